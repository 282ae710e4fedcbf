#pragma once
// smclab tune's command line: argv → exp::TuneRequest. The options are the request's fields
// (exp::TuneRequestFields(): names, help, kinds), so --help, the parser, the JSON record and
// Python's keywords cannot drift apart; the command adds --help, --list-genes and --quiet.

#include <string>
#include <vector>

#include "smclab/exp/tune.hpp"

namespace smclab::cli {

struct TuneArgs {
  exp::TuneRequest request;
  bool help{false};
  bool list_genes{false};
  bool quiet{false};
};

/// Parses the arguments after the word "tune". Throws std::invalid_argument with one line naming
/// the option and what it allows (an unknown option, a stray word, a value that does not parse);
/// what the values mean together is checked by exp::Tuning.
TuneArgs ParseTuneArgs(const std::vector<std::string>& args);

/// The option table --help prints.
std::string TuneArgsHelp();

/// A bad field of the request in the command's words ("--threads '-1': must be >= 0").
std::string TuneWords(const core::FieldError& e);

}  // namespace smclab::cli
