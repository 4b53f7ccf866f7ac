"""Figures of baxter_tracking_supervised (thesis figs. 2.7 and 2.8, and the training curves).

Reads example_trajectory.csv, square_trajectory.csv and losses.csv from the output folder given as
the only argument and writes shoulder_yaw.png, eef_path.png (fig. 2.8a/b), square.png (fig. 2.8c/d)
and losses.png there. Simulated arm (sim/baxter.hpp).
"""
import csv
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"Baseline": "#d62728", "FIN_f-DWH": "#1f77b4", "MLP": "#2ca02c", "RNN": "#9467bd", "DWH": "#8c564b",
          "FIN_u-DWH": "#ff7f0e", "reference": "#333333"}


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def by_method(path):
    """Rows of a per-method CSV as floats, grouped by the `method` column (in file order)."""
    by = defaultdict(list)
    for r in read(path):
        by[r["method"]].append({k: float(v) for k, v in r.items() if k != "method"})
    return by


def plot_eef_error(ax, rows, method):
    """The end-effector position error (cm) of one method's rows over time."""
    e = [100 * ((r["x_ref"] - r["x_obs"]) ** 2 + (r["y_ref"] - r["y_obs"]) ** 2 + (r["z_ref"] - r["z_obs"]) ** 2) ** 0.5
         for r in rows]
    ax.plot([r["t"] for r in rows], e, color=COLORS[method], label=method)


def finish_error_axis(ax, title):
    ax.set_title(title)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("error [cm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)


def main(out):
    out = Path(out)
    by = by_method(out / "example_trajectory.csv")

    fig, ax = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    ref = by["Baseline"]
    t = [r["t"] for r in ref]
    ax[0][0].plot(t, [r["q_ref_s0"] for r in ref], color=COLORS["reference"], ls="--", label="reference")
    ax[1][0].plot(t, [r["qd_ref_s0"] for r in ref], color=COLORS["reference"], ls="--", label="reference")
    for m in ("Baseline", "FIN_f-DWH"):
        d = by[m]
        tm = [r["t"] for r in d]
        ax[0][0].plot(tm, [r["q_obs_s0"] for r in d], color=COLORS[m], label=m)
        ax[0][1].plot(tm, [r["q_ref_s0"] - r["q_obs_s0"] for r in d], color=COLORS[m], label=m)
        ax[1][0].plot(tm, [r["qd_obs_s0"] for r in d], color=COLORS[m], label=m)
        ax[1][1].plot(tm, [r["qd_ref_s0"] - r["qd_obs_s0"] for r in d], color=COLORS[m], label=m)
    for a, title in zip(ax.flat, ["(a) position [rad]", "(b) position error [rad]", "(c) velocity [rad/s]",
                                  "(d) velocity error [rad/s]"]):
        a.set_title(title)
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    for a in ax[1]:
        a.set_xlabel("time [s]")
    fig.suptitle("Shoulder yaw (s0), one unseen trajectory at 1.0 rad/s - simulated Baxter (cf. thesis fig. 2.7)")
    fig.tight_layout()
    fig.savefig(out / "shoulder_yaw.png", dpi=120)
    plt.close(fig)

    fig = plt.figure(figsize=(11, 4.5))
    a3 = fig.add_subplot(1, 2, 1, projection="3d")
    a3.plot([r["x_ref"] for r in ref], [r["y_ref"] for r in ref], [r["z_ref"] for r in ref],
            color=COLORS["reference"], ls="--", label="reference")
    err = fig.add_subplot(1, 2, 2)
    for m in ("Baseline", "FIN_f-DWH"):
        d = by[m]
        a3.plot([r["x_obs"] for r in d], [r["y_obs"] for r in d], [r["z_obs"] for r in d], color=COLORS[m], label=m)
        plot_eef_error(err, d, m)
    a3.set_xlabel("x [m]")
    a3.set_ylabel("y [m]")
    a3.set_zlabel("z [m]")
    a3.set_title("(a) end-effector path")
    a3.legend(fontsize=8)
    finish_error_axis(err, "(b) end-effector position error")
    fig.suptitle("Simulated Baxter (cf. thesis fig. 2.8)")
    fig.tight_layout()
    fig.savefig(out / "eef_path.png", dpi=120)
    plt.close(fig)

    square_path = out / "square_trajectory.csv"
    if square_path.exists() and square_path.stat().st_size > 0:
        sq = by_method(square_path)
        if sq:
            fig, (xy, err) = plt.subplots(1, 2, figsize=(11, 4.5))
            ref = next(iter(sq.values()))
            xy.plot([r["x_ref"] for r in ref], [r["y_ref"] for r in ref], color=COLORS["reference"], ls="--",
                    label="reference")
            for m in ("Baseline", "MLP", "FIN_f-DWH"):
                if m not in sq:
                    continue
                d = sq[m]
                xy.plot([r["x_obs"] for r in d], [r["y_obs"] for r in d], color=COLORS[m], label=m)
                plot_eef_error(err, d, m)
            xy.set_aspect("equal", adjustable="datalim")
            xy.set_xlabel("x [m]")
            xy.set_ylabel("y [m]")
            xy.set_title("(c) end-effector path, projected on XY")
            xy.grid(alpha=0.3)
            xy.legend(fontsize=8)
            finish_error_axis(err, "(d) end-effector position error")
            fig.suptitle("A 30 cm square, unlike the training data - simulated Baxter (cf. thesis fig. 2.8c/d)")
            fig.tight_layout()
            fig.savefig(out / "square.png", dpi=120)
            plt.close(fig)

    losses = defaultdict(lambda: ([], [], []))
    for r in read(out / "losses.csv"):
        e, tr, va = losses[r["model"]]
        e.append(int(r["epoch"]))
        tr.append(float(r["train"]))
        va.append(float(r["validation"]))
    models = list(losses)
    fig, axes = plt.subplots(1, len(models), figsize=(3.2 * len(models), 3.2), squeeze=False)
    for a, m in zip(axes[0], models):
        e, tr, va = losses[m]
        a.semilogy(e, tr, color="#1f77b4", label="train")
        a.semilogy(e, va, color="#ff7f0e", label="validation")
        a.set_title(m)
        a.set_xlabel("epoch")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    axes[0][0].set_ylabel("MSE (standardized)")
    fig.tight_layout()
    fig.savefig(out / "losses.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1])
