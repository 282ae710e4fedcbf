// smclab command-line interface: simulate, list. Exit codes: 0 success, 2 bad input (nothing
// written), 3 the run failed (outputs written and marked failed), 1 internal error.
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "list_args.hpp"
#include "progress_printer.hpp"
#include "signals.hpp"
#include "smclab/control/presets.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/output_set.hpp"
#include "smclab/core/version.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/tune/cluster.hpp"

namespace po = boost::program_options;
using namespace smclab;

namespace {

using smclab::cli::kExitBadInput;
using smclab::cli::kExitInternal;
using smclab::cli::kExitOk;
using smclab::cli::kExitRunFailed;
using smclab::cli::kExitWriteFailed;
using smclab::cli::ParseOptions;

const char* kUsage =
    "smclab - sliding-mode control workbench for robot manipulators\n"
    "\n"
    "usage: smclab <command> [options]\n"
    "\n"
    "commands:\n"
    "  simulate   run one closed-loop simulation, write timeseries.csv and metrics.json\n"
    "  tune       tune a controller's gains: genetic algorithm, then NLopt refinement\n"
    "  reproduce  the paper's Table 3 and Figures 3-9 side by side with ours, and a report\n"
    "  bench      the controller benchmark: presets and tuned gains over a scenario matrix\n"
    "  workprec   work-precision diagram of the integrators (CVODE and Boost.Odeint peers)\n"
    "  robot      describe an n-joint arm's model file (DH table or URDF): joints, M(q), g(q)\n"
    "  list       list the controller presets and their defaults\n"
    "\n"
    "  smclab <command> --help   options of a command\n"
    "  smclab --version          the version and the commit it was built from\n"
    "\n"
    "exit codes: 0 ok, 2 bad input (nothing written), 3 run failed (outputs marked failed),\n"
    "            4 an output could not be written (disk full; earlier outputs untouched),\n"
    "            130 interrupted (tune: best so far written), 1 internal error\n";

void PrintKeys(std::ostream& os) {
  os << "configuration keys (INI: [section] then name = value; --set section.name=value):\n";
  std::string section;
  for (const auto& spec : exp::AllParams().specs()) {
    const std::string sec = spec.key.substr(0, spec.key.find('.'));
    if (sec != section) {
      os << "\n  [" << sec << "]\n";
      section = sec;
    }
    os << "  " << spec.key << " = " << (spec.default_value.empty() ? "''" : spec.default_value)
       << "  [" << spec.unit << "]\n      " << spec.help << "\n";
  }
  os << "\npresets set controller.* defaults first; see smclab list.\n";
}

int Simulate(int argc, char** argv) {
  po::options_description opts("smclab simulate options");
  std::string controller, out;
  std::vector<std::string> configs, sets;
  opts.add_options()("help,h", "show this help and every configuration key")(
      "controller,c", po::value(&controller), "preset name (smclab list)")(
      "config", po::value(&configs)->composing(), "INI file; several merge in order, later wins")(
      "set", po::value(&sets)->composing(), "key=value, applied after every --config")(
      "out,o", po::value(&out), "output folder (created if missing)")("quiet,q",
                                                                      "print nothing on success");
  po::variables_map vm;
  if (!ParseOptions("simulate", argc, argv, opts, &vm)) return kExitBadInput;
  if (vm.count("help")) {
    std::cout << "usage: smclab simulate --controller NAME [--config FILE.ini ...] "
                 "[--set key=value ...] --out DIR\n\n"
              << opts << "\n";
    PrintKeys(std::cout);
    return kExitOk;
  }
  if (controller.empty()) {
    std::cerr << "smclab simulate: error: --controller is required (one of the presets in "
                 "smclab list)\n";
    return kExitBadInput;
  }
  if (out.empty()) {
    std::cerr << "smclab simulate: error: --out is required (an output folder)\n";
    return kExitBadInput;
  }
  core::Config config(exp::AllParams());
  exp::RunSetup setup;
  core::OutputSet outputs;  // created, locked, its files declared before the run
  try {
    config = exp::ResolveConfig(controller, configs, sets);
    setup = exp::BuildRun(config);
    outputs = exp::RunOutputs(out);
  } catch (const std::invalid_argument& e) {
    std::cerr << "smclab simulate: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  for (const std::string& w : setup.warnings)
    std::cerr << "smclab simulate: warning: " << w << "\n";
  // A long run (beyond a second of wall time) shows how far it got.
  smclab::cli::ProgressPrinter printer(/*quiet_for=*/1.0);
  if (!vm.count("quiet")) setup.sim.progress = printer.Callback();
  // SIGINT, SIGTERM, SIGHUP end the run at its next output point; what it reached is written,
  // marked incomplete (status "interrupted"), and the exit code says which signal.
  setup.sim.stop = smclab::cli::InstallStopHandlers();
  const auto t0 = std::chrono::steady_clock::now();
  const exp::RunResult result = exp::Execute(setup);
  printer.Finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  try {
    exp::WriteRunFiles(outputs, result, exp::MetricsJson(config, setup, result));
  } catch (const core::WriteError& e) {  // nothing renamed in; a folder we created is removed
    std::cerr << "smclab simulate: error: " << e.what() << "\n";
    return kExitWriteFailed;
  }
  const auto& sum = result.sim.summary;
  if (!vm.count("quiet") || !sum.ok) {
    std::printf("controller %s: %s (t_end = %.6g s, wall %.1f ms)\n",
                setup.controller->name().c_str(), sim::ToString(sum.status), sum.t_end, wall * 1e3);
    if (!sum.ok) std::printf("  reason: %s\n", sum.message.c_str());
    if (result.has_metrics) {
      const auto& m = result.metrics;
      // One value per joint: "link1 <v>  link2 <v> ...".
      const auto links = [&](const char* fmt, auto value) {
        std::string out;
        for (std::size_t j = 0; j < m.joint.size(); ++j) {
          out += (j > 0 ? "  link" : "link") + std::to_string(j + 1) + " " + value(m.joint[j], fmt);
        }
        return out;
      };
      const auto field = [](double metrics::JointMetrics::*f) {
        return [f](const metrics::JointMetrics& jm, const char* fmt) {
          return core::FormatNumber(fmt, jm.*f);
        };
      };
      const auto settle = [](const metrics::JointMetrics& jm, const char*) {
        return std::isnan(jm.settling_time) ? std::string("never")
                                            : core::FormatNumber("%.4g s", jm.settling_time);
      };
      using JM = metrics::JointMetrics;
      std::printf("  RMS e [rad]          %s   (paper's RMS, whole run)\n",
                  links("%.6g", field(&JM::rms)).c_str());
      std::printf("  RMS e, t >= %g s     %s\n", m.window_start,
                  links("%.6g", field(&JM::rms_window)).c_str());
      std::printf("  settling (|e|<%g)   %s\n", m.options.settle_tol, links("", settle).c_str());
      std::printf("  TV(tau)/s [N*m/s]    %s   (t >= %g s)\n",
                  links("%.6g", field(&JM::tv_per_s)).c_str(), m.window_start);
      std::printf("  HF ratio (> %g Hz)   %s\n", m.options.hf_cutoff,
                  links("%.4g", field(&JM::hf_ratio)).c_str());
      std::printf("  peak |tau| [N*m]     %s;  effort %.6g N^2 m^2 s\n",
                  links("%.6g", field(&JM::peak_tau)).c_str(), m.effort);
    }
    const auto& st = sum.stats;
    std::printf(
        "  solver %s/%s: %ld steps, %ld RHS (+%ld Jacobian DQ), %ld Jacobians, %ld "
        "error-test and %ld Newton failures, %ld events, %ld restarts\n",
        sim::ToString(setup.sim.solver.method), sim::ToString(setup.sim.mode), st.steps,
        st.rhs_evals, st.jac_rhs_evals, st.jac_evals, st.err_test_fails, st.nonlin_conv_fails,
        st.events, st.restarts);
    std::printf("  wrote %s/timeseries.csv, %s/metrics.json\n", out.c_str(), out.c_str());
  }
  if (sum.status == sim::RunStatus::kInterrupted) {
    std::fprintf(stderr,
                 "smclab simulate: %s: stopped at t = %.6g s of %.6g; %s/timeseries.csv holds "
                 "the run so far, metrics.json says \"complete\": false\n",
                 smclab::cli::StopSignalName(), sum.t_end, setup.sim.t_final, out.c_str());
    return smclab::cli::InterruptedExitCode();
  }
  return sum.ok ? kExitOk : kExitRunFailed;
}

int List(int argc, char** argv) {
  if (argc > 1) {
    const std::string a = argv[1];
    if (a == "--help" || a == "-h") {
      std::cout << "usage: smclab list\n  the controller presets and the controller.* values "
                   "each sets\n";
      return kExitOk;
    }
    std::cerr << "smclab list: error: unexpected argument '" << a << "' (takes none)\n";
    return kExitBadInput;
  }
  for (const auto& p : control::Presets()) {
    std::cout << p.name << "\n  " << p.description << "\n";
    for (const auto& [k, v] : p.values) std::cout << "    " << k << " = " << v << "\n";
  }
  std::cout << "\nevery other key keeps its default (smclab simulate --help)\n";
  return kExitOk;
}

}  // namespace

namespace {

int Dispatch(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return kExitBadInput;
  }
  // Boost 1.74's option parser builds its error messages by substituting placeholders such as
  // %canonical_option% and loops forever when the user's text holds one (found by fuzzing;
  // `smclab simulate --%canonical_option%` hung). No smclab argument needs a '%'.
  for (int i = 1; i < argc; ++i) {
    if (std::strchr(argv[i], '%') != nullptr) {
      std::cerr << "smclab: error: argument '" << argv[i]
                << "': '%' is not allowed in smclab arguments\n";
      return kExitBadInput;
    }
  }
  const std::string cmd = argv[1];
  if (cmd == "--version" || cmd == "-V") {
    std::cout << smclab::core::VersionLine() << "\n";
    return kExitOk;
  }
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kUsage << "\nbuilt with " << smclab::tune::Cluster::Describe() << "\n";
    return kExitOk;
  }
  if (smclab::tune::Cluster::Get().distributed() && cmd != "tune" && cmd != "bench") {
    std::cerr << "smclab: error: '" << cmd
              << "' runs in one process; only tune and bench run across MPI ranks\n";
    return kExitBadInput;
  }
  if (cmd == "simulate") return Simulate(argc - 1, argv + 1);
  if (cmd == "list") return List(argc - 1, argv + 1);
  if (cmd == "tune") return smclab::cli::TuneCommand(argc - 1, argv + 1);
  if (cmd == "reproduce") return smclab::cli::ReproduceCommand(argc - 1, argv + 1);
  if (cmd == "bench") return smclab::cli::BenchCommand(argc - 1, argv + 1);
  if (cmd == "workprec") return smclab::cli::WorkPrecCommand(argc - 1, argv + 1);
  if (cmd == "robot") return smclab::cli::RobotCommand(argc - 1, argv + 1);
  std::cerr
      << "smclab: error: unknown command '" << cmd
      << "' (one of simulate, tune, reproduce, bench, workprec, robot, list; smclab --help)\n";
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    smclab::tune::Cluster::Init(&argc, &argv);
  } catch (const std::exception& e) {
    std::cerr << "smclab: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  // Under MPI every rank runs the command; rank 0 alone prints and writes.
  if (!smclab::tune::Cluster::Get().root()) {
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) {
      return kExitInternal;
    }
  }
  int code = kExitInternal;
  try {
    // One way in, one way out: this run's inputs and outputs are checked against each other.
    const smclab::core::RunFilesScope files;
    code = Dispatch(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "smclab: internal error: " << e.what() << "\n";
    code = kExitInternal;
  }
  std::fflush(stdout);
  smclab::tune::Cluster::Finalize();
  return code;
}
