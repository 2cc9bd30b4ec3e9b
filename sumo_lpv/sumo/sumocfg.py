"""Reading a user's .sumocfg: its network and route files."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from sumo_lpv.errors import SumocfgError


def read_sumocfg(path: Path) -> tuple[Path, list[Path]]:
    """(net-file, route-files) of a .sumocfg, resolved relative to it."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise SumocfgError(f"{path}: cannot read the SUMO configuration ({exc})") from None
    base = path.resolve().parent

    def values(tag: str) -> list[str]:
        node = root.find(f"input/{tag}")
        return node.get("value", "").replace(",", " ").split() if node is not None else []

    nets = values("net-file")
    if len(nets) != 1:
        raise SumocfgError(f"{path}: key 'net-file' must name one network")
    return base / nets[0], [base / r for r in values("route-files")]
