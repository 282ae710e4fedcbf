#include "smclab/plant/disturbance.hpp"

#include <gtest/gtest.h>

#include "smclab/core/error.hpp"

namespace smclab::plant {
namespace {

TEST(Disturbance, BoundedAndRoughlyUniform) {
  DisturbanceParams p;
  p.bound = 1.0;
  p.seed = 7;
  const Disturbance d(p);
  double mean = 0.0, maxabs = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const Vec2 s = d.Sample(k);
    maxabs = std::max(maxabs, s.cwiseAbs().maxCoeff());
    mean += s.sum() / 2.0;
  }
  mean /= n;
  EXPECT_LE(maxabs, 1.0);
  EXPECT_GT(maxabs, 0.99);       // fills the band
  EXPECT_NEAR(mean, 0.0, 0.02);  // 4σ of the mean of 40000 U(−1, 1) samples is 0.012
}

TEST(Disturbance, SeedDeterministicAndSeedsDiffer) {
  DisturbanceParams p;
  p.seed = 42;
  const Disturbance a(p), b(p);
  p.seed = 43;
  const Disturbance c(p);
  int same = 0;
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(a.Sample(k), b.Sample(k));
    same += a.Sample(k) == c.Sample(k);
  }
  EXPECT_EQ(same, 0);
}

TEST(Disturbance, HeldIsPiecewiseConstantLinearIsContinuous) {
  DisturbanceParams p;
  p.rate = 10.0;
  const Disturbance held(p);
  EXPECT_EQ(held.At(0.01, 0), held.At(0.09, 0));
  p.kind = DisturbanceKind::kLinear;
  const Disturbance lin(p);
  // Continuous across the breakpoint t = 0.1: interval 0 at its end equals interval 1 at start.
  EXPECT_NEAR((lin.At(0.1, 0) - lin.At(0.1, 1)).norm(), 0.0, 1e-15);
  EXPECT_EQ(lin.At(0.1, 1), lin.Sample(1));
  p.kind = DisturbanceKind::kOff;
  EXPECT_EQ(Disturbance(p).At(0.3, 3), Vec2::Zero());
}

TEST(Disturbance, IntervalAtMatchesBreakTimes) {
  DisturbanceParams p;
  p.rate = 10.0;
  const Disturbance d(p);
  for (long k = 0; k < 300; ++k) {
    EXPECT_EQ(d.IntervalAt(d.BreakTime(k)), k);
    EXPECT_EQ(d.IntervalAt(d.BreakTime(k + 1) - 1e-9), k);
  }
}

TEST(Disturbance, RejectsBadParams) {
  DisturbanceParams p;
  p.rate = 0.0;
  EXPECT_THROW(Disturbance{p}, core::ConfigError);
  p = DisturbanceParams{};
  p.bound = -1.0;
  EXPECT_THROW(Disturbance{p}, core::ConfigError);
}

}  // namespace
}  // namespace smclab::plant
