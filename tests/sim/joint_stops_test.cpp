// plant.joint_limits = enforce (docs/design.md §3, "Joint stops"): the inelastic impact, the hold
// while the net torque pushes into the stop, the release when it pulls back, on the arms' own
// limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sim_test_util.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/sim/closed_loop.hpp"
#include "smclab/sim/simulate.hpp"

namespace smclab::sim {
namespace {

using smclab::testing::MakeSetup;

// The impact of the joints on their stops is the plastic impact of mechanics: their velocities
// become 0, the impulse acts through them alone (M Δq̇ vanishes on the other rows), and the
// kinetic energy falls by exactly ½ Δq̇ᵀ M Δq̇ (Carnot's theorem for a perfectly inelastic impact).
TEST(JointStops, TheImpactIsPlasticAndActsOnlyThroughTheHeldJoints) {
  const exp::RunSetup s = MakeSetup("nnbsmc", {"plant.model=data/robots/puma560.ini",
                                               "ref.kind=sinusoid", "plant.joint_limits=enforce"});
  const ClosedLoop loop(s.scenario, *s.controller, false);
  const plant::Manipulator& arm = *s.scenario.arm;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> z(static_cast<std::size_t>(loop.num_states()));
    loop.SetInitialState(z.data());
    for (int i = 0; i < 12; ++i) z[static_cast<std::size_t>(i)] = u(rng);
    SegmentState seg;
    seg.stop[static_cast<std::size_t>(trial % 6)] = 1;
    if (trial % 3 == 0) seg.stop[static_cast<std::size_t>((trial + 2) % 6)] = -1;
    const VecN q = Eigen::Map<const VecN>(z.data(), 6);
    const VecN before = Eigen::Map<const VecN>(z.data() + 6, 6);
    loop.ApplyStopImpact(0.0, z.data(), seg);
    const VecN after = Eigen::Map<const VecN>(z.data() + 6, 6);
    const MatN M = arm.MassMatrix(q, {});
    const VecN impulse = M * (after - before);
    for (int i = 0; i < 6; ++i) {
      if (seg.stop[static_cast<std::size_t>(i)] != 0) {
        EXPECT_EQ(after[i], 0.0) << "trial " << trial << " joint " << i;
      } else {
        EXPECT_NEAR(impulse[i], 0.0, 1e-12 * (1.0 + impulse.norm())) << "trial " << trial;
      }
    }
    const double ke0 = arm.KineticEnergy(q, before, {}), ke1 = arm.KineticEnergy(q, after, {});
    const VecN dv = after - before;
    EXPECT_NEAR(ke0 - ke1, 0.5 * dv.dot(M * dv), 1e-12 * ke0) << "trial " << trial;
    EXPECT_GT(ke0 - ke1, 0.0);
  }
}

// The unforced, frictionless Panda falls onto its stops: no joint leaves its range, a joint on
// a stop has q̇ = 0 there, and the energy never rises (between impacts it is kept to the
// integration's tolerance, at each impact it drops).
TEST(JointStops, TheFallingPandaStopsAtItsLimitsAndNeverGainsEnergy) {
  const exp::RunSetup s = MakeSetup(
      "nnbsmc", {"plant.model=data/robots/panda.ini", "ref.kind=sinusoid", "noise.kind=off",
                 "plant.q0=0,-0.3,0,-2,0,1.8,0.8", "plant.qd0=0,0,0,1.5,0,0,0", "sim.T=3",
                 "solver.rtol=1e-10", "solver.atol=1e-12", "plant.joint_limits=enforce"});
  const smclab::testing::ZeroController zero(7);
  const SimulationResult r = Simulate(s.scenario, zero, s.sim);
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  const plant::Manipulator& arm = *s.scenario.arm;
  const plant::Scenario& sc = s.scenario;
  const auto energy = [&](std::size_t k) {
    return arm.KineticEnergy(r.trajectory.q[k], r.trajectory.qd[k], {}) +
           arm.PotentialEnergy(r.trajectory.q[k], {});
  };
  double rise = 0.0, excess = 0.0;
  int on_stop = 0;
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    if (k > 0) rise = std::max(rise, energy(k) - energy(k - 1));
    for (int j = 0; j < 7; ++j) {
      const double q = r.trajectory.q[k][j];
      excess = std::max({excess, q - sc.q_max[j], sc.q_min[j] - q});
      if (q == sc.q_max[j] || q == sc.q_min[j]) {
        ++on_stop;
        EXPECT_NEAR(r.trajectory.qd[k][j], 0.0, 1e-12) << "joint " << j + 1 << " at k = " << k;
      }
    }
  }
  EXPECT_GT(on_stop, 10) << "the test needs a joint that reaches a stop";
  EXPECT_LE(excess, 1e-12);
  EXPECT_LT(rise, 1e-6);
  EXPECT_LT(energy(r.trajectory.size() - 1), energy(0) - 1e-3) << "an impact dissipates";
}

// Driven past its limits by a reference of 2 rad, the PUMA under NNBSMC is held on its stops
// while the law pushes into them and leaves them when it pulls back: the run completes, no joint
// leaves its range, a joint is on a stop and later inside again; sampled (the scenario's 1 kHz)
// and continuous alike, with the notes saying which joint and when.
TEST(JointStops, ADrivenArmIsHeldOnItsStopsAndReleased) {
  for (const char* mode : {"sampled", "continuous"}) {
    const exp::RunSetup s = exp::BuildRun(exp::ResolveConfig(
        "nnbsmc", {"data/scenarios/puma560.ini"},
        {"ref.amp=2", "sim.T=10", "plant.joint_limits=enforce", std::string("sim.mode=") + mode}));
    const exp::RunResult r = exp::Execute(s);
    ASSERT_TRUE(r.sim.summary.ok) << mode << ": " << r.sim.summary.message;
    const Trajectory& tr = r.sim.trajectory;
    const plant::Scenario& sc = s.scenario;
    bool held_then_released = false;
    double excess = 0.0;
    for (int j = 0; j < 6; ++j) {
      std::size_t first = tr.size();
      for (std::size_t k = 0; k < tr.size(); ++k) {
        const double q = tr.q[k][j];
        excess = std::max({excess, q - sc.q_max[j], sc.q_min[j] - q});
        const bool on = std::abs(q - sc.q_max[j]) <= 1e-12 || std::abs(q - sc.q_min[j]) <= 1e-12;
        if (on && first == tr.size()) first = k;
        if (first < tr.size() && !on &&
            std::min(std::abs(q - sc.q_max[j]), std::abs(q - sc.q_min[j])) > 1e-2) {
          held_then_released = true;
        }
      }
    }
    EXPECT_LE(excess, 1e-12) << mode;
    EXPECT_TRUE(held_then_released) << mode;
    ASSERT_FALSE(r.notes.empty()) << mode;
    EXPECT_NE(r.notes.front().find("stop"), std::string::npos) << r.notes.front();
    for (const auto& m : r.metrics.joint) EXPECT_LE(m.limit_excess, 1e-12) << mode;
  }
}

}  // namespace
}  // namespace smclab::sim
