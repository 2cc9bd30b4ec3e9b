"""sumo-lpv: gain-scheduling LPV cascade control of automated vehicles in Eclipse SUMO.

The control core (``vehicle``, ``lpv``, ``control``, ``planning``) never imports SUMO; only
``sumo_lpv.sumo`` does. Inside the package every quantity is SI and every angle is in radians,
counter-clockwise from the world x axis.
"""

__version__ = "0.1.0"
