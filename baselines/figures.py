"""Matplotlib figures: the paper's snapshot panels and the time series of one episode."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle
from matplotlib.ticker import NullFormatter

from baselines.rollout import Rollout

WALL, REGION, INSIDE, OUTSIDE, CLOSE = "0.45", "tab:blue", "tab:green", "tab:red", "orange"


def draw_frame(ax, frame, view: tuple[float, float, float, float], title: str | None = None) -> None:
    """Walls, region boundary, robots (green inside, red outside) and close pairs on ``ax``; view in m."""
    for x0, x1, y0, y1 in frame.walls:
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color=WALL, lw=0))
    for curve in frame.boundaries:
        closed = np.vstack([curve, curve[:1]])
        ax.plot(closed[:, 0], closed[:, 1], color=REGION, lw=1.0)
    if len(frame.violation_pairs):
        segs = frame.positions[frame.violation_pairs]
        ax.add_collection(LineCollection(segs, colors=CLOSE, linewidths=0.4, alpha=0.7))
    colors = np.where(frame.inside, INSIDE, OUTSIDE)
    d = 2 * frame.radius
    ax.add_collection(EllipseCollection(d, d, 0, units="xy", offsets=frame.positions, offset_transform=ax.transData,
                                        facecolors=colors, edgecolors="none"))
    ax.set_xlim(view[0], view[1])
    ax.set_ylim(view[2], view[3])
    ax.set_aspect("equal")
    ax.set_title(title if title is not None else f"t = {frame.time:g} s", fontsize=9)
    ax.set_xlabel("x1 (m)", fontsize=8)
    ax.set_ylabel("x2 (m)", fontsize=8)
    ax.tick_params(labelsize=7)


def _legend_handles(radius: float) -> list:
    return [Line2D([], [], color=REGION, lw=1.0, label="region boundary"),
            Line2D([], [], ls="", marker="o", color=INSIDE,
                   label=f"robot within tolerance (drawn at its radius, {radius * 100:g} cm)"),
            Line2D([], [], ls="", marker="o", color=OUTSIDE, label="robot outside"),
            Line2D([], [], color=CLOSE, lw=1.0, label="pair closer than 0.9 r·s"),
            Patch(color=WALL, label="wall")]


def _title(scenario: str, rollout: Rollout) -> str:
    """What a figure shows: the scenario, the policy, the seed and the swarm's size."""
    seed = "" if rollout.seed is None else f", seed {rollout.seed}"
    return f"{scenario}: {rollout.policy}{seed}, N = {rollout.num_robots}"


def snapshot_figure(rollout: Rollout, path: Path, scenario: str) -> Path:
    """The paper's snapshot panels at the scenario's snapshot times, over the episode's whole view (robots
    drawn at their radius)."""
    times = sorted(rollout.snapshots)
    view = rollout.view
    cols = 2
    rows = max(1, int(np.ceil(len(times) / cols)))
    aspect = (view[3] - view[2]) / (view[1] - view[0])
    fig, axes = plt.subplots(rows, cols, figsize=(11, 5.5 * aspect * rows + 0.9), squeeze=False)
    for ax, t in zip(axes.ravel(), times, strict=False):
        draw_frame(ax, rollout.snapshots[t], view, title=f"t = {t:g} s")
    for ax in axes.ravel()[len(times):]:
        ax.axis("off")
    fig.suptitle(_title(scenario, rollout), fontsize=11)
    radius = rollout.snapshots[times[0]].radius if times else 0.0
    fig.legend(handles=_legend_handles(float(radius)), loc="lower center", ncol=5, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# (title, [(series key, label)], log scale, x axis: "env" step times or "control" times)
PANELS = [
    ("fraction of robots inside", [("fraction_inside", "within tolerance"),
                                   ("fraction_strictly_inside", "strictly")], False, "env"),
    ("min distance / (r·s)", [("min_pair_distance_over_rs", None)], False, "env"),
    ("‖Δε_i‖ (m/s: ẋ_r's pull, eq. 11)", [("max_delta_eps", "max"), ("mean_delta_eps", "mean")], True, "control"),
    ("‖s_i‖ (m/s)", [("max_s", "max"), ("mean_s", "mean")], True, "control"),
    ("V of eq. 19 (J)", [("V", None)], True, "control"),
    ("‖u_i‖ (N)", [("max_force", "max"), ("mean_force", "mean")], False, "env"),
]


def timeseries_figure(rollout: Rollout, path: Path, scenario: str) -> Path:
    """The panels that have data: fraction inside, min distance / (r·s), ‖u‖ for every policy; for the
    analytic controller also max ‖Δε‖, ‖s‖, V(t) and θ̂ of a few robots."""
    t = np.asarray(rollout.times)
    tc = np.asarray(rollout.series.get("control_time", []))
    ser = {k: np.asarray(v) for k, v in rollout.series.items()}
    panels = [p for p in PANELS if any(key in ser and ser[key].size for key, _ in p[1])]
    theta = np.stack(rollout.theta_hat) if rollout.theta_hat else None
    count = len(panels) + (2 if theta is not None else 0)
    rows = int(np.ceil(count / 2))
    fig, axes = plt.subplots(rows, 2, figsize=(10, 2.5 * rows), squeeze=False)
    axes = axes.ravel()
    for ax, (title, keys, log, clock) in zip(axes, panels, strict=False):
        x = tc if clock == "control" else t
        labelled = False
        for key, label in keys:
            if key in ser:
                ax.plot(x, ser[key], lw=1, label=label)
                labelled |= label is not None
        values = np.concatenate([ser[key] for key, _ in keys if key in ser])
        positive = values[values > 0]
        if log and positive.size and positive.max() > 10 * positive.min():
            ax.set_yscale("log")
            ax.yaxis.set_minor_formatter(NullFormatter())  # matplotlib labels minor ticks in a larger font
        # under a decade (V once the swarm has gathered) a log axis shows only crowded minor labels: linear
        ax.set_title(title, fontsize=9)
        if labelled:
            ax.legend(fontsize=7)
    if theta is not None:
        ax_m, ax_b = axes[len(panels)], axes[len(panels) + 1]
        for i in range(theta.shape[1]):
            ax_m.plot(tc, theta[:, i, 0], lw=1)
            ax_b.plot(tc, theta[:, i, 1], lw=1)
        ax_m.set_title("M̂_i of a few robots (kg; true 1 kg)", fontsize=9)
        ax_b.set_title("β̂_i of a few robots (N·s/m; true 0.5)", fontsize=9)
    for ax in axes[count:]:
        ax.axis("off")
    for ax in axes[:count]:
        ax.set_xlabel("t (s)", fontsize=8)
        ax.tick_params(which="both", labelsize=7)
    fig.suptitle(_title(scenario, rollout), fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
