#pragma once
// The cost of one closed-loop right-hand-side evaluation, the unit of every floor in bench/
// (docs/speed.md): the benchmarks and the tuning floor measure it the same way.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "smclab/exp/run.hpp"
#include "smclab/sim/closed_loop.hpp"

namespace smclab::bench {

/// Nanoseconds per closed-loop RHS evaluation of `setup`: median of 7 batches of 100 000.
inline double MeasureRhsNs(const exp::RunSetup& setup) {
  const sim::ClosedLoop loop(setup.scenario, *setup.controller, false);
  std::vector<double> z(static_cast<std::size_t>(loop.num_states()), 0.1), zd(z.size());
  sim::SegmentState seg;
  loop.StoreDisturbance(&seg);  // as the driver does at each interval of a held τ_d
  std::vector<double> ns;
  constexpr int kBatch = 100000;
  // Three batches to warm up (the clock and the caches: the first ones at start-up ran ~30 %
  // slower than BM_ClosedLoopRhs, which made every floor too high), then seven measured.
  for (int b = 0; b < 10; ++b) {
    double t = 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kBatch; ++i) {
      loop.CalcRhs(t, z.data(), seg, zd.data());
      t += 1e-7;
      benchmark::DoNotOptimize(zd.data());
    }
    ns.push_back(
        std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
        kBatch);
  }
  ns.erase(ns.begin(), ns.begin() + 3);
  std::sort(ns.begin(), ns.end());
  return ns[3];
}

}  // namespace smclab::bench
