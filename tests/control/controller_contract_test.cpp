// Contract over every preset: the same checks for every controller (Crocoddyl's habit).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "smclab/control/law.hpp"
#include "smclab/control/nn_smc_controller.hpp"
#include "smclab/control/presets.hpp"
#include "smclab/core/error.hpp"
#include "smclab/exp/run.hpp"

namespace smclab::control {
namespace {

/// The scenario a preset runs on here: the paper's, or the PUMA's for a law that needs a model
/// file's arm (LawDefinition::needs_model).
std::vector<std::string> ScenarioFor(const std::string& preset) {
  if (PresetNeedsModel(preset)) return {"data/scenarios/puma560.ini"};
  return {};
}

VecN RandomJoints(int n, std::mt19937_64* gen) {
  std::uniform_real_distribution<double> u(-2, 2);
  VecN v(n);
  for (int i = 0; i < n; ++i) v[i] = u(*gen);
  return v;
}

class ControllerContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    config_ =
        std::make_unique<core::Config>(exp::ResolveConfig(GetParam(), ScenarioFor(GetParam()), {}));
    setup_ = exp::BuildRun(*config_);
  }
  std::unique_ptr<core::Config> config_;
  exp::RunSetup setup_;
};

TEST_P(ControllerContract, SizesAreChecked) {
  const Controller& c = *setup_.controller;
  ControlInput in;
  std::vector<double> x(c.num_states() + 1, 0.0), xd(c.num_states() + 1, 0.0);
  ControlOutput out;
  EXPECT_THROW(c.Calc(in, x, {xd.data(), xd.size() - 1}, &out), std::invalid_argument);
  EXPECT_THROW(c.Calc(in, {x.data(), x.size() - 1}, {xd.data(), xd.size() - 1}, nullptr),
               std::invalid_argument);
  EXPECT_THROW(c.SetInitialStates(x), std::invalid_argument);
}

TEST_P(ControllerContract, FiniteOutputsOverRandomStatesIncludingZeroError) {
  const Controller& c = *setup_.controller;
  std::mt19937_64 gen(99);
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<double> x(c.num_states()), xd(c.num_states());
  for (int trial = 0; trial < 200; ++trial) {
    ControlInput in;
    in.t = std::abs(u(gen)) * 5;
    in.ref = setup_.scenario.reference->Eval(in.t);
    const int n = c.num_joints();
    in.q = trial % 4 == 0 ? in.ref.q : RandomJoints(n, &gen);  // e = 0 every fourth trial
    in.qdot = trial % 4 == 0 ? in.ref.qd : RandomJoints(n, &gen);
    in.robust_sign = VecN::Ones(n);
    in.robust_sign[0] = trial % 2 ? 1.0 : -1.0;
    in.friction = VecN::Zero(n);
    for (double& w : x) w = u(gen);
    ControlOutput out;
    c.Calc(in, x, xd, &out);
    EXPECT_TRUE(out.tau.allFinite());
    EXPECT_TRUE(out.s.allFinite());
    for (double v : xd) EXPECT_TRUE(std::isfinite(v));
    EXPECT_EQ(c.CalcSurface(in), out.s);
  }
}

// The state norm is the controller's own: ‖Ŵ(:, j)‖ of the column-major n×2 weights for the RBF
// laws (a layout only the controller knows), zero for a law without states.
TEST_P(ControllerContract, StateNormIsPerJointColumnNorm) {
  const Controller& c = *setup_.controller;
  std::vector<double> x(c.num_states());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = (i < x.size() / 2 ? 1.0 : -2.0) * (i + 1);
  const VecN norm = c.CalcStateNorm(x);
  ASSERT_EQ(norm.size(), c.num_joints());
  const std::size_t n = x.size() / 2;
  for (int j = 0; j < std::min(2, c.num_joints()); ++j) {
    double acc = 0.0;
    for (std::size_t i = 0; i < n; ++i) acc += x[j * n + i] * x[j * n + i];
    EXPECT_DOUBLE_EQ(norm[j], std::sqrt(acc)) << "joint " << j + 1;
  }
  if (c.num_states() > 0) {
    EXPECT_LT(norm[0], norm[1]);
  }
}

