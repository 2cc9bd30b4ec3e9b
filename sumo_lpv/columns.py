"""The columns of every log: the closed-loop harness's, the inner loop's and trajectory.csv.

One row per sample: the plant state before the sample (CoG, world frame, radians), the
commands, the reference and the errors in the body frame (the paper's eq. 9); a run's
trajectory adds where SUMO had the ego and what it saw.
"""

from __future__ import annotations

TRACKING_COLUMNS = (
    "x_m", "y_m", "yaw_rad", "speed_mps", "slip_rad", "yaw_rate_radps", "force_n",
    "steer_rad", "x_ref_m", "y_ref_m", "yaw_ref_rad", "speed_ref_mps", "yaw_rate_ref_radps",
    "err_long_m", "err_lat_m", "err_yaw_rad",
)
"""One inner sample: state (6), commands (2), reference (5), errors (3)."""

LOG_COLUMNS = ("time_s", *TRACKING_COLUMNS)
"""A timed sample: the closed-loop harness's log, and the numeric part of a trajectory row."""

CONTEXT_COLUMNS = ("edge", "lane", "leader_id", "leader_gap_m", "tls_state")
"""What SUMO reported at that step (labels, and the leader gap in m)."""

TRAJECTORY_COLUMNS = (*LOG_COLUMNS, *CONTEXT_COLUMNS)
"""The columns of trajectory.csv."""

COLUMN = {name: index for index, name in enumerate(TRAJECTORY_COLUMNS)}
"""Index of each trajectory column in a row."""

FLEET_COLUMNS = ("time_s", "vehicle_id", *TRACKING_COLUMNS, "edge", "lane",
                 "lane_offset_m", "leader_gap_m")
"""Columns of fleet_trajectory.parquet; ``lane_offset_m``: SUMO's lateral position of the
front bumper from its lane's centre."""

FLEET_SUMMARY_KEYS = (
    "fleet_vehicles", "fleet_refused", "fleet_collisions", "fleet_red_light_violations",
    "fleet_off_lane_steps", "fleet_rmse_lat_m", "fleet_max_abs_lat_m", "fleet_lane_changes",
    "fleet_planned_lane_changes",
    *(f"traffic_{group}_{figure}" for group in ("automated", "human")
      for figure in ("trips", "unfinished", "mean_duration_s", "mean_time_loss_s",
                     "mean_waiting_time_s", "mean_stops")),
)
"""The summary keys of a fleet and of the traffic (also results.csv columns of a study)."""
