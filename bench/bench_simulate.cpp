// Timings of the simulation core on the paper scenario (20 s, 1 ms output grid, rtol 1e-6).
// Counters: CVODE steps, RHS evaluations (integrator + difference-quotient Jacobian), events,
// restarts, per run. Run on one core: taskset -c 0 ./build/bench/smclab_bench
#include <benchmark/benchmark.h>

#include "smclab/exp/run.hpp"
#include "smclab/metrics/metrics.hpp"
#include "smclab/sim/closed_loop.hpp"
#include "smclab/sim/simulate.hpp"

namespace {

using namespace smclab;

exp::RunSetup Make(const std::string& preset, const std::vector<std::string>& sets) {
  return exp::BuildRun(exp::ResolveConfig(preset, {}, sets));
}

void Counters(benchmark::State& state, const sim::SolverStats& st) {
  state.counters["steps"] = static_cast<double>(st.steps);
  state.counters["rhs"] = static_cast<double>(st.rhs_evals);
  state.counters["rhs_jac"] = static_cast<double>(st.jac_rhs_evals);
  state.counters["jacs"] = static_cast<double>(st.jac_evals);
  state.counters["events"] = static_cast<double>(st.events);
  state.counters["restarts"] = static_cast<double>(st.restarts);
}

void RunPaper(benchmark::State& state, const std::string& preset,
              const std::vector<std::string>& sets) {
  const exp::RunSetup setup = Make(preset, sets);
  sim::SolverStats st;
  for (auto _ : state) {
    const sim::SimulationResult r = sim::Simulate(setup.scenario, *setup.controller, setup.sim);
    if (!r.summary.ok) state.SkipWithError(r.summary.message.c_str());
    st = r.summary.stats;
    benchmark::DoNotOptimize(r.trajectory.q.back());
  }
  Counters(state, st);
}

// The reference case: nnbtsmc, tanh robust term, 7 neurons, rtol 1e-6, 1 ms grid.
void BM_Paper_nnbtsmc_tanh(benchmark::State& s) {
  RunPaper(s, "nnbtsmc", {"controller.switching=tanh"});
}
// Same with the output grid as coarse as it gets: the cost of the 1 ms grid itself.
void BM_Paper_nnbtsmc_tanh_no_grid(benchmark::State& s) {
  RunPaper(s, "nnbtsmc", {"controller.switching=tanh", "sim.dt_out=20"});
}
// Same, all smooth and no disturbance: no restart at all.
void BM_Paper_nnbtsmc_tanh_smooth_no_noise(benchmark::State& s) {
  RunPaper(s, "nnbtsmc", {"controller.switching=tanh", "plant.coulomb=tanh", "noise.kind=off"});
}
// Event-located exact sign (the preset's default), hysteresis band 1e-3 rad/s.
void BM_Paper_nnbtsmc_sign(benchmark::State& s) { RunPaper(s, "nnbtsmc", {}); }
void BM_Paper_nnbtsmc_sign_band_1e2(benchmark::State& s) {
  RunPaper(s, "nnbtsmc", {"switch.hysteresis=1e-2"});
}
void BM_Paper_nnbtsmc_tanh_adams(benchmark::State& s) {
  RunPaper(s, "nnbtsmc", {"controller.switching=tanh", "solver.method=adams"});
}
void BM_Paper_nnbtsmc_sampled_1ms(benchmark::State& s) {
  RunPaper(s, "nnbtsmc", {"sim.mode=sampled", "sim.Ts=1e-3"});
}
void BM_Paper_nnbsmc(benchmark::State& s) { RunPaper(s, "nnbsmc", {}); }
void BM_Paper_nnbbtsmc(benchmark::State& s) { RunPaper(s, "nnbbtsmc", {}); }
void BM_Paper_computed_torque(benchmark::State& s) { RunPaper(s, "computed-torque", {}); }

// One evaluation of the closed-loop right-hand side (7 neurons, 18 states).
void BM_ClosedLoopRhs(benchmark::State& state) {
  const exp::RunSetup setup = Make("nnbtsmc", {"controller.switching=tanh"});
  const sim::ClosedLoop loop(setup.scenario, *setup.controller, false);
  std::vector<double> z(loop.num_states(), 0.1), zd(loop.num_states());
  sim::SegmentState seg;
  double t = 0.0;
  for (auto _ : state) {
    loop.CalcRhs(t, z.data(), seg, zd.data());
    t += 1e-7;
    benchmark::DoNotOptimize(zd.data());
  }
}

void BM_Metrics(benchmark::State& state) {
  const exp::RunSetup setup = Make("nnbtsmc", {"controller.switching=tanh"});
  const sim::SimulationResult r = sim::Simulate(setup.scenario, *setup.controller, setup.sim);
  for (auto _ : state) {
    benchmark::DoNotOptimize(metrics::ComputeMetrics(r.trajectory, setup.metrics));
  }
}

}  // namespace

BENCHMARK(BM_ClosedLoopRhs);
BENCHMARK(BM_Paper_nnbtsmc_tanh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper_nnbtsmc_tanh_no_grid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper_nnbtsmc_tanh_smooth_no_noise)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper_nnbtsmc_tanh_adams)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper_nnbtsmc_sign)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper_nnbtsmc_sign_band_1e2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper_nnbtsmc_sampled_1ms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper_nnbsmc)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper_nnbbtsmc)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper_computed_torque)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Metrics)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
