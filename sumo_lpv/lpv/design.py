"""Design settings, the synthesised gain design, its verification, cache and shipped default.

A design is keyed by a hash of everything that determines it (settings and vehicle
parameters). ``load_design()`` returns the design shipped in ``data/default_design.json``
for the default settings (no solver needed), otherwise a cached one, otherwise it
synthesises, verifies and caches it.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import platform
import warnings
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path

import numpy as np

from sumo_lpv.errors import one_line
from sumo_lpv.lpv import models
from sumo_lpv.lpv.gain_schedule import GainSchedule
from sumo_lpv.lpv.polytope import BoxPolytope
from sumo_lpv.lpv.verification import LoopReport, verify_loop
from sumo_lpv.vehicle.params import VehicleParams

KINEMATIC_SCHEDULING = ("v_d", "omega", "theta_e")
DYNAMIC_SCHEDULING = ("v", "sigma")
DYNAMIC_STATE = ("v", "alpha", "omega", "F_xR", "delta", "i_p")
SHIPPED_DESIGN = Path(__file__).with_name("data") / "default_design.json"
DESIGN_ENV = "SUMO_LPV_DESIGN"
"""Environment variable naming a design file to use instead of the shipped one (for the
settings it was made with), e.g. one written by ``sumo-lpv synthesize --save``."""
PAPER_DESIGN = SHIPPED_DESIGN.with_name("paper_design.json")
"""The design of ``PAPER_SETTINGS`` (filter gain 10), shipped for the ``lpv-paper`` cascade."""


@dataclass(frozen=True)
class KinematicDesignSettings:
    """Outer-loop design: the paper's bounds and Q/R (Table 3, bold row), our decay strip."""

    v_d_bounds: tuple[float, float] = (1.0, 18.0)  # m/s
    omega_bounds: tuple[float, float] = (-1.417, 1.417)  # rad/s
    theta_e_bounds: tuple[float, float] = (-0.139, 0.139)  # rad
    q: tuple[float, float, float] = (3.0, 2.0, 20.0)
    r: tuple[float, float] = (0.5, 0.001)
    min_decay: float = 0.1  # beta, 1/s; above ~0.167 infeasible with max_decay 3
    max_decay: float = 3.0  # eta, 1/s: the outer loop stays slower than the inner one
    objective: str = "h2"
    sample_time_s: float = 0.1

    def polytope(self) -> BoxPolytope:
        lo, hi = zip(self.v_d_bounds, self.omega_bounds, self.theta_e_bounds, strict=True)
        return BoxPolytope(KINEMATIC_SCHEDULING, lo, hi)


@dataclass(frozen=True)
class DynamicDesignSettings:
    """Inner-loop design: the paper's bounds and Q/R, decay 3, a disk for 0.01 s sampling.

    The filter gain gamma is not given by the paper. 50 1/s (the filter's lag 0.02 s) is
    the default; 10 1/s (``PAPER_SETTINGS``, the ``lpv-paper`` cascade) lags the speed by
    0.1 s. Both designs verify; the filter pole -gamma lies in the disk for both.
    """

    v_bounds: tuple[float, float] = (1.0, 18.0)  # m/s
    sigma_bounds: tuple[float, float] = (0.0873, 0.9599)  # rad, sigma = delta + offset
    q: tuple[float, ...] = (0.01, 0.01, 0.01, 0.01, 1e5, 9e4)
    r: tuple[float, float] = (0.01, 10.0)
    min_decay: float = 3.0  # 1/s
    disk_center: float = 60.0  # disk centred at s = -60 ...
    disk_radius: float = 60.0  # ... of radius 60, so the loop holds at 0.01 s
    filter_gain: float = 50.0  # 1/s, Apkarian filter gamma (not given by the paper; see below)
    sigma_offset: float = models.DEFAULT_SIGMA_OFFSET  # rad
    state_scale: tuple[float, ...] = (10.0, 0.05, 0.5, 2000.0, 0.4, 0.1)
    input_scale: tuple[float, float] = (2000.0, 0.4)
    objective: str = "h2"
    sample_time_s: float = 0.01

    def polytope(self) -> BoxPolytope:
        lo, hi = zip(self.v_bounds, self.sigma_bounds, strict=True)
        return BoxPolytope(DYNAMIC_SCHEDULING, lo, hi)


@dataclass(frozen=True)
class DesignSettings:
    """Everything that determines a design; ``key()`` hashes it."""

    kinematic: KinematicDesignSettings = field(default_factory=KinematicDesignSettings)
    dynamic: DynamicDesignSettings = field(default_factory=DynamicDesignSettings)
    vehicle: VehicleParams = field(default_factory=VehicleParams)
    kinematic_grid: tuple[int, int, int] = (18, 15, 5)
    dynamic_grid: tuple[int, int] = (69, 37)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> DesignSettings:
        def build(kind, values):
            return kind(**{k: tuple(v) if isinstance(v, list) else v for k, v in values.items()})

        return cls(
            kinematic=build(KinematicDesignSettings, data["kinematic"]),
            dynamic=build(DynamicDesignSettings, data["dynamic"]),
            vehicle=build(VehicleParams, data["vehicle"]),
            kinematic_grid=tuple(data["kinematic_grid"]),
            dynamic_grid=tuple(data["dynamic_grid"]),
        )

    def key(self) -> str:
        canonical = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(canonical.encode()).hexdigest()[:16]


