// smclab bench: the controller benchmark over a scenario matrix (seeds x mass profiles x
// switching options), written as CSV, markdown and a Pareto plot. A face over exp::Bench: the
// options are exp::BenchRequestFields().
#include <iostream>

#include "commands.hpp"
#include "exit_for.hpp"
#include "progress_printer.hpp"
#include "request_args.hpp"
#include "signals.hpp"
#include "smclab/exp/bench.hpp"
#include "smclab/tune/cluster.hpp"

namespace smclab::cli {

int BenchCommand(int argc, char** argv) {
  const RequestArgs<exp::BenchRequest> args(
      "bench", exp::BenchRequestFields(),
      {{"help,h", "show this help"}, {"quiet,q", "print nothing on success"}});
  try {
    const auto parsed = args.Parse(std::vector<std::string>(argv + 1, argv + argc));
    if (parsed.Has("help")) {
      std::cout << "usage: smclab bench [--out results/bench] [--configs A,B] [--seeds N] "
                   "[--profiles ...] [--switching ...]\n\n"
                << args.Help()
                << "\nwrites bench_runs.csv (every run), bench.csv (per configuration and "
                   "switching option), bench.md and pareto.png under --out.\n";
      return kExitOk;
    }
    const exp::BenchRequest& request = parsed.request;
    ProgressPrinter printer;
    core::StudyHooks hooks;
    if (!parsed.Has("quiet") && tune::Cluster::Get().root()) hooks.progress = printer.Callback();
    hooks.stop = InstallStopHandlers();
    const exp::BenchReport report = exp::Bench(request, hooks);
    printer.Finish();
    if (!parsed.Has("quiet")) {
      std::cout << "\n"
                << report.markdown << "\nwrote " << request.out
                << "/bench_runs.csv, bench.csv, bench.md" << (request.plots ? ", pareto.png, joints.png" : "")
                << "\n";
    }
  } catch (...) {
    return ExitForCurrentException("bench", args.infos());
  }
  return kExitOk;
}

}  // namespace smclab::cli
