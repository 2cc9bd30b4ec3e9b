"""Command line: ``sumo-lpv run``, ``batch``, ``report``, ``plot``, ``synthesize``,
``circuit``, ``networks build``.

Errors in the user's input end the program with one line on stderr and exit code 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np


class UsageError(Exception):
    """Bad input from the user: reported as one line, exit code 2."""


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
    from sumo_lpv.closed_loop import simulate, tracking_metrics, write_log_csv
    from sumo_lpv.control.cascade import LPVCascade
    from sumo_lpv.planning.slip import SteadySlip
    from sumo_lpv.planning.speed_profile import SpeedLimits
    from sumo_lpv.planning.synthetic import paper_circuit
    from sumo_lpv.planning.trajectory import Trajectory

    controller = LPVCascade()
    params = controller.params
    trajectory = Trajectory.plan(paper_circuit(), SpeedLimits(), SteadySlip.of(params))
    log = simulate(controller, trajectory, params)
    metrics = tracking_metrics(log, controller.saturation_count,
                               controller.scheduling_clamped_count)
    if args.csv:
        write_log_csv(log, Path(args.csv))
    if args.json:
        print(json.dumps(dataclasses.asdict(metrics)))
    else:
        print(f"paper circuit, {trajectory.path.length:.0f} m in {trajectory.duration:.1f} s "
              f"(no traffic, LPV cascade on the nonlinear plant)")
        print(f"  RMSE speed {metrics.rmse_speed_mps:.4f} m/s (paper 0.045), yaw rate "
              f"{metrics.rmse_yaw_rate_radps:.4f} rad/s (paper 0.0077), lateral "
              f"{metrics.rmse_lat_m:.4f} m (paper 0.0177 / 0.05)")
        print(f"  max |error| speed {metrics.max_abs_speed_err_mps:.3f} m/s, yaw rate "
              f"{metrics.max_abs_yaw_rate_err_radps:.3f} rad/s, lateral "
              f"{metrics.max_abs_lat_m:.3f} m, longitudinal {metrics.max_abs_long_m:.3f} m")
        print(f"  saturated steps {metrics.saturated_steps}, scheduling clamped "
              f"{metrics.scheduling_clamped_steps} of {metrics.steps}")
    return 0


def _run_overrides(args: argparse.Namespace) -> dict:
    overrides: dict = {}
    for key in ("seed", "duration", "density", "controller"):
        value = getattr(args, key, None)
        if value is not None:
            overrides[key] = value
    ego: dict = {}
    if args.ego_route:
        ego["route"] = args.ego_route.replace(",", " ").split()
    if args.ego_from or args.ego_to:
        ego["from"], ego["to"] = args.ego_from or "", args.ego_to or ""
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
    from sumo_lpv.config import ConfigError, load_scenario
    from sumo_lpv.run import execute
    from sumo_lpv.sumo.network import NetworkError, RouteError
    from sumo_lpv.sumo.sumocfg import SumocfgError

    try:
        scenario = load_scenario(Path(args.target), _run_overrides(args))
    except (ConfigError, SumocfgError) as exc:
        raise UsageError(str(exc)) from None
    out = Path(args.out) if args.out else Path("runs") / scenario.run_name
    progress = None if args.quiet else _ProgressBar(scenario.duration)
    try:
        result = execute(scenario, out, progress=progress)
    except RouteError as exc:
        raise UsageError(f"{args.target}: key 'ego': {exc}") from None
    except NetworkError as exc:
        raise UsageError(str(exc)) from None
    finally:
        if progress is not None:
            progress.close()
    s = result.summary
    print(f"{s['status']}: {s['distance_m']:.0f} m of {s['route_length_m']:.0f} m in "
          f"{s['sim_time_s']:.0f} s simulated ({s['wall_time_s']:.1f} s wall), RMSE speed "
          f"{s['rmse_speed_mps']:.3f} m/s, lateral {s['rmse_lat_m']:.3f} m, collisions "
          f"{s['collisions']}, red-light violations {s['red_light_violations']} -> {out}")
    return 0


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
    from sumo_lpv.config import ConfigError

    try:
        study = load_study(Path(args.study))
    except ConfigError as exc:
        raise UsageError(str(exc)) from None
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"{args.study}: option '--workers' must be >= 1, got {args.workers}")
    out = Path(args.out) if args.out else Path("runs") / study.name
    rows = run_study(study, out, args.workers, args.scheduler or "", progress=not args.quiet)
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


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sumo-lpv", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="drive the LPV ego through a SUMO network with traffic")
    run.add_argument("target", help="network folder, scenario .toml, .net.xml or .sumocfg")
    run.add_argument("--seed", type=int)
    run.add_argument("--duration", type=float, help="simulated seconds")
    run.add_argument("--density", type=float, help="vehicles per hour per km of lane")
    run.add_argument("--controller", help="controller name (default lpv)")
    run.add_argument("--out", help="run directory (default runs/<name>-seed<N>)")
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
    net_sub = networks.add_subparsers(dest="networks_command", required=True)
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
    circ.add_argument("--json", action="store_true", help="print the metrics as JSON")
    circ.add_argument("--csv", metavar="PATH", help="write the 0.01 s log as CSV")
    circ.set_defaults(func=cmd_circuit)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except UsageError as exc:
        print(f"sumo-lpv: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sumo-lpv: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
