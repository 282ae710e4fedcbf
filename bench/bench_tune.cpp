// Tuning throughput: one GA generation (population 40) of the nnbsmc objective on the paper
// scenario, on 1 and 2 threads. items_per_second = objective evaluations per second; parallel
// efficiency = rate(2 threads) / (2 · rate(1 thread)).
#include <benchmark/benchmark.h>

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

}  // namespace

BENCHMARK_CAPTURE(BM_GaGeneration, nnbsmc, std::string("nnbsmc"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK_MAIN();
