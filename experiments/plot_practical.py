#!/usr/bin/python3
"""The reproduction's practical part: OUT_DIR/practical_fronts.csv -> fig11_practical_fronts.

RMS against chattering (training objectives: worst over the tuning scenarios) for the NSGA-II
front of each surface, its knee (the gains the practical rows use) starred, and the RMS-only
GA's last population scored in the same objectives (crosses; hollow when it fails a constraint
of the front). Written atomically as PNG and PDF; Debian's python3-matplotlib only.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figio  # noqa: E402


def main(out):
    path = os.path.join(out, "practical_fronts.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    fig, ax = plt.subplots(figsize=(7.0, 5.0))
    names = []
    for r in rows:
        if r["row"] not in names:
            names.append(r["row"])
    for k, name in enumerate(names):
        colour = f"C{k}"
        front = sorted((float(r["rms"]), float(r["chatter"])) for r in rows
                       if r["row"] == name and r["source"] == "nsga2")
        if front:
            ax.plot([p[0] for p in front], [p[1] for p in front], "o-", ms=4, c=colour,
                    label=f"{name}: NSGA-II front")
        knee = [r for r in rows if r["row"] == name and r["source"] == "nsga2" and r["knee"] == "1"]
        for r in knee:
            ax.scatter([float(r["rms"])], [float(r["chatter"])], marker="*", s=220, c=colour,
                       edgecolors="k", zorder=5)
        for feasible, style in (("1", dict(c=colour)), ("0", dict(c=colour, alpha=0.35))):
            ga = [r for r in rows if r["row"] == name and r["source"] == "ga"
                  and r["feasible"] == feasible]
            if ga:
                ax.scatter([float(r["rms"]) for r in ga], [float(r["chatter"]) for r in ga],
                           marker="x", s=30, **style,
                           label=f"{name}: RMS-only GA" + ("" if feasible == "1"
                                                          else " (infeasible)"))
    ax.set_xlabel("RMS₁ + RMS₂ [rad], worst over the tuning scenarios")
    ax.set_ylabel("TV(τ₁)/s + TV(τ₂)/s [N·m/s], worst")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("Practical scenario: tracking against chattering (★ = the gains used)")
    fig.tight_layout()
    figio.save(fig, out, "fig11_practical_fronts", exts=("png", "pdf"), dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
