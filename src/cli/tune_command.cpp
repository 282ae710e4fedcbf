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
#include "list_args.hpp"
#include "progress_printer.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/exp/tuning.hpp"
#include "smclab/tune/cluster.hpp"

namespace po = boost::program_options;

namespace smclab::cli {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSigint(int) { g_stop.store(true); }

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

/// A default shown in --help as written ("0.1", not "0.10000000000000001").
std::string Short(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

std::vector<std::uint64_t> Seeds(std::uint64_t first, int n) {
  std::vector<std::uint64_t> s;
  for (int i = 0; i < n; ++i) s.push_back(first + static_cast<std::uint64_t>(i));
  return s;
}

}  // namespace

int TuneCommand(int argc, char** argv) {
  // Options bind straight into the structs they configure, their defaults taken from them.
  const tune::GaOptions ga_defaults;
  const exp::TuneSpec spec_defaults;
  const exp::TuneRunOptions run_defaults;
  tune::GaOptions ga = ga_defaults;
  exp::TuneSpec spec = spec_defaults;
  exp::TuneRunOptions run = run_defaults;
  po::options_description opts("smclab tune options");

  std::string refine = tune::ToString(run_defaults.refine);
  std::string selection = core::NameOf(tune::kSelectionNames, ga_defaults.selection);
  std::string crossover = core::NameOf(tune::kCrossoverNames, ga_defaults.crossover);
  std::string mutation = core::NameOf(tune::kMutationNames, ga_defaults.mutation);
  std::string profiles;
  int threads = 0, train = 1, holdout = 10;
  U64 seed{ga_defaults.seed}, train_first{1}, holdout_first{1001};
  opts.add_options()("help,h", "show this help")("controller,c", po::value(&spec.preset),
                                                 "preset name (smclab list)")(
      "config", po::value(&spec.config_files)->composing(), "INI file(s), merged in order")(
      "set", po::value(&spec.sets)->composing(), "key=value after the config files")(
      "out,o", po::value(&run.out), "gains INI to write; history and checkpoint go next to it")(
      "population", po::value(&ga.population)->default_value(ga_defaults.population),
      "GA population (>= 4)")(
      "generations", po::value(&ga.generations)->default_value(ga_defaults.generations),
      "GA generations (>= 1)")("stall", po::value(&ga.stall)->default_value(ga_defaults.stall),
                               "stop after this many generations without improvement (0 = off)")(
      "seed", po::value(&seed)->default_value(seed), "GA seed")(
      "threads", po::value(&threads)->default_value(0), "evaluation threads (0 = all cores)")(
      "selection", po::value(&selection)->default_value(selection),
      "tournament | threshold (the paper's)")(
      "crossover", po::value(&crossover)->default_value(crossover), "blend (BLX-0.5) | sbx")(
      "mutation", po::value(&mutation)->default_value(mutation), "gaussian | polynomial")(
      "mutation-prob",
      po::value(&ga.mutation_prob)
          ->default_value(ga_defaults.mutation_prob, Short(ga_defaults.mutation_prob)),
      "per-gene mutation probability")(
      "mutation-scale",
      po::value(&ga.mutation_scale)
          ->default_value(ga_defaults.mutation_scale, Short(ga_defaults.mutation_scale)),
      "Gaussian sigma in unit space")(
      "elitism", po::value(&ga.elitism)->default_value(ga_defaults.elitism),
      "best individuals kept unchanged")("refine", po::value(&refine)->default_value(refine),
                                         "bobyqa | sbplx | neldermead | cobyla | none")(
      "refine-evals", po::value(&run.refine_evals)->default_value(run_defaults.refine_evals),
      "NLopt evaluation budget")("bound", po::value(&spec.bounds)->composing(),
                                 "gene bounds name=lo:hi, e.g. Kv=1:400 or phi1=0.1:0.9")(
      "train-seeds", po::value(&train)->default_value(train),
      "training scenarios: noise seeds train-first ...")(
      "train-first", po::value(&train_first)->default_value(train_first),
      "first training noise seed")(
      "train-profiles", po::value(&profiles),
      "mass profiles each seed runs with, comma-separated (e.g. table,constant,sinusoid); "
      "default: the configured one")("holdout-seeds", po::value(&holdout)->default_value(holdout),
                                     "held-out scenarios scored after tuning")(
      "holdout-first", po::value(&holdout_first)->default_value(holdout_first),
      "first held-out noise seed")(
      "w-chatter", po::value(&spec.w_chatter)->default_value(spec_defaults.w_chatter),
      "cost weight on TV(tau1)+TV(tau2) per second")(
      "w-effort", po::value(&spec.w_effort)->default_value(spec_defaults.w_effort),
      "cost weight on the integral of tau'tau")(
      "penalty", po::value(&spec.penalty)->default_value(spec_defaults.penalty),
      "cost of a failed run (times 1 + unfinished share)")(
      "resume", "continue from the checkpoint next to --out")(
      "list-genes", "print the controller's genes and default bounds, then exit")(
      "quiet,q", "no progress lines");
  po::variables_map vm;
  if (!ParseOptions("tune", argc, argv, opts, &vm)) return kExitBadInput;
  if (vm.count("help")) {
    std::cout << "usage: smclab tune --controller NAME [--config F] [--set k=v] --population P "
                 "--generations G --seed S --threads N --refine METHOD --out FILE\n\n"
              << opts
              << "\ncost = mean over training scenarios of RMS1 + RMS2 + w_chatter*(TV1+TV2) + "
                 "w_effort*effort;\na failed run costs penalty*(1 + unfinished share of T). "
                 "Exit: 0 ok, 2 bad input, 130 interrupted\n(best so far written).\n";
    return kExitOk;
  }
  auto fail = [](const std::string& msg) {
    std::cerr << "smclab tune: error: " << msg << "\n";
    return kExitBadInput;
  };
  if (spec.preset.empty()) return fail("--controller is required (smclab list)");
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (threads < 0) return fail("--threads " + std::to_string(threads) + ": must be >= 0");
  if (run.refine_evals < 0) return fail("--refine-evals: must be >= 0");
  if (train < 1) return fail("--train-seeds " + std::to_string(train) + ": must be >= 1");
  if (holdout < 0) return fail("--holdout-seeds: must be >= 0");

  std::unique_ptr<exp::TuningProblem> problem;
  std::string fingerprint;
  const std::string& out = run.out;
  try {
    ga.seed = seed.value;
    ga.threads = threads;
    ga.selection = core::ParseName(tune::kSelectionNames, "--selection", selection);
    ga.crossover = core::ParseName(tune::kCrossoverNames, "--crossover", crossover);
    ga.mutation = core::ParseName(tune::kMutationNames, "--mutation", mutation);
    ga.Validate();
    run.refine = tune::ParseRefineMethod(refine);
    spec.train_seeds = Seeds(train_first.value, train);
    spec.holdout_seeds = Seeds(holdout_first.value, holdout);
    for (auto s : spec.holdout_seeds) {
      for (auto t : spec.train_seeds) {
        if (s == t) return fail("held-out seed " + std::to_string(s) + " is also a training seed");
      }
    }
    std::size_t start = 0;
    while (!profiles.empty()) {
      const auto comma = profiles.find(',', start);
      const std::string p =
          profiles.substr(start, comma == std::string::npos ? comma : comma - start);
      if (p.empty()) return fail("--train-profiles '" + profiles + "': an empty profile name");
      spec.profiles.push_back(p);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    problem = std::make_unique<exp::TuningProblem>(spec);
    if (vm.count("list-genes")) {
      for (const auto& g : problem->genes()) {
        std::printf("%-8s %-20s [%g, %g]%s\n", g.name.c_str(), g.key.c_str(), g.lo, g.hi,
                    g.log ? " log" : "");
      }
      return kExitOk;
    }
    if (out.empty()) return fail("--out is required (the gains INI to write)");
    if (std::filesystem::is_directory(out)) {
      return fail("--out '" + out + "': is a folder; give the gains file to write, e.g. " + out +
                  "/gains.ini");
    }
    fingerprint = problem->Fingerprint(ga);
    if (vm.count("resume")) exp::ReadCheckpoint(exp::CheckpointPathFor(out), fingerprint);
    const std::string dir = std::filesystem::path(out).parent_path().string();
    core::PrepareOutputDir(dir.empty() ? "." : dir);
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }

  std::signal(SIGINT, OnSigint);
  if (tune::Cluster::Get().distributed()) {
    const std::string msg =
        "smclab tune: stopped by the MPI launcher (a rank failed or the job was cancelled); " +
        exp::CheckpointPathFor(out) +
        " holds the last complete generation; rerun the same command with --resume (with or "
        "without mpirun) to finish\n";
    g_term_len = std::min(msg.size(), sizeof g_term_msg);
    std::memcpy(g_term_msg, msg.data(), g_term_len);
    std::signal(SIGTERM, OnSigterm);
  }
  run.ga = ga;
  run.resume = vm.count("resume") != 0;
  const bool quiet = vm.count("quiet") != 0;
  ProgressPrinter printer;
  if (!quiet && tune::Cluster::Get().root()) run.progress = printer.Callback();
  run.stop = &g_stop;
  run.command_line = "smclab tune";
  for (int i = 1; i < argc; ++i) run.command_line += std::string(" ") + argv[i];
  exp::TuneOutcome o;
  try {
    o = exp::RunTuning(*problem, run);
    printer.Finish();
    std::signal(SIGTERM, SIG_DFL);  // the files are written: nothing left to explain
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  } catch (const core::WriteError& e) {
    std::cerr << "smclab tune: error: " << e.what() << "\n";
    return kExitWriteFailed;
  } catch (const std::exception& e) {
    std::cerr << "smclab tune: error: " << e.what() << "\n";
    return kExitInternal;
  }
  if (o.state.generation < 0) {
    std::fprintf(stderr,
                 "smclab tune: interrupted before the first generation finished; "
                 "nothing written\n");
    return kExitInterrupted;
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
    if (!o.interrupted && !spec.holdout_seeds.empty()) {
      std::string why;
      for (const auto& [status, count] : o.holdout.failure_status) {
        why += (why.empty() ? " (" : ", ") + status + " " + std::to_string(count);
      }
      if (!why.empty()) why += ")";
      std::printf("  held-out (%zu seeds): %.6g +- %.3g, %d failed%s\n", spec.holdout_seeds.size(),
                  o.holdout.mean, o.holdout.stddev, o.holdout.failures, why.c_str());
    }
    std::printf("  wrote %s, %s (checkpoint %s), %.1f s\n", out.c_str(), o.history_path.c_str(),
                o.checkpoint_path.c_str(), o.wall_seconds);
  }
  return o.interrupted ? kExitInterrupted : kExitOk;
}

}  // namespace smclab::cli
