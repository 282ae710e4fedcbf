#!/usr/bin/env python3
"""What a sweep holds (docs/python.md, "Sweeps that fit in memory"): smclab.simulate_many of N
runs of the paper's scenario (NNBSMC, 20 s, noise seeds 1..N) with keep="metrics" (default) or
keep="all", on 2 threads; prints the wall time, the process's peak resident memory before and
after, and the largest joint-1 RMS (so that the runs are used).

usage: PYTHONPATH=build/python python3 bench/python_sweep_memory.py [N] [metrics|all] [T]
"""
import resource
import sys
import time

import smclab

n = int(sys.argv[1]) if len(sys.argv) > 1 else 10000
keep = sys.argv[2] if len(sys.argv) > 2 else "metrics"
T = float(sys.argv[3]) if len(sys.argv) > 3 else 20.0
configs = [{"controller": "nnbsmc", "sim.T": T, "noise.seed": s} for s in range(1, n + 1)]
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
t0 = time.perf_counter()
runs = smclab.simulate_many(configs, threads=2, keep=keep)
wall = time.perf_counter() - t0
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
worst = max(r.metrics["joint1"]["rms"] for r in runs)
print("%d runs of %g s, keep=%s: %.1f s wall, peak RSS %.0f MB before, %.0f MB after "
      "(%.1f KB per run kept); all ok: %s; largest RMS1 %.4g"
      % (n, T, keep, wall, before, after, 1024.0 * (after - before) / n,
         all(r.ok for r in runs), worst))
