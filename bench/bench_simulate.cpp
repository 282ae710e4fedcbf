// Timings of the simulation core on the paper scenario (20 s, 1 ms output grid, rtol 1e-6),
// CVODE and its Boost.Odeint peers on the same right-hand side and hybrid driver.
//
// Counters per run: steps, RHS evaluations (integrator; Jacobian difference quotients apart),
// events, restarts; err_q = max |q − q_ref| against CVODE BDF at rtol 1e-11 (the peer benchmarks
// only, so ratios compare equal accuracy); rhs_floor_ms = every RHS evaluation × the cost of one
// and floor_ms = that plus one controller evaluation per sample and recorded grid point, both
// costs measured beside each benchmark's runs in thread CPU time (Floors).
//
// Run on one core: taskset -c 0 ./build/bench/smclab_bench --benchmark_repetitions=3
//   --benchmark_report_aggregates_only=true      (docs/speed.md quotes medians)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "rhs_cost.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/exp/workprec.hpp"
#include "smclab/metrics/metrics.hpp"
#include "smclab/sim/closed_loop.hpp"
#include "smclab/sim/simulate.hpp"

namespace {

using namespace smclab;

exp::RunSetup Make(const std::string& preset, const std::vector<std::string>& sets,
                   const std::vector<std::string>& files = {}) {
  return exp::BuildRun(exp::ResolveConfig(preset, files, sets));
}

using bench::MeasureRhsNs;

double MeasureRhsNs() { return MeasureRhsNs(Make("nnbtsmc", {"controller.switching=tanh"})); }

double g_rhs_ns = 0.0;
sim::Trajectory g_reference;  // nnbtsmc tanh, CVODE BDF at rtol 1e-11

void Counters(benchmark::State& state, const sim::SimulationResult& r) {
  const sim::SolverStats& st = r.summary.stats;
  state.counters["steps"] = static_cast<double>(st.steps);
  state.counters["rhs"] = static_cast<double>(st.rhs_evals);
  state.counters["rhs_jac"] = static_cast<double>(st.jac_rhs_evals);
  state.counters["events"] = static_cast<double>(st.events);
  state.counters["restarts"] = static_cast<double>(st.restarts);
}

/// The benchmark's loop over one setup: the last run, with its counters set.
sim::SimulationResult TimeRuns(benchmark::State& state, const exp::RunSetup& setup) {
  sim::SimulationResult last;
  for (auto _ : state) {
    sim::SimulationResult r = sim::Simulate(setup.scenario, *setup.controller, setup.sim);
    if (!r.summary.ok) state.SkipWithError(r.summary.message.c_str());
    benchmark::DoNotOptimize(r.trajectory.q.back());
    last = std::move(r);
  }
  Counters(state, last);
  return last;
}

/// The floor of `setup`'s run, its costs measured beside it in thread CPU time (rhs_cost.hpp):
/// every RHS evaluation at this loop's own RHS cost (rhs_ns; a sampled loop's RHS holds τ and
/// evaluates no controller), and one controller evaluation (sample_ns) per sample of a sampled
/// loop and per recorded grid point.
void Floors(benchmark::State& state, const exp::RunSetup& setup,
            const sim::SimulationResult& last) {
  const double rhs_ns = MeasureRhsNs(setup), sample_ns = bench::MeasureSampleNs(setup);
  const sim::SolverStats& st = last.summary.stats;
  const double evals = static_cast<double>(st.rhs_evals + st.jac_rhs_evals);
  const bool sampled = setup.sim.mode == sim::SimOptions::Mode::kSampled;
  const double samples = sampled ? std::floor(setup.sim.t_final / setup.sim.Ts + 1e-9) + 1 : 0;
  const double grid = setup.sim.record_trajectory ? static_cast<double>(last.trajectory.size()) : 0;
  state.counters["rhs_ns"] = rhs_ns;
  state.counters["sample_ns"] = sample_ns;
  state.counters["rhs_floor_ms"] = evals * rhs_ns * 1e-6;
  state.counters["floor_ms"] = (evals * rhs_ns + (samples + grid) * sample_ns) * 1e-6;
}

void RunPaper(benchmark::State& state, const std::string& preset,
              const std::vector<std::string>& sets, bool with_error, bool record = true,
              const std::vector<std::string>& files = {}) {
  exp::RunSetup setup = Make(preset, sets, files);
  setup.sim.record_trajectory = record;
  const sim::SimulationResult last = TimeRuns(state, setup);
  Floors(state, setup, last);
  if (with_error) state.counters["err_q"] = exp::MaxJointError(last.trajectory, g_reference);
}

/// A committed arm's scenario with its tuned gains (data/scenarios/ARM.ini,
/// data/gains/ARM/LAW.ini), beside its floor (Floors).
void RunArm(benchmark::State& state, const std::string& arm, const std::string& law,
            const std::vector<std::string>& sets = {}) {
  const std::string root = SMCLAB_SOURCE_DIR;
  const exp::RunSetup setup = Make(
      law, sets,
      {root + "/data/scenarios/" + arm + ".ini", root + "/data/gains/" + arm + "/" + law + ".ini"});
  const sim::SimulationResult last = TimeRuns(state, setup);
  Floors(state, setup, last);
}

// One evaluation of the closed-loop right-hand side (7 neurons, 18 states).
void BM_ClosedLoopRhs(benchmark::State& state) {
  const exp::RunSetup setup = Make("nnbtsmc", {"controller.switching=tanh"});
  const sim::ClosedLoop loop(setup.scenario, *setup.controller, false);
  std::vector<double> z(static_cast<std::size_t>(loop.num_states()), 0.1), zd(z.size());
  sim::SegmentState seg;
  loop.StoreDisturbance(&seg);  // as the driver does at each interval of a held τ_d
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

/// A benchmark reported in milliseconds.
void Ms(benchmark::internal::Benchmark* b) { b->Unit(benchmark::kMillisecond); }

/// The largest RK4 step (1 ms halved) whose error on the reference case is at most `target`.
double Rk4StepFor(double target) {
  for (double h = 1e-3; h > 1e-6; h *= 0.5) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "solver.h=%.17g", h);
    const exp::RunSetup s =
        Make("nnbtsmc", {"controller.switching=tanh", "solver.method=rk4", buf});
    const sim::SimulationResult r = sim::Simulate(s.scenario, *s.controller, s.sim);
    if (r.summary.ok && exp::MaxJointError(r.trajectory, g_reference) <= target) return h;
  }
  return 1e-6;
}

