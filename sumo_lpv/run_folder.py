"""The folder of one run: checked before anything is computed, and never mixed with an
earlier run.

A folder holds a run when it has ``summary.json`` or ``trajectory.csv``. Such a folder is
refused unless ``overwrite`` is set; then the files and folders a run writes (RUN_OUTPUTS)
are removed first, so nothing of the earlier run (plots, traffic of another network) stays
beside the new one. Other files in the folder are left alone.
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from sumo_lpv.errors import RunFolderError

RUN_MARKERS = ("summary.json", "trajectory.csv")
SSM_OUTPUT = "ssm.xml"  # SUMO's SSM device output of the ego
RUN_OUTPUTS = ("summary.json", "summary.tmp", "trajectory.csv", "config.toml", SSM_OUTPUT,
               "plots", "traffic", "tripinfo.xml", "fleet_trajectory.parquet",
               "fleet_vehicles.csv")


def holds_run(folder: Path) -> bool:
    return any((folder / name).exists() for name in RUN_MARKERS)


def check_folder(folder: Path, overwrite: bool = False) -> None:
    """RunFolderError unless ``folder`` can take a new run (see module doc); writes nothing."""
    if folder.exists() and not folder.is_dir():
        raise RunFolderError(f"{folder}: is a file, expected a run folder")
    for parent in folder.parents:
        if parent.exists():
            if not parent.is_dir():
                raise RunFolderError(f"{folder}: cannot be created, {parent} is a file")
            break
    if folder.is_dir() and holds_run(folder) and not overwrite:
        found = next(name for name in RUN_MARKERS if (folder / name).exists())
        raise RunFolderError(f"{folder}: holds a run already ({found}); pass --overwrite to "
                             f"replace it, or choose another folder with --out")


def claim_folder(folder: Path, overwrite: bool = False) -> None:
    """Check ``folder``, create it and, with ``overwrite``, remove an earlier run's outputs."""
    check_folder(folder, overwrite)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass  # writable
        if overwrite:
            for name in RUN_OUTPUTS:
                path = folder / name
                if path.is_dir() and not path.is_symlink():
                    shutil.rmtree(path)
                elif path.exists() or path.is_symlink():
                    path.unlink()
    except OSError as exc:
        raise RunFolderError(f"{folder}: cannot write the run folder "
                             f"({exc.strerror or exc})") from None
