#pragma once

#include <boost/program_options.hpp>
#include <charconv>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "smclab/core/suggest.hpp"

namespace smclab::cli {

/// " (did you mean '--seeds'?)" for an unknown option close to one of `opts`' long names.
inline std::string OptionSuggestion(const boost::program_options::error& e,
                                    const boost::program_options::options_description& opts) {
  const auto* unknown = dynamic_cast<const boost::program_options::unknown_option*>(&e);
  if (unknown == nullptr) return "";
  std::string typed = unknown->get_option_name();
  while (!typed.empty() && typed.front() == '-') typed.erase(0, 1);
  std::vector<std::string> names;
  for (const auto& o : opts.options()) names.push_back(o->long_name());
  const std::string pick = core::Closest(typed, names);
  return pick.empty() ? "" : " (did you mean '--" + pick + "'?)";
}

/// An unsigned 64-bit option value parsed strictly: Boost's lexical_cast accepts "-1" for an
/// unsigned type and wraps it to 2^64 − 1; this refuses a sign, a fraction and trailing text.
struct U64 {
  std::uint64_t value{0};
};
inline std::ostream& operator<<(std::ostream& os, const U64& u) { return os << u.value; }
/// Boost.Program_options' hook for U64 (found by argument-dependent lookup).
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
