"""Scenario configuration: frozen dataclasses, loaded from TOML and validated in one place.

Every bad value becomes a ``ConfigError`` whose message names the file, the key and what
was expected; the CLI prints it as one line and exits with code 2. Units are SI (m, s,
m/s); ``density`` is vehicles inserted per hour per km of lane (randomTrips'
``--insertion-density``). The tables [plant], [sensors] and [actuators] describe the true
vehicle, its sensors and actuators (``plant_io.Robustness``).
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
import types
import typing
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sumo_lpv.control.registry import NAMES as CONTROLLERS
from sumo_lpv.errors import ConfigError
from sumo_lpv.plant_io import Robustness
from sumo_lpv.vehicle.disturbances import ActuatorLimits, PlantScale, SensorNoise

LOG_RATES = ("outer", "inner")
TRAFFIC_ROUTING = ("duarouter", "insertion")  # how random trips are routed (sumo.traffic)
MAX_DENSITY = 1000.0  # vehicles / h / km of lane: a lane carries ~2000 vehicles / h
MAX_SEED = 2**31 - 1  # SUMO's --seed is a signed 32-bit integer


@dataclass(frozen=True)
class EgoConfig:
    """The automated vehicle: its route (edge IDs) or its origin and destination edges."""

    route: tuple[str, ...] = ()
    origin: str = ""  # TOML key "from"
    destination: str = ""  # TOML key "to"
    via: tuple[str, ...] = ()  # edges the route from "from" to "to" must pass, in order
    depart: float = 0.0  # s after the start of the simulation (a .sumocfg's begin)
    min_route_length: float = 1000.0  # m, for a route chosen by the seed
    vehicle_id: str = "ego"
    vclass: str = "passenger"  # SUMO vehicle class: the lanes and edges it may use


@dataclass(frozen=True)
class PlannerConfig:
    """Local planner limits (SI units)."""

    max_speed: float = 13.89  # m/s, on top of the lane speed limits
    max_lateral_accel: float = 1.5  # m/s^2
    max_accel: float = 2.0  # m/s^2 (SUMO's passenger car: 2.6)
    max_decel: float = 3.0  # m/s^2, comfortable braking
    emergency_decel: float = 6.0  # m/s^2, only when a leader, a red light or a foe forces it
    max_jerk: float = 3.0  # m/s^3
    emergency_jerk: float = 20.0  # m/s^3, how fast emergency braking builds up
    min_gap: float = 2.5  # m, bumper to bumper when standing behind a leader
    time_headway: float = 1.2  # s of its own speed in the gap to a leader it follows
    stop_line_margin: float = 1.5  # m between front bumper and stop line when waiting
    horizon: float = 200.0  # m of route looked at ahead
    curvature_smoothing: float = 4.0  # m, window of the curvature estimate


@dataclass(frozen=True)
class SumoConfig:
    """SUMO options."""

    step_length: float = 0.1  # s
    gui: bool = False
    backend: str = "libsumo"  # or "traci"
    collision_action: str = "warn"
    extra_args: tuple[str, ...] = ()


@dataclass(frozen=True)
class OutputConfig:
    log_rate: str = "outer"  # "outer": every 0.1 s, "inner": every 0.01 s
    plots: bool = True


@dataclass(frozen=True)
class FleetConfig:
    """Background vehicles driven by a plant controller instead of SUMO's driver: a
    ``share`` of them (each chosen by the seed) or the first ``count`` inserted."""

    share: float = 0.0  # fraction of the background vehicles, 0..1
    count: int = 0  # vehicles, instead of a share
    controller: str = "lpv"  # a plant controller (not "sumo")

    @property
    def enabled(self) -> bool:
        return self.share > 0 or self.count > 0


@dataclass(frozen=True)
class Scenario:
    """One run: a network, traffic, the ego and its controller."""

    network: Path
    name: str = ""
    seed: int = 1
    duration: float = 600.0  # s, from the start of the simulation (a .sumocfg's begin)
    stuck_after: float = 300.0  # s without progress that end the run as stuck
    density: float = 20.0  # vehicles / h / km of lane
    controller: str = "lpv"
    routes: tuple[Path, ...] = ()  # background traffic files instead of random trips
    traffic_routing: str = "duarouter"  # random trips routed before the run, or "insertion"
    sumocfg: Path | None = None
    ego: EgoConfig = field(default_factory=EgoConfig)
    planner: PlannerConfig = field(default_factory=PlannerConfig)
    sumo: SumoConfig = field(default_factory=SumoConfig)
    output: OutputConfig = field(default_factory=OutputConfig)
    plant: PlantScale = field(default_factory=PlantScale)
    sensors: SensorNoise = field(default_factory=SensorNoise)
    actuators: ActuatorLimits = field(default_factory=ActuatorLimits)
    fleet: FleetConfig = field(default_factory=FleetConfig)

    @property
    def robustness(self) -> Robustness:
        """The true plant, sensors and actuators (``plant_io``)."""
        return Robustness(self.plant, self.sensors, self.actuators)

    @property
    def run_name(self) -> str:
        name = self.name or network_name(self.network)
        return f"{name}-{self.controller}-seed{self.seed}"


NETWORK_SUFFIXES = (".net.xml", ".net.xml.gz")


def network_name(path: Path) -> str:
    """The name of a network file without its suffix (``.net.xml`` or ``.net.xml.gz``)."""
    name = path.name
    for suffix in sorted(NETWORK_SUFFIXES, key=len, reverse=True):
        if name.endswith(suffix):
            return name.removesuffix(suffix)
    return path.stem


_TABLES = {"ego": EgoConfig, "planner": PlannerConfig, "sumo": SumoConfig,
           "output": OutputConfig, "plant": PlantScale, "sensors": SensorNoise,
           "actuators": ActuatorLimits, "fleet": FleetConfig}
_FIELD_TO_TOML = {"origin": "from", "destination": "to"}


def _check(source: str, key: str, value: Any, annotation: Any) -> Any:
    """Convert a TOML value to the field's type or raise ConfigError."""
    origin = typing.get_origin(annotation)
    if annotation is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{source}: key '{key}' must be true or false, got {value!r}")
        return value
    if annotation is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{source}: key '{key}' must be an integer, got {value!r}")
        return value
    if annotation is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{source}: key '{key}' must be a number, got {value!r}")
        if not math.isfinite(value):
            raise ConfigError(f"{source}: key '{key}' must be a finite number, got {value!r}")
        return float(value)
    if annotation is str:
        if not isinstance(value, str):
            raise ConfigError(f"{source}: key '{key}' must be a string, got {value!r}")
        return value
    if origin is tuple:
        if not isinstance(value, list):
            raise ConfigError(f"{source}: key '{key}' must be a list, got {value!r}")
        item = typing.get_args(annotation)[0]
        return tuple(_check(source, key, v, item) for v in value)
    if origin is types.UnionType:  # Path | None
        return None if value is None else _check(source, key, value, typing.get_args(annotation)[0])
    if annotation is Path:
        if not isinstance(value, str):
            raise ConfigError(f"{source}: key '{key}' must be a path string, got {value!r}")
        return Path(value)
    raise TypeError(f"unsupported config type {annotation}")


