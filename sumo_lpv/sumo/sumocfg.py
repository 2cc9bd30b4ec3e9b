"""A user's .sumocfg as SUMO reads it: handed to SUMO whole (``-c``), with only what the run
needs added on the command line (SUMO lets command-line options override the file's).

This module reads what sumo-lpv itself must know before SUMO starts (the network, the route
files, the time window, the seed) and builds that command line. Every other option of the
file (additional files, ``ignore-route-errors``, teleport times, ...) is left to SUMO.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from sumo_lpv.errors import SumocfgError
from sumo_lpv.sumo.file_list import file_list


@dataclass(frozen=True)
class SumoConfiguration:
    """What sumo-lpv reads of a .sumocfg (paths resolved relative to it; times in s)."""

    path: Path
    net_file: Path
    route_files: tuple[Path, ...] = ()
    additional_files: tuple[Path, ...] = ()
    begin: float = 0.0
    end: float | None = None
    seed: int | None = None
    step_length: float | None = None
    options: tuple[tuple[str, str], ...] = ()  # every option of the file, as written

    def option(self, name: str) -> str | None:
        """The file's value of option ``name`` (long name), or None."""
        return dict(self.options).get(name)


def parse_time(text: str) -> float:
    """SUMO's time values: seconds, or [[D:]H:]M:S; ValueError otherwise."""
    parts = [float(p) for p in text.strip().split(":")]
    if not 1 <= len(parts) <= 4:
        raise ValueError(text)
    seconds = 0.0
    for part, unit in zip(reversed(parts), (1.0, 60.0, 3600.0, 86400.0), strict=False):
        seconds += part * unit
    return seconds


def _options(path: Path) -> list[tuple[str, str]]:
    """(option, value) of every option element of the file (sections flattened)."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise SumocfgError(f"{path}: cannot read the SUMO configuration "
                           f"({str(exc).splitlines()[0]})") from None
    found = []
    for section in root:
        for option in section:
            value = option.get("value", option.text or "")
            found.append((option.tag, value.strip()))
    return found


def read_sumocfg(path: Path) -> SumoConfiguration:
    """Read ``path``; SumocfgError (one line, naming the key) when it cannot be used."""
    path = Path(path).resolve()
    options = _options(path)
    values = dict(options)
    base = path.parent

    def files(key: str) -> tuple[Path, ...]:
        names = values.get(key, "").replace(",", " ").split()
        paths = tuple(base / name for name in names)
        for p in paths:
            if not p.is_file():
                raise SumocfgError(f"{path}: key '{key}': file {p} not found")
        return paths

    nets = files("net-file")
    if len(nets) != 1:
        raise SumocfgError(f"{path}: key 'net-file' must name one network")

    def number(key: str, kind):
        text = values.get(key)
        if text is None or text == "":
            return None
        try:
            return kind(text)
        except ValueError:
            raise SumocfgError(f"{path}: key '{key}' must be a number, got {text!r}") from None

    begin = number("begin", parse_time)
    end = number("end", parse_time)
    if end is not None and end <= (begin or 0.0):
        raise SumocfgError(f"{path}: key 'end' must be after 'begin', got {end} <= {begin}")
    seed = None if values.get("random", "false").lower() == "true" else number("seed", int)
    return SumoConfiguration(path, nets[0], files("route-files"), files("additional-files"),
                             begin or 0.0, end, seed, number("step-length", parse_time),
                             tuple(options))


def command_line(config: SumoConfiguration, options: dict[str, str],
                 extra_routes: tuple[Path, ...] = (), links: Path | None = None) -> list[str]:
    """SUMO's arguments: ``-c`` the file, then ``options`` (long names without dashes, their
    values win over the file's), and ``extra_routes`` loaded beside the file's route files
    (one ``--route-files`` list: on the command line it replaces the file's; paths holding
    a comma are linked in ``links``)."""
    args = ["-c", str(config.path)]
    for name, value in options.items():
        args += [f"--{name}", value]
    if extra_routes:
        args += ["--route-files", file_list([*config.route_files, *extra_routes], links)]
    return args
