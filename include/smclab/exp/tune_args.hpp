#pragma once

#include <string>
#include <vector>

#include "smclab/exp/pareto.hpp"
#include "smclab/exp/tuning.hpp"

namespace smclab::exp {

/// smclab tune's arguments, bound into the structs they configure (defaults taken from them).
enum class TuneAlgorithm { kGa, kNsga2 };
inline constexpr core::NameTable<TuneAlgorithm, 2> kTuneAlgorithmNames{
    {{TuneAlgorithm::kGa, "ga"}, {TuneAlgorithm::kNsga2, "nsga2"}}};

struct TuneArgs {
  TuneSpec spec;
  TuneRunOptions run;  ///< run.ga.threads resolved (0 = every core)
  TuneAlgorithm algorithm{TuneAlgorithm::kGa};
  /// --algorithm nsga2: population and generations (default 64 × 60), seed and threads as given.
  tune::Nsga2Options nsga2;
  bool plots{true};
  bool help{false};
  bool list_genes{false};
  bool quiet{false};
};

/// Parses smclab tune's arguments (after the word "tune"): a command line, or the one a gains
/// file records (reproduce --retune). Validates what needs no configuration (counts, names,
/// seed overlap); the configuration itself is checked by TuningProblem. Throws
/// std::invalid_argument with one line naming the option and what it allows.
TuneArgs ParseTuneArgs(const std::vector<std::string>& args);

/// The output checks of a tuning, before any work: --out given, not a folder, and none of the
/// files the tuning writes (gains, history, checkpoint, front) one of its inputs (config,
/// scenario files). Throws std::invalid_argument naming --out. (The command and the Python
/// module both call it.)
void CheckTuneOutput(const TuneArgs& args);

/// A NSGA-II run's options as the parsed arguments give them (population, generations, seed,
/// threads, --out, --no-plots, --resume); the caller adds the stop flag and the progress.
ParetoRunOptions ParetoOptionsFor(const TuneArgs& args, const std::string& command_line);

/// "smclab tune" and the arguments after it, as a gains file records the command.
std::string TuneCommandLine(const std::vector<std::string>& args);

/// The option table --help prints.
std::string TuneArgsHelp();

}  // namespace smclab::exp
