"""Batch studies: product of values, failures recorded, resumable, Dask = local pool."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from sumo_lpv.batch.report import write_report
from sumo_lpv.batch.runner import TIMING_KEYS, finished_summary, run_study
from sumo_lpv.batch.study import load_study
from sumo_lpv.config import ConfigError, load_scenario, read_toml


def study_file(folder: Path, net: Path, vary: str) -> Path:
    path = folder / "study.toml"
    path.write_text(f'network = "{net}"\nname = "tiny"\nduration = 60.0\n'
                    f'[ego]\nmin_route_length = 300.0\n[vary]\n{vary}')
    return path


def read(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("status, done", [
    ("completed", True), ("duration_reached", True), ("ego_removed", True), ("stuck", True),
    ("interrupted", False), ("failed", False)])
def test_a_resumed_study_keeps_every_run_that_ran_to_an_end(tmp_path, status, done):
    (tmp_path / "summary.json").write_text(f'{{"status": "{status}"}}')
    assert (finished_summary(tmp_path) is not None) == done


@pytest.mark.slow
def test_two_by_two_study_on_two_workers_then_resume(networks, tmp_path):
    study = load_study(study_file(tmp_path, networks["grid3"],
                                  "density = [0, 30]\nseed = [1, 2]\n"))
    assert [r.varied for r in study.runs] == [
        {"density": 0, "seed": 1}, {"density": 0, "seed": 2},
        {"density": 30, "seed": 1}, {"density": 30, "seed": 2}]
    out = tmp_path / "out"
    rows = run_study(study, out, workers=2, progress=False)
    assert len(rows) == 4 and all(r["status"] == "ok" for r in rows)
    table = read(out / "results.csv")
    assert [(r["density"], r["seed"]) for r in table] == [("0", "1"), ("0", "2"),
                                                           ("30", "1"), ("30", "2")]
    assert all(r["controller"] == "lpv" and r["rmse_lat_m"] for r in table)
    stamps = {p: p.stat().st_mtime_ns for p in out.glob("*/summary.json")}
    assert len(stamps) == 4
    again = run_study(study, out, workers=2, progress=False)
    assert again == rows  # nothing ran again ...
    assert {p: p.stat().st_mtime_ns for p in out.glob("*/summary.json")} == stamps
    written = write_report(out)
    assert (out / "report.md").read_text().count("| lpv |") == 2
    assert any(p.name == "rmse_lat_m.png" for p in written)


@pytest.mark.slow
def test_a_failing_run_is_recorded_and_the_rest_complete(networks, tmp_path):
    study = load_study(study_file(tmp_path, networks["grid3"],
                                  '"ego.route" = [["A0B0", "B0C0"], ["A0B0", "NOPE"]]\n'
                                  "seed = [1, 2]\n"))
    out = tmp_path / "out"
    rows = run_study(study, out, workers=2, progress=False)
    assert [r["status"] for r in rows] == ["ok", "ok", "failed", "failed"]
    assert "NOPE" in rows[2]["error"]
    assert len(read(out / "results.csv")) == 4
    # the failed runs are tried again on the next invocation, the others are not
    stamp = (out / rows[0]["run"] / "summary.json").stat().st_mtime_ns
    again = run_study(study, out, workers=1, progress=False)
    assert [r["status"] for r in again] == ["ok", "ok", "failed", "failed"]
    assert (out / rows[0]["run"] / "summary.json").stat().st_mtime_ns == stamp


@pytest.mark.slow
def test_dask_local_cluster_gives_the_local_results(networks, tmp_path):
    from dask.distributed import LocalCluster

    study = load_study(study_file(tmp_path, networks["grid3"],
                                  "density = [0, 30]\nseed = [3]\n"))
    run_study(study, tmp_path / "local", workers=2, progress=False)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        run_study(study, tmp_path / "dask", scheduler=cluster.scheduler_address,
                  progress=False)

    def strip(rows):
        return [{k: v for k, v in r.items() if k not in TIMING_KEYS} for r in rows]

    local, dask = read(tmp_path / "local" / "results.csv"), read(tmp_path / "dask" /
                                                                  "results.csv")
    assert len(local) == 2 and strip(local) == strip(dask)


def test_study_needs_a_vary_table(tmp_path, networks):
    path = tmp_path / "s.toml"
    path.write_text(f'network = "{networks["grid3"]}"\n')
    with pytest.raises(ConfigError, match="vary"):
        load_study(path)
    path.write_text(f'network = "{networks["grid3"]}"\n[vary]\ndensity = [10, -5]\n')
    with pytest.raises(ConfigError, match="density"):
        load_study(path)


SHIPPED = sorted((Path(__file__).resolve().parents[1] / "scenarios").glob("*.toml"))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_scenario_and_study_file_loads(path):
    """The files the README and the benchmarks name are valid as shipped: a study file
    (with [vary]) checks every one of its runs, a scenario file its one scenario."""
    if "vary" in read_toml(path):
        assert load_study(path).runs
    else:
        assert load_scenario(path).network.exists()
