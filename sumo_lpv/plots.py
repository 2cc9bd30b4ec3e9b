"""Figures of a run, like the paper's: map with the driven path, speed, yaw rate, errors,
control actions. ``sumo-lpv plot RUN_DIR`` redraws them from the run's files."""

from __future__ import annotations

import tomllib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd


def _network_lines(net_file: Path):
    from sumo_lpv.sumo.network import read_net

    net = read_net(net_file)
    for edge in net.getEdges(withInternal=False):
        for lane in edge.getLanes():
            xs, ys = zip(*lane.getShape(), strict=True)
            yield xs, ys


def plot_run(run_dir: Path) -> list[Path]:
    """Write plots/*.png for the run in ``run_dir``; return their paths."""
    run_dir = Path(run_dir)
    data = pd.read_csv(run_dir / "trajectory.csv")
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

    config_file = run_dir / "config.toml"
    fig, ax = plt.subplots(figsize=(7, 7))
    if config_file.exists():
        with open(config_file, "rb") as f:
            net_file = Path(tomllib.load(f)["network"])
        if net_file.exists():
            for xs, ys in _network_lines(net_file):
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
