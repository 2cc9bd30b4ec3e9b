"""Faults: signals, a failed run into a finished folder, the same --out twice, killed batch
workers (local and Dask), an unreachable scheduler, a corrupt design cache."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import psutil
import pytest

from sumo_lpv.batch.runner import run_study
from sumo_lpv.batch.study import load_study
from sumo_lpv.cli import main
from sumo_lpv.interrupts import Interrupted, interrupt_on_termination
from sumo_lpv.outputs import FLUSH_EVERY, NUMERIC_COLUMNS, TRAJECTORY_COLUMNS, TrajectoryWriter

QUIET = ("--quiet", "--no-plots")


def cli(*args: str, cwd: Path | None = None, **kwargs) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "sumo_lpv.cli", *args], cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            **kwargs)


def summary_of(folder: Path) -> dict:
    return json.loads((folder / "summary.json").read_text())


def straight_run(networks, out: Path, *extra: str) -> int:
    return main(["run", str(networks["straight"]), "--ego-route", "AB,BC", "--duration", "15",
                 "--density", "0", "--out", str(out), *QUIET, *extra])


@pytest.mark.parametrize("signal_number", [signal.SIGTERM, signal.SIGHUP])
def test_a_signal_ends_a_run_like_ctrl_c(signal_number, networks, tmp_path):
    out = tmp_path / "run"
    process = cli("run", str(networks["grid3"]), "--duration", "600", "--density", "0",
                  "--seed", "7", "--out", str(out), *QUIET)
    trajectory = out / "trajectory.csv"
    deadline = time.monotonic() + 120
    while not (trajectory.exists() and trajectory.read_text().count("\n") > 100):
        assert process.poll() is None and time.monotonic() < deadline, process.stderr.read()
        time.sleep(0.1)
    process.send_signal(signal_number)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 128 + signal_number
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "interrupted" in lines[0] and str(out) in lines[0], err
    summary = summary_of(out)
    assert summary["status"] == "interrupted" and summary["sim_time_s"] > 10.0
    with open(trajectory, newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == list(TRAJECTORY_COLUMNS)
    assert len(rows) > 100 and all(len(r) == len(TRAJECTORY_COLUMNS) for r in rows)
    times = [float(r[0]) for r in rows[1:]]
    assert times == sorted(times) and times[-1] <= summary["sim_time_s"]


class _SignalAfterWrite:
    """A trajectory file that sends this process ``signal_number`` just after one write."""

    def __init__(self, file, signal_number: int) -> None:
        self._file, self._signal_number = file, signal_number

    def write(self, text: str) -> int:
        written = self._file.write(text)
        signal_number, self._signal_number = self._signal_number, 0
        if signal_number:
            os.kill(os.getpid(), signal_number)
        return written

    def __getattr__(self, name: str):
        return getattr(self._file, name)


@pytest.mark.skipif(not hasattr(signal, "SIGHUP"), reason="POSIX signals")
def test_a_signal_while_rows_are_written_writes_them_once(tmp_path, own_signals):
    """A signal arriving after a block of rows is written but before it is taken off the
    pending list (CI, issue 11's closing run: 50 rows twice) ends the run with each row once."""
    interrupt_on_termination()
    path = tmp_path / "trajectory.csv"
    writer = TrajectoryWriter(path)
    writer._file = _SignalAfterWrite(writer._file, signal.SIGTERM)
    numbers, context = (0.0,) * (NUMERIC_COLUMNS - 1), ("AB", 0, "", 0.0, "G")
    with pytest.raises(Interrupted) as raised:
        for k in range(1, 2 * FLUSH_EVERY):
            writer.write((k / 10, *numbers, *context))
    writer.close()
    assert raised.value.signal_number == signal.SIGTERM
    with open(path, newline="") as f:
        times = [float(r[0]) for r in list(csv.reader(f))[1:]]
    assert times == [k / 10 for k in range(1, FLUSH_EVERY + 1)]


def test_a_run_failing_into_a_finished_folder_says_failed(networks, tmp_path, capfd,
                                                          own_signals):
    out = tmp_path / "run"
    assert straight_run(networks, out) == 0
    assert summary_of(out)["status"] in ("completed", "duration_reached")
    (out / "plots").mkdir()
    (out / "plots" / "map.png").write_bytes(b"an earlier figure")
    (out / "traffic").mkdir()
    (out / "traffic" / "traffic.rou.xml").write_text("<routes/>")
    (out / "notes.txt").write_text("mine")
    capfd.readouterr()
    bad = tmp_path / "bad.toml"
    bad.write_text(f'network = "{networks["straight"]}"\nduration = 15.0\ndensity = 0.0\n'
                   '[ego]\nroute = ["AB", "BC"]\n[sumo]\nextra_args = ["--no-such-option"]\n')
    assert main(["run", str(bad), "--out", str(out), "--overwrite", *QUIET]) == 2
    lines = capfd.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "no-such-option" in lines[0], lines
    summary = summary_of(out)
    assert summary["status"] == "failed" and "no-such-option" in summary["error"]
    assert not (out / "plots").exists() and not (out / "traffic").exists()
    trajectory = out / "trajectory.csv"
    assert not trajectory.exists() or trajectory.read_text().count("\n") <= 1
    assert (out / "notes.txt").read_text() == "mine"  # not a run's file: left alone


def test_the_same_out_twice_is_refused_unless_overwrite(networks, tmp_path, capfd,
                                                        own_signals):
    out = tmp_path / "run"
    assert straight_run(networks, out) == 0
    first = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    capfd.readouterr()
    assert straight_run(networks, out, "--seed", "2") == 2
    lines = capfd.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "--overwrite" in lines[0]
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == first
    assert straight_run(networks, out, "--seed", "2", "--overwrite") == 0
    assert summary_of(out)["seed"] == 2


def test_the_default_run_folder_names_the_controller(networks, tmp_path, monkeypatch,
                                                     own_signals):
    monkeypatch.chdir(tmp_path)
    for controller in ("lpv", "stanley"):
        assert main(["run", str(networks["straight"]), "--ego-route", "AB,BC", "--duration",
                     "10", "--density", "0", "--controller", controller, *QUIET]) == 0
    runs = sorted(p.name for p in (tmp_path / "runs").iterdir())
    assert runs == ["straight-lpv-seed1", "straight-stanley-seed1"]


def study(tmp_path: Path, networks, seeds: str = "[1, 2]"):
    path = tmp_path / "study.toml"
    path.write_text(f'network = "{networks["grid3"]}"\nname = "kill"\nduration = 60.0\n'
                    f'density = 0.0\n[ego]\nmin_route_length = 300.0\n[vary]\nseed = {seeds}\n')
    return load_study(path)


def kill_when_started(run_dir: Path, stop: threading.Event) -> None:
    """SIGKILL the process running ``run_dir`` as soon as it exists."""
    while not stop.is_set():
        for process in psutil.process_iter(["cmdline"]):
            cmdline = process.info["cmdline"] or []
            if "sumo_lpv.batch.child" in cmdline and str(run_dir) in cmdline:
                process.kill()
                return
        time.sleep(0.05)


def run_with_a_killed_run(the_study, out: Path, **kwargs) -> list[dict]:
    victim = out / the_study.runs[0].name
    stop = threading.Event()
    killer = threading.Thread(target=kill_when_started, args=(victim, stop))
    killer.start()
    try:
        return run_study(the_study, out, progress=False, **kwargs)
    finally:
        stop.set()
        killer.join()


def check_killed_then_resumed(the_study, out: Path, rows: list[dict], **kwargs) -> None:
    assert [r["status"] for r in rows] == ["failed", "ok"]
    assert "SIGKILL" in rows[0]["error"]
    with open(out / "results.csv", newline="") as f:
        assert [r["status"] for r in csv.DictReader(f)] == ["failed", "ok"]
    victim = out / rows[0]["run"]
    if (victim / "summary.json").exists():
        assert summary_of(victim)["status"] == "failed"
    stamp = (out / rows[1]["run"] / "summary.json").stat().st_mtime_ns
    again = run_study(the_study, out, progress=False, **kwargs)
    assert [r["status"] for r in again] == ["ok", "ok"]  # the killed run ran again ...
    assert (out / rows[1]["run"] / "summary.json").stat().st_mtime_ns == stamp  # ... alone


@pytest.mark.slow
def test_a_killed_local_worker_costs_only_its_run(networks, tmp_path):
    the_study, out = study(tmp_path, networks), tmp_path / "out"
    rows = run_with_a_killed_run(the_study, out, workers=2)
    check_killed_then_resumed(the_study, out, rows, workers=2)


@pytest.mark.slow
def test_a_killed_dask_worker_run_costs_only_its_run(networks, tmp_path):
    from dask.distributed import LocalCluster

    the_study, out = study(tmp_path, networks), tmp_path / "out"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        rows = run_with_a_killed_run(the_study, out, scheduler=address)
        check_killed_then_resumed(the_study, out, rows, scheduler=address)


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:1", "foo://x"])
def test_an_unreachable_or_malformed_scheduler_fails_fast(address, networks, tmp_path):
    path = tmp_path / "study.toml"
    path.write_text(f'network = "{networks["grid3"]}"\nduration = 10.0\n[vary]\nseed = [1]\n')
    start = time.monotonic()
    process = cli("batch", str(path), "--scheduler", address, "--out", str(tmp_path / "out"),
                  "--quiet")
    _, err = process.communicate(timeout=60)
    elapsed = time.monotonic() - start
    assert process.returncode == 2 and elapsed < 10.0, (elapsed, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and address in lines[0] and "Traceback" not in err, err
    assert not (tmp_path / "out" / "results.csv").exists()


def test_a_corrupt_cache_entry_is_named_and_recomputed(tmp_path, monkeypatch, shipped_design):
    import dataclasses

    from sumo_lpv.lpv import design as design_module

    settings = dataclasses.replace(shipped_design.settings, kinematic_grid=(9, 7, 3))
    entry = tmp_path / f"{settings.key()}.json"
    for corrupt in ("{not json", json.dumps({"settings": {}}), "[]"):
        entry.write_text(corrupt)
        solved = dataclasses.replace(shipped_design, settings=settings)
        monkeypatch.setattr(design_module, "synthesize_design", lambda s, d=solved: d)
        with pytest.warns(UserWarning, match=str(entry)):
            loaded = design_module.load_design(settings, cache=tmp_path)
        assert loaded is solved
        assert design_module.Design.load(entry).settings.key() == settings.key()  # rewritten


@pytest.mark.slow
def test_the_runs_of_a_killed_study_end_with_it(networks, tmp_path):
    """No orphan keeps writing a run folder that a resumed study (or a Dask retry) reuses."""
    laps = ", ".join(['"north", "south"'] * 30)
    path = tmp_path / "study.toml"
    path.write_text(f'network = "{networks["ring"]}"\nduration = 1500.0\ndensity = 0.0\n'
                    f'[ego]\nroute = [{laps}]\n[vary]\nseed = [1, 2]\n')
    out = tmp_path / "out"
    study = cli("batch", str(path), "--workers", "2", "--out", str(out), "--quiet")
    deadline = time.monotonic() + 120
    trajectories = [out / f"00{i}_seed={i + 1}" / "trajectory.csv" for i in range(2)]
    while not all(t.exists() and t.read_text().count("\n") > 100 for t in trajectories):
        assert study.poll() is None and time.monotonic() < deadline, study.stderr.read()
        time.sleep(0.1)
    study.kill()
    study.wait()

    def orphans() -> list[psutil.Process]:
        return [p for p in psutil.process_iter(["cmdline"])
                if "sumo_lpv.batch.child" in (p.info["cmdline"] or [])
                and any(str(out) in part for part in p.info["cmdline"])]

    deadline = time.monotonic() + 30
    while orphans():
        assert time.monotonic() < deadline, "a run outlived its study"
        time.sleep(0.2)
    for trajectory in trajectories:
        assert summary_of(trajectory.parent)["status"] == "interrupted"
