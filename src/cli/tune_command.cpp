// smclab tune: the paper's genetic algorithm over a controller's genes, NLopt refinement of its
// best, then a held-out score; or NSGA-II's front. argv becomes an exp::TuneRequest
// (tune_args.cpp) and exp::Tuning does the work; this file prints and maps outcomes to exit
// codes.

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "commands.hpp"
#include "exit_for.hpp"
#include "progress_printer.hpp"
#include "signals.hpp"
#include "smclab/exp/tune.hpp"
#include "smclab/tune/cluster.hpp"
#include "tune_args.hpp"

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

void ExplainLauncherStops(const exp::Tuning& tuning) {
  const std::string msg =
      "smclab tune: stopped by the MPI launcher (a rank failed or the job was cancelled); " +
      tuning.paths().checkpoint +
      " holds the last complete generation; rerun the same command with --resume (with or "
      "without mpirun) to finish\n";
  g_term_len = std::min(msg.size(), sizeof g_term_msg);
  std::memcpy(g_term_msg, msg.data(), g_term_len);
  std::signal(SIGTERM, OnSigterm);
}

int PrintHelp() {
  std::cout << "usage: smclab tune --controller NAME [--config F] [--set k=v] --population P "
               "--generations G --seed S --threads N --refine METHOD --out FILE\n\n"
            << TuneArgsHelp()
            << "\ncost = mean over training scenarios of RMS1 + RMS2 + w_chatter*(TV1+TV2) + "
               "w_effort*effort;\na failed run costs penalty*(1 + unfinished share of T). "
               "Exit: 0 ok, 2 bad input, 3 the gains fail the held-out verdict (written,\n"
               "marked) or nsga2 found no feasible candidate, 128 + signal when stopped by\n"
               "SIGINT/SIGHUP/SIGTERM (130/129/143; best so far written).\n";
  return kExitOk;
}

int ListGenes(const exp::TuneRequest& request) {
  const exp::TuningProblem problem(exp::PlanTune(request).spec);
  for (const auto& g : problem.genes()) {
    std::printf("%-8s %-20s [%g, %g]%s\n", g.name.c_str(), g.key.c_str(), g.lo, g.hi,
                g.log ? " log" : "");
  }
  return kExitOk;
}

/// The held-out verdict: on stdout (stderr too when it fails, so that a quiet run says why it
/// exits 3); its exit code.
int ReportVerdict(const exp::TuneReport& o, bool quiet) {
  if (o.verdict.outcome == exp::TuneVerdict::Outcome::kNone) return kExitOk;
  if (!quiet) std::printf("  verdict: %s\n", o.verdict.Line().c_str());
  if (!o.verdict.failing()) return kExitOk;
  std::fprintf(stderr,
               "smclab tune: the gains do not hold on held-out scenarios (%s); they are written, "
               "marked as failing, in %s\n",
               o.verdict.reason.c_str(), o.paths.gains.c_str());
  return kExitRunFailed;
}

/// The GA's outcome on stdout; its exit code.
int ReportGa(const exp::Tuning& tuning, const exp::TuneReport& o, bool quiet) {
  if (quiet && !o.interrupted) return ReportVerdict(o, quiet);
  std::printf("%s: GA best %.6g after %d generations, %s -> %.6g (%ld evaluations)\n",
              o.interrupted ? "interrupted" : "tuned", o.state.best_cost, o.state.generation + 1,
              tune::ToString(tuning.plan().refine), o.refine.cost, o.refine.evaluations);
  long failed = 0, unranked = 0;
  for (const auto& g : o.state.history) {
    failed += g.failures;
    unranked += g.unranked;
  }
  std::printf(
      "  failed candidates (penalised, not fatal): %ld of the GA's %ld evaluations (among the "
      "ranked; %ld shaped nothing and are unranked)\n",
      failed, o.state.evaluations, unranked);
  const std::size_t held_out = tuning.problem().spec().HeldOut().size();
  if (!o.interrupted && held_out > 0) {
    std::string why;
    for (const auto& [status, count] : o.holdout.failure_status) {
      why += (why.empty() ? " (" : ", ") + status + " " + std::to_string(count);
    }
    if (!why.empty()) why += ")";
    std::printf("  held-out (%zu scenarios): %.6g +- %.3g, worst %.6g, %d failed%s\n", held_out,
                o.holdout.mean, o.holdout.stddev, o.holdout.worst, o.holdout.failures, why.c_str());
  }
  for (const std::string& line : o.comments) {
    if (line.rfind("on a bound: ", 0) == 0) std::printf("  %s\n", line.c_str());
  }
  std::printf("  wrote %s, %s (checkpoint %s), %.1f s\n", o.paths.gains.c_str(),
              o.paths.history.c_str(), o.paths.checkpoint.c_str(), o.wall_seconds);
  return ReportVerdict(o, quiet);
}

