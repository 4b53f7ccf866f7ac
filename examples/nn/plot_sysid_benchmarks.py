#!/usr/bin/env python3
"""Figures of sysid_benchmarks, drawn from the files it wrote into its --out folder.

usage: plot_sysid_benchmarks.py OUT_DIR

<dataset>_test.png: the measured test record and the trained model's simulation (top) and the
simulation error (bottom), from <dataset>_test.csv (k,t_s,y,y_hat) and summary.json (fit, RMSE).
training_loss.png: one panel per dataset, the normalized training MSE per Adam iteration, from
<Name>_loss.csv (iteration,loss). Only the datasets that ran are drawn. dynonet_protocol_fits.png
(with --emps-model dynonet or --bw-model dynonet): the fit on the training record and on the test
record every 1,000 iterations beside dynoNet's published figure, from <dataset>_dynonet_fits.csv.
Run by the example when matplotlib is installed.
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator  # noqa: E402

DPI = 130
MEASURED, MODEL, ERROR = "#333333", "#d9822b", "#3b6fb6"

# summary.json name -> test-record file stem, output quantity, scale from the CSV's unit, unit,
# and a time window (s) drawn enlarged when the whole record is too dense to read.
DATASETS = {
    "EMPS": ("emps_test", "motor position", 1e3, "mm", None),
    "EMPS (dynoNet protocol)": ("emps_test", "motor position (pulses record)", 1e3, "mm", None),
    "EMPS (dynoNet protocol, float)": ("emps_test", "motor position (pulses record)", 1e3, "mm", None),
    "Bouc-Wen": ("bouc_wen_test", "displacement", 1e3, "mm", (5.0, 5.4)),
    "Bouc-Wen (dynoNet protocol)": ("bouc_wen_test", "displacement", 1e3, "mm", (5.0, 5.4)),
    "Cascaded tanks": ("cascaded_tanks_test", "lower tank level (sensor)", 1.0, "V", None),
}


def read_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path} holds no rows")
    return {key: [float(r[key]) for r in rows] for key in rows[0]}


def time_axis(t):
    """Seconds, or minutes for long records, and the axis label."""
    if t[-1] > 600:
        return [v / 60 for v in t], "time (min)"
    return t, "time (s)"


def test_record(out, d):
    stem, quantity, scale, unit, zoom = DATASETS[d["name"]]
    c = read_columns(out / f"{stem}.csv")
    t, t_label = time_axis(c["t_s"])
    y = [v * scale for v in c["y"]]
    y_hat = [v * scale for v in c["y_hat"]]
    rows = 3 if zoom else 2
    fig, axes = plt.subplots(rows, 1, figsize=(9.5, 2.6 + 2.3 * rows),
                             gridspec_kw={"height_ratios": [2.2, 1.6, 1] if zoom else [2.2, 1]})
    top, bottom = axes[0], axes[-1]
    panels = [(top, t, y, y_hat)]
    if zoom:
        window = [k for k, v in enumerate(c["t_s"]) if zoom[0] <= v <= zoom[1]]
        panels.append((axes[1], [c["t_s"][k] for k in window], [y[k] for k in window], [y_hat[k] for k in window]))
    for ax, tt, yy, yh in panels:
        ax.plot(tt, yy, color=MEASURED, linewidth=0.9, label="measured")
        ax.plot(tt, yh, color=MODEL, linewidth=0.9, label="model (simulated from the input only)")
        ax.set_ylabel(f"{quantity} ({unit})")
    top.set_xlabel(t_label)
    top.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=2, fontsize=9, frameon=False)
    if zoom:
        axes[1].set_title(f"enlarged: {zoom[0]:g} s to {zoom[1]:g} s", fontsize=10)
        axes[1].set_xlabel("time (s)")
        per_unit = 60.0 if t_label == "time (min)" else 1.0
        top.axvspan(zoom[0] / per_unit, zoom[1] / per_unit, color="0.8", alpha=0.5, linewidth=0)
    fig.suptitle(f"{d['name']}: test record, fit {d['fit_test']:.1f} %, RMSE {d['rmse_test']:.3g} {d['rmse_unit']}",
                 fontsize=11)
    bottom.plot(t, [a - b for a, b in zip(y_hat, y)], color=ERROR, linewidth=0.8)
    bottom.axhline(0.0, color="0.5", linewidth=0.6)
    bottom.set_ylabel(f"model − measured ({unit})")
    bottom.set_xlabel(t_label)
    for ax in axes:
        ax.grid(True, color="0.88", linewidth=0.6)
        ax.margins(x=0)
    fig.tight_layout()
    fig.savefig(out / f"{stem}.png", dpi=DPI)
    plt.close(fig)


def training_loss(out, datasets):
    colours = plt.get_cmap("tab10").colors
    fig, axes = plt.subplots(1, len(datasets), figsize=(4.4 * len(datasets), 3.9), squeeze=False)
    for i, (ax, d) in enumerate(zip(axes[0], datasets)):
        c = read_columns(out / (d["name"].split(" ")[0] + "_loss.csv"))
        ax.semilogy(c["iteration"], c["loss"], color=colours[i % len(colours)], linewidth=1.1, label="training loss")
        ax.set_title(f"{d['name']} ({d['params']} parameters)", fontsize=11)
        ax.set_xlabel("Adam iteration")
        ax.set_ylabel("MSE / var(y) (training record)")
        # Plain numbers at 1, 2 and 5 per decade: readable however few decades the loss spans.
        plain = FuncFormatter(lambda v, _: f"{v:g}")
        ax.yaxis.set_major_formatter(plain)
        ax.yaxis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))
        ax.yaxis.set_minor_formatter(plain)
        ax.tick_params(axis="y", which="both", labelsize=9)
        ax.grid(True, which="both", color="0.9", linewidth=0.5)
        ax.legend(loc="upper right", fontsize=9)
    fig.suptitle("Simulation-error training loss", fontsize=12)
    fig.tight_layout()
    fig.savefig(out / "training_loss.png", dpi=DPI)
    plt.close(fig)


# <dataset>_dynonet_fits.csv -> panel title, its test-record column and label, dynoNet's published fit
# and the record it is on.
PROTOCOLS = {
    "emps_dynonet_fits.csv": ("EMPS, dynoNet's protocol", "fit_pulses_record", "pulses record (test)",
                              96.8, "dynoNet published 96.8 % (on the training record)"),
    "bouc_wen_dynonet_fits.csv": ("Bouc-Wen, dynoNet's protocol", "fit_test_multisine", "test multisine",
                                  93.2, "dynoNet published 93.2 % (test multisine)"),
}


def protocol_fits(out):
    present = [(f, v) for f, v in PROTOCOLS.items() if (out / f).exists()]
    if not present:
        return
    fig, axes = plt.subplots(1, len(present), figsize=(5.6 * len(present), 4.0), squeeze=False)
    for ax, (f, (title, test_col, test_label, published, published_label)) in zip(axes[0], present):
        c = read_columns(out / f)
        ax.plot(c["iteration"], c["fit_train_record"], color="#3b6fb6", marker="o", markersize=3, linewidth=1.2,
                label="training record")
        ax.plot(c["iteration"], c[test_col], color="#d9822b", marker="s", markersize=3, linewidth=1.2, label=test_label)
        ax.axhline(published, color="#333333", linestyle="--", linewidth=0.9, label=published_label)
        ax.set_title(title, fontsize=11)
        ax.set_xlabel("Adam iteration")
        ax.set_ylabel("fit (%)")
        ax.grid(True, color="0.9", linewidth=0.5)
        ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "dynonet_protocol_fits.png", dpi=DPI)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    out = Path(sys.argv[1])
    with open(out / "summary.json") as f:
        datasets = [d for d in json.load(f)["datasets"] if d["name"] in DATASETS]
    if not datasets:
        raise SystemExit("summary.json lists no known dataset")
    for d in datasets:
        test_record(out, d)
    training_loss(out, datasets)
    protocol_fits(out)


if __name__ == "__main__":
    main()
