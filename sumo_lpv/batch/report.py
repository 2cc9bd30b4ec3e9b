"""``sumo-lpv report STUDY_DIR``: mean and 95 % interval over seeds per group, as CSV,
Markdown and plots of the main metrics against density."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scipy import stats

from sumo_lpv.outputs import read_table

METRICS = (
    ("rmse_lat_m", "lateral RMSE [m]"),
    ("max_abs_lat_m", "max abs lateral error [m]"),
    ("rmse_speed_mps", "speed RMSE [m/s]"),
    ("rmse_yaw_rate_radps", "yaw-rate RMSE [rad/s]"),
    ("rms_jerk_mps3", "RMS jerk [m/s^3]"),
    ("mean_speed_mps", "mean speed [m/s]"),
    ("time_to_complete_s", "time to complete [s]"),
    ("route_completed", "route completed [share]"),
    ("collisions", "collisions"),
    ("red_light_violations", "red-light violations"),
    ("ssm_serious_conflicts", "serious SSM conflicts (TTC < 1.5 s or PET < 1 s)"),
    ("ssm_ttc_conflicts", "SSM conflicts with TTC < 1.5 s"),
    ("min_ttc_s", "minimum TTC [s]"),
    ("min_pet_s", "minimum PET [s]"),
    ("max_drac_mps2", "maximum DRAC [m/s^2]"),
    ("junction_went", "junctions crossed without a stop"),
    ("junction_yielded", "junctions yielded at (before the entry)"),
    ("junction_waited_in_junction", "junctions waited in (internal stop)"),
    ("junction_kept_clear", "junctions kept clear (queue beyond)"),
    ("lane_changes", "lane changes"),
    ("mean_vehicles", "vehicles in the network"),
)
TRAFFIC_METRICS = (
    ("traffic_human_mean_time_loss_s", "time loss, human-driven [s]"),
    ("traffic_automated_mean_time_loss_s", "time loss, automated [s]"),
    ("traffic_human_mean_stops", "stops, human-driven"),
    ("traffic_automated_mean_stops", "stops, automated"),
    ("traffic_human_mean_duration_s", "trip duration, human-driven [s]"),
    ("traffic_automated_mean_duration_s", "trip duration, automated [s]"),
    ("traffic_human_mean_waiting_time_s", "waiting time, human-driven [s]"),
    ("traffic_automated_mean_waiting_time_s", "waiting time, automated [s]"),
    ("fleet_collisions", "collisions of fleet vehicles"),
)
"""Traffic-level figures (SUMO's tripinfo) of studies over ``fleet.share``."""
SHARE = "fleet.share"
GROUP_KEYS = ("controller", "density", SHARE)
REQUIRED_COLUMNS = ("run", "status")  # what makes a results.csv one of ours


def aggregate(results: pd.DataFrame) -> pd.DataFrame:
    """Per (controller, density) present: runs, failed runs, and mean / 95 % CI half-width."""
    ok = results[results["status"] == "ok"]
    groups = [k for k in GROUP_KEYS if k in results.columns]
    rows = []
    for key, frame in ok.groupby(groups, sort=True):
        key = key if isinstance(key, tuple) else (key,)
        row = dict(zip(groups, key, strict=True))
        row["runs"] = len(frame)
        for metric, _ in (*METRICS, *TRAFFIC_METRICS):
            column = frame[metric] if metric in frame else pd.Series(dtype=float)
            values = pd.to_numeric(column, errors="coerce").dropna().astype(float)
            n = len(values)
            row[metric] = float(values.mean()) if n else np.nan
            half = stats.t.ppf(0.975, n - 1) * values.std(ddof=1) / np.sqrt(n) if n > 1 else np.nan
            row[f"{metric}_ci95"] = float(half)
        rows.append(row)
    return pd.DataFrame(rows)


def markdown(table: pd.DataFrame) -> str:
    """The aggregate as a Markdown table: mean +- 95 % half-width."""
    keys = [k for k in GROUP_KEYS if k in table.columns]
    metrics = (*METRICS, *TRAFFIC_METRICS) if SHARE in table.columns else METRICS
    header = keys + ["runs"] + [label for _, label in metrics]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for _, row in table.iterrows():
        cells = [str(row[k]) for k in keys] + [str(int(row["runs"]))]
        for metric, _ in metrics:
            mean, half = row[metric], row[f"{metric}_ci95"]
            cells.append("-" if pd.isna(mean) else
                         f"{mean:.4g}" + ("" if pd.isna(half) else f" ± {half:.2g}"))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_report(study_dir: Path) -> list[Path]:
    """report.csv, report.md and plots/*.png of a study folder; returns the files."""
    study_dir = Path(study_dir)
    results = read_table(study_dir / "results.csv", "a study's results.csv", REQUIRED_COLUMNS)
    table = aggregate(results)
    written = [study_dir / "report.csv", study_dir / "report.md"]
    table.to_csv(written[0], index=False)
    written[1].write_text(f"# Study report: {study_dir.name}\n\nMean ± 95 % interval over "
                          f"the runs of each group ({len(results)} runs, "
                          f"{int((results['status'] != 'ok').sum())} failed).\n\n"
                          + markdown(table))
    if SHARE in table.columns:
        written += _plots_against_share(table, study_dir / "plots")
    elif "density" in table.columns:
        written += _plot_lines(table.groupby("controller"), "density", METRICS,
                               "density [vehicles / h / km of lane]", "density", str,
                               study_dir / "plots")
    return written


def _plots_against_share(table: pd.DataFrame, plots: Path) -> list[Path]:
    """The traffic-level figures against the fleet's share, one line per density."""
    lines = table.groupby("density") if "density" in table.columns else [("", table)]
    return _plot_lines(lines, SHARE, TRAFFIC_METRICS, "share of automated vehicles", "share",
                       lambda density: f"density {density}", plots)


def _plot_lines(lines, x: str, metrics, xlabel: str, against: str, label_of,
                plots: Path) -> list[Path]:
    """One figure per metric ("<metric> against <against>"): each (key, frame) of
    ``lines`` as a line over column ``x`` with its 95 % interval, labelled
    ``label_of(key)``; returns the files."""
    plots.mkdir(exist_ok=True)
    written = []
    for metric, label in metrics:
        fig, ax = plt.subplots(figsize=(6, 4))
        for key, frame in lines:
            frame = frame.sort_values(x)
            ax.errorbar(frame[x], frame[metric], yerr=frame[f"{metric}_ci95"], marker="o",
                        capsize=3, label=label_of(key))
        ax.set(xlabel=xlabel, ylabel=label, title=f"{label} against {against}")
        ax.legend()
        fig.tight_layout()
        path = plots / f"{metric}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(path)
    return written