def _fields(kind: type, values: dict, source: str, prefix: str = "",
            skip: tuple[str, ...] = ()) -> dict[str, Any]:
    """The dataclass ``kind``'s field values found in ``values`` (TOML keys), checked."""
    hints = typing.get_type_hints(kind)
    allowed = {_FIELD_TO_TOML.get(f.name, f.name): f.name for f in dataclasses.fields(kind)
               if f.name not in skip}
    kwargs = {}
    for toml_key, value in values.items():
        if toml_key not in allowed:
            raise ConfigError(f"{source}: unknown key '{prefix}{toml_key}'; expected one of "
                              f"{', '.join(sorted(allowed))}")
        name = allowed[toml_key]
        kwargs[name] = _check(source, f"{prefix}{toml_key}", value, hints[name])
    return kwargs


def _validate(s: Scenario, source: str) -> None:
    def need(ok: bool, key: str, expected: str, value: Any) -> None:
        if not ok:
            raise ConfigError(f"{source}: key '{key}' must be {expected}, got {value!r}")

    need(0 <= s.seed <= MAX_SEED, "seed", f"in 0 ... {MAX_SEED} (SUMO's range)", s.seed)
    need(s.duration > 0, "duration", "> 0 (seconds)", s.duration)
    need(s.stuck_after > 0, "stuck_after", "> 0 (seconds)", s.stuck_after)
    need(bool(s.ego.vclass), "ego.vclass", "a SUMO vehicle class such as passenger",
         s.ego.vclass)
    need(0 <= s.density <= MAX_DENSITY, "density",
         f">= 0 and <= {MAX_DENSITY:.0f} (vehicles per hour per km of lane)", s.density)
    need(s.controller in CONTROLLERS, "controller", f"one of {', '.join(CONTROLLERS)}",
         s.controller)
    need(s.traffic_routing in TRAFFIC_ROUTING, "traffic_routing",
         " or ".join(TRAFFIC_ROUTING), s.traffic_routing)
    need(0 <= s.ego.depart < s.duration, "ego.depart",
         f">= 0 and before the end of the run (duration {s.duration:g} s)", s.ego.depart)
    need(s.ego.min_route_length >= 0, "ego.min_route_length", ">= 0 (m)",
         s.ego.min_route_length)
    need(bool(s.ego.vehicle_id.strip()), "ego.vehicle_id", "a SUMO vehicle ID, not empty",
         s.ego.vehicle_id)
    need(not (s.ego.route and (s.ego.origin or s.ego.destination or s.ego.via)), "ego.route",
         "given alone, without ego.from / ego.to / ego.via", list(s.ego.route))
    need(not s.ego.via or bool(s.ego.origin), "ego.via", "given with ego.from and ego.to",
         list(s.ego.via))
    need(bool(s.ego.origin) == bool(s.ego.destination), "ego.from",
         "given together with ego.to", s.ego.origin or s.ego.destination)
    for f in dataclasses.fields(PlannerConfig):
        value = getattr(s.planner, f.name)
        need(value > 0, f"planner.{f.name}", "> 0", value)
    need(s.planner.emergency_decel >= s.planner.max_decel, "planner.emergency_decel",
         ">= planner.max_decel", s.planner.emergency_decel)
    need(s.planner.emergency_jerk >= s.planner.max_jerk, "planner.emergency_jerk",
         ">= planner.max_jerk", s.planner.emergency_jerk)
    need(s.sumo.step_length in (0.1,), "sumo.step_length", "0.1 (the kinematic loop's period)",
         s.sumo.step_length)
    need(s.sumo.backend in ("libsumo", "traci"), "sumo.backend", "libsumo or traci",
         s.sumo.backend)
    need(s.sumo.collision_action in ("warn", "none", "teleport", "remove"),
         "sumo.collision_action", "warn, none, teleport or remove", s.sumo.collision_action)
    need(s.output.log_rate in LOG_RATES, "output.log_rate", "outer or inner", s.output.log_rate)
    _validate_robustness(s, need)
    need(0.0 <= s.fleet.share <= 1.0, "fleet.share", "between 0 and 1", s.fleet.share)
    need(s.fleet.count >= 0, "fleet.count", ">= 0", s.fleet.count)
    need(not (s.fleet.share > 0 and s.fleet.count > 0), "fleet.share",
         "given alone, without fleet.count", s.fleet.share)
    plant_controllers = [c for c in CONTROLLERS if c != "sumo"]
    need(s.fleet.controller in plant_controllers, "fleet.controller",
         f"one of {', '.join(plant_controllers)}", s.fleet.controller)
    need(s.network.suffix != ".sumocfg", "network",
         "a network (.net.xml): a .sumocfg goes in key 'sumocfg' (its network in 'network'), "
         "or is run itself", str(s.network))
    need(s.network.is_file(), "network", "an existing .net.xml or .net.xml.gz file",
         str(s.network))
    for route in s.routes:
        need(route.is_file(), "routes", "existing route files", str(route))
    need(s.sumocfg is None or s.sumocfg.is_file(), "sumocfg", "an existing .sumocfg file",
         str(s.sumocfg))


