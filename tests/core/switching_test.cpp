#include "smclab/core/switching.hpp"

#include <gtest/gtest.h>

#include "smclab/core/error.hpp"

namespace smclab::core {
namespace {

TEST(Switching, SmoothSwitchesApproachSignAsEpsShrinks) {
  for (SwitchKind k : {SwitchKind::kSat, SwitchKind::kTanh, SwitchKind::kSigmoid}) {
    for (double x : {-0.3, -1e-2, 1e-2, 0.3}) {
      const double sg = x > 0 ? 1.0 : -1.0;
      double prev = 2.0;
      for (double eps : {1e-1, 1e-2, 1e-3, 1e-4}) {
        const double err = std::abs(Switch(k, x, eps) - sg);
        EXPECT_LE(err, prev) << ToString(k) << " x=" << x << " eps=" << eps;
        prev = err;
      }
      EXPECT_LT(prev, 1e-2) << ToString(k);
    }
    EXPECT_EQ(Switch(k, 0.0, 0.1), 0.0);
    EXPECT_LE(std::abs(Switch(k, 100.0, 0.1)), 1.0);
  }
  EXPECT_EQ(Switch(SwitchKind::kSign, -2.0, 1.0), -1.0);
  EXPECT_EQ(Switch(SwitchKind::kSign, 0.0, 1.0), 0.0);
  EXPECT_EQ(Switch(SwitchKind::kNone, 5.0, 1.0), 0.0);
}

TEST(Switching, ParseRejectsUnknown) {
  EXPECT_EQ(ParseSwitchKind("k", "tanh"), SwitchKind::kTanh);
  EXPECT_THROW(ParseSwitchKind("k", "signum"), ConfigError);
}

}  // namespace
}  // namespace smclab::core
