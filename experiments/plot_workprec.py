#!/usr/bin/python3
"""Work-precision diagram: error against a tight reference versus cost, per integrator.

usage: experiments/plot_workprec.py OUT_DIR

Reads OUT_DIR/workprec.csv written by `smclab workprec`; writes OUT_DIR/workprec.png
atomically: one row of panels per case (smooth, events), error against median wall time (left)
and against right-hand-side evaluations (right), each method a line over its tolerances, the
reference floor dashed. Needs Debian's python3-matplotlib and python3-numpy.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import figio  # noqa: E402  (experiments/figio.py, next to this script)

STYLE = {"bdf": ("tab:blue", "o"), "adams": ("tab:orange", "s"), "dopri5": ("tab:green", "^"),
         "rosenbrock4": ("tab:red", "D"), "rk4": ("tab:purple", "v")}


def main(out):
    with open(os.path.join(out, "workprec.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    cases = list(dict.fromkeys(r["case"] for r in rows))
    fig, axes = plt.subplots(len(cases), 2, figsize=(12, 4.6 * len(cases)), squeeze=False)
    for i, c in enumerate(cases):
        rc = [r for r in rows if r["case"] == c]
        for j, (col, label) in enumerate((("time_ms", "median wall time per run [ms]"),
                                          ("rhs", "RHS evaluations per run"))):
            ax = axes[i][j]
            for m in dict.fromkeys(r["method"] for r in rc):
                pts = [(float(r[col]), float(r["err_q"]), r["tol"]) for r in rc
                       if r["method"] == m and r["ok"] == "1" and float(r["err_q"]) > 0
                       and float(r["err_q"]) != float("inf")]
                if not pts:
                    continue
                color, marker = STYLE.get(m, ("k", "o"))
                ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=marker, color=color,
                        lw=1.0, ms=5, label=m + (" (h)" if m == "rk4" else " (rtol)"))
                for x, y, tol in pts:
                    ax.annotate(tol, (x, y), fontsize=6, xytext=(3, 2), textcoords="offset points",
                                color=color)
            floor = float(rc[0]["floor"])
            if floor > 0 and floor != float("inf"):
                ax.axhline(floor, color="gray", ls="--", lw=0.8, label="reference floor")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel(label)
            ax.set_ylabel("max |q - q_ref| [rad]")
            ax.set_title(f"{c}: error against cost")
            ax.grid(True, which="both", lw=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    figio.save(fig, out, "workprec", dpi=100)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
