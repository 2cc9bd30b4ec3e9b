"""Time to the first step of a run as a user starts it: ``python benchmarks/bench_start.py
[NETWORK] [--repeats K]`` (default networks/barcelona_grid, its scenario as it is: density,
seed, route; no plots).

Each repeat is a fresh child process (spawned), with Python, libsumo and sumo-lpv imported
before the clock starts; measured: from loading the scenario through ``run.execute`` until
its first SUMO step (the progress callback, which then ends the run): reading the network,
the ego's route and path, the background traffic (randomTrips, duarouter), the set-up and
SUMO's start. To
compare with other code, run it with ``PYTHONPATH=<that tree>``, alternating.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_run import NETWORK, child
from machine import describe


class _FirstStepError(Exception):
    """Not an error: ends the run at its first step."""


def to_first_step(load: Callable, out: Path, at_first: Callable[[], dict]) -> dict:
    """``run.execute`` of the scenario ``load()`` returns, stopped at its first SUMO step:
    what ``at_first()`` returns then, with ``wall``, the seconds since ``load`` was
    called (also bench_large's measurement)."""
    from sumo_lpv.run import execute

    start = time.perf_counter()
    first: dict = {}

    def progress(_sim_time: float, _total: float) -> None:
        first.update(wall=time.perf_counter() - start, **at_first())
        raise _FirstStepError

    with contextlib.suppress(_FirstStepError):
        execute(load(), out, progress=progress)
    return first


def first_step(network: str, out: str, queue) -> None:
    """Seconds from loading ``network``'s own scenario to its run's first step."""
    import libsumo  # noqa: F401 (imported before the clock)

    from sumo_lpv.config import load_scenario

    queue.put(to_first_step(lambda: load_scenario(Path(network), {"output": {"plots": False}}),
                            Path(out), dict)["wall"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("network", nargs="?", default=str(NETWORK))
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print(f"machine: {describe()}")
    with tempfile.TemporaryDirectory() as tmp:
        times = [child(first_step, args.network, str(Path(tmp) / f"run{k}"))
                 for k in range(args.repeats)]
    print(f"{args.network}: to the first step {min(times):.2f} s (best of {args.repeats}; "
          f"all: {', '.join(f'{t:.2f}' for t in times)})")


if __name__ == "__main__":
    main()
