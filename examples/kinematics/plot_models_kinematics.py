#!/usr/bin/env python3
"""Figures of models_kinematics, drawn from the CSV files it wrote into its --out folder.

usage: plot_models_kinematics.py OUT_DIR

workspace.png: reachable tip positions (workspace_points.csv: robot,arm,x,y,z; the first 3000
random in-limit configurations per arm), one column of panels per robot, top view (x-y) above
and side view (x-z) below, one colour per arm.
timing.png: median time per call of each arm (timing.csv: FK, chain Jacobian, FK + Jacobian;
dynamics.csv: RNEA, ABA, CRBA), one colour per quantity. Run by the example when matplotlib is
installed.
"""
import csv
import sys
from collections import OrderedDict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

DPI = 130


def read_points(path):
    """{robot: {arm: ([x], [y], [z])}} in file order."""
    robots = OrderedDict()
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            arms = robots.setdefault(row["robot"], OrderedDict())
            xs, ys, zs = arms.setdefault(row["arm"], ([], [], []))
            xs.append(float(row["x"]))
            ys.append(float(row["y"]))
            zs.append(float(row["z"]))
    return robots


def workspace(out):
    robots = read_points(out / "workspace_points.csv")
    if not robots:
        raise SystemExit("workspace_points.csv holds no points")
    colours = plt.get_cmap("tab10").colors
    fig, axes = plt.subplots(2, len(robots), figsize=(4.6 * len(robots), 9.0), squeeze=False)
    series = 0
    for col, (robot, arms) in enumerate(robots.items()):
        top, side = axes[0][col], axes[1][col]
        handles = []
        for arm, (xs, ys, zs) in arms.items():
            colour = colours[series % len(colours)]
            series += 1
            # Few points (smoke runs): larger and more opaque, so each arm's colour reads.
            size, alpha = (7, 0.7) if len(xs) < 1000 else (4, 0.5)
            top.scatter(xs, ys, s=size, color=colour, alpha=alpha, linewidths=0, rasterized=True)
            side.scatter(xs, zs, s=size, color=colour, alpha=alpha, linewidths=0, rasterized=True)
            name = "arm" if arm == "arm" else f"{arm} arm"
            handles.append(Line2D([], [], color=colour, marker="o", markersize=6, linestyle="none",
                                  label=f"{name} ({len(xs)} samples)"))
        handles.append(Line2D([], [], color="black", marker="+", markersize=9, linestyle="none",
                              label="world origin"))
        for ax, view, ylabel in ((top, "top view", "y (m)"), (side, "side view", "z (m)")):
            ax.plot([0], [0], marker="+", color="black", markersize=12, markeredgewidth=1.5, linestyle="none")
            ax.set_title(f"{robot}: {view}")
            ax.set_xlabel("x (m)")
            ax.set_ylabel(ylabel)
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(True, color="0.88", linewidth=0.6)
            ax.set_axisbelow(True)
            ax.legend(handles=handles, loc="best", fontsize=8, framealpha=0.9)
    fig.suptitle("Reachable tip positions of random in-limit configurations (simulated models)")
    fig.tight_layout()
    fig.savefig(out / "workspace.png", dpi=DPI)
    plt.close(fig)


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def timing(out):
    """Grouped horizontal bars: one group per arm, one bar (and colour) per quantity."""
    panels = [
        (read_rows(out / "timing.csv"), "Kinematics",
         [("fk_all_links_us", "FK, all links and frames"), ("chain_jacobian_us", "chain Jacobian after FK"),
          ("fk_plus_chain_jacobian_us", "FK + chain Jacobian")]),
        (read_rows(out / "dynamics.csv"), "Dynamics of each arm as its own model",
         [("rnea_us", "RNEA (inverse dynamics)"), ("aba_us", "ABA (forward dynamics)"),
          ("crba_us", "CRBA (mass matrix)")]),
    ]
    colours = plt.get_cmap("tab10").colors
    n_arms = max(len(rows) for rows, _, _ in panels)
    fig, axes = plt.subplots(1, 2, figsize=(12.5, 2.0 + 0.75 * n_arms), sharey=True)
    for p, (ax, (rows, title, columns)) in enumerate(zip(axes, panels)):
        labels = [f"{r['robot']} {r['arm']}" for r in rows]
        height = 0.8 / len(columns)
        for i, (key, name) in enumerate(columns):
            ys = [k + (i - (len(columns) - 1) / 2) * height for k in range(len(rows))]
            values = [float(r[key]) for r in rows]
            bars = ax.barh(ys, values, height=height * 0.95, color=colours[3 * p + i], label=name)
            ax.bar_label(bars, fmt="%.2g", fontsize=7, padding=2)
        ax.set_yticks(range(len(rows)), labels)
        if p == 0:  # the panels share y: invert once, first arm on top
            ax.invert_yaxis()
        ax.set_xlabel("median time per call (µs)")
        ax.set_title(title, fontsize=11)
        ax.margins(x=0.15)
        ax.grid(True, axis="x", color="0.88", linewidth=0.6)
        ax.set_axisbelow(True)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, fontsize=8.5, frameon=False)
    fig.suptitle("Time per call on this machine (shared and noisy; median of batches)", fontsize=12)
    fig.tight_layout()
    fig.savefig(out / "timing.png", dpi=DPI)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    out = Path(sys.argv[1])
    workspace(out)
    timing(out)


if __name__ == "__main__":
    main()
