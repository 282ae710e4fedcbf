// Every integrator behind sim::Integrator keeps the driver's contract: stop times are reached
// exactly and not stepped across, roots are located where they are and only in the requested
// direction, and on the closed loop the Boost.Odeint peers agree with CVODE.
#include "smclab/sim/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "sim_test_util.hpp"
#include "smclab/core/error.hpp"
#include "smclab/exp/workprec.hpp"
#include "smclab/sim/simulate.hpp"

namespace smclab::sim {
namespace {

using Method = SolverOptions::Method;

/// x'' = −x from (1, 0); g = x. Downward zero crossings at π/2 + 2kπ, upward at 3π/2 + 2kπ.
class Oscillator final : public OdeSystem {
 public:
  bool Rhs(double, const double* z, double* zd) override {
    zd[0] = z[1];
    zd[1] = -z[0];
    ++rhs;
    return true;
  }
  void Roots(double, const double* z, double* g) override { g[0] = z[0]; }
  long rhs{0};
};

SolverOptions Options(Method m) {
  SolverOptions o;
  o.method = m;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.fixed_step = 1e-3;
  o.max_steps = 100000;
  return o;
}

class EveryMethod : public ::testing::TestWithParam<Method> {};

TEST_P(EveryMethod, LocatesRootsInTheRequestedDirectionOnly) {
  Oscillator sys;
  const double z0[2] = {1.0, 0.0};
  auto integ = MakeIntegrator(Options(GetParam()), &sys, 2, 1, 0.0, z0);
  const int up = 1;
  integ->SetRootDirection(&up);  // only upward crossings: the first is at 3π/2, not π/2
  integ->SetStopTime(10.0);
  double z[2];
  double t = 0.0;
  ASSERT_EQ(integ->Advance(10.0, z, &t), AdvanceResult::kRoot);
  EXPECT_NEAR(t, 1.5 * std::numbers::pi, 1e-8);
  EXPECT_NEAR(z[0], 0.0, 1e-8);
  EXPECT_NEAR(z[1], 1.0, 1e-7);
  int found = 0;
  integ->GetRootInfo(&found);
  EXPECT_EQ(found, 1);
  SolverStats st;
  integ->Collect(&st);
  EXPECT_GT(st.steps, 0);
  EXPECT_GT(st.rhs_evals, 0);
}

TEST_P(EveryMethod, StopsExactlyAtTheStopTimeAndRestarts) {
  Oscillator sys;
  const double z0[2] = {1.0, 0.0};
  auto integ = MakeIntegrator(Options(GetParam()), &sys, 2, 0, 0.0, z0);
  double z[2];
  double t = 0.0;
  // Two outputs before the stop time, then the stop time itself.
  integ->SetStopTime(0.75);
  EXPECT_EQ(integ->Advance(0.3, z, &t), AdvanceResult::kReachedOutput);
  EXPECT_DOUBLE_EQ(t, 0.3);
  EXPECT_NEAR(z[0], std::cos(0.3), 1e-8);
  EXPECT_EQ(integ->Advance(0.75, z, &t), AdvanceResult::kReachedStop);
  EXPECT_DOUBLE_EQ(t, 0.75);
  EXPECT_NEAR(z[0], std::cos(0.75), 1e-8);
  // A jump at the stop time: restart from a new state, as the driver does at a breakpoint.
  const double jumped[2] = {z[0], z[1] + 1.0};
  SolverStats st;
  integ->ReInit(0.75, jumped, &st);
  EXPECT_EQ(st.restarts, 1);
  integ->SetStopTime(1.0);
  EXPECT_EQ(integ->Advance(1.0, z, &t), AdvanceResult::kReachedStop);
  // Exact solution from (x, v) at 0.75 over 0.25 s.
  const double x = jumped[0] * std::cos(0.25) + jumped[1] * std::sin(0.25);
  EXPECT_NEAR(z[0], x, 1e-8);
}

/// x'' = −x + sin t from (1, 0): x = cos t + (sin t − t cos t)/2. Non-autonomous, so ∂f/∂t
/// matters (Boost 1.74's rosenbrock4 has the wrong sign on it; see integrator_odeint.cpp).
class ForcedOscillator final : public OdeSystem {
 public:
  bool Rhs(double t, const double* z, double* zd) override {
    zd[0] = z[1];
    zd[1] = -z[0] + std::sin(t);
    return true;
  }
  void Roots(double, const double*, double*) override {}
};

/// Largest |x − x_exact| of the forced oscillator over 10 s at rtol 1e-8 (outputs every 0.1 s);
/// +inf when the integrator fails.
double ForcedOscillatorError(SolverOptions o) {
  ForcedOscillator sys;
  const double z0[2] = {1.0, 0.0};
  o.rtol = 1e-8;
  o.atol = 1e-10;
  auto integ = MakeIntegrator(o, &sys, 2, 0, 0.0, z0);
  integ->SetStopTime(10.0);
  double z[2];
  double t = 0.0;
  double worst = 0.0;
  for (int k = 1; k <= 100; ++k) {
    if (integ->Advance(0.1 * k, z, &t) == AdvanceResult::kFailure) {
      return std::numeric_limits<double>::infinity();
    }
    worst = std::max(worst, std::abs(z[0] - (std::cos(t) + (std::sin(t) - t * std::cos(t)) / 2)));
  }
  return worst;
}

TEST_P(EveryMethod, NonAutonomousErrorFollowsTheTolerance) {
  // Global error within a few hundred tolerances over 10 s (with d4's sign wrong, rosenbrock4's
  // was 1.2e-4 here).
  EXPECT_LT(ForcedOscillatorError(Options(GetParam())), 1e-6) << ToString(GetParam());
}

TEST_P(EveryMethod, StepBudgetIsAFailureWithAReason) {
  Oscillator sys;
  const double z0[2] = {1.0, 0.0};
  SolverOptions o = Options(GetParam());
  o.max_steps = 3;
  auto integ = MakeIntegrator(o, &sys, 2, 0, 0.0, z0);
  integ->SetStopTime(100.0);
  double z[2];
  double t = 0.0;
  ASSERT_EQ(integ->Advance(100.0, z, &t), AdvanceResult::kFailure);
  EXPECT_FALSE(integ->failure().head.empty());
  EXPECT_LT(t, 100.0);
}

// solver.max_step bounds every adaptive method's step (dopri5 and rosenbrock4 ignored it: a
// limit the user set did nothing). rk4 steps solver.h and is not asked.
TEST_P(EveryMethod, MaxStepBoundsTheStep) {
  if (GetParam() == Method::kRk4) GTEST_SKIP() << "fixed step solver.h";
  Oscillator sys;
  const double z0[2] = {1.0, 0.0};
  SolverOptions o = Options(GetParam());
  o.rtol = 1e-4;
  o.atol = 1e-6;
  o.max_step = 1e-2;
  auto integ = MakeIntegrator(o, &sys, 2, 0, 0.0, z0);
  integ->SetStopTime(2.0);
  double z[2];
  double t = 0.0;
  ASSERT_NE(integ->Advance(2.0, z, &t), AdvanceResult::kFailure);
  SolverStats st;
  integ->Collect(&st);
  EXPECT_GE(st.steps, 200) << ToString(GetParam());  // 2 s in steps of at most 10 ms
}

INSTANTIATE_TEST_SUITE_P(AllMethods, EveryMethod,
                         ::testing::Values(Method::kAuto, Method::kBdf, Method::kAdams,
                                           Method::kErk, Method::kDopri5, Method::kRosenbrock4,
                                           Method::kRk4),
                         [](const ::testing::TestParamInfo<Method>& i) {
                           return std::string(ToString(i.param));
                         });

// --- on the closed loop: the peers reproduce CVODE's trajectory -----------------------------

class PeerAgrees : public ::testing::TestWithParam<std::string> {};

TEST_P(PeerAgrees, WithCvodeOnThePaperScenarioSmoothAndWithEvents) {
  for (const std::string sw : {"tanh", "sign", "relay"}) {
    // sign: Filippov sliding; relay: the exact sign with hysteresis (chattering, many events).
    const std::vector<std::string> common = {
        "controller.switching=" + std::string(sw == "tanh" ? "tanh" : "sign"),
        "switch.mode=" + std::string(sw == "relay" ? "hysteresis" : "filippov"),
        "sim.T=2",
        "solver.rtol=1e-9",
        "solver.atol=1e-11",
        "solver.h=2e-5",
        "solver.max_steps=1000000"};
    auto with = [&](const std::string& m) {
      std::vector<std::string> sets = common;
      sets.push_back("solver.method=" + m);
      const exp::RunSetup setup = smclab::testing::MakeSetup("nnbtsmc", sets);
      return Simulate(setup.scenario, *setup.controller, setup.sim);
    };
    const SimulationResult ref = with("bdf");
    const SimulationResult peer = with(GetParam());
    ASSERT_TRUE(ref.summary.ok) << ref.summary.message;
    ASSERT_TRUE(peer.summary.ok) << peer.summary.message;
    ASSERT_EQ(ref.trajectory.size(), peer.trajectory.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < ref.trajectory.size(); ++k) {
      worst = std::max(worst, (ref.trajectory.q[k] - peer.trajectory.q[k]).cwiseAbs().maxCoeff());
    }
    // Events are located by each method to its own time tolerance; the trajectories agree to
    // far better than the tracking errors (1e-2 rad) the metrics report.
    EXPECT_LT(worst, sw == "tanh" ? 1e-6 : 1e-5) << sw << ": max |Δq| = " << worst;
    if (sw != "tanh") {
      EXPECT_GT(peer.summary.stats.events, sw == "relay" ? 100 : 5);
      EXPECT_NEAR(static_cast<double>(peer.summary.stats.events),
                  static_cast<double>(ref.summary.stats.events),
                  0.02 * static_cast<double>(ref.summary.stats.events));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Peers, PeerAgrees,
                         ::testing::Values("auto", "adams", "erk", "dopri5", "rosenbrock4", "rk4"));

// Each of ARKODE's explicit tables (solver.erk_table) follows its tolerance, as the default does.
TEST(ErkTables, EachFollowsItsTolerance) {
  for (const auto table :
       {SolverOptions::ErkTable::kDormandPrince, SolverOptions::ErkTable::kBogackiShampine}) {
    SolverOptions o = Options(Method::kErk);
    o.erk_table = table;
    EXPECT_LT(ForcedOscillatorError(o), 1e-6) << static_cast<int>(table);
  }
}

// --- solver.method = auto: stiffness detected and followed within a run --------------------

/// y₀' = −λ(t)(y₀ − cos t) − sin t (exact solution cos t, whatever λ) with λ(t) = 1 + 10⁴ on
/// t ∈ (2, 4) smoothly (a bump), and an oscillator y₁'' = −y₁ that keeps the explicit steps
/// accuracy-limited elsewhere. Stiff in the middle only.
class StiffInTheMiddle final : public OdeSystem {
 public:
  static double Lambda(double t) { return 1.0 + 1e4 * std::exp(-std::pow((t - 3.0) / 0.7, 8)); }
  bool Rhs(double t, const double* z, double* zd) override {
    zd[0] = -Lambda(t) * (z[0] - std::cos(t)) - std::sin(t);
    zd[1] = z[2];
    zd[2] = -z[1];
    ++rhs;
    return true;
  }
  void Roots(double, const double*, double*) override {}
  long rhs{0};
};

struct AutoRun {
  SolverStats stats;
  double worst{0.0};  ///< max |y₀ − cos t| and |y₁ − cos t| on the outputs
  long rhs{0};        ///< counted by the system itself
};

AutoRun RunStiffInTheMiddle(Method m) {
  StiffInTheMiddle sys;
  const double z0[3] = {1.0, 1.0, 0.0};
  SolverOptions o = Options(m);
  o.rtol = 1e-6;
  o.atol = 1e-9;
  auto integ = MakeIntegrator(o, &sys, 3, 0, 0.0, z0);
  integ->SetStopTime(8.0);
  AutoRun r;
  double z[3];
  double t = 0.0;
  for (int k = 1; k <= 800; ++k) {
    EXPECT_NE(integ->Advance(0.01 * k, z, &t), AdvanceResult::kFailure) << ToString(m);
    r.worst = std::max({r.worst, std::abs(z[0] - std::cos(t)), std::abs(z[1] - std::cos(t))});
  }
  integ->Collect(&r.stats);
  r.rhs = sys.rhs;
  return r;
}

TEST(AutoMethod, SwitchesToBdfWhereStiffAndBack) {
  const AutoRun a = RunStiffInTheMiddle(Method::kAuto);
  const AutoRun erk = RunStiffInTheMiddle(Method::kErk);
  const AutoRun bdf = RunStiffInTheMiddle(Method::kBdf);
  // Into BDF in the stiff window and out of it after: at least two switches, and most of the
  // 8 s explicit. The window where λ > 10³ is about (2.1, 3.9).
  EXPECT_GE(a.stats.method_switches, 2);
  EXPECT_GT(a.stats.t_stiff, 1.0);
  EXPECT_LT(a.stats.t_stiff, 4.0);
  EXPECT_NEAR(a.stats.t_stiff + a.stats.t_explicit, 8.0, 1e-9);
  // Far cheaper than the explicit method alone (held at h·λ ≈ 3 through the window) and every
  // evaluation accounted for, the stiffness estimates and BDF's Jacobians included.
  EXPECT_LT(a.rhs, erk.rhs / 2) << "auto " << a.rhs << " erk " << erk.rhs << " bdf " << bdf.rhs;
  EXPECT_EQ(a.rhs, a.stats.rhs_evals + a.stats.jac_rhs_evals);
  EXPECT_GT(a.stats.stiffness_rhs_evals, 0);
  // As accurate as the method in charge: BDF at rtol 1e-6 lets y₀ drift by ~1e-3 where λ falls
  // steeply (t ≈ 4; the drift then decays at rate λ = 1), the explicit method does not (its
  // stability-bound steps are tiny); auto is in BDF there.
  EXPECT_LT(a.worst, 2.0 * bdf.worst) << "bdf " << bdf.worst << " erk " << erk.worst;
}

TEST(AutoMethod, StaysExplicitWhereNothingIsStiff) {
  Oscillator sys;
  const double z0[2] = {1.0, 0.0};
  SolverOptions o = Options(Method::kAuto);
  auto integ = MakeIntegrator(o, &sys, 2, 0, 0.0, z0);
  integ->SetStopTime(50.0);
  double z[2];
  double t = 0.0;
  for (int k = 1; k <= 500; ++k) ASSERT_NE(integ->Advance(0.1 * k, z, &t), AdvanceResult::kFailure);
  SolverStats st;
  integ->Collect(&st);
  EXPECT_EQ(st.method_switches, 0);
  EXPECT_DOUBLE_EQ(st.t_stiff, 0.0);
  EXPECT_NEAR(z[0], std::cos(50.0), 1e-7);
}

}  // namespace
}  // namespace smclab::sim

namespace smclab::sim {
namespace {

// solver.linear: SUNDIALS' own dense solver and Eigen's blocked LU solve the same Newton
// systems; on the stiff runs (BDF on the paper's loop and on the PUMA 560) the trajectories
// differ by round-off carried through the steps, far inside the tolerance's error, and the
// step counts are nearly the same. A name that is neither is refused naming the key.
TEST(LinearSolver, SundialsDenseAndEigenLuGiveTheSameRuns) {
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{}, {"controller.switching=tanh", "solver.method=bdf", "sim.T=5"}},
      {{"data/scenarios/puma560.ini", "data/gains/puma560/nnbsmc.ini"},
       {"solver.method=bdf", "sim.T=1"}}};
  for (const auto& [files, sets] : cases) {
    SimulationResult runs[2];
    for (int k = 0; k < 2; ++k) {
      std::vector<std::string> s = sets;
      s.push_back(k == 0 ? "solver.linear=eigen-lu" : "solver.linear=dense");
      const exp::RunSetup setup = exp::BuildRun(exp::ResolveConfig("nnbsmc", files, s));
      EXPECT_EQ(setup.sim.solver.linear, k == 0 ? SolverOptions::LinearSolver::kEigenLu
                                                : SolverOptions::LinearSolver::kDense);
      runs[k] = Simulate(setup.scenario, *setup.controller, setup.sim);
      ASSERT_TRUE(runs[k].summary.ok) << runs[k].summary.message;
    }
    const double dq = exp::MaxJointError(runs[1].trajectory, runs[0].trajectory);
    EXPECT_LT(dq, 1e-6) << (files.empty() ? "paper" : files[0]);
    EXPECT_GT(dq, 0.0) << "the same bits: is solver.linear read?";
    const double steps[2] = {static_cast<double>(runs[0].summary.stats.steps),
                             static_cast<double>(runs[1].summary.stats.steps)};
    EXPECT_NEAR(steps[1] / steps[0], 1.0, 0.02);
  }
  EXPECT_THROW(exp::BuildRun(exp::ResolveConfig("nnbsmc", {}, {"solver.linear=lapack"})),
               core::ConfigError);
}

}  // namespace
}  // namespace smclab::sim
