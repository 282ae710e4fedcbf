// Tuning throughput: one GA generation (population 40) of the nnbsmc objective on the paper
// scenario, on 1 and 2 threads. items_per_second = objective evaluations per second; parallel
// efficiency = rate(2 threads) / (2 · rate(1 thread)).
#include <benchmark/benchmark.h>

#include "smclab/exp/run.hpp"
#include "smclab/exp/tuning.hpp"

namespace {

using namespace smclab;

void BM_GaGeneration(benchmark::State& state, const std::string& preset) {
  exp::TuneSpec spec;
  spec.preset = preset;
  const exp::TuningProblem problem(spec);
  tune::GaOptions o;
  o.population = 40;
  o.generations = 1;
  o.threads = static_cast<int>(state.range(0));
  long evals = 0;
  for (auto _ : state) {
    const tune::GaResult r =
        tune::RunGa([&](const std::vector<double>& u) { return problem.Evaluate(u); },
                    static_cast<int>(problem.genes().size()), o, {}, {}, {problem.BaseGenes()});
    evals += r.state.evaluations;
  }
  state.SetItemsProcessed(evals);
}

// What a candidate costs besides its simulation: a 1 ms run (one grid step) of nnbtsmc at an
// interior point, through the typed path the tuner takes (Gene::Write, MakeController on the
// prepared scenario) and through text, as before the typed path: the genes formatted as --set
// assignments, every INI and the mass table read again, the controller parsed back.
void BM_CandidateOverhead(benchmark::State& state, bool typed) {
  exp::TuneSpec spec;
  spec.preset = "nnbtsmc";
  spec.sets = {"sim.T=1e-3"};
  const exp::TuningProblem problem(spec);
  const std::vector<double> u(problem.genes().size(), 0.5);
  for (auto _ : state) {
    if (typed) {
      benchmark::DoNotOptimize(problem.Evaluate(u));
    } else {
      std::vector<std::string> sets = spec.sets;
      sets.push_back("noise.seed=1");
      for (const std::string& a : problem.Assignments(u)) sets.push_back(a);
      exp::RunSetup s = exp::BuildRun(exp::ResolveConfig(spec.preset, {}, sets));
      s.sim.record_trajectory = false;
      benchmark::DoNotOptimize(sim::Simulate(s.scenario, *s.controller, s.sim));
    }
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_CandidateOverhead, typed, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CandidateOverhead, text, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_GaGeneration, nnbsmc, std::string("nnbsmc"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK_MAIN();
