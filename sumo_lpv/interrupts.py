"""SIGINT, SIGTERM and SIGHUP end a run the way Ctrl-C does: as ``KeyboardInterrupt``, so the
rows computed so far are written and the summary says ``interrupted``. Inside
``interrupts_deferred()`` (writing a block of rows, the summary) a signal is held and raised
when the block ends, so nothing is written twice or half."""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType


class Interrupted(KeyboardInterrupt):
    """Raised by the handlers of ``interrupt_on_termination``; ``signal_number`` tells which."""

    def __init__(self, signal_number: int) -> None:
        super().__init__(signal.Signals(signal_number).name)
        self.signal_number = signal_number


_deferring = 0  # depth of open interrupts_deferred() blocks (main thread only)
_held: list[int] = []  # signals that arrived inside them, first first


def _raise(signal_number: int, _frame: FrameType | None) -> None:
    if _deferring:
        _held.append(signal_number)
        return
    raise Interrupted(signal_number)


@contextmanager
def interrupts_deferred() -> Iterator[None]:
    """Hold the signals of ``interrupt_on_termination`` until the block ends, then raise the
    first as ``Interrupted``. Where the handlers are not installed this changes nothing."""
    global _deferring
    _deferring += 1
    try:
        yield
    finally:
        _deferring -= 1
    if not _deferring and _held:
        first = _held[0]
        _held.clear()
        raise Interrupted(first)


def interrupt_on_termination() -> None:
    """Install the handlers (only the main thread may; elsewhere this does nothing)."""
    if threading.current_thread() is not threading.main_thread():
        return
    for name in ("SIGINT", "SIGTERM", "SIGHUP"):
        if hasattr(signal, name):  # no SIGHUP on Windows
            signal.signal(getattr(signal, name), _raise)


def exit_code(exc: KeyboardInterrupt) -> int:
    """128 + the signal number, the shell's convention (130 for Ctrl-C)."""
    return 128 + getattr(exc, "signal_number", signal.SIGINT)
