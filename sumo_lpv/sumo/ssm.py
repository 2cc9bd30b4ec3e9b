"""Surrogate safety measures of the ego from SUMO's SSM device (``device.ssm``).

SUMO logs a *conflict* whenever an encounter of the equipped vehicle with another one
passes a threshold: time to collision (TTC) below ``THRESHOLDS["TTC"]``, deceleration
rate to avoid a crash (DRAC) above its threshold, or post-encroachment time (PET) at a
junction below its threshold (SUMO's defaults: 3 s, 3 m/s^2, 2 s). A conflict counts as
*serious* here when its minimum TTC is below ``SERIOUS_TTC`` (1.5 s, the usual
threshold for a critical rear-end or crossing encounter in the SSM literature) or its PET
below ``SERIOUS_PET`` (1 s); the TTC part alone is counted too (``ttc_conflicts``), the
measure issue 12's target is set in. PET is only known at junctions SUMO has right-of-way
data for.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import NamedTuple

THRESHOLDS = {"TTC": 3.0, "DRAC": 3.0, "PET": 2.0}  # s, m/s^2, s: logged beyond these
SERIOUS_TTC = 1.5  # s
SERIOUS_PET = 1.0  # s


def ssm_options(vehicle_id: str, output: Path) -> list[str]:
    """SUMO options that equip ``vehicle_id`` alone with the device, writing to ``output``.

    ``explicit`` alone: with ``--device.ssm.deterministic`` as well, SUMO 1.28 equips every
    vehicle (measured on barcelona_grid at density 120: 527 equipped vehicles, each
    conflict of the ego logged twice, and the whole run 3.6 times slower)."""
    return ["--device.ssm.explicit", vehicle_id,
            "--device.ssm.measures", " ".join(THRESHOLDS),
            "--device.ssm.thresholds", " ".join(str(v) for v in THRESHOLDS.values()),
            "--device.ssm.file", str(output)]


class SafetyMeasures(NamedTuple):
    """The ego's conflicts over a run (None where no conflict had the measure)."""

    conflicts: int  # every logged conflict
    serious_conflicts: int  # TTC < SERIOUS_TTC or PET < SERIOUS_PET
    ttc_conflicts: int  # TTC < SERIOUS_TTC
    min_ttc_s: float | None
    min_pet_s: float | None
    max_drac_mps2: float | None


def read_safety_measures(output: Path, vehicle_id: str) -> SafetyMeasures:
    """The measures of the conflicts that ``vehicle_id``'s own device logged in the SSM
    ``output`` file (where other vehicles carry the device too, e.g. by a user's .sumocfg,
    their log of the same encounter is not counted twice); no file (SUMO writes it when it
    closes) or no conflicts: zero counts."""
    ttc: list[float] = []
    pet: list[float] = []
    drac: list[float] = []
    conflicts = serious = close = 0
    text = output.read_text() if output.is_file() else ""
    # from the root element on: SUMO's header comment repeats the options, and a "--" in a
    # path there would make the comment, and so the file, malformed XML
    start = text.find("<SSMLog")
    if start >= 0:
        for conflict in ET.fromstring(text[start:]).iter("conflict"):
            if conflict.get("ego") != vehicle_id:
                continue
            conflicts += 1
            t, p = _value(conflict, "minTTC"), _value(conflict, "PET")
            d = _value(conflict, "maxDRAC")
            ttc += [t] if t is not None else []
            pet += [p] if p is not None else []
            drac += [d] if d is not None else []
            close += t is not None and t < SERIOUS_TTC
            serious += ((t is not None and t < SERIOUS_TTC)
                        or (p is not None and p < SERIOUS_PET))
    return SafetyMeasures(conflicts, serious, close, min(ttc, default=None),
                          min(pet, default=None), max(drac, default=None))


def _value(conflict: ET.Element, measure: str) -> float | None:
    element = conflict.find(measure)
    text = element.get("value", "NA") if element is not None else "NA"
    try:
        value = float(text)
    except ValueError:  # "NA": not measured in this conflict
        return None
    # SUMO writes its INVALID_DOUBLE (-DBL_MAX, -1.79e308) where it could not compute a
    # measure (seen for PET of a moveToXY ego); every measure here is >= 0
    return value if math.isfinite(value) and value >= 0.0 else None
