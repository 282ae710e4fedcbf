#include "smclab/control/surface.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "smclab/core/error.hpp"

namespace smclab::control {
namespace {

SurfaceParams Params(SurfaceKind kind, double L, double l, double p) {
  SurfaceParams sp;
  sp.kind = kind;
  sp.Lambda = Vec2::Constant(L);
  sp.lambda = Vec2::Constant(l);
  sp.phi = Vec2::Constant(p);
  return sp;
}

const SurfaceKind kAll[] = {SurfaceKind::kLinear, SurfaceKind::kTerminal,
                            SurfaceKind::kBacksteppingLiteral, SurfaceKind::kBacksteppingOdd};

TEST(SlidingSurface, FiniteAtZeroErrorE4) {
  for (SurfaceKind k : kAll) {
    const SlidingSurface s(Params(k, 2.0, 1.0, 0.5));
    const Vec2 v = s.Calc(Vec2::Zero(), Vec2(0.3, -0.2));
    EXPECT_TRUE(v.allFinite()) << ToString(k);
    EXPECT_EQ(v, Vec2(0.3, -0.2)) << ToString(k);  // σ(0) = 0
    // The guarded slope is finite at e = 0 (the unguarded one is not, for φ < 1).
    EXPECT_TRUE(s.ShiftSlope(Vec2::Zero(), 1e-6).allFinite()) << ToString(k);
    for (double e : {-1e-300, 1e-300, -0.0}) {
      EXPECT_TRUE(s.Calc(Vec2::Constant(e), Vec2::Zero()).allFinite()) << ToString(k);
    }
  }
}

TEST(SlidingSurface, ShiftSlopeMatchesFiniteDifferenceAwayFromZero) {
  for (SurfaceKind k : kAll) {
    const SlidingSurface s(Params(k, 2.0, 1.0, 0.6));
    for (double e : {-0.7, -0.05, 0.05, 0.9}) {
      const double h = 1e-7;
      const double fd =
          (s.Shift(Vec2::Constant(e + h))[0] - s.Shift(Vec2::Constant(e - h))[0]) / (2 * h);
      EXPECT_NEAR(s.ShiftSlope(Vec2::Constant(e), 1e-9)[0], fd, 1e-5) << ToString(k) << e;
    }
  }
}

// Reduced sliding dynamics on s = 0: ė = −σ(e), integrated with RK4.
double SlideTo(const SlidingSurface& s, double e0, double T) {
  const double h = 1e-4;
  double e = e0;
  auto f = [&](double x) { return -s.Shift(Vec2::Constant(x))[0]; };
  for (double t = 0; t < T; t += h) {
    const double k1 = f(e), k2 = f(e + 0.5 * h * k1), k3 = f(e + 0.5 * h * k2), k4 = f(e + h * k3);
    e += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return e;
}

TEST(SlidingSurface, LiteralBacksteppingHasOffsetEquilibriumE2) {
  const double L = 2.0, l = 1.0, p = 0.5;
  const double e_star = -std::pow((1 + l) * L, -1.0 / (1 - p));  // −1/16
  const SlidingSurface literal(Params(SurfaceKind::kBacksteppingLiteral, L, l, p));
  EXPECT_NEAR(literal.Shift(Vec2::Constant(e_star))[0], 0.0, 1e-15);
  // From either side of 0 the error slides to e*, not to 0.
  EXPECT_NEAR(SlideTo(literal, M_PI / 4, 20.0), e_star, 1e-6);
  EXPECT_NEAR(SlideTo(literal, -0.01, 20.0), e_star, 1e-6);
  const SlidingSurface odd(Params(SurfaceKind::kBacksteppingOdd, L, l, p));
  EXPECT_NE(odd.Shift(Vec2::Constant(e_star))[0], 0.0);
  EXPECT_NEAR(SlideTo(odd, M_PI / 4, 20.0), 0.0, 1e-6);
  EXPECT_NEAR(SlideTo(odd, -0.3, 20.0), 0.0, 1e-6);
}

TEST(SlidingSurface, TerminalReachesZeroInFiniteTime) {
  // ė = −Λ|e|^φ sgn e reaches 0 at t* = |e0|^{1−φ} / (Λ(1−φ)).
  const double L = 1.0, p = 0.5, e0 = M_PI / 4;
  const SlidingSurface s(Params(SurfaceKind::kTerminal, L, 0, p));
  const double t_star = std::pow(e0, 1 - p) / (L * (1 - p));
  EXPECT_GT(std::abs(SlideTo(s, e0, 0.9 * t_star)), 1e-3);
  EXPECT_LT(std::abs(SlideTo(s, e0, 1.1 * t_star)), 1e-6);
}

TEST(SurfaceParams, RejectsOutOfRange) {
  EXPECT_THROW(SlidingSurface(Params(SurfaceKind::kTerminal, 1, 0, 1.0)), core::ConfigError);
  EXPECT_THROW(SlidingSurface(Params(SurfaceKind::kTerminal, 1, 0, 0.0)), core::ConfigError);
  EXPECT_THROW(SlidingSurface(Params(SurfaceKind::kLinear, 0.0, 0, 0.5)), core::ConfigError);
  EXPECT_THROW(SlidingSurface(Params(SurfaceKind::kBacksteppingOdd, 1, -1, 0.5)),
               core::ConfigError);
  try {
    SlidingSurface(Params(SurfaceKind::kTerminal, 1, 0, 1.5));
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.key(), "controller.phi");
    EXPECT_NE(std::string(e.what()).find("(0, 1)"), std::string::npos);
  }
  // The linear surface ignores φ.
  EXPECT_NO_THROW(SlidingSurface(Params(SurfaceKind::kLinear, 1, 0, 7.0)));
}

}  // namespace
}  // namespace smclab::control
