#!/usr/bin/env python3
"""Figures of centauro_shelf, drawn from the files it wrote into its --out folder.

usage: plot_centauro_shelf.py OUT_DIR

eef_paths.png: the tool-point paths of the first attempt of every problem (one colour per problem;
left hand solid, right hand dashed) in the shelf, seen from the front (y-z) and from above (x-y),
Ours-OV and RRTConnect side by side, one row per task (eef_paths.csv, scene_boxes.csv).
cost_history.png: STOMP's cost of the noiseless mean per iteration (log scale), one panel per task,
Ours solid and Ours-OV dashed, one colour per problem (cost_history.csv). Run by the example when
matplotlib is installed.
"""
import csv
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

DPI = 130
BOX = "#c8c8c8"
PROBLEM_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"]


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def problem_colours(problems):
    return {p: PROBLEM_COLOURS[i % len(PROBLEM_COLOURS)] for i, p in enumerate(problems)}


def paths_figure(out):
    paths = rows(out / "eef_paths.csv")
    boxes = rows(out / "scene_boxes.csv")
    tasks = sorted({r["task"] for r in paths}, key=lambda t: ["Easy", "Hard"].index(t) if t in ("Easy", "Hard") else 9)
    methods = [m for m in ("Ours-OV", "RRTConnect", "Ours", "KPIECE") if any(r["method"] == m for r in paths)][:2]
    if not tasks or not methods:
        return False
    problems = []
    for r in paths:
        if r["problem"] not in problems:
            problems.append(r["problem"])
    colours = problem_colours(problems)
    series = defaultdict(lambda: ([], [], []))
    for r in paths:
        xs, ys, zs = series[(r["task"], r["method"], r["problem"], r["arm"])]
        xs.append(float(r["x"]))
        ys.append(float(r["y"]))
        zs.append(float(r["z"]))
    views = [("front (looking along +x)", 1, 2, "y (m)", "z (m)"), ("above (looking down)", 0, 1, "x (m)", "y (m)")]
    fig, axes = plt.subplots(len(tasks), 2 * len(methods), figsize=(5.0 * 2 * len(methods), 4.6 * len(tasks)),
                             squeeze=False)
    for ti, task in enumerate(tasks):
        for mi, method in enumerate(methods):
            for vi, (view, a, b, la, lb) in enumerate(views):
                ax = axes[ti][2 * mi + vi]
                for bx in boxes:
                    if bx["task"] != task:
                        continue
                    c = [float(bx["cx"]), float(bx["cy"]), float(bx["cz"])]
                    s = [float(bx["sx"]), float(bx["sy"]), float(bx["sz"])]
                    ax.add_patch(Rectangle((c[a] - s[a] / 2, c[b] - s[b] / 2), s[a], s[b], facecolor=BOX,
                                           edgecolor="#909090", linewidth=0.6, alpha=0.6))
                for p in problems:
                    for arm, style in (("left", "-"), ("right", "--")):
                        pts = series.get((task, method, p, arm))
                        if not pts:
                            continue
                        ax.plot(pts[a], pts[b], style, color=colours[p], linewidth=1.4)
                ax.set_aspect("equal", adjustable="datalim")
                if vi == 0:
                    ax.invert_xaxis()  # seen from behind the robot: +y (the left hand) on the left
                ax.set_xlabel(la)
                ax.set_ylabel(lb)
                ax.set_title(f"{task}: {method}, from {view}", fontsize=10)
                ax.grid(alpha=0.3)
    handles = [Line2D([], [], color=colours[p], label=p) for p in problems]
    handles += [Line2D([], [], color="black", linestyle="-", label="left hand"),
                Line2D([], [], color="black", linestyle="--", label="right hand")]
    fig.legend(handles=handles, loc="lower center", ncol=(len(handles) + 1) // 2, fontsize=9, frameon=False)
    fig.suptitle("Centauro shelf: tool-point paths (simulated model; first attempt per problem)", fontsize=12)
    fig.tight_layout(rect=(0, 0.07, 1, 0.96))
    fig.savefig(out / "eef_paths.png", dpi=DPI)
    plt.close(fig)
    return True


def history_figure(out):
    hist = rows(out / "cost_history.csv")
    if not hist:
        return False
    tasks = sorted({r["task"] for r in hist}, key=lambda t: ["Easy", "Hard"].index(t) if t in ("Easy", "Hard") else 9)
    problems = []
    for r in hist:
        if r["problem"] not in problems:
            problems.append(r["problem"])
    colours = problem_colours(problems)
    series = defaultdict(lambda: ([], []))
    for r in hist:
        it, cost = series[(r["task"], r["method"], r["problem"])]
        it.append(int(r["iteration"]))
        cost.append(max(float(r["cost"]), 1e-3))
    fig, axes = plt.subplots(1, len(tasks), figsize=(6.4 * len(tasks), 4.6), squeeze=False)
    for ti, task in enumerate(tasks):
        ax = axes[0][ti]
        for (t, method, p), (it, cost) in series.items():
            if t != task:
                continue
            ax.plot(it, cost, "-" if method == "Ours" else "--", color=colours[p], linewidth=1.3)
        ax.set_yscale("log")
        ax.set_xlabel("iteration")
        ax.set_ylabel("cost of the noiseless mean (state + control)")
        ax.set_title(f"{task}: infeasible above the constant C = 1000", fontsize=10)
        ax.axhline(1000.0, color="#909090", linewidth=0.8)
        ax.grid(alpha=0.3, which="both")
    handles = [Line2D([], [], color=colours[p], label=p) for p in problems]
    handles += [Line2D([], [], color="black", linestyle="-", label="Ours (sum of depths)"),
                Line2D([], [], color="black", linestyle="--", label="Ours-OV (overlap volume)")]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=9, frameon=False)
    fig.suptitle("Centauro shelf: STOMP cost per iteration (first attempt per problem)", fontsize=12)
    fig.tight_layout(rect=(0, 0.12, 1, 0.94))
    fig.savefig(out / "cost_history.png", dpi=DPI)
    plt.close(fig)
    return True


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    out = Path(sys.argv[1])
    # A run whose attempts all failed has no paths to draw; the cost history is always there.
    drew_paths = paths_figure(out)
    drew_history = history_figure(out)
    if not (drew_paths or drew_history):
        raise SystemExit("centauro_shelf wrote no paths and no cost history to plot")


if __name__ == "__main__":
    main()
