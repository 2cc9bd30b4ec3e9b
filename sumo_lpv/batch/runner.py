"""Running a study: every run in a process of its own (libsumo holds one simulation per
process, and a run that dies, killed or out of memory or crashed inside SUMO, must take
nothing else with it), at most ``workers`` at a time locally or on the workers of a Dask
cluster; results.csv rewritten after every run."""

from __future__ import annotations

import csv
import json
import os
import pickle
import signal
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

from sumo_lpv.batch.study import RunSpec, Study
from sumo_lpv.columns import FLEET_SUMMARY_KEYS
from sumo_lpv.errors import SchedulerError, one_line
from sumo_lpv.planning.junction import JUNCTION_DECISIONS

# how a run that ran to an end ended: a resumed study keeps these runs (a "stuck" run gives
# the same result again; re-running one threw its trajectory away for nothing)
DONE_STATUSES = ("completed", "duration_reached", "ego_removed", "stuck")
SUMMARY_KEYS = (
    "status", "route_completed", "sim_time_s", "wall_time_s", "distance_m", "route_length_m",
    "time_to_complete_s", "mean_speed_mps", "rmse_speed_mps", "rmse_yaw_rate_radps",
    "rmse_lat_m", "max_abs_lat_m", "max_abs_speed_err_mps", "collisions",
    "red_light_violations", "teleports", "off_lane_steps", "saturated_steps",
    "scheduling_clamped_steps", "mean_vehicles", "rms_jerk_mps3", "ssm_conflicts",
    "ssm_serious_conflicts", "ssm_ttc_conflicts", "min_ttc_s", "min_pet_s", "max_drac_mps2",
    "lane_changes", "speed_lane_changes", "planned_lane_changes",
    *(f"junction_{kind}" for kind in JUNCTION_DECISIONS),
    *FLEET_SUMMARY_KEYS,
)
TIMING_KEYS = ("wall_time_s",)
CONNECT_TIMEOUT_S = 3  # a scheduler that does not answer within this is unreachable
_running: set[subprocess.Popen] = set()  # the run processes this process started
_running_lock = threading.Lock()


def run_one(spec: RunSpec, base: str, run_dir: str) -> dict:
    """Execute one run in this process; never raises: failures come back as a row."""
    from sumo_lpv.config import scenario_from_dict
    from sumo_lpv.run import execute

    start = time.perf_counter()
    try:
        data = dict(spec.data)
        data.setdefault("output", {})
        data["output"] = {"plots": False, **data["output"]}
        scenario = scenario_from_dict(data, f"run {spec.name}", Path(base))
        summary = execute(scenario, Path(run_dir), overwrite=True).summary
        return {"index": spec.index, "summary": summary, "error": ""}
    except Exception as exc:
        message = f"{type(exc).__name__}: {one_line(exc, 500)}"
        return {"index": spec.index, "summary": {"wall_time_s": time.perf_counter() - start},
                "error": message}


