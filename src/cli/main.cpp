// smclab command-line interface: the dispatch to each command, and list. Exit codes: 0 success, 2
// bad input (nothing written), 3 the run failed (outputs written and marked failed), 1 internal
// error.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "progress_printer.hpp"
#include "signals.hpp"
#include "smclab/control/presets.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/output_set.hpp"
#include "smclab/core/version.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/tune/cluster.hpp"

using namespace smclab;

namespace {

using smclab::cli::kExitBadInput;
using smclab::cli::kExitInternal;
using smclab::cli::kExitOk;
using smclab::cli::kExitRunFailed;
using smclab::cli::kExitWriteFailed;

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
    "  animate    draw a run as the arm moving: a self-contained page (three.js), a GIF or MP4\n"
    "  list       list the controller presets and their defaults\n"
    "\n"
    "  smclab <command> --help   options of a command\n"
    "  smclab --version          the version and the commit it was built from\n"
    "\n"
    "exit codes: 0 ok, 2 bad input (nothing written), 3 run failed (outputs marked failed),\n"
    "            4 an output could not be written (disk full; earlier outputs untouched),\n"
    "            130 interrupted (tune: best so far written), 1 internal error\n";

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
  if (cmd == "simulate") return smclab::cli::SimulateCommand(argc - 1, argv + 1);
  if (cmd == "list") return List(argc - 1, argv + 1);
  if (cmd == "tune") return smclab::cli::TuneCommand(argc - 1, argv + 1);
  if (cmd == "reproduce") return smclab::cli::ReproduceCommand(argc - 1, argv + 1);
  if (cmd == "bench") return smclab::cli::BenchCommand(argc - 1, argv + 1);
  if (cmd == "workprec") return smclab::cli::WorkPrecCommand(argc - 1, argv + 1);
  if (cmd == "robot") return smclab::cli::RobotCommand(argc - 1, argv + 1);
  if (cmd == "animate") return smclab::cli::AnimateCommand(argc - 1, argv + 1);
  std::cerr << "smclab: error: unknown command '" << cmd
            << "' (one of simulate, tune, reproduce, bench, workprec, robot, animate, list; smclab "
               "--help)\n";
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
