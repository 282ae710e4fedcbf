#!/usr/bin/python3
"""Plot one `smclab simulate` run: joint tracking, errors and torques.

usage: experiments/plot_run.py RUN_DIR [OUT.png]

Reads RUN_DIR/timeseries.csv (and metrics.json for the title) and writes OUT.png (default
RUN_DIR/run.png). Uses Debian's python3-matplotlib and python3-numpy.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) >= 2 else 2
    run = argv[1]
    out = argv[2] if len(argv) > 2 else os.path.join(run, "run.png")
    csv = os.path.join(run, "timeseries.csv")
    if not os.path.isfile(csv):
        print(f"plot_run.py: error: '{csv}' not found (run smclab simulate --out {run})",
              file=sys.stderr)
        return 2
    d = np.genfromtxt(csv, delimiter=",", names=True)
    title = run
    try:
        with open(os.path.join(run, "metrics.json")) as f:
            m = json.load(f)
        title = f"{m['controller']} ({m['status']})"
    except (OSError, KeyError, ValueError):
        pass
    fig, ax = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    for j in (0, 1):
        k = str(j + 1)
        ax[0, j].plot(d["t"], d["qd" + k], "k--", lw=1, label="q_d")
        ax[0, j].plot(d["t"], d["q" + k], lw=1, label="q")
        ax[0, j].set_ylabel(f"q{k} [rad]")
        ax[0, j].legend(loc="best")
        ax[1, j].plot(d["t"], d["e" + k], lw=1)
        ax[1, j].set_ylabel(f"e{k} [rad]")
        ax[2, j].plot(d["t"], d["tau" + k], lw=0.6)
        ax[2, j].set_ylabel(f"tau{k} [N m]")
        ax[2, j].set_xlabel("t [s]")
        ax[0, j].set_title(f"link {k}")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