MAX_DELAY_S = 1.0
"""The longest actuator delay a scenario may ask for, s."""


def _validate_robustness(s: Scenario, need: Callable[[bool, str, str, Any], None]) -> None:
    for f in dataclasses.fields(PlantScale):
        value = getattr(s.plant, f.name)
        need(value > 0, f"plant.{f.name}", "> 0 (a scale factor)", value)
    for f in dataclasses.fields(SensorNoise):
        value = getattr(s.sensors, f.name)
        need(value >= 0, f"sensors.{f.name}", ">= 0 (a standard deviation)", value)
    for name in ("steer_delay_s", "force_delay_s"):
        value = getattr(s.actuators, name)
        need(0 <= value <= MAX_DELAY_S, f"actuators.{name}", f"in [0, {MAX_DELAY_S}] s",
             value)
    rate = s.actuators.steer_rate_max_radps
    need(rate is None or rate > 0, "actuators.steer_rate_max_radps", "> 0 (rad/s)", rate)


def scenario_from_dict(data: dict, source: str, base: Path) -> Scenario:
    """Build and validate a Scenario; relative paths are relative to ``base``.

    When ``network`` is a network folder with a ``scenario.toml``, that file's values are
    the defaults under ``data``.
    """
    data = dict(data)
    if isinstance(data.get("network"), str):
        folder = _resolve(base, Path(data["network"]))
        defaults = folder / "scenario.toml"
        if folder.is_dir() and defaults.is_file():
            inherited = read_toml(defaults)
            inherited.pop("network", None)
            inherited.pop("name", None)
            data = merge(inherited, data)
    tables = {}
    for name, kind in _TABLES.items():
        table = data.pop(name, {})
        if not isinstance(table, dict):
            raise ConfigError(f"{source}: '{name}' must be a table [{name}]")
        tables[name] = kind(**_fields(kind, table, source, f"{name}."))
    if "network" not in data:
        raise ConfigError(f"{source}: missing key 'network' (path of a .net.xml or a folder)")
    top = _fields(Scenario, data, source, skip=tuple(_TABLES))
    network = _resolve(base, top["network"])
    top["network"] = find_network(network, source) if network.is_dir() else network
    top["routes"] = tuple(_resolve(base, r) for r in top.get("routes", ()))
    if top.get("sumocfg") is not None:
        top["sumocfg"] = _resolve(base, top["sumocfg"])
    scenario = Scenario(**top, **tables)
    _validate(scenario, source)
    return scenario


