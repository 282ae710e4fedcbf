// smclab workprec: the work-precision diagram of every integrator on the paper scenario. A face
// over exp::WorkPrecision: the options are exp::WorkPrecRequestFields().
#include <iostream>

#include "commands.hpp"
#include "exit_for.hpp"
#include "progress_printer.hpp"
#include "request_args.hpp"
#include "signals.hpp"
#include "smclab/exp/workprec.hpp"

namespace smclab::cli {

int WorkPrecCommand(int argc, char** argv) {
  const RequestArgs<exp::WorkPrecRequest> args(
      "workprec", exp::WorkPrecRequestFields(),
      {{"help,h", "show this help"}, {"quiet,q", "print nothing on success"}});
  try {
    const auto parsed = args.Parse(std::vector<std::string>(argv + 1, argv + argc));
    if (parsed.Has("help")) {
      std::cout
          << "usage: smclab workprec [--out results/workprec] [--cases smooth,events,tuned,...] "
             "[--methods ...]\n\n"
          << args.Help() << "\nwrites workprec.csv, workprec.md and workprec.png under --out.\n";
      return kExitOk;
    }
    const exp::WorkPrecRequest& request = parsed.request;
    ProgressPrinter printer;
    core::StudyHooks hooks;
    if (!parsed.Has("quiet")) hooks.progress = printer.Callback();
    hooks.stop = InstallStopHandlers();
    const exp::WorkPrecReport report = exp::WorkPrecision(request, hooks);
    printer.Finish();
    if (!parsed.Has("quiet")) {
      std::cout << "\n"
                << report.markdown << "wrote " << request.out << "/workprec.csv, workprec.md"
                << (request.plots ? ", workprec.png" : "") << "\n";
    }
  } catch (...) {
    return ExitForCurrentException("workprec", args.infos());
  }
  return kExitOk;
}

}  // namespace smclab::cli
