"""Matplotlib figures: the paper's snapshot panels and the time series of one episode."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.patches import Rectangle

from baselines.rollout import Rollout

PAPER_AXES = (-5.0, 15.0, -5.0, 5.0)


def draw_frame(ax, frame, axes=PAPER_AXES, title: str | None = None) -> None:
    """Walls, region boundary, robots (green inside, red outside) and spacing violations on ``ax``."""
    for x0, x1, y0, y1 in frame.walls:
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color="0.45", lw=0))
    for curve in frame.boundaries:
        closed = np.vstack([curve, curve[:1]])
        ax.plot(closed[:, 0], closed[:, 1], color="tab:blue", lw=1.0)
    if len(frame.violation_pairs):
        segs = frame.positions[frame.violation_pairs]
        ax.add_collection(LineCollection(segs, colors="orange", linewidths=0.4, alpha=0.7))
    colors = np.where(frame.inside, "tab:green", "tab:red")
    d = 2 * frame.radius
    ax.add_collection(EllipseCollection(d, d, 0, units="xy", offsets=frame.positions, offset_transform=ax.transData,
                                        facecolors=colors, edgecolors="none"))
    ax.set_xlim(axes[0], axes[1])
    ax.set_ylim(axes[2], axes[3])
    ax.set_aspect("equal")
    ax.set_title(title if title is not None else f"t = {frame.time:g} s", fontsize=9)
    ax.tick_params(labelsize=7)


def snapshot_figure(rollout: Rollout, path: Path, scenario: str) -> Path:
    """The paper's six snapshot panels (x1 ∈ [−5, 15], x2 ∈ [−5, 5] m)."""
    times = sorted(rollout.snapshots)
    cols = 2
    rows = int(np.ceil(len(times) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(10, 2.6 * rows), squeeze=False)
    for ax, t in zip(axes.ravel(), times, strict=False):
        draw_frame(ax, rollout.snapshots[t], title=f"t = {t:g} s")
    for ax in axes.ravel()[len(times):]:
        ax.axis("off")
    fig.suptitle(f"{scenario}: analytic baseline", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def timeseries_figure(rollout: Rollout, path: Path, scenario: str) -> Path:
    """Fraction inside, min distance / (r·s), max ‖Δε‖, max ‖s‖, V(t), ‖u‖ and θ̂ of a few robots."""
    t = np.asarray(rollout.times)
    ser = {k: np.asarray(v) for k, v in rollout.series.items()}
    panels = [
        ("fraction inside", [("fraction_inside", "within tolerance"), ("fraction_strictly_inside", "strictly")]),
        ("min distance / (r·s)", [("min_pair_distance_over_rs", None)]),
        ("max ‖Δε_i‖", [("max_delta_eps", "max"), ("mean_delta_eps", "mean")]),
        ("‖s_i‖ (m/s)", [("max_s", "max"), ("mean_s", "mean")]),
        ("V (eq. 19)", [("V", None)]),
        ("‖u_i‖ (N)", [("max_force", "max"), ("mean_force", "mean")]),
    ]
    fig, axes = plt.subplots(4, 2, figsize=(10, 10))
    axes = axes.ravel()
    tc = np.asarray(rollout.series.get("control_time", []))
    for ax, (title, keys) in zip(axes, panels, strict=False):
        labelled = False
        for key, label in keys:
            if key not in ser:
                continue
            x = tc if key in ("max_delta_eps", "mean_delta_eps", "max_s", "mean_s", "V") else t
            ax.plot(x, ser[key], lw=1, label=label)
            labelled |= label is not None
        if title.startswith("max ‖Δε") or title.startswith("‖s") or title.startswith("V"):
            ax.set_yscale("log")
        ax.set_title(title, fontsize=9)
        if labelled:
            ax.legend(fontsize=7)
    if rollout.theta_hat:
        th = np.stack(rollout.theta_hat)
        for i in range(th.shape[1]):
            axes[6].plot(tc, th[:, i, 0], lw=1)
            axes[7].plot(tc, th[:, i, 1], lw=1)
    axes[6].set_title("M̂_i of a few robots (true 1 kg)", fontsize=9)
    axes[7].set_title("β̂_i of a few robots (true 0.5 N·s/m)", fontsize=9)
    for ax in axes:
        ax.set_xlabel("t (s)", fontsize=8)
        ax.tick_params(labelsize=7)
    fig.suptitle(f"{scenario}: analytic baseline", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