def run_isolated(spec: RunSpec, base: str, run_dir: str) -> dict:
    """``run_one`` in a child process (``python -m sumo_lpv.batch.child``); a child that
    dies without an answer gives a failed row with the reason, and a summary.json saying
    so in its run folder."""
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="sumo-lpv-run-") as tmp:
        task, answer = Path(tmp) / "task.pkl", Path(tmp) / "outcome.pkl"
        task.write_bytes(pickle.dumps((spec, base, run_dir)))
        # run_dir on the command line only names the process for ps / top
        process = subprocess.Popen(
            [sys.executable, "-m", "sumo_lpv.batch.child", str(task), str(answer), run_dir],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        with _running_lock:
            _running.add(process)
        try:
            _, stderr = process.communicate()
        finally:
            with _running_lock:
                _running.discard(process)
        if answer.exists():
            return pickle.loads(answer.read_bytes())
    reason = _death_reason(process.returncode, stderr)
    _record_death(spec, Path(run_dir), reason)
    return {"index": spec.index, "summary": {"wall_time_s": time.perf_counter() - start},
            "error": reason}


def _death_reason(returncode: int, stderr: str) -> str:
    if returncode < 0:
        try:
            name = signal.Signals(-returncode).name
        except ValueError:  # a signal without a name (real-time signals)
            name = f"signal {-returncode}"
        cause = {"SIGKILL": " (killed, e.g. out of memory)",
                 "SIGSEGV": " (a crash inside SUMO or a compiled library)"}.get(name, "")
        return f"WorkerDied: the run's process was ended by {name}{cause}"
    lines = [line for line in stderr.strip().splitlines() if line.strip()]
    last = f": {lines[-1].strip()[:300]}" if lines else ""
    return f"WorkerDied: the run's process exited with code {returncode}{last}"


def _record_death(spec: RunSpec, run_dir: Path, reason: str) -> None:
    """A summary.json of status ``failed`` in the run folder (if the run made one), so that
    the folder never looks like an earlier or a finished run."""
    from sumo_lpv.outputs import write_json

    if run_dir.is_dir():
        write_json(run_dir / "summary.json", {"status": "failed", "error": reason,
                                               "run": spec.name})


def terminate_runs() -> None:
    """Ask every run process still going to end (SIGTERM: it writes its summary)."""
    with _running_lock:
        for process in _running:
            if process.poll() is None:
                process.terminate()


def finished_summary(run_dir: Path) -> dict | None:
    """The run's summary if it ran to an end, else None (missing, failed, interrupted)."""
    try:
        summary = json.loads((run_dir / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(summary, dict):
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
    """Run every unfinished run of ``study`` into ``out_dir``; return the rows in order.

    SchedulerError (before anything is written) when the Dask scheduler address is
    malformed or does not answer within CONNECT_TIMEOUT_S.
    """
    address = scheduler or study.scheduler
    client = connect(address, "option '--scheduler'" if scheduler else
                     f"{study.path}: key 'scheduler'") if address else None
    try:
        return _run_all(study, out_dir, workers, client, progress)
    finally:
        if client is not None:
            client.close()


def _run_all(study: Study, out_dir: Path, workers: int | None, client,
             progress: bool) -> list[dict]:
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
    count = workers or study.workers or os.cpu_count() or 1
    for outcome in _execute(todo, study, out_dir, count, client):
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


def connect(address: str, where: str):
    """A Dask client of the scheduler at ``address``; SchedulerError naming ``where``."""
    from distributed import Client
    from distributed.comm import parse_address
    from distributed.comm.addressing import parse_host_port
    from distributed.comm.registry import backends

    expected = "an address like tcp://host:8786"
    try:
        scheme, location = parse_address(address)
        if scheme not in backends:
            raise ValueError(f"unknown scheme '{scheme}'")
        if scheme != "inproc":
            parse_host_port(location)
    except ValueError as exc:
        raise SchedulerError(f"{where} must be {expected}, got {address!r} "
                             f"({one_line(exc)})") from None
    try:
        return Client(address, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError) as exc:
        raise SchedulerError(f"{where}: no Dask scheduler answers at {address} within "
                             f"{CONNECT_TIMEOUT_S} s ({one_line(exc)})") from None


def _bar(total: int, done: int, enabled: bool):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, initial=done, unit="run", file=sys.stderr, disable=None)


def _execute(todo: list[RunSpec], study: Study, out_dir: Path, count: int, client):
    """Yield outcomes as runs finish, from a Dask cluster or ``count`` local slots."""
    if not todo:
        return
    args = [(spec, str(study.base), str(out_dir / spec.name)) for spec in todo]
    if client is not None:
        from distributed import as_completed as dask_completed

        tasks = {client.submit(run_isolated, *a, pure=False): a[0] for a in args}
        try:
            for task in dask_completed(tasks):
                yield _dask_outcome(task, tasks[task])
        finally:
            client.cancel(list(tasks))
        return
    with ThreadPoolExecutor(max_workers=min(count, len(todo))) as pool:
        futures = [pool.submit(run_isolated, *a) for a in args]
        try:
            for future in as_completed(futures):
                yield future.result()
        finally:
            for future in futures:
                future.cancel()
            terminate_runs()


def _dask_outcome(future, spec: RunSpec) -> dict:
    """The outcome of a Dask task; a lost task (its worker died again and again) as a row."""
    try:
        return future.result()
    except Exception as exc:
        return {"index": spec.index, "summary": {},
                "error": f"{type(exc).__name__}: {one_line(exc, 500)}"}
