#pragma once

#include <boost/program_options.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <ostream>
#include <string>
#include <vector>

#include "smclab/core/error.hpp"
#include "program_options.hpp"

namespace smclab::cli {

/// Parses a command's options into *vm. On a Boost error (unknown option, bad value) prints the
/// one line "smclab COMMAND: error: ... (smclab COMMAND --help)" and returns false.
inline bool ParseOptions(const std::string& command, int argc, char** argv,
                         const boost::program_options::options_description& opts,
                         boost::program_options::variables_map* vm) {
  namespace po = boost::program_options;
  try {
    // No positional arguments: a stray word (a typo, a value without its option) is bad input,
    // not silently ignored. It is collected under a hidden name to be named in the message.
    po::options_description all;
    all.add(opts).add_options()("smclab-stray-argument", po::value<std::vector<std::string>>());
    po::positional_options_description stray;
    stray.add("smclab-stray-argument", -1);
    po::store(po::command_line_parser(argc, argv).options(all).positional(stray).run(), *vm);
    if (vm->count("smclab-stray-argument")) {
      std::cerr << "smclab " << command << ": error: unexpected argument '"
                << (*vm)["smclab-stray-argument"].as<std::vector<std::string>>().front()
                << "' (options start with --; smclab " << command << " --help)\n";
      return false;
    }
    po::notify(*vm);
  } catch (const po::error& e) {
    std::cerr << "smclab " << command << ": error: " << e.what() << OptionSuggestion(e, opts)
              << " (smclab " << command << " --help)\n";
    return false;
  }
  return true;
}

/// "a,b,c" -> {a, b, c}. Throws ConfigError(option, value, ...) on an empty item or list.
inline std::vector<std::string> SplitList(const std::string& option, const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    if (item.empty()) {
      throw core::ConfigError(option, text, "must be a comma-separated list with no empty item");
    }
    out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

/// "1e-3,1e-4" -> {1e-3, 1e-4}; every item a finite number, else ConfigError naming it.
inline std::vector<double> ParseDoubles(const std::string& option, const std::string& text) {
  std::vector<double> out;
  for (const std::string& item : SplitList(option, text)) {
    double x = 0.0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), x);
    if (ec != std::errc() || end != item.data() + item.size() || !std::isfinite(x)) {
      throw core::ConfigError(option, item, "must be a finite number");
    }
    out.push_back(x);
  }
  return out;
}



}  // namespace smclab::cli
