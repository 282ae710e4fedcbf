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

namespace smclab::cli {

/// Parses a command's options into *vm. On a Boost error (unknown option, bad value) prints the
/// one line "smclab COMMAND: error: ... (smclab COMMAND --help)" and returns false.
inline bool ParseOptions(const std::string& command, int argc, char** argv,
                         const boost::program_options::options_description& opts,
                         boost::program_options::variables_map* vm) {
  namespace po = boost::program_options;
  try {
    po::store(po::command_line_parser(argc, argv).options(opts).run(), *vm);
    po::notify(*vm);
  } catch (const po::error& e) {
    std::cerr << "smclab " << command << ": error: " << e.what() << " (smclab " << command
              << " --help)\n";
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

/// An unsigned 64-bit option value parsed strictly: Boost's lexical_cast accepts "-1" for an
/// unsigned type and wraps it to 2^64 − 1; this refuses a sign, a fraction and trailing text.
struct U64 {
  std::uint64_t value{0};
};
inline std::ostream& operator<<(std::ostream& os, const U64& u) { return os << u.value; }
inline void validate(boost::any& v, const std::vector<std::string>& values, U64*, int) {
  namespace po = boost::program_options;
  po::validators::check_first_occurrence(v);
  const std::string& s = po::validators::get_single_string(values);
  std::uint64_t x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
    std::string shown = s;  // '%' would start a substitution in Boost's message template
    for (char& c : shown) c = c == '%' ? '?' : c;
    throw po::error_with_option_name("the argument ('" + shown +
                                     "') for option '%canonical_option%' must be an unsigned "
                                     "integer (0 to 18446744073709551615)");
  }
  v = U64{x};
}

}  // namespace smclab::cli