/// NSGA-II's outcome; its exit code (3 when nothing was feasible).
int ReportFront(const exp::TuneReport& o, bool quiet) {
  if (o.front.front.empty()) {
    std::fprintf(stderr,
                 "smclab tune: no feasible candidate in %ld evaluations over %d generations: "
                 "every one failed a run or a --constraint (smallest violation %.3g, as a "
                 "fraction of its bound); no gains written (loosen the constraints, or --resume "
                 "with more --generations)\n",
                 o.front.evaluations_count, o.front.generations_run, o.least_violation);
    return kExitRunFailed;
  }
  if (quiet && !o.interrupted) return ReportVerdict(o, quiet);
  std::printf(
      "%s: NSGA-II front of %zu members after %d generations (%ld evaluations), "
      "hypervolume %.6g\n",
      o.interrupted ? "interrupted" : "tuned", o.front.front.size(), o.front.generations_run,
      o.front.evaluations_count, o.hypervolume.empty() ? 0.0 : o.hypervolume.back());
  std::printf("  wrote %s (the knee, member %d), %s, %s/, %s, %.1f s\n", o.paths.gains.c_str(),
              o.knee, o.paths.front_csv.c_str(), o.paths.members_dir.c_str(),
              o.paths.history.c_str(), o.wall_seconds);
  return ReportVerdict(o, quiet);
}

}  // namespace

int TuneCommand(int argc, char** argv) {
  auto fail = [](const std::string& msg) {
    std::cerr << "smclab tune: error: " << msg << "\n";
    return kExitBadInput;
  };
  TuneArgs args;
  std::unique_ptr<exp::Tuning> tuning;
  try {
    args = ParseTuneArgs(std::vector<std::string>(argv + 1, argv + argc));
    if (args.help) return PrintHelp();
    if (args.list_genes) return ListGenes(args.request);
    tuning = std::make_unique<exp::Tuning>(args.request);
  } catch (const core::FieldError& e) {
    return fail(TuneWords(e));
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }
  const bool root = tune::Cluster::Get().root();
  if (root) {
    for (const std::string& w : tuning->warnings()) {
      std::fprintf(stderr, "smclab tune: warning: %s\n", w.c_str());
    }
  }
  InstallStopHandlers();  // SIGINT, SIGTERM, SIGHUP: stop after the generation in flight
  // Under mpirun a SIGTERM means the launcher is ending the job (a rank died): say what is on
  // disk and go.
  if (tune::Cluster::Get().distributed()) ExplainLauncherStops(*tuning);
  ProgressPrinter printer;
  exp::TuneHooks hooks;
  if (!args.quiet && root) hooks.progress = printer.Callback();
  hooks.stop = &g_stop_requested;
  exp::TuneReport o;
  try {
    o = tuning->Run(hooks);
    printer.Finish();
    if (tune::Cluster::Get().distributed()) std::signal(SIGTERM, SIG_DFL);  // files are written
  } catch (...) {
    return ExitForCurrentException("tune");
  }
  const bool started = o.algorithm == exp::TuneAlgorithm::kGa ? o.state.generation >= 0
                                                              : o.front.generations_run > 0;
  if (!started) {
    std::fprintf(stderr,
                 "smclab tune: interrupted before the first generation finished; "
                 "nothing written\n");
    return InterruptedExitCode();
  }
  if (!root) {
    return o.interrupted ? InterruptedExitCode()
           : o.algorithm == exp::TuneAlgorithm::kNsga2 && o.front.front.empty() ? kExitRunFailed
                                                                                : kExitOk;
  }
  const int code = o.algorithm == exp::TuneAlgorithm::kGa ? ReportGa(*tuning, o, args.quiet)
                                                          : ReportFront(o, args.quiet);
  return o.interrupted ? InterruptedExitCode() : code;
}

}  // namespace smclab::cli
