// smclab bench: the controller benchmark over a scenario matrix (seeds x mass profiles x
// switching options), written as CSV, markdown and a Pareto plot.
#include <boost/program_options.hpp>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "exit_for.hpp"
#include "list_args.hpp"
#include "progress_printer.hpp"
#include "signals.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/exp/bench.hpp"
#include "smclab/tune/cluster.hpp"

namespace po = boost::program_options;

namespace smclab::cli {

int BenchCommand(int argc, char** argv) {
  po::options_description opts("smclab bench options");
  exp::BenchSpec spec;
  std::string out = "results/bench", configs, profiles = "constant,payload,heavy,sinusoid",
              switching = "exact,relay,smooth,sampled";
  std::string tau_max, ts;
  int threads = 0;
  U64 first_seed;
  opts.add_options()("help,h", "show this help")("out,o", po::value(&out)->default_value(out),
                                                 "output folder")(
      "suite", po::value(&spec.suite)->default_value(spec.suite),
      "configurations: CSV name,preset,gains,sets,what")(
      "configs", po::value(&configs), "comma list of suite names to run (default: all)")(
      "seeds", po::value(&spec.seeds)->default_value(spec.seeds), "noise seeds per scenario")(
      "first-seed", po::value(&first_seed)->default_value(U64{spec.first_seed}),
      "first noise seed (held out from tuning)")(
      "profiles", po::value(&profiles)->default_value(profiles),
      "comma list: constant | payload (default table) | heavy | sinusoid | configured (the "
      "configuration's own; the only one for an arm from a model file)")(
      "config", po::value(&spec.config_files)->composing(),
      "INI file(s) for every run, e.g. an arm's scenario data/scenarios/puma560.ini")(
      "switching", po::value(&switching)->default_value(switching),
      "comma list: exact (event-located sign) | smooth (tanh) | sat | sampled (1 ms ZOH)")(
      "tau-max", po::value(&tau_max),
      "actuator-limit axis: values of plant.tau_max separated by '/', '-' for the "
      "configuration's own (e.g. -/150,65)")(
      "ts", po::value(&ts),
      "sample-time axis of the sampled option: comma list [s] (default 1e-3)")(
      "set", po::value(&spec.sets)->composing(), "key=value for every run (e.g. sim.T=5)")(
      "threads", po::value(&threads)->default_value(0), "threads (0 = all cores)")(
      "max-runs", po::value(&spec.max_runs)->default_value(spec.max_runs),
      "largest number of runs planned before the first (docs/reliability.md)")(
      "no-plots", "skip pareto.png (no matplotlib needed)")("quiet,q", "print nothing on success");
  po::variables_map vm;
  if (!ParseOptions("bench", argc, argv, opts, &vm)) return kExitBadInput;
  if (vm.count("help")) {
    std::cout << "usage: smclab bench [--out results/bench] [--configs A,B] [--seeds N] "
                 "[--profiles ...] [--switching ...]\n\n"
              << opts
              << "\nwrites bench_runs.csv (every run), bench.csv (per configuration and "
                 "switching option), bench.md and pareto.png under --out.\n";
    return kExitOk;
  }
  if (threads < 0) {
    std::cerr << "smclab bench: error: --threads " << threads << ": must be >= 0\n";
    return kExitBadInput;
  }
  if (spec.max_runs < 1) {
    std::cerr << "smclab bench: error: --max-runs " << spec.max_runs << ": must be >= 1\n";
    return kExitBadInput;
  }
  spec.first_seed = first_seed.value;
  spec.threads =
      threads == 0 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) : threads;
  const bool quiet = vm.count("quiet") != 0;
  try {
    if (!configs.empty()) spec.only = SplitList("--configs", configs);
    spec.profiles = SplitList("--profiles", profiles);
    spec.switching = SplitList("--switching", switching);
    if (!tau_max.empty()) {
      spec.tau_max.clear();
      std::size_t start = 0;
      while (true) {
        const auto slash = tau_max.find('/', start);
        const std::string v =
            tau_max.substr(start, slash == std::string::npos ? slash : slash - start);
        if (v.empty()) {
          throw core::ConfigError("--tau-max", tau_max, "must be values separated by '/'");
        }
        spec.tau_max.push_back(v == "-" ? "" : v);
        if (slash == std::string::npos) break;
        start = slash + 1;
      }
    }
    if (!ts.empty()) {
      spec.ts = ParseDoubles("--ts", ts);
      for (double t : spec.ts) {
        if (!(t > 0.0)) throw core::ConfigError("--ts", ts, "every sample time must be > 0");
      }
    }
    ProgressPrinter printer;
    if (!quiet && tune::Cluster::Get().root()) spec.progress = printer.Callback();
    // Every bad input is reported here, before anything is written.
    const std::vector<exp::BenchTask> tasks = exp::PlanBench(spec);
    core::OutputSet outputs;  // created, locked, its files declared (rank 0 writes)
    if (tune::Cluster::Get().root()) outputs = exp::BenchOutputs(out);
    spec.stop = InstallStopHandlers();
    const exp::BenchResult r = exp::RunBench(spec, tasks);
    if (tune::Cluster::Get().root()) exp::WriteBench(spec, r, outputs, vm.count("no-plots") == 0);
    printer.Finish();
    if (!quiet) {
      std::cout << "\n"
                << exp::BenchMarkdown(spec, r) << "\nwrote " << out
                << "/bench_runs.csv, bench.csv, bench.md"
                << (vm.count("no-plots") ? "" : ", pareto.png") << "\n";
    }
  } catch (...) {
    return ExitForCurrentException("bench");
  }
  return kExitOk;
}

}  // namespace smclab::cli
