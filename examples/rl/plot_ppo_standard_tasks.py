#!/usr/bin/env python3
"""Learning curves of ppo_standard_tasks, drawn from the files it wrote into its --out folder.

usage: plot_ppo_standard_tasks.py OUT_DIR

ppo_learning_curves.png: one panel per task; per seed (one colour each) the deterministic
evaluation return against environment steps (solid) and the training episodes' mean return
(thin, dotted), from curve_<task>.csv (task,seed,env_steps,eval_return,train_return,seconds);
the published return from summary.json as a dashed grey line.
Run by the example when matplotlib is installed.
"""
import csv
import json
import math
import sys
import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 130
SEED_COLOURS = plt.get_cmap("tab10").colors  # one colour per seed, up to ten
TITLES = {"pendulum": "Pendulum-v1", "inverted_pendulum": "InvertedPendulum-v4 (MuJoCo)", "hopper": "Hopper-v4 (MuJoCo)"}


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    out = Path(sys.argv[1])
    summary = json.loads((out / "summary.json").read_text())
    tasks = [t for t in summary.get("tasks", {}) if (out / f"curve_{t}.csv").exists()]
    if not tasks:
        raise SystemExit(f"{out}: no curve_<task>.csv with a task in summary.json")
    fig, axes = plt.subplots(1, len(tasks), figsize=(6.4 * len(tasks), 5.6), squeeze=False)
    for ax, task in zip(axes[0], tasks):
        rows = read_rows(out / f"curve_{task}.csv")
        seeds = sorted({int(r["seed"]) for r in rows})
        for k, seed in enumerate(seeds):
            colour = SEED_COLOURS[k % len(SEED_COLOURS)]
            mine = [r for r in rows if int(r["seed"]) == seed]
            steps = [float(r["env_steps"]) / 1e3 for r in mine]
            ev = [float(r["eval_return"]) for r in mine]
            tr = [float(r["train_return"]) for r in mine]
            final = summary["tasks"][task]["seeds"].get(str(seed), {}).get("mean_return", float("nan"))
            ax.plot(steps, ev, color=colour, lw=1.6, label=f"seed {seed} (final {final:.0f})")
            ax.plot([s for s, v in zip(steps, tr) if not math.isnan(v)], [v for v in tr if not math.isnan(v)],
                    color=colour, lw=0.8, ls=":")
        published = summary["tasks"][task].get("published_return")
        if published is not None:
            ax.axhline(published, color="#777777", ls="--", lw=1.0, label=f"published {published:.0f}")
        source = summary["tasks"][task].get("published_source", "")
        ax.set_title(TITLES.get(task, task) + "\n" + textwrap.fill(f"published: {source}", 64), fontsize=9)
        ax.set_xlabel("environment steps (thousands)")
        ax.set_ylabel("episode return")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3, frameon=False)
    fig.suptitle("PPO (motiongen rl/): deterministic evaluation (solid) and training episodes (dotted)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "ppo_learning_curves.png", dpi=DPI)


if __name__ == "__main__":
    main()
