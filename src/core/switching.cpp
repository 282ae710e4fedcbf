#include "smclab/core/switching.hpp"

#include <algorithm>
#include <cmath>

#include "smclab/core/error.hpp"

namespace smclab::core {

SwitchKind ParseSwitchKind(const std::string& key, const std::string& value) {
  return ParseName(kSwitchKindNames, key, value);
}

const char* ToString(SwitchKind kind) { return NameOf(kSwitchKindNames, kind); }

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
