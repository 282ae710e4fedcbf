#!/usr/bin/env python3
"""Tune NNBSMC's gains with scipy's differential evolution instead of smclab's GA
(docs/python.md, "Bring your own optimiser"): smclab.problem gives the cost the GA minimises,
its bounds, and a batch evaluation on smclab's threads (scipy's vectorized=True hands it a
whole population at once). Then the gains are scored held out and simulated.

usage: PYTHONPATH=build/python python3 examples/own_optimiser.py [--maxiter 10] [--T 5]
"""
import argparse

from scipy.optimize import differential_evolution

import smclab


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--maxiter", type=int, default=10)
    ap.add_argument("--popsize", type=int, default=5)
    ap.add_argument("--T", type=float, default=5.0)
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    sets = {"sim.T": a.T}
    p = smclab.problem("nnbsmc", sets=sets, threads=a.threads)
    print("%d genes (%s); cost %s" % (len(p.genes), ", ".join(g["name"] for g in p.genes),
                                      p.objective_names[0]))
    # scipy gives the population as columns (genes x candidates); batch_fitness takes rows.
    count = [0]

    def cost(X):
        count[0] += X.shape[1]
        return p.batch_fitness(X.T)

    res = differential_evolution(cost, p.bounds, vectorized=True,
                                 updating="deferred", maxiter=a.maxiter, popsize=a.popsize,
                                 seed=1, polish=False)
    print("differential evolution: cost %.6g after %d generations, %d candidates scored"
          % (res.fun, res.nit, count[0]))
    gains = p.gains(res.x)
    for k, v in sorted(gains.items()):
        print("  %s = %s" % (k, v))
    held = [smclab.simulate("nnbsmc", [gains, {"sim.T": a.T, "noise.seed": s,
                                                "mass.profile": "constant"}])
            for s in (1001, 1002, 1003)]
    print("held out (seeds 1001-1003, constant masses): RMS1+RMS2 = %s"
          % ", ".join("%.6g" % (r.metrics["joint1"]["rms"] + r.metrics["joint2"]["rms"])
                      for r in held))


if __name__ == "__main__":
    main()
