"""One run of a study in a process of its own: ``python -m sumo_lpv.batch.child TASK ANSWER
RUN_DIR`` reads (spec, base, run_dir) pickled in TASK and pickles the outcome to ANSWER.

SIGTERM and SIGHUP end the run like Ctrl-C (its summary says ``interrupted``), and so does
the end of the process that started it (a study killed, or a Dask worker lost: its task
runs again elsewhere, and two runs must never write one folder).
"""

from __future__ import annotations

import os
import pickle
import signal
import sys
import threading
import time
from pathlib import Path

PARENT_POLL_S = 1.0


def main(argv: list[str]) -> int:
    from sumo_lpv.batch.runner import run_one
    from sumo_lpv.interrupts import exit_code, interrupt_on_termination

    interrupt_on_termination()
    _end_with_parent()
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


def _end_with_parent() -> None:
    """SIGTERM to this process once its parent is gone (checked every PARENT_POLL_S)."""
    parent = os.getppid()

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL_S)
        os.kill(os.getpid(), signal.SIGTERM)

    threading.Thread(target=watch, daemon=True, name="end-with-parent").start()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
