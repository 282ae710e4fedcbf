#include "smclab/core/error.hpp"

#include <utility>

namespace smclab::core {

ConfigError::ConfigError(std::string key, std::string value, std::string allowed)
    : std::invalid_argument("key '" + key + "' = '" + value + "': " + allowed),
      key_(std::move(key)),
      value_(std::move(value)),
      allowed_(std::move(allowed)) {}

namespace {

/// `text` with every {name} replaced by spell(name).
std::string SpellFields(const std::string& text,
                        const std::function<std::string(const std::string&)>& spell) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t open = text.find('{', i);
    const std::size_t close = open == std::string::npos ? open : text.find('}', open);
    if (close == std::string::npos) {
      out += text.substr(i);
      break;
    }
    out += text.substr(i, open - i) + spell(text.substr(open + 1, close - open - 1));
    i = close + 1;
  }
  return out;
}

std::string Plain(const std::string& name) { return name; }

}  // namespace

std::string FieldError::Words(const std::function<std::string(const std::string&)>& spell,
                              const std::string& assign) const {
  const std::string allowed = SpellFields(allowed_, spell);
  if (field_.empty()) return allowed;
  // An empty value is a missing one: "--controller: is required ...".
  return spell(field_) + (value_.empty() ? "" : assign + "'" + value_ + "'") + ": " + allowed;
}

FieldError::FieldError(std::string field, std::string value, std::string allowed)
    : std::invalid_argument(field.empty()
                                ? SpellFields(allowed, Plain)
                                : field + " '" + value + "': " + SpellFields(allowed, Plain)),
      field_(std::move(field)),
      value_(std::move(value)),
      allowed_(std::move(allowed)) {}

}  // namespace smclab::core
