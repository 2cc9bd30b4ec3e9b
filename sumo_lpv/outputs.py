"""Run outputs: the trajectory CSV (written and flushed as it goes), summary and config."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import tomli_w

TRAJECTORY_COLUMNS = (
    "time_s", "x_m", "y_m", "yaw_rad", "speed_mps", "slip_rad", "yaw_rate_radps", "force_n",
    "steer_rad", "x_ref_m", "y_ref_m", "yaw_ref_rad", "speed_ref_mps", "yaw_rate_ref_radps",
    "err_long_m", "err_lat_m", "err_yaw_rad", "edge", "lane", "leader_id", "leader_gap_m",
    "tls_state",
)
FLUSH_EVERY = 50  # rows


class TrajectoryWriter:
    """Appends rows to ``trajectory.csv``; flushes every ``FLUSH_EVERY`` rows and on close."""

    def __init__(self, path: Path) -> None:
        self._file = open(path, "w", newline="")  # noqa: SIM115 (closed in close())
        self._csv = csv.writer(self._file)
        self._csv.writerow(TRAJECTORY_COLUMNS)
        self._rows = 0

    def write(self, row: tuple) -> None:
        self._csv.writerow(_fmt(v) for v in row)
        self._rows += 1
        if self._rows % FLUSH_EVERY == 0:
            self._file.flush()

    def close(self) -> None:
        if not self._file.closed:
            self._file.flush()
            self._file.close()


def _fmt(value):
    if isinstance(value, float):
        if math.isinf(value):
            return ""
        return f"{value:.6f}"
    return value


def write_json(path: Path, data: dict) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    tmp.replace(path)


def write_toml(path: Path, data: dict) -> None:
    def clean(value):
        if isinstance(value, dict):
            return {k: clean(v) for k, v in value.items() if v is not None}
        return value

    path.write_text(tomli_w.dumps(clean(data)))
