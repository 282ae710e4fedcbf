#!/usr/bin/python3
"""The Pareto front of `smclab tune --algorithm nsga2`: <stem>.pareto.csv -> <stem>.pareto.png.

The first two objectives against each other (training: filled, held-out: hollow, the knee
marked); with three objectives the third is the colour. Debian's python3-matplotlib only.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import figio  # noqa: E402


def main(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no members")
    header = list(rows[0].keys())
    objectives = [h for h in header if "holdout_" + h in header]
    x, y = objectives[0], objectives[1] if len(objectives) > 1 else objectives[0]
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    colour = [float(r[objectives[2]]) for r in rows] if len(objectives) > 2 else "C0"
    sc = ax.scatter([float(r[x]) for r in rows], [float(r[y]) for r in rows], c=colour,
                    label="front (training)", zorder=3)
    if len(objectives) > 2:
        fig.colorbar(sc, label=objectives[2])
    held = [r for r in rows if r["holdout_" + x] != "" and r["holdout_" + y] != ""]
    if held:  # none without held-out scenarios (--holdout-seeds 0)
        ax.scatter([float(r["holdout_" + x]) for r in held],
                   [float(r["holdout_" + y]) for r in held],
                   facecolors="none", edgecolors="grey", label="same gains, held out", zorder=2)
    knee = [r for r in rows if r["knee"] == "1"]
    if knee:
        ax.scatter([float(knee[0][x])], [float(knee[0][y])], marker="*", s=220, c="C3",
                   label="knee (the gains file)", zorder=4)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title(os.path.basename(path))
    fig.tight_layout()
    stem = os.path.splitext(path)[0]
    figio.save(fig, os.path.dirname(stem), os.path.basename(stem), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
