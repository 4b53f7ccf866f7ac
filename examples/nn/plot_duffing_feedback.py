#!/usr/bin/env python3
"""Figures of duffing_feedback, drawn from the files it wrote into its --out folder.

usage: plot_duffing_feedback.py OUT_DIR

duffing_test.png: the simulated oscillator's unseen test record against each model's simulation
(top, a 30 s window) and each model's simulation error (bottom), from duffing_test.csv
(k,t_s,u,y,linear,WH,feedback) and summary.json (fit on the test record).
duffing_loss.png: the training MSE per Adam iteration of each model, from duffing_loss.csv.
Run by the example when matplotlib is installed.
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 130
MEASURED = "#333333"
MODELS = {"linear": "#3b6fb6", "WH": "#d9822b", "feedback": "#2e9e5b"}


def read_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path} holds no rows")
    return {key: [float(r[key]) for r in rows] for key in rows[0]}


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    out = Path(sys.argv[1])
    summary = json.loads((out / "summary.json").read_text())
    test = read_columns(out / "duffing_test.csv")
    t = test["t_s"]
    end = next((k for k, v in enumerate(t) if v > 30.0), len(t))

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    top.plot(t[:end], test["y"][:end], color=MEASURED, lw=1.6, label="simulated oscillator (test record)")
    for name, colour in MODELS.items():
        fit = summary["models"][name]["fit_test"]
        top.plot(t[:end], test[name][:end], color=colour, lw=1.0, label=f"{name} (fit {fit:.1f} %)")
        err = [a - b for a, b in zip(test[name][:end], test["y"][:end])]
        bottom.plot(t[:end], err, color=colour, lw=0.9, label=name)
    top.set_ylabel("displacement x")
    top.set_title("Duffing oscillator x'' + 2ζωx' + ω²x + k₃x³ = ω²u: unseen input, simulation")
    top.legend(loc="upper right", fontsize=8, ncol=2)
    bottom.set_ylabel("model − system")
    bottom.set_xlabel("time [s]")
    bottom.axhline(0.0, color="#999999", lw=0.6)
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "duffing_test.png", dpi=DPI)
    plt.close(fig)

    loss = read_columns(out / "duffing_loss.csv")
    fig, ax = plt.subplots(figsize=(7, 4))
    for name, colour in MODELS.items():
        ax.plot(loss["iteration"], loss[name], color=colour, lw=1.0, label=name)
    ax.set_yscale("log")
    ax.set_xlabel("Adam iteration")
    ax.set_ylabel("training MSE (standardized output)")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "duffing_loss.png", dpi=DPI)
    plt.close(fig)


if __name__ == "__main__":
    main()
