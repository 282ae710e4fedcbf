#!/usr/bin/python3
"""Figures of the controller benchmark: the Pareto plot, mean RMS over the joints against
chattering (TV/s), one point per configuration x switching option, the Pareto front joined; and
every joint's RMS per row (joints.png), so the joint that tracks worst is seen on any arm.

usage: experiments/plot_bench.py OUT_DIR

Reads OUT_DIR/bench.csv written by `smclab bench`; writes OUT_DIR/pareto.png and
OUT_DIR/joints.png atomically.
Deterministic: no dates in the file. Needs Debian's python3-matplotlib and python3-numpy.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import figio  # noqa: E402  (experiments/figio.py, next to this script)

MARK = {"exact": "o", "smooth": "s", "sat": "D", "sampled": "^", "none": "x"}


def mean_rms(r):
    """Mean of rms1 .. rmsN (the columns bench.csv has: one per joint of the arm)."""
    values = [float(r["rms%d" % j]) for j in range(1, 13) if ("rms%d" % j) in r]
    if len(values) == 2:
        return 0.5 * (values[0] + values[1])
    return sum(values) / len(values)


def main(out):
    with open(os.path.join(out, "bench.csv"), newline="") as f:
        rows = [r for r in csv.DictReader(f) if int(r["failed"]) < int(r["runs"])]
    fig, ax = plt.subplots(figsize=(10, 6.5))
    names = sorted({r["config"] for r in rows})
    cmap = plt.get_cmap("tab10" if len(names) <= 10 else "tab20")
    color = {n: cmap(i % cmap.N) for i, n in enumerate(names)}
    for r in rows:
        x = float(r["tv"])
        y = mean_rms(r)
        ax.scatter(x, y, marker=MARK.get(r["switching"], "o"), color=color[r["config"]], s=46,
                   zorder=3)
        ax.annotate(f'{r["config"]} ({r["switching"]})', (x, y), fontsize=6.5,
                    xytext=(4, 3), textcoords="offset points")
    # One front per time model: bench.csv flags a row against the rows of its own.
    models = sorted({(r.get("mode", "continuous"), r.get("Ts", "0")) for r in rows})
    for k, (mode, ts) in enumerate(models):
        front = sorted(((float(r["tv"]), mean_rms(r)) for r in rows if r["pareto"] == "1"
                        and (r.get("mode", "continuous"), r.get("Ts", "0")) == (mode, ts)))
        if front:
            what = mode if mode != "sampled" else "sampled %g ms" % (1e3 * float(ts))
            ax.plot([p[0] for p in front], [p[1] for p in front], ["k--", "k:", "k-."][k % 3],
                    lw=0.8, zorder=2, label="Pareto front (%s)" % what)
    for sw, m in MARK.items():
        if any(r["switching"] == sw for r in rows):
            ax.scatter([], [], marker=m, color="gray", label=sw)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("chattering: total variation of tau per second, links summed [N m/s]")
    ax.set_ylabel("tracking: RMS error, mean of the joints [rad]")
    ax.set_title("Controller benchmark: tracking against chattering (lower left is better)")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    figio.save(fig, out, "pareto", dpi=110)
    joints_figure(rows, out)


def joint_count(r):
    """How many rmsK columns the table has (one per joint of the arm)."""
    n = 0
    while ("rms%d" % (n + 1)) in r:
        n += 1
    return n


def joints_figure(rows, out):
    """Every joint's mean RMS over the seeds per row, grouped bars, log scale."""
    n = joint_count(rows[0]) if rows else 0
    fig, ax = plt.subplots(figsize=(max(8.0, 0.32 * n * len(rows) + 2.0), 5.5))
    width = 0.8 / max(n, 1)
    cmap = plt.get_cmap("tab10" if n <= 10 else "tab20")
    for j in range(n):
        x = [k + (j - 0.5 * (n - 1)) * width for k in range(len(rows))]
        y = [float(r["rms%d" % (j + 1)]) for r in rows]
        ax.bar(x, y, width, color=cmap(j % cmap.N), label="joint %d" % (j + 1))
    ax.set_xticks(range(len(rows)))
    ax.set_xticklabels(["%s (%s)" % (r["config"], r["switching"]) for r in rows], rotation=35,
                       ha="right", fontsize=7)
    ax.set_yscale("log")
    ax.set_ylabel("RMS error over the metrics window [rad], mean of the seeds")
    ax.set_title("Controller benchmark: every joint's tracking")
    ax.grid(True, axis="y", which="both", lw=0.3)
    ax.legend(fontsize=7, ncol=min(n, 7))
    fig.tight_layout()
    figio.save(fig, out, "joints", dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
