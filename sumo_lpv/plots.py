"""Figures of a run, like the paper's: map with the driven path, speed, yaw rate, errors,
control actions. ``sumo-lpv plot RUN_DIR`` redraws them from the run's files."""

from __future__ import annotations

import tomllib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from sumo_lpv.columns import TRAJECTORY_COLUMNS
from sumo_lpv.outputs import read_table


def _network_of(run_dir: Path) -> Path | None:
    """The run's network file per its config.toml, or None (then the map has no streets)."""
    try:
        with open(run_dir / "config.toml", "rb") as f:
            net_file = Path(tomllib.load(f)["network"])
    except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError, KeyError, TypeError):
        return None
    return net_file if net_file.is_file() else None


def _network_lines(net_file: Path | None):
    from sumo_lpv.sumo.network import read_net

    if net_file is None:
        return
    net = read_net(net_file)
    for edge in net.getEdges(withInternal=False):
        for lane in edge.getLanes():
            xs, ys = zip(*lane.getShape(), strict=True)
            yield xs, ys


def plot_run(run_dir: Path) -> list[Path]:
    """Write plots/*.png for the run in ``run_dir``; return their paths."""
    run_dir = Path(run_dir)
    data = read_table(run_dir / "trajectory.csv", "a run's trajectory.csv", TRAJECTORY_COLUMNS)
    out = run_dir / "plots"
    out.mkdir(exist_ok=True)
    written = []
    t = data["time_s"]

    def save(fig, name):
        path = out / name
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

    fig, ax = plt.subplots(figsize=(7, 7))
    for xs, ys in _network_lines(_network_of(run_dir)):
        ax.plot(xs, ys, color="0.8", lw=0.5)
    ax.plot(data["x_ref_m"], data["y_ref_m"], "b--", lw=1.0, label="reference")
    ax.plot(data["x_m"], data["y_m"], "r-", lw=1.0, label="driven")
    ax.set(xlabel="x [m]", ylabel="y [m]", title="Route and driven path", aspect="equal")
    ax.legend(loc="upper left")  # a fixed place: "best" searches every line (seconds)
    save(fig, "map.png")

    for name, (col, ref, unit, title) in {
        "speed.png": ("speed_mps", "speed_ref_mps", "m/s", "Speed"),
        "yaw_rate.png": ("yaw_rate_radps", "yaw_rate_ref_radps", "rad/s", "Yaw rate"),
    }.items():
        fig, ax = plt.subplots(figsize=(9, 3.5))
        ax.plot(t, data[ref], "b--", lw=1.0, label="reference")
        ax.plot(t, data[col], "r-", lw=0.8, label="response")
        ax.set(xlabel="time [s]", ylabel=f"{title.lower()} [{unit}]", title=title)
        ax.legend(loc="upper right")
        save(fig, name)

    for name, title, (top, top_label), (bottom, bottom_label) in (
        ("errors.png", "Position errors (body frame)", ("err_long_m", "longitudinal [m]"),
         ("err_lat_m", "lateral [m]")),
        ("controls.png", "Control actions", ("force_n", "rear force [N]"),
         ("steer_rad", "steering [rad]")),
    ):
        fig, axes = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
        axes[0].plot(t, data[top], "k-", lw=0.8)
        axes[0].set(ylabel=top_label, title=title)
        axes[1].plot(t, data[bottom], "k-", lw=0.8)
        axes[1].set(xlabel="time [s]", ylabel=bottom_label)
        save(fig, name)
    return written
