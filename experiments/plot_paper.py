#!/usr/bin/python3
"""Figures 3-9 of the paper (and Fig. 10, RMS against chattering) from a reproduction.

usage: experiments/plot_paper.py OUT_DIR

Reads OUT_DIR/table3.csv and OUT_DIR/series/<row>.csv written by `smclab reproduce` and writes
OUT_DIR/fig*.png and .pdf, each atomically (temporary file, then rename). Deterministic: no
dates in the files. Needs Debian's python3-matplotlib and python3-numpy.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import figio  # noqa: E402  (experiments/figio.py, next to this script)

PAPER = ["NNBSMC", "NNBSMCWGA", "NNBTSMCWGA", "NNBBTSMCWGA"]
STYLE = {
    "NNBSMC": dict(color="tab:gray", lw=1.0),
    "NNBSMCWGA": dict(color="tab:blue", lw=1.0),
    "NNBTSMCWGA": dict(color="tab:red", lw=0.8),
    "NNBBTSMCWGA": dict(color="tab:green", lw=1.0),
}


def load(out, row):
    return np.genfromtxt(os.path.join(out, "series", row + ".csv"), delimiter=",", names=True)


def save(fig, out, name):
    figio.save(fig, out, name, exts=("png", "pdf"), dpi=110)


def per_link(out, rows, series, ylabel, title, name, xlim=None, ref=None, zoom_from=None):
    """One panel per link; with zoom_from, a second column shows t >= zoom_from, autoscaled,
    where the initial transient no longer hides the steady behaviour (e.g. chattering)."""
    cols = 2 if zoom_from is not None else 1
    fig, axes = plt.subplots(2, cols, figsize=(9 if cols == 1 else 13, 6.5), squeeze=False)
    for c in range(cols):
        for j in (0, 1):
            a = axes[j][c]
            k = str(j + 1)
            if ref:
                d = series[rows[0]]
                a.plot(d["t"], d[ref + k], "k--", lw=1.2, label="reference")
            for r in rows:
                d = series[r]
                m = d["t"] >= (zoom_from if c == 1 else -1.0)
                a.plot(d["t"][m], d[ylabel[0] + k][m], label=r, **STYLE.get(r, {}))
            a.set_ylabel(f"link {k}: {ylabel[1]}")
            a.grid(alpha=0.3)
            if xlim and c == 0:
                a.set_xlim(*xlim)
            if c == 1:
                a.set_title(f"t >= {zoom_from:g} s", fontsize=9)
            a.set_xlabel("t [s]")
    axes[0][0].legend(loc="best", fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, out, name)


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) == 2 else 2
    out = argv[1]
    with open(os.path.join(out, "table3.csv")) as f:
        table = list(csv.DictReader(f))
    rows = [r["row"] for r in table]
    series = {r: load(out, r) for r in rows}
    T = series[rows[0]]["t"][-1]

    d = series[rows[0]]
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(d["t"], d["m1"], label="m1 (link 1)")
    ax.plot(d["t"], d["m2"], label="m2 (link 2)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("mass [kg]")
    ax.set_title("Fig. 3 - link masses (our assumption: the paper's Figure 3 is lost)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, out, "fig3_masses")

    paper = [r for r in PAPER if r in series]
    per_link(out, paper, series, ("q", "q [rad]"), "Fig. 4 - joint-angle tracking",
             "fig4_tracking", ref="qd")
    per_link(out, paper, series, ("q", "q [rad]"), "Fig. 5 - transient (first 3 s)",
             "fig5_transient", xlim=(0, min(3.0, T)), ref="qd")
    per_link(out, paper, series, ("dq", "qdot [rad/s]"), "Fig. 6 - angular-velocity tracking",
             "fig6_velocity", ref="dqd")
    per_link(out, paper, series, ("e", "e [rad]"), "Fig. 7 - tracking errors", "fig7_errors")
    smooth = [r for r in ("NNBSMC", "NNBSMCWGA", "NNBBTSMCWGA") if r in series]
    zoom = min(2.0, T / 2)
    per_link(out, smooth, series, ("tau", "tau [N m]"),
             "Fig. 8 - control torques of the smooth controllers", "fig8_torques",
             zoom_from=zoom)
    if "NNBTSMCWGA" in series:
        per_link(out, ["NNBTSMCWGA"], series, ("tau", "tau [N m]"),
                 "Fig. 9 - NNBTSMCWGA torques (exact sign: chattering)",
                 "fig9_nnbtsmcwga_torques", zoom_from=zoom)

    fig, ax = plt.subplots(figsize=(8, 5.5))
    for r in table:
        x = float(r["tv1"]) + float(r["tv2"])
        y = float(r["rms1"]) + float(r["rms2"])
        ax.scatter([x], [y], s=30, color=STYLE.get(r["row"], {}).get("color", "tab:purple"))
        ax.annotate(r["row"], (x, y), textcoords="offset points", xytext=(4, 3), fontsize=8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("chattering: TV(tau1) + TV(tau2) per second [N m/s] (t >= window start)")
    ax.set_ylabel("tracking: RMS1 + RMS2 [rad] (whole run)")
    ax.set_title("Fig. 10 (not in the paper) - tracking against chattering")
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    save(fig, out, "fig10_rms_vs_chattering")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
