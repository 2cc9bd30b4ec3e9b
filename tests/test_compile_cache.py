"""numba's cache folder follows the package's source, so a change anywhere starts afresh."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from sumo_lpv import compile_cache


def test_the_key_changes_with_any_source_file(tmp_path, monkeypatch):
    (tmp_path / "planning").mkdir()
    (tmp_path / "a.py").write_text("x = 1\n")
    (tmp_path / "planning" / "reference.py").write_text("class R: pass\n")
    monkeypatch.setattr(compile_cache, "PACKAGE", tmp_path)
    before = compile_cache.source_key()
    assert compile_cache.source_key() == before
    (tmp_path / "planning" / "reference.py").write_text("class R:\n    sideslip = 0\n")
    assert compile_cache.source_key() != before


@pytest.mark.parametrize("numba_first", [False, True])
def test_numba_caches_in_the_folder_of_this_source(tmp_path, numba_first):
    """Whether or not numba was imported before sumo_lpv."""
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["HOME"] = str(tmp_path)
    code = ("import numba; " if numba_first else "") + (
        "import sumo_lpv; from numba.core import config; print(config.CACHE_DIR)")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True).stdout.strip()
    assert out == str(tmp_path / ".cache" / "sumo-lpv" / "numba" / compile_cache.source_key())
