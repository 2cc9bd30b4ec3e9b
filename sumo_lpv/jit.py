"""Calling numba-compiled functions from Python at a low, fixed cost per call.

numba's dispatcher infers the numba type of every argument on every call; for the named
tuples that carry gains and constants into the compiled loops that runs a good deal of
Python (about 1 us per tuple, several times that when the caches are cold, as they are
after every SUMO step). A caller whose arguments keep their types from call to call binds
the compiled code once (``bind``) and calls its entry point, which only converts them.
"""

from __future__ import annotations

from collections.abc import Callable

from numba import typeof


def bind(function, *args) -> Callable:
    """The compiled entry point of numba ``function`` for arguments of the types of
    ``args`` (compiled, or loaded from the cache, now). Later calls must pass arguments of
    the same types: the entry point converts them without checking that they are (an
    array of another dtype is read as if it were of this one). Falls back to ``function``
    itself where numba offers no entry point."""
    signature = tuple(typeof(a) for a in args)
    function.compile(signature)
    return getattr(function.overloads.get(signature), "entry_point", function)
