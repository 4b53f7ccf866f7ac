#!/usr/bin/env python3
"""Figures of scene_sdf, drawn from the files it wrote into its --out folder.

usage: plot_scene_sdf.py OUT_DIR

slice_z.png, slice_y.png: the environment's signed distance field on the plane through the left
hand at home (slice_<axis>.csv: x,y,z,distance in m, the plane's own coordinate constant), with
iso-distance lines, the obstacles in one flat colour and the robot's spheres the plane cuts
(slice_<axis>_spheres.csv: sphere,x,y,z,radius,cut_radius). Scene name from summary.json. Run by
the example when matplotlib is installed.
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle, Patch  # noqa: E402

DPI = 130
OBSTACLE, SPHERES, LEVELS = "#b0b0b0", "#ff7f0e", "white"


def read_csv(path):
    """{column: array}; a file with only its header gives empty columns."""
    with open(path) as f:
        lines = [line for line in f.read().splitlines() if line]
    names = lines[0].split(",")
    rows = np.array([[float(x) for x in line.split(",")] for line in lines[1:]], dtype=float)
    rows = rows.reshape(-1, len(names))
    return {name: rows[:, i] for i, name in enumerate(names)}


def slice_figure(out, normal, scene):
    grid = read_csv(out / f"slice_{normal}.csv")
    if grid["distance"].size == 0:
        raise SystemExit(f"slice_{normal}.csv holds no samples")
    ax_u, ax_v = "x", ("y" if normal == "z" else "z")
    u, v, d = grid[ax_u], grid[ax_v], grid["distance"]
    us, vs = np.unique(u), np.unique(v)
    field = np.full((vs.size, us.size), np.nan)
    field[np.searchsorted(vs, v), np.searchsorted(us, u)] = d
    step_u = us[1] - us[0] if us.size > 1 else 1.0
    step_v = vs[1] - vs[0] if vs.size > 1 else 1.0
    extent = (us[0] - step_u / 2, us[-1] + step_u / 2, vs[0] - step_v / 2, vs[-1] + step_v / 2)
    lo, hi = float(np.nanmin(field)), float(np.nanmax(field))

    # Free space: distance on a sequential scale with iso-distance lines; obstacles: one flat colour.
    fig, ax = plt.subplots(figsize=(8.0, 6.4))
    image = ax.imshow(np.ma.masked_less(field, 0.0), origin="lower", extent=extent, cmap="viridis", vmin=0.0,
                      vmax=max(hi, 1e-3), interpolation="nearest")
    ax.imshow(np.ma.masked_where(~(field < 0.0), np.ones_like(field)), origin="lower", extent=extent,
              cmap=ListedColormap([OBSTACLE]), vmin=0.0, vmax=1.0, interpolation="nearest")
    bar = fig.colorbar(image, ax=ax, shrink=0.9)
    label = "distance to the nearest obstacle (m)"
    levels = [level for level in (0.1, 0.2, 0.4, 0.8) if level < hi]
    if levels and us.size > 1 and vs.size > 1:
        # Iso-distance lines, labelled on the colour bar (labels in the plot would cover spheres).
        lines = ax.contour(us, vs, field, levels=levels, colors=LEVELS, linewidths=0.8, alpha=0.9)
        bar.add_lines(lines)
        label += "; white lines: " + ", ".join(f"{level:g}" for level in levels) + " m"
    bar.set_label(label)
    spheres = read_csv(out / f"slice_{normal}_spheres.csv")
    for cu, cv, r in zip(spheres[ax_u], spheres[ax_v], spheres["cut_radius"]):
        ax.add_patch(Circle((cu, cv), r, fill=False, edgecolor=SPHERES, linewidth=1.4))
    handles = [
        Patch(facecolor=OBSTACLE, label=f"inside an obstacle (distance down to {lo:.3f} m)"),
        Line2D([], [], color=SPHERES, marker="o", markerfacecolor="none", linestyle="none", markersize=9, mew=1.4,
               label=f"robot spheres cut by the plane ({spheres['sphere'].size}, home)"),
    ]
    ax.legend(handles=handles, loc="upper right", fontsize=9, framealpha=0.9)
    offset = float(grid[normal][0])
    ax.set_title(f"scene '{scene}': environment field at {normal} = {offset:.3f} m (through the left hand)",
                 fontsize=11)
    ax.set_xlabel(f"{ax_u} (m)")
    ax.set_ylabel(f"{ax_v} (m)")
    ax.set_aspect("equal")
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    fig.tight_layout()
    fig.savefig(out / f"slice_{normal}.png", dpi=DPI)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    out = Path(sys.argv[1])
    with open(out / "summary.json") as f:
        scene = json.load(f)["scene"]["name"]
    for normal in ("z", "y"):
        slice_figure(out, normal, scene)


if __name__ == "__main__":
    main()