TEST_P(ControllerContract, InitialStatesAreTheConfiguredOnes) {
  const Controller& c = *setup_.controller;
  std::vector<double> x(c.num_states(), 5.0);
  c.SetInitialStates(x);
  for (double v : x) EXPECT_EQ(v, 0.0);  // Ŵ(0) = 0, the paper's
}

// Every preset of every registered law: the built-ins and the test law of
// super_twisting_law.cpp, registered as a user's law is.
std::vector<std::string> AllPresets() {
  std::vector<std::string> names;
  for (const Preset& p : Presets()) names.push_back(p.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllControllers, ControllerContract, ::testing::ValuesIn(AllPresets()));

TEST(NnSmcController, TorqueIsNetworkPlusKvSPlusRobustTerm) {
  // (22) by hand for one input: τ = Ŵᵀφ + K_v s + b tanh(s/ε).
  const core::Config cfg = exp::ResolveConfig("nnbsmc", {}, {"controller.neurons=2"});
  const exp::RunSetup setup = exp::BuildRun(cfg);
  const auto& c = dynamic_cast<const NnSmcController&>(*setup.controller);
  ControlInput in;
  in.ref = setup.scenario.reference->Eval(1.0);
  in.q = Vec2(0.5, 0.2);
  in.qdot = Vec2(0.1, -0.3);
  const std::vector<double> x{1.0, 2.0, -1.0, 0.5};  // Ŵ(:,1) = (1, 2), Ŵ(:,2) = (−1, 0.5)
  std::vector<double> xd(4);
  ControlOutput out;
  c.Calc(in, x, xd, &out);
  const Vec2 e = in.ref.q - in.q, ed = in.ref.qd - in.qdot;
  const Vec2 s = ed + c.params().surface.Lambda.cwiseProduct(e);
  const NeuronVector phi = c.rbf().Eval(NnSmcController::NetworkInput(in));
  for (int j = 0; j < 2; ++j) {
    const double nn = x[2 * j] * phi[0] + x[2 * j + 1] * phi[1];
    const double tau =
        nn + c.params().Kv[j] * s[j] + c.params().b[j] * std::tanh(s[j] / c.params().eps);
    EXPECT_NEAR(out.tau[j], tau, 1e-12);
    EXPECT_NEAR(xd[2 * j], c.params().Fw[j] * phi[0] * s[j], 1e-12);  // Ŵ̇ = F_w φ sᵀ
  }
}

// The baselines' model error: the nominal model's inertial parameters are 1 + δ times the true
// ones, so on the reference (e = ė = 0) PD + gravity gives (1 + δ) g(q) and computed torque
// (1 + δ)(M q̈_d + C q̇ + g) + F, on the paper's arm and on the PUMA alike; δ <= −1 is refused.
TEST(Baselines, ModelErrorScalesTheNominalModel) {
  const auto setup = [](const std::string& preset, const std::vector<std::string>& sets) {
    return exp::BuildRun(exp::ResolveConfig(preset, {}, sets));
  };
  for (const std::vector<std::string>& arm :
       {std::vector<std::string>{},
        std::vector<std::string>{"plant.model=data/robots/puma560.ini", "ref.kind=sinusoid"}}) {
    for (const std::string preset : {"pd-gravity", "computed-torque"}) {
      std::vector<std::string> sets = arm, scaled = arm;
      scaled.push_back("controller.model_error=0.25");
      const exp::RunSetup a = setup(preset, sets);
      const exp::RunSetup b = setup(preset, scaled);
      ControlInput in;
      in.t = 0.7;
      in.ref = a.scenario.reference->Eval(in.t);
      in.q = in.ref.q;
      in.qdot = in.ref.qd;
      in.friction = VecN::Zero(in.q.size());
      in.robust_sign = VecN::Ones(in.q.size());
      ControlOutput ta, tb;
      a.controller->Calc(in, {}, {}, &ta);
      b.controller->Calc(in, {}, {}, &tb);
      EXPECT_LT((tb.tau - 1.25 * ta.tau).cwiseAbs().maxCoeff(), 1e-12 * ta.tau.norm())
          << preset << " on " << a.scenario.arm->name();
      EXPECT_GT(ta.tau.norm(), 1.0);
    }
  }
  EXPECT_THROW(setup("pd-gravity", {"controller.model_error=-1"}), core::ConfigError);
}

}  // namespace
}  // namespace smclab::control
