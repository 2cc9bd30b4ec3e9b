"""One run of a study in a process of its own: ``python -m sumo_lpv.batch.child TASK ANSWER
RUN_DIR`` reads (spec, base, run_dir) pickled in TASK and pickles the outcome to ANSWER.

SIGTERM and SIGHUP end the run like Ctrl-C (its summary says ``interrupted``).
"""

from __future__ import annotations

import pickle
import sys
from pathlib import Path


def main(argv: list[str]) -> int:
    from sumo_lpv.batch.runner import run_one
    from sumo_lpv.interrupts import exit_code, interrupt_on_termination

    interrupt_on_termination()
    task, answer = Path(argv[0]), Path(argv[1])
    spec, base, run_dir = pickle.loads(task.read_bytes())
    code = 0
    try:
        outcome = run_one(spec, base, run_dir)
    except KeyboardInterrupt as exc:  # the run wrote its summary (status interrupted)
        outcome = {"index": spec.index, "summary": {}, "error": "interrupted"}
        code = exit_code(exc)
    tmp = answer.with_suffix(".tmp")
    tmp.write_bytes(pickle.dumps(outcome))
    tmp.replace(answer)
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
