"""The SUMO boundary: the only package that imports libsumo, traci or sumolib.

SUMO's conventions live here and nowhere else: navigation degrees (clockwise from north),
front-bumper positions, lane indices, its binaries and file formats.
"""
