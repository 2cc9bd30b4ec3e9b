"""Safety beside SUMO's driver: ``python benchmarks/bench_safety.py [--study FILE] [--out DIR]``.

Runs (or resumes) the study ``scenarios/safety.toml`` (barcelona_grid, default route,
density 40 / 80 / 120 / 160 x seeds 1-10, controllers lpv and sumo) and prints, per density
and controller: runs with a collision, routes completed, the median time to complete, SSM
conflicts and serious conflicts (TTC < 1.5 s or PET < 1 s) per km driven, the lowest TTC
and PET and the highest DRAC; then, per density, the LPV ego's completion and median time
against SUMO's driver's on the same seeds. Issue 12's targets for lpv: 0 collisions;
completion at 40-120 no lower than SUMO's driver's; median time within 15 %; fewer
serious conflicts per km than SUMO's driver. ``--study scenarios/safety_baselines.toml``
runs lqr, stanley and pure-pursuit at density 120 on the same seeds (target: 0 collisions).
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
        both = [s for s in seeds if lpv.loc[s, "route_completed"] == True  # noqa: E712
                and sumo.loc[s, "route_completed"] == True]  # noqa: E712
        ratio = (lpv.loc[both, "time_to_complete_s"] / sumo.loc[both, "time_to_complete_s"])
        rows.append({
            "density": density, "seeds": len(seeds),
            "lpv_completed": int((lpv.loc[seeds, "route_completed"] == True).sum()),  # noqa: E712
            "sumo_completed": int((sumo.loc[seeds, "route_completed"] == True).sum()),  # noqa: E712
            "median_time_ratio": ratio.median() if len(ratio) else float("nan"),
        })
    return pd.DataFrame(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--study", default=str(ROOT / "scenarios" / "safety.toml"))
    parser.add_argument("--out", default=str(ROOT / "runs" / "safety"))
    parser.add_argument("--workers", type=int)
    args = parser.parse_args()
    print(f"machine: {describe()}")
    study = load_study(Path(args.study))
    run_study(study, Path(args.out), args.workers, progress=True)
    results = pd.read_csv(Path(args.out) / "results.csv")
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
