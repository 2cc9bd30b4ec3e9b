"""Controllers by name: ``make_controller("pure-pursuit")``."""

from __future__ import annotations

from sumo_lpv.control.base import Controller

LQR_OPERATING_POINT = (8.0, 0.0)  # m/s, rad/s: 8 m/s straight
NAMES = ("lpv", "lpv-paper", "pure-pursuit", "stanley", "lqr", "sumo")
"""Every controller; "sumo" leaves the ego to SUMO's own driver model (no plant)."""


def make_controller(name: str, delays_s: tuple[float, float] = (0.0, 0.0)) -> Controller:
    """A fresh controller; ValueError for an unknown name or for "sumo". ``delays_s``
    (force, steering) are the actuators' delays [s], which the LPV cascade predicts over."""
    from sumo_lpv.control.cascade import LPVCascade
    from sumo_lpv.control.geometric import PurePursuit, Stanley
    from sumo_lpv.lpv.design import load_design

    if name == "lpv":
        return LPVCascade(delays_s=delays_s)
    if name == "lpv-paper":
        return LPVCascade.paper()
    if name == "lqr":
        return LPVCascade(operating_point=LQR_OPERATING_POINT, delays_s=delays_s)
    params = load_design().settings.vehicle
    if name == "pure-pursuit":
        return PurePursuit(params)
    if name == "stanley":
        return Stanley(params)
    raise ValueError(f"no plant controller named {name!r}; expected one of {NAMES}")
