#pragma once

#include <boost/program_options.hpp>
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

}  // namespace smclab::cli
