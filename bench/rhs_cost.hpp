#pragma once
// The cost of one closed-loop right-hand-side evaluation, the unit of every floor in bench/
// (docs/speed.md): the benchmarks and the tuning floor measure it the same way. Times are the
// thread's CPU time (CLOCK_THREAD_CPUTIME_ID), not the wall clock: another process on the
// machine deschedules the thread without adding to its CPU time, so a loaded machine does not
// raise the floor (the wall clock at start-up read floors up to 2.8x too high under load).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <vector>

#include "smclab/exp/run.hpp"
#include "smclab/sim/closed_loop.hpp"

namespace smclab::bench {

/// The calling thread's CPU time [ns].
inline double ThreadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

/// Median thread-CPU nanoseconds per call of `f`, over 7 batches of `batch` calls after 3
/// warm-up batches (the clock and the caches).
template <typename F>
double MedianNsPerCall(F&& f, int batch) {
  std::vector<double> ns;
  for (int b = 0; b < 10; ++b) {
    const double t0 = ThreadCpuNs();
    for (int i = 0; i < batch; ++i) f(i);
    ns.push_back((ThreadCpuNs() - t0) / batch);
  }
  ns.erase(ns.begin(), ns.begin() + 3);
  std::sort(ns.begin(), ns.end());
  return ns[3];
}

/// Nanoseconds per closed-loop RHS evaluation of `setup`, in its own time model: a sampled
/// loop's RHS holds τ and evaluates no controller. The segment stores its held disturbance as
/// the driver does.
inline double MeasureRhsNs(const exp::RunSetup& setup) {
  const bool sampled = setup.sim.mode == sim::SimOptions::Mode::kSampled;
  const sim::ClosedLoop loop(setup.scenario, *setup.controller, sampled);
  std::vector<double> z(static_cast<std::size_t>(loop.num_states()), 0.1), zd(z.size());
  sim::SegmentState seg;
  loop.StoreDisturbance(&seg);
  return MedianNsPerCall(
      [&](int i) {
        loop.CalcRhs(1e-7 * i, z.data(), seg, zd.data());
        benchmark::DoNotOptimize(zd.data());
      },
      100000);
}

/// Nanoseconds per controller evaluation as a sample or a recorded grid point makes it
/// (ClosedLoop::CalcSample: the input, the law, the disturbance).
inline double MeasureSampleNs(const exp::RunSetup& setup) {
  const bool sampled = setup.sim.mode == sim::SimOptions::Mode::kSampled;
  const sim::ClosedLoop loop(setup.scenario, *setup.controller, sampled);
  std::vector<double> z(static_cast<std::size_t>(loop.num_states()), 0.1), xd(z.size());
  sim::SegmentState seg;
  loop.StoreDisturbance(&seg);
  return MedianNsPerCall(
      [&](int i) {
        const sim::LoopSample s = loop.CalcSample(1e-7 * i, z.data(), seg, xd.data());
        benchmark::DoNotOptimize(s.control.tau.data());
      },
      20000);
}

}  // namespace smclab::bench
