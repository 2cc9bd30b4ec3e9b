"""SIGTERM and SIGHUP end a run the way Ctrl-C does: as ``KeyboardInterrupt``, so the rows
computed so far are written and the summary says ``interrupted``."""

from __future__ import annotations

import signal
import threading
from types import FrameType


class Interrupted(KeyboardInterrupt):
    """Raised by the handlers of ``interrupt_on_termination``; ``signal_number`` tells which."""

    def __init__(self, signal_number: int) -> None:
        super().__init__(signal.Signals(signal_number).name)
        self.signal_number = signal_number


def _raise(signal_number: int, _frame: FrameType | None) -> None:
    raise Interrupted(signal_number)


def interrupt_on_termination() -> None:
    """Install the handlers (only the main thread may; elsewhere this does nothing)."""
    if threading.current_thread() is not threading.main_thread():
        return
    for name in ("SIGTERM", "SIGHUP"):
        if hasattr(signal, name):  # no SIGHUP on Windows
            signal.signal(getattr(signal, name), _raise)


def exit_code(exc: KeyboardInterrupt) -> int:
    """128 + the signal number, the shell's convention (130 for Ctrl-C)."""
    return 128 + getattr(exc, "signal_number", signal.SIGINT)
