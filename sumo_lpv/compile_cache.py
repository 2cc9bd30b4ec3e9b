"""Where numba keeps the package's compiled machine code: a folder per version of the source.

numba invalidates a cached function when the file that defines it changes, but not when a
function or type it uses from another file does (a named tuple gaining a field in
``planning/reference.py`` leaves ``local_planner.reference_car_step`` cached with the old
one, and the next run fails to compile). So the cache lives in a folder keyed by a hash of
every source file of the package: any change to the source starts a fresh cache, which the
first run fills (about 10 s). ``$NUMBA_CACHE_DIR``, when set, is left as the user set it.
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent


def source_key() -> str:
    """Hash of the package's Python sources (names and contents), 16 hex digits."""
    digest = hashlib.sha256()
    for path in sorted(PACKAGE.rglob("*.py")):
        digest.update(path.relative_to(PACKAGE).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def use_source_keyed_cache() -> None:
    """Point numba's cache at ``~/.cache/sumo-lpv/numba/<source key>`` unless the user
    chose a folder (or it cannot be made); before any of the package's compiled functions
    are defined."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    folder = Path.home() / ".cache" / "sumo-lpv" / "numba" / source_key()
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:  # no writable home: numba's own choice (next to the sources)
        return
    os.environ["NUMBA_CACHE_DIR"] = str(folder)
    numba_config = sys.modules.get("numba.core.config")
    if numba_config is not None:  # numba imported before sumo_lpv: it has read the variable
        numba_config.CACHE_DIR = str(folder)  # type: ignore[attr-defined]
