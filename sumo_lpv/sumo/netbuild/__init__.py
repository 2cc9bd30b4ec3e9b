"""Builders of the shipped SUMO networks: plain XML written by code, then netconvert.

Each builder writes its plain node/edge (and traffic-light) files into the network folder
and runs the installed netconvert on them; ``build(name, folder)`` rebuilds a shipped
network byte for byte (netconvert's time stamp is replaced by a fixed line).
"""

from sumo_lpv.sumo.netbuild.build import BUILDERS, build

__all__ = ["BUILDERS", "build"]