@dataclass
class LoopDesign:
    """Vertex gains (u = K x, physical units) of one loop, its common P and solver facts."""

    polytope: BoxPolytope
    gains: np.ndarray
    P: np.ndarray | None
    solver: str = ""
    status: str = ""
    objective: str = ""
    objective_value: float = float("nan")
    solve_time_s: float = float("nan")

    def schedule(self) -> GainSchedule:
        return GainSchedule(self.polytope, self.gains)


@dataclass
class Design:
    """A verified pair of gain-scheduled controllers."""

    settings: DesignSettings
    kinematic: LoopDesign
    dynamic: LoopDesign
    verification: dict[str, LoopReport] = field(default_factory=dict)
    versions: dict[str, str] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        return bool(self.verification) and all(r.passed for r in self.verification.values())

    def to_dict(self) -> dict:
        """The JSON form printed by ``sumo-lpv synthesize --json`` and stored in caches."""
        k, d = self.settings.kinematic, self.settings.dynamic

        def loop(design: LoopDesign, names, sample_time_s) -> dict:
            return {
                "scheduling": list(names),
                "bounds": design.polytope.bounds,
                "vertices": design.polytope.vertices().tolist(),
                "gains": design.gains.tolist(),
                "sample_time_s": sample_time_s,
                "P": design.P.tolist() if design.P is not None else None,
                "solver": design.solver,
                "status": design.status,
                "objective": design.objective,
                "objective_value": design.objective_value,
                "solve_time_s": design.solve_time_s,
            }

        dynamic = loop(self.dynamic, DYNAMIC_SCHEDULING, d.sample_time_s)
        dynamic.update(sigma_offset=d.sigma_offset, filter_gain=d.filter_gain,
                       state=list(DYNAMIC_STATE))
        return {
            "kinematic": loop(self.kinematic, KINEMATIC_SCHEDULING, k.sample_time_s),
            "dynamic": dynamic,
            "verification": {name: r.to_dict() for name, r in self.verification.items()},
            "settings": self.settings.to_dict(),
            "key": self.settings.key(),
            "versions": self.versions,
        }

    @classmethod
    def from_dict(cls, data: dict) -> Design:
        settings = DesignSettings.from_dict(data["settings"])

        def loop(entry: dict, polytope: BoxPolytope) -> LoopDesign:
            return LoopDesign(
                polytope=polytope,
                gains=np.array(entry["gains"], dtype=float),
                P=np.array(entry["P"], dtype=float) if entry.get("P") is not None else None,
                solver=entry.get("solver", ""),
                status=entry.get("status", ""),
                objective=entry.get("objective", ""),
                objective_value=entry.get("objective_value", float("nan")),
                solve_time_s=entry.get("solve_time_s", float("nan")),
            )

        return cls(
            settings=settings,
            kinematic=loop(data["kinematic"], settings.kinematic.polytope()),
            dynamic=loop(data["dynamic"], settings.dynamic.polytope()),
            verification={n: LoopReport(**r) for n, r in data.get("verification", {}).items()},
            versions=data.get("versions", {}),
        )

    def save(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(self.to_dict(), indent=1) + "\n")
        tmp.replace(path)

    @classmethod
    def load(cls, path: Path) -> Design:
        return cls.from_dict(json.loads(Path(path).read_text()))


def kinematic_vertex_As(settings: KinematicDesignSettings) -> list[np.ndarray]:
    return [models.kinematic_A(*vertex) for vertex in settings.polytope().vertices()]


def dynamic_A_of(settings: DesignSettings):
    """theta = (v, sigma) -> 6x6 A of the dynamic LPV model."""
    d, p = settings.dynamic, settings.vehicle
    return lambda theta: models.dynamic_A(p, theta[0], theta[1], d.filter_gain, d.sigma_offset)


def verify_design(
    settings: DesignSettings, kinematic: LoopDesign, dynamic: LoopDesign
) -> dict[str, LoopReport]:
    """Grid verification of both loops (see ``sumo_lpv.lpv.verification``)."""
    k, d = settings.kinematic, settings.dynamic
    return {
        "kinematic": verify_loop(
            lambda theta: models.kinematic_A(*theta), models.KINEMATIC_B, kinematic.schedule(),
            kinematic.P, k.polytope().grid(list(settings.kinematic_grid)), k.min_decay,
            k.max_decay, k.sample_time_s,
        ),
        "dynamic": verify_loop(
            dynamic_A_of(settings), models.dynamic_B(d.filter_gain), dynamic.schedule(),
            dynamic.P, d.polytope().grid(list(settings.dynamic_grid)), d.min_decay, None,
            d.sample_time_s,
        ),
    }


