#include "smclab/core/switching.hpp"

#include <algorithm>
#include <cmath>

#include "smclab/core/error.hpp"

namespace smclab::core {

SwitchKind ParseSwitchKind(const std::string& key, const std::string& value) {
  if (value == "none") return SwitchKind::kNone;
  if (value == "sign") return SwitchKind::kSign;
  if (value == "sat") return SwitchKind::kSat;
  if (value == "tanh") return SwitchKind::kTanh;
  if (value == "sigmoid") return SwitchKind::kSigmoid;
  throw ConfigError(key, value, "must be one of none, sign, sat, tanh, sigmoid");
}

const char* ToString(SwitchKind kind) {
  switch (kind) {
    case SwitchKind::kNone:
      return "none";
    case SwitchKind::kSign:
      return "sign";
    case SwitchKind::kSat:
      return "sat";
    case SwitchKind::kTanh:
      return "tanh";
    case SwitchKind::kSigmoid:
      return "sigmoid";
  }
  return "?";
}

double Switch(SwitchKind kind, double x, double eps) {
  switch (kind) {
    case SwitchKind::kNone:
      return 0.0;
    case SwitchKind::kSign:
      return (x > 0.0) - (x < 0.0);
    case SwitchKind::kSat:
      return std::clamp(x / eps, -1.0, 1.0);
    case SwitchKind::kTanh:
      return std::tanh(x / eps);
    case SwitchKind::kSigmoid:
      return x / (std::abs(x) + eps);
  }
  return 0.0;
}

}  // namespace smclab::core
