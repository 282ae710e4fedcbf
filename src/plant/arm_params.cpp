#include "smclab/plant/arm_params.hpp"

#include <cmath>
#include <string>

#include "smclab/core/error.hpp"

namespace smclab::plant {

namespace {
void RequirePositive(const char* key, double x) {
  if (!(x > 0.0) || !std::isfinite(x)) {
    throw core::ConfigError(key, std::to_string(x), "must be a finite number > 0");
  }
}
void RequireNonNegative(const char* key, double x) {
  if (!(x >= 0.0) || !std::isfinite(x)) {
    throw core::ConfigError(key, std::to_string(x), "must be a finite number >= 0");
  }
}
}  // namespace

void ArmParams::Validate() const {
  RequirePositive("plant.a1", a1);
  RequirePositive("plant.a2", a2);
  RequireNonNegative("plant.g", g);
  RequireNonNegative("plant.Fv", Fv);
  RequireNonNegative("plant.Fc", Fc);
}

}  // namespace smclab::plant
