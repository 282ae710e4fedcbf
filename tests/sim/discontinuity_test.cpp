// No integrator step crosses a known jump: every evaluation of the model on piece p of the mass
// profile happens inside piece p's closed interval, and the solver stops at every breakpoint.
#include <gtest/gtest.h>

#include "sim_test_util.hpp"
#include "smclab/sim/simulate.hpp"

namespace smclab::sim {
namespace {

/// A step profile with large jumps that logs every (t, piece) it is asked for.
class LoggingSteps final : public plant::MassProfile {
 public:
  explicit LoggingSteps(std::vector<double> times) { breakpoints_ = std::move(times); }
  plant::Masses At(double t, int piece) const override {
    log_.emplace_back(t, piece);
    return piece % 2 == 0 ? plant::Masses{0.8, 2.3} : plant::Masses{1.6, 4.6};
  }
  double MinMass() const override { return 0.8; }
  std::string Describe() const override { return "logging steps"; }
  mutable std::vector<std::pair<double, int>> log_;
};

TEST(Discontinuities, NoEvaluationCrossesAMassBreakpoint) {
  exp::RunSetup setup = smclab::testing::MakeSetup("nnbsmc", {"sim.T=2"});
  const std::vector<double> bps{0.5037, 1.2345, 1.5};  // 1.5 also a noise breakpoint
  auto profile = std::make_shared<LoggingSteps>(bps);
  setup.scenario.masses = profile;
  const SimulationResult r = Simulate(setup.scenario, *setup.controller, setup.sim);
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  ASSERT_GT(profile->log_.size(), 1000u);
  const double tol = 1e-9;
  std::vector<int> hits_before(bps.size(), 0), hits_after(bps.size(), 0);
  for (const auto& [t, p] : profile->log_) {
    const double lo = p == 0 ? -1.0 : bps[p - 1];
    const double hi = p < static_cast<int>(bps.size()) ? bps[p] : 1e9;
    ASSERT_GE(t, lo - tol) << "piece " << p << " evaluated at t = " << t;
    ASSERT_LE(t, hi + tol) << "piece " << p << " evaluated at t = " << t;
    for (std::size_t b = 0; b < bps.size(); ++b) {
      if (std::abs(t - bps[b]) < tol) (p == static_cast<int>(b) ? hits_before : hits_after)[b]++;
    }
  }
  for (std::size_t b = 0; b < bps.size(); ++b) {
    EXPECT_GT(hits_before[b], 0) << "the solver did not reach breakpoint " << bps[b];
    EXPECT_GT(hits_after[b], 0) << "the solver did not restart at breakpoint " << bps[b];
  }
}

TEST(Discontinuities, HeldNoiseMatchesRk4AlignedWithTheSamples) {
  // Independent route: RK4 whose steps divide the noise intervals never straddles a sample.
  const exp::RunSetup setup = smclab::testing::MakeSetup(
      "nnbsmc",
      {"plant.coulomb=tanh", "plant.coulomb_eps=0.05", "noise.rate=50", "sim.T=1",
       "solver.rtol=1e-10", "solver.atol=1e-12", "sim.dt_out=0.02", "mass.profile=constant"});
  const SimulationResult r = Simulate(setup.scenario, *setup.controller, setup.sim);
  ASSERT_TRUE(r.summary.ok);
  EXPECT_GE(r.summary.stats.restarts, 49);
  const ClosedLoop loop(setup.scenario, *setup.controller, false);
  const auto rk = smclab::testing::Rk4(loop, 1.0, 1e-4, 50.0, 0.02);
  double worst = 0.0;
  for (std::size_t k = 0; k < rk.size(); ++k) {
    worst = std::max(worst, (r.trajectory.qd[k] - Vec2(rk[k][2], rk[k][3])).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-7);
}

TEST(Discontinuities, StickSlipCoulombHoldsAStuckJoint) {
  // A small constant torque below F_c on an arm at rest, gravity off: nothing moves.
  const exp::RunSetup setup = smclab::testing::MakeSetup(
      "pd-gravity", {"noise.kind=off", "plant.g=0", "ref.kind=setpoint", "ref.setpoint=0.001,0",
                     "controller.Kp=1000", "sim.T=1"});
  // Kp·e = 1 N·m < F_c = 2 N·m at joint 1.
  const SimulationResult r = Simulate(setup.scenario, *setup.controller, setup.sim);
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    ASSERT_EQ(r.trajectory.q[k], Vec2::Zero());
  }
  EXPECT_EQ(r.summary.stats.events_coulomb, 0);
}

TEST(Discontinuities, StickSlipBreaksAwayAboveCoulombLimit) {
  const exp::RunSetup setup = smclab::testing::MakeSetup(
      "pd-gravity", {"noise.kind=off", "plant.g=0", "ref.kind=setpoint", "ref.setpoint=0.01,0",
                     "controller.Kp=1000", "sim.T=1"});
  // Kp·e = 10 N·m > F_c: joint 1 breaks away at once, then settles where Kp·e <= F_c.
  const SimulationResult r = Simulate(setup.scenario, *setup.controller, setup.sim);
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  EXPECT_GT(r.summary.stats.events_coulomb, 0);
  const double e_end = r.trajectory.e(r.trajectory.size() - 1)[0];
  EXPECT_LE(std::abs(e_end) * 1000.0, 2.0 + 1e-6);  // stuck inside the Coulomb band
  EXPECT_GT(r.trajectory.q.back()[0], 0.005);
}

}  // namespace
}  // namespace smclab::sim
