#pragma once

#include <string>
#include <vector>

#include "smclab/exp/tuning.hpp"

namespace smclab::exp {

/// smclab tune's arguments, bound into the structs they configure (defaults taken from them).
struct TuneArgs {
  TuneSpec spec;
  TuneRunOptions run;  ///< run.ga.threads resolved (0 = every core)
  bool help{false};
  bool list_genes{false};
  bool quiet{false};
};

/// Parses smclab tune's arguments (after the word "tune"): a command line, or the one a gains
/// file records (reproduce --retune). Validates what needs no configuration (counts, names,
/// seed overlap); the configuration itself is checked by TuningProblem. Throws
/// std::invalid_argument with one line naming the option and what it allows.
TuneArgs ParseTuneArgs(const std::vector<std::string>& args);

/// The option table --help prints.
std::string TuneArgsHelp();

}  // namespace smclab::exp