def _resolve(base: Path, path: Path) -> Path:
    return path if path.is_absolute() else (base / path).resolve()


def find_network(folder: Path, source: str) -> Path:
    """The single ``*.net.xml`` (or ``*.net.xml.gz``) in a network folder."""
    nets = sorted(p for suffix in NETWORK_SUFFIXES for p in folder.glob(f"*{suffix}"))
    if len(nets) != 1:
        raise ConfigError(f"{source}: network folder {folder} must hold exactly one "
                          f".net.xml or .net.xml.gz, found {len(nets)}")
    return nets[0]


def read_toml(path: Path) -> dict:
    """Parse a TOML file; ConfigError naming the file when unreadable or malformed."""
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise ConfigError(f"{path}: file not found") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read ({exc.strerror})") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: malformed TOML ({exc})") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not a TOML text file (not UTF-8)") from None


def merge(base: dict, overrides: dict) -> dict:
    """Deep merge of TOML-like dicts; ``overrides`` wins."""
    out = dict(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = value
    return out


def load_scenario(target: Path, overrides: dict | None = None) -> Scenario:
    """A scenario from a network folder, a scenario .toml, a .net.xml or a .sumocfg.

    ``overrides`` (command-line options) win over the files.
    """
    target = Path(target)
    overrides = overrides or {}
    source = str(target)
    if not target.exists():
        raise ConfigError(f"{target}: no such file or folder (expected a network folder, a "
                          f"scenario .toml, a .net.xml or a .sumocfg)")
    if target.is_dir():
        defaults = target / "scenario.toml"
        source = str(defaults) if defaults.exists() else source
        data = merge({"network": str(target.resolve())}, overrides)
        if defaults.exists():
            data.setdefault("name", read_toml(defaults).get("name", ""))
        return scenario_from_dict(data, source, target.resolve())
    if target.suffix == ".toml":
        return scenario_from_dict(merge(read_toml(target), overrides), source,
                                  target.resolve().parent)
    if target.name.endswith(NETWORK_SUFFIXES):
        return scenario_from_dict(merge({"network": str(target.resolve())}, overrides),
                                  source, target.resolve().parent)
    if target.suffix == ".sumocfg":
        return scenario_from_dict(merge(_sumocfg_defaults(target), overrides), source,
                                  target.resolve().parent)
    raise ConfigError(f"{target}: expected a network folder, a .toml, a .net.xml or a .sumocfg")


def _sumocfg_defaults(target: Path) -> dict:
    """A .sumocfg's network, seed and time window as scenario values (SUMO loads its route
    and additional files itself; no random traffic unless asked)."""
    from sumo_lpv.sumo.sumocfg import read_sumocfg

    config = read_sumocfg(target)
    data: dict[str, Any] = {"network": str(config.net_file), "sumocfg": str(config.path),
                            "density": 0.0}
    if config.seed is not None:
        data["seed"] = config.seed
    if config.end is not None:
        data["duration"] = config.end - config.begin
    return data


def scenario_to_dict(s: Scenario) -> dict:
    """The fully resolved scenario as TOML-ready data (absolute paths)."""
    def table(obj) -> dict:
        out = {}
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name)
            key = _FIELD_TO_TOML.get(f.name, f.name)
            if value is not None:  # TOML has no null: an absent key is the default
                out[key] = list(value) if isinstance(value, tuple) else value
        return out

    data = {
        "network": str(s.network), "name": s.name, "seed": s.seed, "duration": s.duration,
        "stuck_after": s.stuck_after, "density": s.density, "controller": s.controller,
        "routes": [str(r) for r in s.routes], "traffic_routing": s.traffic_routing,
    }
    if s.sumocfg is not None:
        data["sumocfg"] = str(s.sumocfg)
    for name in _TABLES:
        data[name] = table(getattr(s, name))
    return data
