// smclab reproduce: the paper's Table 3 and Figures 3-9 side by side with our runs, and a report.
// A face over exp::Reproduce: the options are exp::ReproduceRequestFields().
#include <chrono>
#include <iostream>

#include "commands.hpp"
#include "exit_for.hpp"
#include "progress_printer.hpp"
#include "request_args.hpp"
#include "signals.hpp"
#include "smclab/exp/reproduce.hpp"

namespace smclab::cli {

int ReproduceCommand(int argc, char** argv) {
  const RequestArgs<exp::ReproduceRequest> args(
      "reproduce", exp::ReproduceRequestFields(),
      {{"help,h", "show this help"}, {"quiet,q", "print nothing on success"}});
  ProgressPrinter printer;
  try {
    const auto parsed = args.Parse(std::vector<std::string>(argv + 1, argv + argc));
    if (parsed.Has("help")) {
      std::cout << "usage: smclab reproduce [--out results/paper] [--retune] [--seeds N] "
                   "[--no-plots]\n\n"
                << args.Help()
                << "\nwrites table3.md, table3.csv, report.md, series/*.csv and fig3-fig10 "
                   "(.png, .pdf) under --out.\n";
      return kExitOk;
    }
    const exp::ReproduceRequest& request = parsed.request;
    core::StudyHooks hooks;
    if (!parsed.Has("quiet")) hooks.progress = printer.Callback();
    hooks.stop = InstallStopHandlers();
    const auto t0 = std::chrono::steady_clock::now();
    const exp::ReproduceReport report = exp::Reproduce(request, hooks);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    printer.Finish();
    if (!parsed.Has("quiet")) {
      std::cout << report.table << "\nwrote " << request.out << "/table3.md, table3.csv, report.md"
                << (report.figures ? ", fig3-fig10 (.png, .pdf)" : "") << " in " << wall << " s\n";
    }
  } catch (...) {
    printer.Finish();  // end an open progress line before the message
    return ExitForCurrentException("reproduce", args.infos());
  }
  return kExitOk;
}

}  // namespace smclab::cli
