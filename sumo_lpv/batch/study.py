"""Study files: a scenario plus a ``[vary]`` table of scenario keys with lists of values.

    network = "../networks/barcelona_grid"
    duration = 600
    [vary]
    density = [10, 40, 80, 160]
    seed = [1, 2, 3, 4, 5]
    "planner.max_speed" = [8.33, 13.89]   # a key of a table, dotted

Every run is an ordinary scenario: the study's keys, then its values of the varied keys.
Runs are numbered in the order of ``itertools.product`` over the [vary] keys as written.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass
from pathlib import Path

from sumo_lpv.config import read_toml, scenario_from_dict
from sumo_lpv.errors import ConfigError


@dataclass(frozen=True)
class RunSpec:
    index: int
    name: str  # folder name, e.g. "003_density=40_seed=2"
    varied: dict  # {key: value}
    data: dict  # the run's scenario as TOML data


@dataclass(frozen=True)
class Study:
    path: Path
    name: str
    base: Path  # folder that relative paths in the study are relative to
    varied_keys: tuple[str, ...]
    runs: tuple[RunSpec, ...]
    scheduler: str
    workers: int | None


def _set(data: dict, key: str, value) -> dict:
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
    if "." in key:
        table, sub = key.split(".", 1)
        out.setdefault(table, {})
        out[table] = dict(out[table])
        out[table][sub] = value
    else:
        out[key] = value
    return out


def _slug(value) -> str:
    """A file-name part: lists joined by '+', other characters as single '-' (never '--',
    which SUMO's XML comments reject)."""
    if isinstance(value, list):
        return "+".join(_slug(v) for v in value)
    return re.sub(r"[^A-Za-z0-9.]+", "-", str(value)).strip("-") or "x"


def load_study(path: Path) -> Study:
    """Read and check a study file: every run must be a valid scenario."""
    path = Path(path)
    data = read_toml(path)
    vary = data.pop("vary", None)
    if not isinstance(vary, dict) or not vary:
        raise ConfigError(f"{path}: missing table [vary] (scenario keys with lists of values)")
    for key, values in vary.items():
        if not isinstance(values, list) or not values:
            raise ConfigError(f"{path}: key 'vary.{key}' must be a non-empty list")
    scheduler = data.pop("scheduler", "")
    workers = data.pop("workers", None)
    if not isinstance(scheduler, str):
        raise ConfigError(f"{path}: key 'scheduler' must be an address like tcp://host:8786")
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise ConfigError(f"{path}: key 'workers' must be an integer >= 1, got {workers!r}")
    base = path.resolve().parent
    keys = tuple(vary)
    runs = []
    for index, values in enumerate(itertools.product(*(vary[k] for k in keys))):
        run = data
        for key, value in zip(keys, values, strict=True):
            run = _set(run, key, value)
        varied = dict(zip(keys, values, strict=True))
        scenario_from_dict(run, f"{path} (run {index}: {varied})", base)  # validates
        name = f"{index:03d}_" + "_".join(f"{_slug(k)}={_slug(v)}" for k, v in varied.items())
        runs.append(RunSpec(index, name, varied, run))
    name = data.get("name") or path.stem
    return Study(path, name, base, keys, tuple(runs), scheduler, workers)
