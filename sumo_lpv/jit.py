"""Calling numba-compiled functions from Python at a low, fixed cost per call.

numba's dispatcher infers the numba type of every argument on every call; for the named
tuples that carry gains, state arrays and constants into the compiled loops that runs a
good deal of Python (about 1 us per tuple, several times that when the caches are cold, as
they are after every SUMO step). ``bind`` compiles a function once for its argument
bundles and returns a callable that holds those bundles and passes them on.

The contract that makes this safe: every array a compiled function reads or updates
travels in the bound bundles, which ``bind`` types once and keeps, so they cannot change
type later (their contents change in place). What is passed per call must be numbers,
booleans or named tuples of them, which the compiled entry point converts by value
(``bind`` refuses an array there). Only public numba API is used: ``Dispatcher.compile``
returns the entry point of the signature it compiles. Under ``NUMBA_DISABLE_JIT=1`` the
decorated functions are plain Python functions, and ``bind`` binds them the same way.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import numpy as np
from numba import typeof


def bind(function: Any, *bundles: Any, per_call: tuple = ()) -> Callable[..., Any]:
    """``function`` compiled (or loaded from the cache) now for ``(*bundles, *per_call)``;
    returns ``call(*args)`` = ``function(*bundles, *args)``, ``args`` of the types of the
    examples ``per_call`` (numbers, booleans, named tuples of them)."""
    for example in per_call:
        if _holds_array(example):
            raise TypeError("bind: arrays must travel in the bound bundles, not per call")
    compile_signature = getattr(function, "compile", None)  # absent when JIT is disabled
    if compile_signature is None:
        return functools.partial(function, *bundles)
    signature = tuple(typeof(a) for a in (*bundles, *per_call))
    return functools.partial(compile_signature(signature), *bundles)


def _holds_array(value: Any) -> bool:
    if isinstance(value, np.ndarray):
        return True
    return isinstance(value, tuple) and any(_holds_array(v) for v in value)
