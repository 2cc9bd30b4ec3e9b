"""SUMO's file-list options (``-r``, ``-a``): paths joined by commas, with no escape.

A path that holds a comma is handed to SUMO through a symbolic link of a plain name in a
folder of the caller's (a temporary one, living as long as the simulation reads its files).
"""

from __future__ import annotations

from pathlib import Path

from sumo_lpv.errors import SimulationError


def file_list(paths: list[Path], link_dir: Path | None) -> str:
    """``paths`` as one comma-separated SUMO option value; links in ``link_dir`` when needed."""
    names = []
    for index, path in enumerate(paths):
        path = Path(path).resolve()
        if "," in str(path):
            if link_dir is None:
                raise SimulationError(f"{path}: SUMO cannot read a file whose path holds ','")
            link = link_dir / f"{index}_{path.name.replace(',', '_')}"
            if not link.is_symlink():
                link.symlink_to(path)
            path = link
        names.append(str(path))
    return ",".join(names)
