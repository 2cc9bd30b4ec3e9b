"""sumo-lpv: gain-scheduling LPV cascade control of automated vehicles in Eclipse SUMO.

The control core (``vehicle``, ``lpv``, ``control``, ``planning``) never imports SUMO; only
``sumo_lpv.sumo`` does. Inside the package every quantity is SI and every angle is in radians,
counter-clockwise from the world x axis.
"""

from sumo_lpv.compile_cache import use_source_keyed_cache

__version__ = "0.1.0"

use_source_keyed_cache()


def attach(api, vehicle_id, planner=None, controller=None, net_file=None):
    """Drive ``vehicle_id`` of a running traci / libsumo simulation (see ``sumo_lpv.plugin``)."""
    from sumo_lpv.plugin import attach as _attach

    return _attach(api, vehicle_id, planner, controller, net_file)
