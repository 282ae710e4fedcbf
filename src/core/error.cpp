#include "smclab/core/error.hpp"

#include <utility>

namespace smclab::core {

ConfigError::ConfigError(std::string key, std::string value, std::string allowed)
    : std::invalid_argument("key '" + key + "' = '" + value + "': " + allowed),
      key_(std::move(key)),
      value_(std::move(value)),
      allowed_(std::move(allowed)) {}

FieldError::FieldError(std::string field, std::string value, std::string allowed)
    : std::invalid_argument(field + " '" + value + "': " + allowed),
      field_(std::move(field)),
      value_(std::move(value)),
      allowed_(std::move(allowed)) {}

}  // namespace smclab::core
