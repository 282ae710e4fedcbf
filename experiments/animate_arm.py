#!/usr/bin/python3
"""Draw `smclab animate`'s frames as a film: the arm as a stick figure in 3-D, its reference
(q_d) beside it, the tool's path and the reference path, and each joint's torque against its
limit, one picture per frame.

usage: experiments/animate_arm.py FILE.gif|FILE.mp4

FILE holds the frames as JSON (smclab animate writes them there, src/exp/animation.cpp) and is
replaced by the film: a GIF through Pillow, an MP4 through ffmpeg. Uses Debian's
python3-matplotlib (with python3-pil) and python3-numpy; ffmpeg for .mp4.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import animation  # noqa: E402


def arm_lines(ax, points, style):
    """The stick figure through points (k×3) as one line, joints marked."""
    (line,) = ax.plot(points[:, 0], points[:, 1], points[:, 2], **style)
    return line


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) == 2 else 2
    out = argv[1]
    ext = os.path.splitext(out)[1].lower()
    if ext not in (".gif", ".mp4"):
        print(f"animate_arm.py: error: '{out}' must end in .gif or .mp4", file=sys.stderr)
        return 2
    with open(out) as f:
        d = json.load(f)
    k = d["points_per_frame"]
    points = np.asarray(d["points"], dtype=float).reshape(-1, k, 3)
    ghost = np.asarray(d["ref_points"], dtype=float).reshape(-1, k, 3)
    tool = np.asarray(d["tool_path"], dtype=float).reshape(-1, 3)
    ref = np.asarray(d["ref_path"], dtype=float).reshape(-1, 3)
    path_t = np.asarray(d["path_t"], dtype=float)
    t = np.asarray(d["t"], dtype=float)
    tau = np.asarray(d["tau"], dtype=float)
    tau_max = np.asarray(d["tau_max"], dtype=float)
    n = tau.shape[1]

    fig = plt.figure(figsize=(9.6, 5.4), dpi=100)
    ax = fig.add_axes([0.0, 0.0, 0.66, 0.92], projection="3d")
    bars = fig.add_axes([0.72, 0.12, 0.25, 0.72])
    fig.suptitle(f"{d['title']}  ({d['subtitle']})", fontsize=10)
    everything = np.concatenate([points.reshape(-1, 3), ref])
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    mid, half = (lo + hi) / 2, max((hi - lo).max() / 2, 0.05) * 1.1
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.plot(ref[:, 0], ref[:, 1], ref[:, 2], "--", color="#2f9e6e", lw=1, label="reference path")
    (trace,) = ax.plot([], [], [], color="#c0392b", lw=1.2, label="tool's path")
    link = arm_lines(ax, points[0], dict(color="#5b6b82", lw=4, marker="o", ms=4, mfc="#e07b39"))
    shadow = arm_lines(ax, ghost[0], dict(color="#2f9e6e", lw=3, alpha=0.35))
    ax.legend(loc="upper left", fontsize=8)
    clock = ax.text2D(0.02, 0.02, "", transform=ax.transAxes)

    share = np.where(tau_max > 0, 1.0, np.nan)
    rects = bars.barh(np.arange(n), np.zeros(n), color="#5b6b82")
    bars.set_xlim(0, 1)
    bars.set_yticks(np.arange(n), [f"{i + 1}" for i in range(n)])
    bars.invert_yaxis()
    bars.set_xlabel("|τ| / τ_max" if np.isfinite(share).any() else "|τ| / max |τ| of the run")
    scale = np.where(tau_max > 0, tau_max, np.maximum(np.abs(tau).max(axis=0), 1e-12))

    def draw(f):
        for line, p in ((link, points[f]), (shadow, ghost[f])):
            line.set_data(p[:, 0], p[:, 1])
            line.set_3d_properties(p[:, 2])
        shown = path_t <= t[f]
        trace.set_data(tool[shown, 0], tool[shown, 1])
        trace.set_3d_properties(tool[shown, 2])
        clock.set_text(f"t = {t[f]:.3f} s")
        for i, r in enumerate(rects):
            s = min(abs(tau[f, i]) / scale[i], 1.0)
            r.set_width(s)
            r.set_color("#c0392b" if s >= 0.999 and tau_max[i] > 0 else "#5b6b82")
        return [link, shadow, trace, clock, *rects]

    fps = float(d["fps"])
    film = animation.FuncAnimation(fig, draw, frames=len(t), interval=1000 / fps, blit=False)
    if ext == ".gif":
        writer = animation.PillowWriter(fps=fps)
    else:
        if not animation.writers.is_available("ffmpeg"):
            print("animate_arm.py: error: .mp4 needs ffmpeg (apt-get install ffmpeg)",
                  file=sys.stderr)
            return 2
        writer = animation.FFMpegWriter(fps=fps, bitrate=2400)
    film_path = out + ".film" + ext
    film.save(film_path, writer=writer)
    os.replace(film_path, out)  # the frames' JSON gives way to the film
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