def _versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for package in ("sumo-lpv", "numpy", "scipy", "cvxpy", "clarabel", "scs"):
        try:
            out[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            out[package] = "not installed"
    return out


def synthesize_design(settings: DesignSettings | None = None) -> Design:
    """Solve both LMI problems and verify the result (SynthesisError when infeasible)."""
    from sumo_lpv.lpv.synthesis import PoleRegion, synthesize

    settings = settings or DesignSettings()
    k, d = settings.kinematic, settings.dynamic
    kin = synthesize(
        kinematic_vertex_As(k), models.KINEMATIC_B, np.diag(k.q), np.diag(k.r),
        PoleRegion(min_decay=k.min_decay, max_decay=k.max_decay), objective=k.objective,
    )
    A_of = dynamic_A_of(settings)
    dyn = synthesize(
        [A_of(vertex) for vertex in d.polytope().vertices()], models.dynamic_B(d.filter_gain),
        np.diag(d.q), np.diag(d.r),
        PoleRegion(min_decay=d.min_decay, disk_center=d.disk_center, disk_radius=d.disk_radius),
        objective=d.objective, state_scale=np.array(d.state_scale),
        input_scale=np.array(d.input_scale),
    )

    def loop(result, polytope):
        return LoopDesign(polytope, result.gains, result.P, result.solver, result.status,
                          result.objective, result.objective_value, result.solve_time_s)

    kinematic = loop(kin, k.polytope())
    dynamic = loop(dyn, d.polytope())
    return Design(settings, kinematic, dynamic, verify_design(settings, kinematic, dynamic),
                  _versions())


def cache_dir() -> Path:
    """Design cache folder: $SUMO_LPV_CACHE, else ~/.cache/sumo-lpv/designs."""
    root = os.environ.get("SUMO_LPV_CACHE")
    return Path(root) if root else Path.home() / ".cache" / "sumo-lpv" / "designs"


PAPER_SETTINGS = DesignSettings(dynamic=DynamicDesignSettings(filter_gain=10.0))
"""The settings of the ``lpv-paper`` cascade: the default ones with the filter gain 10 1/s."""


def load_design(settings: DesignSettings | None = None, cache: Path | None = None) -> Design:
    """The design of ``settings`` (default: the default settings): the file named by
    ``$SUMO_LPV_DESIGN`` or a shipped one (default, paper) made with these settings, else a
    cached or freshly synthesised one."""
    settings = settings or DesignSettings()
    key = settings.key()
    given = os.environ.get(DESIGN_ENV)
    if given and not Path(given).is_file():
        raise FileNotFoundError(f"${DESIGN_ENV} names {given}, which is not a file")
    for candidate in ([Path(given)] if given else []) + [SHIPPED_DESIGN, PAPER_DESIGN]:
        if candidate.exists():
            design = Design.load(candidate)
            if design.settings.key() == key:
                return design
    path = (cache or cache_dir()) / f"{key}.json"
    if path.exists():
        cached = _load_cached(path, key)
        if cached is not None:
            return cached
    design = synthesize_design(settings)
    if not design.passed:
        failures = [f for r in design.verification.values() for f in r.failures]
        raise RuntimeError("synthesised design failed verification: " + "; ".join(failures))
    try:
        design.save(path)
    except OSError as exc:  # the design is good; only the next run will solve it again
        warnings.warn(f"{path}: cannot cache the design ({exc.strerror or exc})", stacklevel=2)
    return design


def _load_cached(path: Path, key: str) -> Design | None:
    """The design cached in ``path``, or None with a warning naming the file when it cannot
    be read or is not the design of ``key`` (it is then synthesised again and rewritten)."""
    try:
        design = Design.load(path)
        if design.settings.key() != key:
            raise ValueError(f"it holds the design {design.settings.key()}")
        return design
    except (OSError, ValueError, KeyError, TypeError, IndexError, AttributeError) as exc:
        warnings.warn(f"{path}: unreadable design cache entry ({type(exc).__name__}: "
                      f"{one_line(exc, 120)}); synthesising it again", stacklevel=3)
        return None


def paper_design() -> Design:
    """The shipped design of ``PAPER_SETTINGS``."""
    return load_design(PAPER_SETTINGS)


def sample_time_ratio(settings: DesignSettings) -> int:
    """Inner steps per outer step (0.1 s / 0.01 s = 10); ValueError unless an integer."""
    ratio = settings.kinematic.sample_time_s / settings.dynamic.sample_time_s
    if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise ValueError("the kinematic sample time must be a multiple of the dynamic one")
    return round(ratio)


__all__ = [
    "DYNAMIC_STATE",
    "Design",
    "DesignSettings",
    "DynamicDesignSettings",
    "KinematicDesignSettings",
    "LoopDesign",
    "load_design",
    "paper_design",
    "synthesize_design",
    "verify_design",
]
