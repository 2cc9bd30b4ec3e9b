"""Running a study: every run in its own process (libsumo holds one simulation per process),
on a local process pool or a Dask cluster; results.csv rewritten after every run."""

from __future__ import annotations

import csv
import json
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from pathlib import Path

from sumo_lpv.batch.study import RunSpec, Study

DONE_STATUSES = ("completed", "duration_reached", "ego_removed")
SUMMARY_KEYS = (
    "status", "route_completed", "sim_time_s", "wall_time_s", "distance_m", "route_length_m",
    "time_to_complete_s", "mean_speed_mps", "rmse_speed_mps", "rmse_yaw_rate_radps",
    "rmse_lat_m", "max_abs_lat_m", "max_abs_speed_err_mps", "collisions",
    "red_light_violations", "teleports", "off_lane_steps", "saturated_steps",
    "scheduling_clamped_steps", "mean_vehicles", "rms_jerk_mps3",
)
TIMING_KEYS = ("wall_time_s",)


def run_one(spec: RunSpec, base: str, run_dir: str) -> dict:
    """Execute one run (in a worker); never raises: failures come back as a row."""
    from sumo_lpv.config import scenario_from_dict
    from sumo_lpv.run import execute

    start = time.perf_counter()
    try:
        data = dict(spec.data)
        data.setdefault("output", {})
        data["output"] = {"plots": False, **data["output"]}
        scenario = scenario_from_dict(data, f"run {spec.name}", Path(base))
        summary = execute(scenario, Path(run_dir)).summary
        return {"index": spec.index, "summary": summary, "error": ""}
    except Exception as exc:
        message = f"{type(exc).__name__}: {exc}".splitlines()[0][:500]
        return {"index": spec.index, "summary": {"wall_time_s": time.perf_counter() - start},
                "error": message}


def finished_summary(run_dir: Path) -> dict | None:
    """The run's summary if it ran to an end, else None (missing, failed, interrupted)."""
    try:
        summary = json.loads((run_dir / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    return summary if summary.get("status") in DONE_STATUSES else None


IDENTITY_KEYS = ("controller", "density", "seed")  # always in a row, varied or not


def _identity(study: Study, spec: RunSpec, summary: dict) -> dict:
    """Controller, density and seed of a run: as the run reported them, else as asked."""
    return {k: summary.get(k, spec.data.get(k, "")) for k in IDENTITY_KEYS
            if k not in study.varied_keys}


def _columns(study: Study) -> list[str]:
    fixed = [k for k in IDENTITY_KEYS if k not in study.varied_keys]
    return ["run", *study.varied_keys, *fixed, *SUMMARY_KEYS, "run_status", "error"]


def _row(study: Study, spec: RunSpec, summary: dict, error: str) -> dict:
    row = {"run": spec.name, **{k: spec.varied[k] for k in study.varied_keys},
           **_identity(study, spec, summary)}
    row.update({k: summary.get(k) for k in SUMMARY_KEYS})
    row["status"] = "failed" if error else "ok"
    row["run_status"] = summary.get("status", "")
    row["error"] = error
    return row


def write_results(path: Path, study: Study, rows: dict[int, dict]) -> None:
    columns = _columns(study)
    tmp = path.with_suffix(".tmp")
    with open(tmp, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        for index in sorted(rows):
            writer.writerow({k: "" if v is None else v for k, v in rows[index].items()})
    tmp.replace(path)


def run_study(study: Study, out_dir: Path, workers: int | None = None,
              scheduler: str = "", progress: bool = True) -> list[dict]:
    """Run every unfinished run of ``study`` into ``out_dir``; return the rows in order."""
    out_dir.mkdir(parents=True, exist_ok=True)
    rows: dict[int, dict] = {}
    todo = []
    for spec in study.runs:
        summary = finished_summary(out_dir / spec.name)
        if summary is not None:
            rows[spec.index] = _row(study, spec, summary, "")
        else:
            todo.append(spec)
    results = out_dir / "results.csv"
    write_results(results, study, rows)
    bar = _bar(len(study.runs), len(rows), progress)
    failed = 0
    specs = {spec.index: spec for spec in todo}
    for outcome in _execute(todo, study, out_dir, workers, scheduler or study.scheduler):
        spec = specs[outcome["index"]]
        rows[spec.index] = _row(study, spec, outcome["summary"], outcome["error"])
        failed += bool(outcome["error"])
        write_results(results, study, rows)
        if bar is not None:
            bar.set_postfix(failed=failed, remaining=len(study.runs) - len(rows))
            bar.update(1)
    if bar is not None:
        bar.close()
    return [rows[i] for i in sorted(rows)]


def _bar(total: int, done: int, enabled: bool):
    if not enabled:
        return None
    import sys

    from tqdm import tqdm

    return tqdm(total=total, initial=done, unit="run", file=sys.stderr, disable=None)


def _execute(todo: list[RunSpec], study: Study, out_dir: Path, workers: int | None,
             scheduler: str):
    """Yield outcomes as runs finish, from a Dask cluster or a local process pool."""
    if not todo:
        return
    args = [(spec, str(study.base), str(out_dir / spec.name)) for spec in todo]
    if scheduler:
        from dask.distributed import Client
        from dask.distributed import as_completed as dask_completed

        with Client(scheduler) as client:
            futures = [client.submit(run_one, *a, pure=False) for a in args]
            for future in dask_completed(futures):
                yield future.result()
        return
    count = workers or study.workers or os.cpu_count() or 1
    with ProcessPoolExecutor(max_workers=min(count, len(todo)),
                             mp_context=get_context("spawn")) as pool:
        futures = [pool.submit(run_one, *a) for a in args]
        for future in as_completed(futures):
            yield future.result()
