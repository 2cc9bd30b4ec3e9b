"""Traffic-level figures from SUMO's own trip records (``--tripinfo-output``).

SUMO writes one ``<tripinfo>`` per vehicle when it arrives and, with
``--tripinfo-output.write-unfinished``, one for each vehicle still under way when the
simulation closes (``arrival="-1"``). Durations, time loss and waiting time are SUMO's
(s); ``waitingCount`` is the number of stops (SUMO counts a stop each time the speed
drops below 0.1 m/s).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Collection
from pathlib import Path

import numpy as np
import pandas as pd

FIGURES = ("duration", "timeLoss", "waitingTime", "waitingCount")
NAMES = {"duration": "mean_duration_s", "timeLoss": "mean_time_loss_s",
         "waitingTime": "mean_waiting_time_s", "waitingCount": "mean_stops"}


def tripinfo_args(path: Path) -> list[str]:
    """SUMO options that write every trip, finished or not, to ``path``."""
    return ["--tripinfo-output", str(path), "--tripinfo-output.write-unfinished", "true"]


def read_tripinfo(path: Path) -> pd.DataFrame:
    """One row per vehicle: id, the ``FIGURES`` and ``arrived`` (finished its trip)."""
    rows = []
    if path.is_file():
        for _, element in ET.iterparse(path):
            if element.tag == "tripinfo":
                rows.append((element.get("id"), *(float(element.get(f, "nan")) for f in FIGURES),
                             float(element.get("arrival", "-1")) >= 0))
                element.clear()
    return pd.DataFrame(rows, columns=["id", *FIGURES, "arrived"])


def traffic_figures(trips: pd.DataFrame, automated: Collection[str],
                    exclude: Collection[str] = ()) -> dict[str, float | int | None]:
    """Means over the finished trips of the ``automated`` vehicles and of the others
    (human-driven, SUMO's driver), without ``exclude``: keys ``traffic_<group>_<figure>``,
    with the counts of finished and unfinished trips."""
    trips = trips[~trips["id"].isin(list(exclude))]
    is_automated = trips["id"].isin(list(automated))
    out: dict[str, float | int | None] = {}
    for group, frame in (("automated", trips[is_automated]), ("human", trips[~is_automated])):
        done = frame[frame["arrived"]]
        out[f"traffic_{group}_trips"] = len(done)
        out[f"traffic_{group}_unfinished"] = int(len(frame) - len(done))
        for figure in FIGURES:
            value = done[figure].mean() if len(done) else np.nan
            out[f"traffic_{group}_{NAMES[figure]}"] = None if np.isnan(value) else float(value)
    return out
