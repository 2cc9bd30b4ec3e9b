"""Batch speed-up: ``python benchmarks/bench_batch.py [--duration S]``.

The same study of 8 runs (networks/barcelona_grid, seeds 1-8, default density) with 1 and
with 2 local workers, measured in one invocation, and the speed-up. Target: >= 1.7 on 2
cores.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from machine import describe

from sumo_lpv.batch.runner import run_study
from sumo_lpv.batch.study import load_study

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=150.0)
    args = parser.parse_args()
    print(f"machine: {describe()}")
    with tempfile.TemporaryDirectory() as tmp:
        study_file = Path(tmp) / "bench.toml"
        study_file.write_text(f'network = "{ROOT / "networks" / "barcelona_grid"}"\n'
                              f'name = "bench"\nduration = {args.duration}\n'
                              "[vary]\nseed = [1, 2, 3, 4, 5, 6, 7, 8]\n")
        study = load_study(study_file)
        times = {}
        for workers in (1, 2):
            start = time.perf_counter()
            rows = run_study(study, Path(tmp) / f"w{workers}", workers=workers,
                             progress=False)
            times[workers] = time.perf_counter() - start
            failed = sum(r["status"] != "ok" for r in rows)
            print(f"{workers} worker(s): {len(rows)} runs of {args.duration:.0f} s simulated "
                  f"in {times[workers]:.1f} s wall ({failed} failed)")
    print(f"speed-up with 2 workers: {times[1] / times[2]:.2f}   target 1.7")


if __name__ == "__main__":
    main()
