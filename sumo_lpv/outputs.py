"""Run outputs: the trajectory CSV (written and flushed as it goes), summary and config;
reading sumo-lpv's CSV files back."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import TYPE_CHECKING

import tomli_w

from sumo_lpv.columns import LOG_COLUMNS, TRAJECTORY_COLUMNS
from sumo_lpv.errors import DataFileError
from sumo_lpv.interrupts import interrupts_deferred

if TYPE_CHECKING:
    import pandas as pd

NUMERIC_COLUMNS = len(LOG_COLUMNS)  # numbers first, then the labels of CONTEXT_COLUMNS
FLUSH_EVERY = 50  # rows
_NUMBERS = ",".join(["%.6f"] * NUMERIC_COLUMNS)


class TrajectoryWriter:
    """Appends rows to ``trajectory.csv`` (numbers with 6 decimals, infinity as an empty
    field); formats, writes and flushes them every ``FLUSH_EVERY`` rows and on close."""

    def __init__(self, path: Path) -> None:
        self._file = open(path, "w", newline="")  # noqa: SIM115 (closed in close())
        csv.writer(self._file).writerow(TRAJECTORY_COLUMNS)
        self._pending: list[tuple] = []

    def write(self, row: tuple) -> None:
        self._pending.append(row)
        if len(self._pending) >= FLUSH_EVERY:
            self.flush()

    def flush(self) -> None:
        """Write the pending rows; a signal meanwhile is raised once they are written and no
        longer pending (else close() would write them again)."""
        with interrupts_deferred():
            self._file.write("".join(_line(row) for row in self._pending))
            self._pending.clear()
            self._file.flush()

    def close(self) -> None:
        if not self._file.closed:
            self.flush()
            self._file.close()


def _line(row: tuple) -> str:
    numbers = _NUMBERS % row[:NUMERIC_COLUMNS]
    if "inf" in numbers:
        numbers = ",".join(_number(v) for v in row[:NUMERIC_COLUMNS])
    edge, lane, leader_id, leader_gap, tls_state = row[NUMERIC_COLUMNS:]
    return (f"{numbers},{_text(edge)},{lane},{_text(leader_id)},{_number(leader_gap)},"
            f"{_text(tls_state)}\r\n")


def _number(value: float) -> str:
    return "" if math.isinf(value) else f"{value:.6f}"


def _text(value: str) -> str:
    if "," in value or '"' in value or "\n" in value or "\r" in value:
        return '"' + value.replace('"', '""') + '"'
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


def read_table(path: Path, what: str, required: tuple[str, ...]) -> pd.DataFrame:
    """A CSV file sumo-lpv wrote (``what``: "a run's trajectory.csv", ...) with the
    ``required`` columns and at least one row; DataFileError naming the file otherwise."""
    import pandas as pd

    try:
        table = pd.read_csv(path)
    except pd.errors.EmptyDataError:
        raise DataFileError(f"{path}: empty file (expected {what})") from None
    except (pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{path}: not a CSV file ({type(exc).__name__}; expected "
                            f"{what})") from None
    missing = [c for c in required if c not in table.columns]
    if missing:
        raise DataFileError(f"{path}: not {what} (no column '{missing[0]}')")
    if table.empty:
        raise DataFileError(f"{path}: holds no rows yet")
    return table
