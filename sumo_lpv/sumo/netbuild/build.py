"""Registry of the network builders: ``build("barcelona_grid", folder)``."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from sumo_lpv.sumo.netbuild import barcelona, circuit

BUILDERS: dict[str, Callable[[Path], Path]] = {
    barcelona.NAME: barcelona.build,
    circuit.NAME: circuit.build,
}


def build(name: str, folder: Path) -> Path:
    """Build network ``name`` into ``folder``; return the path of its .net.xml."""
    if name not in BUILDERS:
        raise KeyError(f"unknown network {name!r}; known: {', '.join(sorted(BUILDERS))}")
    return BUILDERS[name](folder)
