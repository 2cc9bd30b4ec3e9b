"""Locate SUMO's binaries and tools from the eclipse-sumo wheel (no system install)."""

from __future__ import annotations

import os
import shutil
import subprocess
from functools import cache
from pathlib import Path

from sumo_lpv.errors import SimulationError


@cache
def sumo_home() -> Path:
    """SUMO_HOME of the installed ``eclipse-sumo`` package (or of the environment)."""
    try:
        import sumo  # the eclipse-sumo wheel

        return Path(sumo.SUMO_HOME)
    except ImportError:
        env = os.environ.get("SUMO_HOME")
        if env:
            return Path(env)
        raise SimulationError("SUMO not found: install the eclipse-sumo package") from None


def binary(name: str) -> Path:
    """Path of a SUMO executable such as ``sumo``, ``netconvert`` or ``duarouter``."""
    path = sumo_home() / "bin" / name
    if path.exists():
        return path
    found = shutil.which(name)
    if found:
        return Path(found)
    raise SimulationError(f"SUMO binary {name!r} not found under {sumo_home() / 'bin'}")


def tool(relative: str) -> Path:
    """Path of a SUMO python tool, e.g. ``randomTrips.py``."""
    path = sumo_home() / "tools" / relative
    if not path.exists():
        raise SimulationError(f"SUMO tool {relative!r} not found under {sumo_home() / 'tools'}")
    return path


def environment() -> dict[str, str]:
    """The process environment with SUMO_HOME set (SUMO's tools want it)."""
    return {**os.environ, "SUMO_HOME": str(sumo_home())}


def run(name: str, *args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Run a SUMO binary; raise SimulationError with its stderr when it fails."""
    result = subprocess.run([str(binary(name)), *args], cwd=cwd, env=environment(),
                            capture_output=True, text=True)
    if result.returncode != 0:
        detail = (result.stderr or result.stdout).strip().splitlines()
        raise SimulationError(f"{name} failed: {detail[-1] if detail else result.returncode}")
    return result
