"""Safety beside SUMO's driver: ``python benchmarks/bench_safety.py [--study FILE] [--out DIR]``.

Runs (or resumes) the study ``scenarios/safety.toml`` (barcelona_grid, default route,
density 40 / 80 / 120 / 160 x seeds 1-10, controllers lpv and sumo) and prints, per density
and controller: runs with a collision, routes completed, the median time to complete, SSM
conflicts, conflicts with TTC < 1.5 s and serious conflicts (TTC < 1.5 s or PET < 1 s) per
km driven, the lowest TTC and PET and the highest DRAC; then, per density, the LPV ego's
completion, median time and TTC < 1.5 s conflicts per km against SUMO's driver's on the same
seeds. Issue 12's targets for lpv: 0 collisions; completion at 40-120 no lower than SUMO's
driver's; median time within 15 %; fewer SSM conflicts with TTC < 1.5 s per km than SUMO's
driver. ``--study scenarios/safety_baselines.toml`` runs lqr, stanley and pure-pursuit at
density 120 on the same seeds (target: 0 collisions). ``--table DIR [DIR ...]`` prints the
tables of study folders already run (a study split into parts) without running anything.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import pandas as pd
from machine import describe

from sumo_lpv.batch.runner import run_study
from sumo_lpv.batch.study import load_study
from sumo_lpv.config import load_scenario
from sumo_lpv.run_folder import SSM_OUTPUT
from sumo_lpv.sumo.ssm import read_safety_measures

ROOT = Path(__file__).resolve().parents[1]


def per_group(results: pd.DataFrame) -> pd.DataFrame:
    """One row per (density, controller)."""
    rows = []
    for (density, controller), frame in results.groupby(["density", "controller"]):
        km = frame["distance_m"].sum() / 1000.0
        completed = frame[frame["route_completed"] == True]  # noqa: E712 (CSV booleans)
        rows.append({
            "density": density, "controller": controller, "runs": len(frame),
            "with_collision": int((frame["collisions"] > 0).sum()),
            "completed": len(completed),
            "median_time_s": completed["time_to_complete_s"].median(),
            "conflicts_per_km": frame["ssm_conflicts"].sum() / km if km else float("nan"),
            "ttc_per_km": frame["ssm_ttc_conflicts"].sum() / km if km else float("nan"),
            "serious_per_km": frame["ssm_serious_conflicts"].sum() / km if km
            else float("nan"),
            "min_ttc_s": frame["min_ttc_s"].min(), "min_pet_s": frame["min_pet_s"].min(),
            "max_drac_mps2": frame["max_drac_mps2"].max(),
        })
    return pd.DataFrame(rows)


def against_sumo(results: pd.DataFrame) -> pd.DataFrame:
    """Per density: LPV against SUMO's driver on the seeds both ran (empty when the study
    has not both)."""
    rows: list[dict] = []
    if not {"lpv", "sumo"} <= set(results["controller"]):
        return pd.DataFrame(rows)
    for density, frame in results.groupby("density"):
        lpv = frame[frame["controller"] == "lpv"].set_index("seed")
        sumo = frame[frame["controller"] == "sumo"].set_index("seed")
        seeds = lpv.index.intersection(sumo.index)
        if not len(seeds):
            continue
        both = [s for s in seeds if lpv.loc[s, "route_completed"] == True  # noqa: E712
                and sumo.loc[s, "route_completed"] == True]  # noqa: E712
        ratio = (lpv.loc[both, "time_to_complete_s"] / sumo.loc[both, "time_to_complete_s"])
        lpv_km, sumo_km = (frame.loc[seeds, "distance_m"].sum() / 1000.0
                           for frame in (lpv, sumo))
        rows.append({
            "density": density, "seeds": len(seeds),
            "lpv_completed": int((lpv.loc[seeds, "route_completed"] == True).sum()),  # noqa: E712
            "sumo_completed": int((sumo.loc[seeds, "route_completed"] == True).sum()),  # noqa: E712
            "median_time_ratio": ratio.median() if len(ratio) else float("nan"),
            "lpv_ttc_per_km": lpv.loc[seeds, "ssm_ttc_conflicts"].sum() / lpv_km,
            "sumo_ttc_per_km": sumo.loc[seeds, "ssm_ttc_conflicts"].sum() / sumo_km,
        })
    return pd.DataFrame(rows)


def study_results(folder: Path) -> pd.DataFrame:
    """A study folder's ``results.csv``; the count of TTC conflicts read from each run's SSM
    output where the study was run by a version that did not count them yet."""
    results = pd.read_csv(folder / "results.csv")
    if "ssm_ttc_conflicts" not in results:
        results["ssm_ttc_conflicts"] = float("nan")
    for i in results.index[results["ssm_ttc_conflicts"].isna() & (results["status"] == "ok")]:
        run = folder / str(results.at[i, "run"])
        ego = load_scenario(run / "config.toml").ego.vehicle_id
        results.at[i, "ssm_ttc_conflicts"] = read_safety_measures(run / SSM_OUTPUT,
                                                                  ego).ttc_conflicts
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--study", default=str(ROOT / "scenarios" / "safety.toml"))
    parser.add_argument("--out", default=str(ROOT / "runs" / "safety"))
    parser.add_argument("--workers", type=int)
    parser.add_argument("--table", nargs="+", metavar="DIR",
                        help="study folders already run: print their tables only")
    args = parser.parse_args()
    if args.table:
        results = pd.concat([study_results(Path(folder)) for folder in args.table],
                            ignore_index=True)
    else:
        print(f"machine: {describe()}")
        study = load_study(Path(args.study))
        run_study(study, Path(args.out), args.workers, progress=True)
        results = study_results(Path(args.out))
    failed = results[results["status"] != "ok"]
    if len(failed):
        print(f"{len(failed)} runs failed: {', '.join(failed['run'].astype(str))}")
    ok = results[results["status"] == "ok"]
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(per_group(ok).to_string(index=False, float_format=lambda v: f"{v:.3g}"))
        print()
        print(against_sumo(ok).to_string(index=False, float_format=lambda v: f"{v:.3f}"))


if __name__ == "__main__":
    main()
