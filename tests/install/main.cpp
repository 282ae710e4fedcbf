// One second of the paper's closed loop through the installed C++ API (the example in
// docs/architecture.md, "Linking smclab"): a configuration resolved from a preset, the run built
// and validated, executed, and its metrics.json written to the path given. It also prints where
// the shipped data was found, which the test checks is the installed tree.
#include <cstdio>
#include <fstream>

#include "smclab/core/data_path.hpp"
#include "smclab/exp/run.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: smclab_outside METRICS_JSON\n");
    return 2;
  }
  namespace exp = smclab::exp;
  const smclab::core::Config config = exp::ResolveConfig("nnbsmc", {}, {"sim.T=1"});
  const exp::RunSetup setup = exp::BuildRun(config);
  const exp::RunResult result = exp::Execute(setup);
  std::ofstream(argv[1]) << exp::MetricsJson(config, setup, result);
  const std::string table = smclab::core::DataFile("data/mass_profile_default.csv", "-");
  std::printf("ok=%d rms1=%.6g data=%s\n", result.sim.summary.ok ? 1 : 0,
              result.metrics.joint[0].rms, table.c_str());
  return result.sim.summary.ok ? 0 : 1;
}
