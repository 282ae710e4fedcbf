#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace smclab::core {

/// JSON text of `j` (indent < 0: compact). Paths and values that users give may hold bytes that
/// are not UTF-8 (Linux paths are bytes); JSON must be UTF-8, and nlohmann's default is to throw
/// — after the run, which then failed with an internal error. Such bytes are written as U+FFFD
/// instead: the record stays readable, and the run's result is not lost over a file name.
template <typename Json>
std::string JsonText(const Json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace smclab::core
