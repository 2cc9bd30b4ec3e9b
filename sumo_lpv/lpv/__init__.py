"""LPV models, polytopes, LMI synthesis and verification, and the shipped gain design.

Only ``synthesis`` imports cvxpy (and only when called), so loading a design costs no solver.
"""
