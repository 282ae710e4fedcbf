// smclab tune: the paper's genetic algorithm over a controller's genes, NLopt refinement of its
// best, then a held-out score. Writes FILE (INI gains), FILE's .history.json and
// .checkpoint.json next to it, each atomically (exp::RunTuning does the work).

#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "exit_for.hpp"
#include "list_args.hpp"
#include "progress_printer.hpp"
#include "signals.hpp"
#include "smclab/control/controller_spec.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/exp/tune_args.hpp"
#include "smclab/exp/tuning.hpp"
#include "smclab/tune/cluster.hpp"

namespace po = boost::program_options;

namespace smclab::cli {

namespace {

// Under MPI, when a rank dies the launcher stops the others (SIGTERM). Rank 0 then says what is
// on disk before it goes; only async-signal-safe calls here, the text is prepared beforehand.
char g_term_msg[1024];
std::size_t g_term_len = 0;
extern "C" void OnSigterm(int) {
  if (g_term_len > 0) {
    const ssize_t ignored = ::write(STDERR_FILENO, g_term_msg, g_term_len);
    (void)ignored;
  }
  ::_exit(143);
}

/// --algorithm nsga2: the Pareto front, its knee as the gains file; across MPI ranks when
/// started by mpirun (rank 0 writes and prints).
int ParetoCommand(const exp::TuneArgs& args, const exp::TuningProblem& problem, int argc,
                  char** argv) {
  exp::ParetoRunOptions opt =
      exp::ParetoOptionsFor(args, exp::TuneCommandLine({argv + 1, argv + argc}));
  opt.stop = &g_stop_requested;
  const bool root = tune::Cluster::Get().root();
  ProgressPrinter printer;
  if (!args.quiet && root) opt.progress = printer.Callback();
  exp::ParetoOutcome o;
  try {
    o = exp::RunParetoTuning(problem, opt);
  } catch (...) {  // e.g. a foreign or corrupt checkpoint: bad input, before any work
    return ExitForCurrentException("tune");
  }
  printer.Finish();
  if (!root) {
    return o.result.generations_run == 0 || o.interrupted ? InterruptedExitCode()
           : o.result.front.empty()                       ? kExitRunFailed
                                                          : kExitOk;
  }
  if (o.result.generations_run == 0) {
    std::fprintf(stderr,
                 "smclab tune: interrupted before the first generation finished; "
                 "nothing written\n");
    return InterruptedExitCode();
  }
  if (o.result.front.empty()) {
    std::fprintf(stderr,
                 "smclab tune: no feasible candidate in %ld evaluations over %d generations: "
                 "every one failed a run or a --constraint (smallest violation %.3g, as a "
                 "fraction of its bound); no gains written (loosen the constraints, or --resume "
                 "with more --generations)\n",
                 o.result.evaluations_count, o.result.generations_run, o.least_violation);
    return o.interrupted ? InterruptedExitCode() : kExitRunFailed;
  }
  if (!args.quiet || o.interrupted) {
    std::printf(
        "%s: NSGA-II front of %zu members after %d generations (%ld evaluations), "
        "hypervolume %.6g\n",
        o.interrupted ? "interrupted" : "tuned", o.result.front.size(), o.result.generations_run,
        o.result.evaluations_count, o.hypervolume.empty() ? 0.0 : o.hypervolume.back());
    std::printf("  wrote %s (the knee, member %d), %s, %s/, %s, %.1f s\n", opt.out.c_str(), o.knee,
                o.csv_path.c_str(), o.members_dir.c_str(), o.history_path.c_str(), o.wall_seconds);
  }
  return o.interrupted ? InterruptedExitCode() : kExitOk;
}

}  // namespace

int TuneCommand(int argc, char** argv) {
  auto fail = [](const std::string& msg) {
    std::cerr << "smclab tune: error: " << msg << "\n";
    return kExitBadInput;
  };
  exp::TuneArgs args;
  try {
    args = exp::ParseTuneArgs(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }
  if (args.help) {
    std::cout << "usage: smclab tune --controller NAME [--config F] [--set k=v] --population P "
                 "--generations G --seed S --threads N --refine METHOD --out FILE\n\n"
              << exp::TuneArgsHelp()
              << "\ncost = mean over training scenarios of RMS1 + RMS2 + w_chatter*(TV1+TV2) + "
                 "w_effort*effort;\na failed run costs penalty*(1 + unfinished share of T). "
                 "Exit: 0 ok, 2 bad input, 3 nsga2 found no feasible candidate, 128 + signal when\n"
                 "stopped by SIGINT/SIGHUP/SIGTERM (130/129/143; best so far written).\n";
    return kExitOk;
  }
  const exp::TuneSpec& spec = args.spec;
  exp::TuneRunOptions& run = args.run;
  const std::string& out = run.out;
  std::unique_ptr<exp::TuningProblem> problem;
  std::string fingerprint;
  try {
    problem = std::make_unique<exp::TuningProblem>(spec);
    if (args.list_genes) {
      for (const auto& g : problem->genes()) {
        std::printf("%-8s %-20s [%g, %g]%s\n", g.name.c_str(), g.key.c_str(), g.lo, g.hi,
                    g.log ? " log" : "");
      }
      return kExitOk;
    }
    exp::CheckTuneOutput(args);
    if (tune::Cluster::Get().root()) {
      for (const std::string& w : control::UnusedControllerKeys(
               problem->base(), control::ControllerSpecFromConfig(problem->base()))) {
        std::fprintf(stderr, "smclab tune: warning: %s\n", w.c_str());
      }
    }
    fingerprint = problem->Fingerprint(run.ga);
    if (run.resume && args.algorithm == exp::TuneAlgorithm::kGa) {
      exp::ReadCheckpoint(exp::CheckpointPathFor(out), fingerprint,
                          {problem->genes().size(), run.ga.population, run.ga.generations});
    }
    const std::string dir = std::filesystem::path(out).parent_path().string();
    core::PrepareOutputDir(dir.empty() ? "." : dir);
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }

  InstallStopHandlers();  // SIGINT, SIGTERM, SIGHUP: stop after the generation in flight
  if (tune::Cluster::Get().distributed()) {
    // Under mpirun a SIGTERM means the launcher is ending the job (a rank died): say what is
    // on disk and go.
    const std::string msg =
        "smclab tune: stopped by the MPI launcher (a rank failed or the job was cancelled); " +
        exp::CheckpointPathFor(out) +
        " holds the last complete generation; rerun the same command with --resume (with or "
        "without mpirun) to finish\n";
    g_term_len = std::min(msg.size(), sizeof g_term_msg);
    std::memcpy(g_term_msg, msg.data(), g_term_len);
    std::signal(SIGTERM, OnSigterm);
  }
  if (args.algorithm == exp::TuneAlgorithm::kNsga2)
    return ParetoCommand(args, *problem, argc, argv);
  const bool quiet = args.quiet;
  ProgressPrinter printer;
  if (!quiet && tune::Cluster::Get().root()) run.progress = printer.Callback();
  run.stop = &g_stop_requested;
  run.command_line = exp::TuneCommandLine({argv + 1, argv + argc});
  exp::TuneOutcome o;
  try {
    o = exp::RunTuning(*problem, run);
    printer.Finish();
    if (tune::Cluster::Get().distributed()) {
      std::signal(SIGTERM, SIG_DFL);  // the files are written: nothing left to explain
    }
  } catch (...) {
    return ExitForCurrentException("tune");
  }
  if (o.state.generation < 0) {
    std::fprintf(stderr,
                 "smclab tune: interrupted before the first generation finished; "
                 "nothing written\n");
    return InterruptedExitCode();
  }
  printer.Finish();
  if (!quiet || o.interrupted) {
    std::printf("%s: GA best %.6g after %d generations, %s -> %.6g (%ld evaluations)\n",
                o.interrupted ? "interrupted" : "tuned", o.state.best_cost, o.state.generation + 1,
                tune::ToString(run.refine), o.refine.cost, o.refine.evaluations);
    long failed = 0;
    for (const auto& g : o.state.history) failed += g.failures;
    std::printf("  failed candidates (penalised, not fatal): %ld of the GA's %ld evaluations\n",
                failed, o.state.evaluations);
    if (!o.interrupted && !spec.HeldOut().empty()) {
      std::string why;
      for (const auto& [status, count] : o.holdout.failure_status) {
        why += (why.empty() ? " (" : ", ") + status + " " + std::to_string(count);
      }
      if (!why.empty()) why += ")";
      std::printf("  held-out (%zu scenarios): %.6g +- %.3g, worst %.6g, %d failed%s\n",
                  spec.HeldOut().size(), o.holdout.mean, o.holdout.stddev, o.holdout.worst,
                  o.holdout.failures, why.c_str());
    }
    std::printf("  wrote %s, %s (checkpoint %s), %.1f s\n", out.c_str(), o.history_path.c_str(),
                o.checkpoint_path.c_str(), o.wall_seconds);
  }
  return o.interrupted ? InterruptedExitCode() : kExitOk;
}

}  // namespace smclab::cli
