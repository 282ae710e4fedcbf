#!/usr/bin/env python3
"""The cost of a control law written in Python against the same law in C++ (docs/laws.md).

Runs the paper's scenario with a Python PD law (smclab.Law) and with the built-in pd-gravity
law, --repeats times each, in turns, one thread, and prints the medians, the right-hand-side
evaluations of each and the cost per call of the Python law over the C++ one:
    (median time Python - median time C++) / RHS evaluations of the Python run.
Usage: PYTHONPATH=build/python python3 bench/python_law.py [--T 4] [--repeats 7]
"""
import argparse
import statistics
import time

import smclab


class PdPy(smclab.Law):
    """PD in Python (no gravity term: a law that cannot use the true model)"""
    params = {"Kp": smclab.Param(400.0), "Kd": smclab.Param(40.0)}

    def __call__(self, t, q, qd, ref):
        return self.Kp * (ref.q - q) + self.Kd * (ref.qd - qd)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--T", type=float, default=4.0)
    ap.add_argument("--repeats", type=int, default=7)
    a = ap.parse_args()
    cfg = {"sim.T": a.T}
    times = {"python": [], "cpp": []}
    evals = {}
    for _ in range(a.repeats):
        for name, law in (("python", PdPy), ("cpp", "pd-gravity")):
            t0 = time.perf_counter()
            r = smclab.simulate(law, cfg)
            times[name].append(time.perf_counter() - t0)
            assert r.ok, r.message
            evals[name] = r.solver["rhs_evals"]
    med = {k: statistics.median(v) for k, v in times.items()}
    for k in ("python", "cpp"):
        print("%-7s median %8.1f ms over %d runs, %d RHS evaluations (%.2f us each)"
              % (k, 1e3 * med[k], a.repeats, evals[k], 1e6 * med[k] / evals[k]))
    print("Python law: %.1f us per call more than the C++ law; %.0fx the run time"
          % (1e6 * (med["python"] - med["cpp"]) / evals["python"], med["python"] / med["cpp"]))


if __name__ == "__main__":
    main()
