"""Command line: ``sumo-lpv run``, ``batch``, ``report``, ``plot``, ``synthesize``,
``circuit``, ``networks build``.

Every expected failure (bad input, SUMO refusing to start or failing, an output that cannot
be written, a scheduler that does not answer) ends the program with one line on stderr and
exit code 2; SIGINT, SIGTERM and SIGHUP with one line and 128 + the signal number.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path
from typing import NoReturn

import numpy as np

from sumo_lpv.errors import SumoLpvError, UsageError, one_line
from sumo_lpv.interrupts import exit_code, interrupt_on_termination


def _format_gain(K: np.ndarray) -> str:
    return "\n".join("      [" + "  ".join(f"{v:11.4f}" for v in row) + "]" for row in K)


def _print_design(design, objective_note: str) -> None:
    from sumo_lpv.lpv.paper_gains import (
        DYNAMIC_TABLE,
        KINEMATIC_TABLE,
        relative_distance,
        vertex_gains,
    )

    settings = design.settings
    for name, loop, table in (
        ("kinematic", design.kinematic, KINEMATIC_TABLE),
        ("dynamic", design.dynamic, DYNAMIC_TABLE),
    ):
        poly = loop.polytope
        print(f"{name} loop: scheduling {', '.join(poly.names)}  bounds {poly.bounds}")
        print(f"  solver {loop.solver} ({loop.status}), objective {loop.objective}, "
              f"{loop.solve_time_s:.3f} s")
        for vertex, K in zip(poly.vertices(), loop.gains, strict=True):
            print(f"  vertex {np.round(vertex, 4).tolist()}:")
            print(_format_gain(K))
        paper = vertex_gains(table, poly)
        print(f"  relative distance to the paper's table: "
              f"{relative_distance(loop.gains, paper):.3f}")
        report = design.verification[name]
        verdict = "PASS" if report.passed else "FAIL"
        print(f"  verification ({report.points} grid points): {verdict}")
        print(f"    slowest pole Re {report.slowest_pole_real:.4f} at {report.slowest_at} "
              f"(required <= {-report.min_decay})")
        bound = f"(required >= {-report.max_decay})" if report.max_decay is not None else ""
        print(f"    fastest pole Re {report.fastest_pole_real:.4f} at {report.fastest_at} {bound}")
        print(f"    Lyapunov certificate margin {report.certificate_margin:.3g} "
              f"at {report.certificate_at} (required <= 0)")
        print(f"    discrete loop at {report.sample_time_s} s: spectral radius "
              f"{report.spectral_radius:.4f} at {report.spectral_radius_at} (required < 1)")
        for failure in report.failures:
            print(f"    failure: {failure}")
    print(objective_note)
    print(f"design key {settings.key()}")


def cmd_synthesize(args: argparse.Namespace) -> int:
    from sumo_lpv.lpv.design import DesignSettings, synthesize_design
    from sumo_lpv.lpv.synthesis import SynthesisError

    base = DesignSettings()
    settings = dataclasses.replace(
        base, kinematic=dataclasses.replace(base.kinematic, objective=args.objective)
    )
    try:
        design = synthesize_design(settings)
    except SynthesisError as exc:
        print(f"sumo-lpv synthesize: {exc}", file=sys.stderr)
        return 1
    if args.save:
        design.save(Path(args.save))
    if args.json:
        data = design.to_dict()
        keep = ("scheduling", "bounds", "vertices", "gains", "sample_time_s", "sigma_offset",
                "filter_gain", "state")
        print(json.dumps({
            "kinematic": {k: v for k, v in data["kinematic"].items() if k in keep},
            "dynamic": {k: v for k, v in data["dynamic"].items() if k in keep},
            "verification": data["verification"],
        }))
    else:
        _print_design(design, f"kinematic objective: {args.objective}; dynamic objective: "
                              f"{settings.dynamic.objective} (gains in physical units, u = K x)")
    return 0 if design.passed else 1


def cmd_circuit(args: argparse.Namespace) -> int:
    from sumo_lpv.circuit import drive_circuit
    from sumo_lpv.closed_loop import write_log_csv
    from sumo_lpv.config import ConfigError, load_scenario
    from sumo_lpv.control.registry import NAMES
    from sumo_lpv.plant_io import Robustness

    robustness, seed, name = Robustness(), 1, "lpv"
    if args.target:
        try:
            scenario = load_scenario(Path(args.target))
        except ConfigError as exc:
            raise UsageError(str(exc)) from None
        robustness, seed, name = scenario.robustness, scenario.seed, scenario.controller
    name = args.controller or name
    plant_controllers = [n for n in NAMES if n != "sumo"]
    if name not in plant_controllers:
        raise UsageError(f"option --controller: expected a plant controller "
                         f"({', '.join(plant_controllers)}), got {name!r}")
    run = drive_circuit(name, robustness, seed)
    metrics = run.metrics
    if args.csv:
        write_log_csv(run.log, Path(args.csv))
    if args.json:
        print(json.dumps(dataclasses.asdict(metrics)))
    else:
        print(f"paper circuit, {run.length_m:.0f} m in {run.duration_s:.1f} s "
              f"(no traffic, {name} on the nonlinear plant)")
        print(f"  RMSE speed {metrics.rmse_speed_mps:.4f} m/s (paper 0.045), yaw rate "
              f"{metrics.rmse_yaw_rate_radps:.4f} rad/s (paper 0.0077), lateral "
              f"{metrics.rmse_lat_m:.4f} m (paper 0.0177 / 0.05)")
        print(f"  max |error| speed {metrics.max_abs_speed_err_mps:.3f} m/s, yaw rate "
              f"{metrics.max_abs_yaw_rate_err_radps:.3f} rad/s, lateral "
              f"{metrics.max_abs_lat_m:.3f} m, longitudinal {metrics.max_abs_long_m:.3f} m")
        print(f"  lateral jerk RMS {metrics.rms_lat_jerk_mps3:.3f} m/s^3; saturated steps "
              f"{metrics.saturated_steps}, scheduling clamped "
              f"{metrics.scheduling_clamped_steps} of {metrics.steps}")
    return 0


def _ego_overrides(args: argparse.Namespace) -> dict:
    """The ego's route from the options; it replaces the file's whole route choice (route,
    from, to and via), never mixes with it."""
    if args.ego_route is not None:
        if args.ego_from is not None or args.ego_to is not None:
            raise UsageError("option '--ego-route' excludes '--ego-from' / '--ego-to'")
        edges = args.ego_route.replace(",", " ").split()
        if not edges:
            raise UsageError(f"option '--ego-route' must name edges (comma or space "
                             f"separated), got {args.ego_route!r}")
        return {"route": edges, "from": "", "to": "", "via": []}
    if args.ego_from is None and args.ego_to is None:
        return {}
    for option, value in (("--ego-from", args.ego_from), ("--ego-to", args.ego_to)):
        if not (value or "").strip():
            raise UsageError(f"option '{option}' must name an edge (the two go together), "
                             f"got {value!r}")
    return {"route": [], "from": args.ego_from.strip(), "to": args.ego_to.strip(), "via": []}


def _run_overrides(args: argparse.Namespace) -> dict:
    overrides: dict = {}
    for key in ("seed", "duration", "density", "controller"):
        value = getattr(args, key, None)
        if value is not None:
            overrides[key] = value
    ego = _ego_overrides(args)
    if ego:
        overrides["ego"] = ego
    sumo: dict = {}
    if args.gui:
        sumo.update(gui=True, backend="traci")
    if sumo:
        overrides["sumo"] = sumo
    output: dict = {}
    if args.log_rate:
        output["log_rate"] = args.log_rate
    if args.no_plots:
        output["plots"] = False
    if output:
        overrides["output"] = output
    return overrides


def cmd_run(args: argparse.Namespace) -> int:
    from sumo_lpv.config import load_scenario
    from sumo_lpv.errors import RouteError
    from sumo_lpv.run import execute
    from sumo_lpv.run_folder import check_folder

    scenario = load_scenario(Path(args.target), _run_overrides(args))
    out = Path(args.out) if args.out else Path("runs") / scenario.run_name
    check_folder(out, args.overwrite)
    progress = None if args.quiet else _ProgressBar(scenario.duration)
    try:
        result = execute(scenario, out, progress=progress, overwrite=args.overwrite)
    except RouteError as exc:
        raise UsageError(f"{args.target}: key 'ego': {exc}") from None
    except KeyboardInterrupt as exc:
        raise _Interrupted(exc, f"the rows so far and summary.json (status interrupted) are "
                                f"in {out}") from None
    finally:
        if progress is not None:
            progress.close()
    s = result.summary
    status = f"{s['status']} ({s['stuck_reason']})" if s.get("stuck_reason") else s["status"]
    print(f"{status}: {s['distance_m']:.0f} m of {s['route_length_m']:.0f} m in "
          f"{s['sim_time_s']:.0f} s simulated ({s['wall_time_s']:.1f} s wall), RMSE speed "
          f"{_number(s['rmse_speed_mps'])} m/s, lateral {_number(s['rmse_lat_m'])} m, "
          f"collisions {s['collisions']}, red-light violations {s['red_light_violations']}"
          f"{_junctions(s)} -> {out}")
    return 0


def _junctions(s: dict) -> str:
    """The junction decisions for the one-line result ("" where SUMO drove)."""
    if s.get("junction_went") is None:
        return ""
    return (f", junctions went {s['junction_went']} yielded {s['junction_yielded']} "
            f"waited inside {s['junction_waited_in_junction']} kept clear "
            f"{s['junction_kept_clear']}")


def _number(value: float | None) -> str:
    return "-" if value is None else f"{value:.3f}"


class _Interrupted(KeyboardInterrupt):
    """A command ended by a signal, with what it leaves behind."""

    def __init__(self, cause: KeyboardInterrupt, left: str) -> None:
        super().__init__(left)
        self.code = exit_code(cause)


class _ProgressBar:
    """tqdm over simulated seconds, on stderr."""

    def __init__(self, total: float) -> None:
        from tqdm import tqdm

        self._bar = tqdm(total=round(total), unit="sim s", file=sys.stderr, leave=False,
                         disable=None)
        self._done = 0

    def __call__(self, sim_time: float, _total: float) -> None:
        now = int(sim_time)
        if now > self._done:
            self._bar.update(now - self._done)
            self._done = now

    def close(self) -> None:
        self._bar.close()


def cmd_batch(args: argparse.Namespace) -> int:
    from sumo_lpv.batch.runner import run_study
    from sumo_lpv.batch.study import load_study

    if args.workers is not None and args.workers < 1:
        raise UsageError(f"option '--workers' must be >= 1, got {args.workers}")
    study = load_study(Path(args.study))
    out = Path(args.out) if args.out else Path("runs") / study.name
    if out.exists() and not out.is_dir():
        raise UsageError(f"option '--out': {out} is a file, expected a study folder")
    try:
        rows = run_study(study, out, args.workers, args.scheduler or "",
                         progress=not args.quiet)
    except KeyboardInterrupt as exc:
        raise _Interrupted(exc, f"the finished runs are in {out / 'results.csv'}; the same "
                                f"command resumes the study") from None
    failed = sum(row["status"] != "ok" for row in rows)
    print(f"{len(rows)} runs, {failed} failed -> {out / 'results.csv'}")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from sumo_lpv.batch.report import write_report

    study_dir = Path(args.study_dir)
    if not (study_dir / "results.csv").is_file():
        raise UsageError(f"{study_dir}: no results.csv (expected a study folder)")
    for path in write_report(study_dir):
        print(path)
    return 0


def cmd_plot(args: argparse.Namespace) -> int:
    from sumo_lpv.plots import plot_run

    run_dir = Path(args.run_dir)
    if not (run_dir / "trajectory.csv").is_file():
        raise UsageError(f"{run_dir}: no trajectory.csv (expected a run directory)")
    for path in plot_run(run_dir):
        print(path)
    return 0


def cmd_networks_build(args: argparse.Namespace) -> int:
    from sumo_lpv.sumo.netbuild import BUILDERS, build

    if args.name not in BUILDERS:
        raise UsageError(f"unknown network '{args.name}'; expected one of "
                         f"{', '.join(sorted(BUILDERS))}")
    folder = Path(args.folder) if args.folder else Path("networks") / args.name
    print(build(args.name, folder))
    return 0


class _Parser(argparse.ArgumentParser):
    """argparse, with its errors as one line (the usage is in --help)."""

    def error(self, message: str) -> NoReturn:
        command = self.prog.removeprefix("sumo-lpv").strip()
        raise UsageError(f"{command + ': ' if command else ''}{message} "
                         f"(see {self.prog} --help)")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="sumo-lpv", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    run = sub.add_parser("run", help="drive the LPV ego through a SUMO network with traffic")
    run.add_argument("target", help="network folder, scenario .toml, .net.xml or .sumocfg")
    run.add_argument("--seed", type=int)
    run.add_argument("--duration", type=float, help="simulated seconds")
    run.add_argument("--density", type=float, help="vehicles per hour per km of lane")
    run.add_argument("--controller", help="controller name (default lpv)")
    run.add_argument("--out", help="run directory (default runs/<name>-<controller>-seed<N>)")
    run.add_argument("--overwrite", action="store_true",
                     help="replace the run already in the run directory")
    run.add_argument("--ego-route", help="the ego's edges, comma or space separated")
    run.add_argument("--ego-from", help="the ego's first edge")
    run.add_argument("--ego-to", help="the ego's last edge")
    run.add_argument("--gui", action="store_true", help="watch it in sumo-gui (traci)")
    run.add_argument("--log-rate", choices=("outer", "inner"),
                     help="trajectory rows every 0.1 s (outer) or 0.01 s (inner)")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument("--no-plots", action="store_true", help="do not draw plots/")
    run.set_defaults(func=cmd_run)
    batch = sub.add_parser("batch", help="run a study: the product of its [vary] values")
    batch.add_argument("study", help="study .toml")
    batch.add_argument("--workers", type=int, help="local worker processes (default: cores)")
    batch.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://host:8786")
    batch.add_argument("--out", help="study folder (default runs/<study name>)")
    batch.add_argument("--quiet", action="store_true", help="no progress bar")
    batch.set_defaults(func=cmd_batch)
    report = sub.add_parser("report", help="aggregate a study folder into tables and plots")
    report.add_argument("study_dir")
    report.set_defaults(func=cmd_report)
    plot = sub.add_parser("plot", help="redraw the plots of a run directory")
    plot.add_argument("run_dir")
    plot.set_defaults(func=cmd_plot)
    networks = sub.add_parser("networks", help="shipped networks")
    net_sub = networks.add_subparsers(dest="networks_command", required=True,
                                      parser_class=_Parser)
    net_build = net_sub.add_parser("build", help="rebuild a shipped network from its script")
    net_build.add_argument("name")
    net_build.add_argument("--folder", help="output folder (default networks/NAME)")
    net_build.set_defaults(func=cmd_networks_build)
    syn = sub.add_parser("synthesize", help="solve the LMI problems, verify, print the gains")
    syn.add_argument("--objective", choices=("h2", "center"), default="h2",
                     help="objective of the kinematic design (the dynamic one is h2)")
    syn.add_argument("--json", action="store_true", help="print one JSON object")
    syn.add_argument("--save", metavar="PATH", help="also write the full design file")
    syn.set_defaults(func=cmd_synthesize)
    circ = sub.add_parser("circuit", help="track the paper-like circuit without SUMO")
    circ.add_argument("target", nargs="?",
                      help="a scenario (network folder or .toml): its controller, seed and "
                           "[plant], [sensors], [actuators] tables apply")
    circ.add_argument("--controller", help="a plant controller (default lpv or the "
                                           "scenario's)")
    circ.add_argument("--json", action="store_true", help="print the metrics as JSON")
    circ.add_argument("--csv", metavar="PATH", help="write the 0.01 s log as CSV")
    circ.set_defaults(func=cmd_circuit)
    return parser


def main(argv: list[str] | None = None) -> int:
    interrupt_on_termination()
    try:
        args = build_parser().parse_args(argv)
        return args.func(args)
    except SumoLpvError as exc:
        return _fail(one_line(exc))
    except OSError as exc:  # an output that cannot be written, a file that cannot be read
        where = f"{exc.filename}: " if exc.filename else ""
        return _fail(f"{where}{exc.strerror or one_line(exc)}")
    except _Interrupted as exc:
        print(f"sumo-lpv: interrupted; {exc}", file=sys.stderr)
        return exc.code
    except KeyboardInterrupt as exc:
        print("sumo-lpv: interrupted", file=sys.stderr)
        return exit_code(exc)


def _fail(message: str) -> int:
    print(f"sumo-lpv: {message}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
