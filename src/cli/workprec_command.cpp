// smclab workprec: the work-precision diagram of every integrator on the paper scenario.
#include <boost/program_options.hpp>
#include <iostream>

#include "commands.hpp"
#include "exit_for.hpp"
#include "list_args.hpp"
#include "progress_printer.hpp"
#include "signals.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/exp/workprec.hpp"

namespace po = boost::program_options;

namespace smclab::cli {

int WorkPrecCommand(int argc, char** argv) {
  po::options_description opts("smclab workprec options");
  exp::WorkPrecSpec spec;
  std::string out = "results/workprec", cases = "smooth,events,tuned,tanh-eps1e-4,coulomb-eps1e-5",
              methods = "auto,bdf,adams,erk,dopri5,rosenbrock4,rk4",
              rtols = "1e-3,1e-4,1e-5,1e-6,1e-7,1e-8",
              steps = "1e-3,5e-4,2.5e-4,1.25e-4,6.25e-5,3.125e-5";
  opts.add_options()("help,h", "show this help")(
      "controller,c", po::value(&spec.controller)->default_value(spec.controller), "preset name")(
      "out,o", po::value(&out)->default_value(out), "output folder")(
      "cases", po::value(&cases)->default_value(cases),
      "comma list: smooth (tanh robust term and Coulomb) | events (exact signs, event-located)")(
      "methods", po::value(&methods)->default_value(methods), "comma list of solver.method values")(
      "rtols", po::value(&rtols)->default_value(rtols), "relative tolerances (atol = rtol/100)")(
      "steps", po::value(&steps)->default_value(steps), "rk4 fixed steps h [s]")(
      "ref-rtol",
      po::value(&spec.ref_rtol)
          ->default_value(spec.ref_rtol, core::FormatNumber("%g", spec.ref_rtol)),
      "reference: CVODE BDF at this rtol")("repeats",
                                           po::value(&spec.repeats)->default_value(spec.repeats),
                                           "timed runs per point (median)")(
      "set", po::value(&spec.sets)->composing(), "key=value for every run (e.g. sim.T=5)")(
      "no-plots", "skip workprec.png (no matplotlib needed)")("quiet,q",
                                                              "print nothing on success");
  po::variables_map vm;
  if (!ParseOptions("workprec", argc, argv, opts, &vm)) return kExitBadInput;
  if (vm.count("help")) {
    std::cout
        << "usage: smclab workprec [--out results/workprec] [--cases smooth,events,tuned,...] "
           "[--methods ...]\n\n"
        << opts << "\nwrites workprec.csv, workprec.md and workprec.png under --out.\n";
    return kExitOk;
  }
  const bool quiet = vm.count("quiet") != 0;
  try {
    spec.cases = SplitList("--cases", cases);
    spec.methods = SplitList("--methods", methods);
    spec.rtols = ParseDoubles("--rtols", rtols);
    spec.steps = ParseDoubles("--steps", steps);
    ProgressPrinter printer;
    if (!quiet) spec.progress = printer.Callback();
    spec.stop = InstallStopHandlers();
    exp::ValidateWorkPrecision(spec);  // every bad input is reported before anything is written
    core::OutputSet outputs = exp::WorkPrecisionOutputs(out);  // locked, declared
    const exp::WorkPrecResult r = exp::RunWorkPrecision(spec);
    exp::WriteWorkPrecision(spec, r, outputs, vm.count("no-plots") == 0);
    printer.Finish();
    if (!quiet) {
      std::cout << "\n"
                << exp::WorkPrecisionMarkdown(spec, r) << "wrote " << out
                << "/workprec.csv, workprec.md" << (vm.count("no-plots") ? "" : ", workprec.png")
                << "\n";
    }
  } catch (...) {
    return ExitForCurrentException("workprec");
  }
  return kExitOk;
}

}  // namespace smclab::cli