/// The Newton solve of BDF (solver.linear; docs/speed.md, "The Newton solve"): today's Eigen
/// blocked LU against SUNDIALS' own dense solver, on the stiff runs: the speed-target case on
/// BDF, the tuned gains' score-only run (auto, stiff most of the time) and the PUMA on BDF.
void RegisterNewtonSolve(const std::string& tuned) {
  for (const std::string linear : {"eigen-lu", "dense"}) {
    const std::string set = "solver.linear=" + linear;
    Ms(benchmark::RegisterBenchmark(
        ("BM_NewtonSolve/" + linear + "/nnbtsmc_tanh_bdf").c_str(), [set](benchmark::State& st) {
          RunPaper(st, "nnbtsmc", {"controller.switching=tanh", "solver.method=bdf", set}, true);
        }));
    Ms(benchmark::RegisterBenchmark(
        ("BM_NewtonSolve/" + linear + "/nnbsmc_tuned_gains_score_only").c_str(),
        [set, tuned](benchmark::State& st) {
          RunPaper(st, "nnbsmc", {set}, false, false, {tuned});
        }));
    Ms(benchmark::RegisterBenchmark(("BM_NewtonSolve/" + linear + "/puma560_bdf").c_str(),
                                    [set](benchmark::State& st) {
                                      RunArm(st, "puma560", "nnbsmc", {"solver.method=bdf", set});
                                    }));
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  g_rhs_ns = MeasureRhsNs();
  std::fprintf(stderr, "one RHS evaluation: %.1f ns (thread CPU, median of 7 batches)\n", g_rhs_ns);
  {
    const exp::RunSetup ref = Make("nnbtsmc", {"controller.switching=tanh", "solver.rtol=1e-11",
                                               "solver.atol=1e-13", "solver.max_steps=1000000"});
    g_reference = sim::Simulate(ref.scenario, *ref.controller, ref.sim).trajectory;
  }
  const exp::RunSetup bdf = Make("nnbtsmc", {"controller.switching=tanh"});
  const double bdf_err = exp::MaxJointError(
      sim::Simulate(bdf.scenario, *bdf.controller, bdf.sim).trajectory, g_reference);
  const double h = Rk4StepFor(bdf_err);
  std::fprintf(stderr, "BDF rtol 1e-6 error %.3g rad; RK4 step for that accuracy: %.4g s\n",
               bdf_err, h);

  benchmark::RegisterBenchmark("BM_ClosedLoopRhs", BM_ClosedLoopRhs);
  // The fast-closed-loop targets (docs/speed.md), each with its floor_ms counter: the default
  // paper run, the score-only run a tuning evaluation makes, the exact sign as Filippov sliding
  // and as a relay, and the 1 kHz sampled-data loop; all with the default solver.method=auto.
  struct Target {
    std::string name, preset;
    std::vector<std::string> sets;
    bool record;
    std::vector<std::string> files;
  };
  const std::string tuned = std::string(SMCLAB_SOURCE_DIR) + "/data/gains/nnbsmc.ini";
  const std::string tuned_t = std::string(SMCLAB_SOURCE_DIR) + "/data/gains/nnbtsmc.ini";
  const std::vector<Target> targets = {
      {"nnbsmc_paper", "nnbsmc", {}, true, {}},
      {"nnbsmc_score_only", "nnbsmc", {}, false, {}},
      {"nnbsmc_tuned_gains", "nnbsmc", {}, true, {tuned}},
      {"nnbsmc_tuned_gains_score_only", "nnbsmc", {}, false, {tuned}},
      {"nnbtsmc_tuned_gains_score_only", "nnbtsmc", {}, false, {tuned_t}},
      {"nnbtsmc_sign_filippov", "nnbtsmc", {"switch.mode=filippov"}, true, {}},
      {"nnbtsmc_sign_relay", "nnbtsmc", {"switch.mode=hysteresis"}, true, {}},
      {"nnbsmc_sampled_1khz", "nnbsmc", {"sim.mode=sampled", "sim.Ts=1e-3"}, true, {}},
      {"nnbsmc_sampled_1khz_bogacki_shampine",
       "nnbsmc",
       {"sim.mode=sampled", "sim.Ts=1e-3", "solver.erk_table=bogacki-shampine"},
       true,
       {}}};
  for (const Target& tg : targets) {
    Ms(benchmark::RegisterBenchmark(("BM_Target/" + tg.name).c_str(), [tg](benchmark::State& st) {
      RunPaper(st, tg.preset, tg.sets, false, tg.record, tg.files);
    }));
  }
  benchmark::RegisterBenchmark("BM_Metrics", BM_Metrics)->Unit(benchmark::kMillisecond);
  // Arms from model files: the committed scenarios with their tuned gains (docs/robots.md).
  for (const std::string arm : {"puma560", "panda"}) {
    Ms(benchmark::RegisterBenchmark(("BM_Arm/" + arm + "_nnbsmc_tuned").c_str(),
                                    [arm](benchmark::State& st) { RunArm(st, arm, "nnbsmc"); }));
  }

  RegisterNewtonSolve(tuned);

  // The speed-target case and its peers: nnbtsmc, tanh robust term, rtol 1e-6 (atol 1e-8),
  // 1 ms output grid; rk4 at the step that reaches BDF's accuracy.
  char hset[64];
  std::snprintf(hset, sizeof hset, "solver.h=%.17g", h);
  const std::map<std::string, std::vector<std::string>> peers = {
      {"auto", {"solver.method=auto"}},     {"bdf", {"solver.method=bdf"}},
      {"adams", {"solver.method=adams"}},   {"erk", {"solver.method=erk"}},
      {"dopri5", {"solver.method=dopri5"}}, {"rosenbrock4", {"solver.method=rosenbrock4"}},
      {"rk4", {"solver.method=rk4", hset}}};
  for (const auto& [name, sets] : peers) {
    std::vector<std::string> s = sets;
    s.insert(s.begin(), "controller.switching=tanh");
    Ms(benchmark::RegisterBenchmark(
        ("BM_Peer_nnbtsmc_tanh/" + name).c_str(),
        [s](benchmark::State& st) { RunPaper(st, "nnbtsmc", s, true); }));
  }
  // Event-located exact sign, on every integrator.
  for (const auto& [name, sets] : peers) {
    std::vector<std::string> s = sets;
    s.insert(s.begin(), "controller.switching=sign");
    Ms(benchmark::RegisterBenchmark(
        ("BM_Peer_nnbtsmc_sign/" + name).c_str(),
        [s](benchmark::State& st) { RunPaper(st, "nnbtsmc", s, false); }));
  }
  // Where the time goes in the reference case: the output grid, restarts at the disturbance
  // samples, the band of the exact sign.
  const std::map<std::string, std::vector<std::string>> probes = {
      {"tanh_no_grid", {"controller.switching=tanh", "sim.dt_out=20"}},
      {"tanh_smooth_no_noise",
       {"controller.switching=tanh", "plant.coulomb=tanh", "noise.kind=off"}},
      {"sign_band_1e-2", {"switch.hysteresis=1e-2"}}};
  for (const auto& [name, s] : probes) {
    Ms(benchmark::RegisterBenchmark(
        ("BM_Probe_nnbtsmc_" + name).c_str(),
        [s](benchmark::State& st) { RunPaper(st, "nnbtsmc", s, false); }));
  }
  // Every preset x switching option (smooth, event-located sign, sampled-data) x method (auto
  // and the CVODE ones).
  const std::map<std::string, std::vector<std::string>> switching = {
      {"smooth", {"controller.switching=tanh"}},
      {"sign", {"controller.switching=sign"}},
      {"sampled", {"controller.switching=sign", "sim.mode=sampled", "sim.Ts=1e-3"}}};
  for (const std::string preset :
       {"nnbsmc", "nnbtsmc", "nnbbtsmc", "pd-gravity", "computed-torque"}) {
    // Without a robust term (nnbbtsmc, the baselines) only the plant's Coulomb sign switches:
    // one continuous run ("none") and the sampled-data one.
    const bool robust = preset == "nnbsmc" || preset == "nnbtsmc";
    const std::map<std::string, std::vector<std::string>> none = {
        {"none", {}}, {"sampled", {"sim.mode=sampled", "sim.Ts=1e-3"}}};
    for (const auto& [sw, sw_sets] : robust ? switching : none) {
      for (const std::string method : {"auto", "bdf", "adams"}) {
        std::vector<std::string> s = sw_sets;
        s.push_back("solver.method=" + method);
        const std::string name = "BM_Matrix/" + preset + "/" + sw + "/" + method;
        Ms(benchmark::RegisterBenchmark(
            name.c_str(), [preset, s](benchmark::State& st) { RunPaper(st, preset, s, false); }));
      }
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
