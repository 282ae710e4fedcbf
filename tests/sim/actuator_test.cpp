// Actuator limits (plant.tau_max) and what the adaptation does while a joint saturates
// (controller.saturated_adaptation), in continuous and sampled-data mode, and the committed
// practical scenario (data/scenarios/practical.ini).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "sim_test_util.hpp"
#include "smclab/sim/simulate.hpp"

namespace smclab::sim {
namespace {

SimulationResult RunWith(const std::string& preset, const std::vector<std::string>& sets,
                         const std::vector<std::string>& files = {}) {
  const exp::RunSetup s = exp::BuildRun(exp::ResolveConfig(preset, files, sets));
  return Simulate(s.scenario, *s.controller, s.sim);
}

/// Largest ‖Ŵ(:, j)‖ over the run.
double MaxWeightNorm(const Trajectory& tr, int j) {
  double w = 0.0;
  for (const Vec2& v : tr.w_norm) w = std::max(w, v[j]);
  return w;
}

// The plant never receives more than its limit; the run touches it (the reaching phase of the
// paper's reference from q(0) = 0 asks for more), and the limit changes the run.
TEST(Actuator, ThePlantReceivesTheClampedTorque) {
  for (const std::string mode : {"continuous", "sampled"}) {
    const SimulationResult r = RunWith("nnbsmc", {"plant.tau_max=60,20", "sim.mode=" + mode});
    ASSERT_TRUE(r.summary.ok) << mode << ": " << r.summary.message;
    int at_limit = 0;
    for (const Vec2& tau : r.trajectory.tau) {
      EXPECT_LE(std::abs(tau[0]), 60.0) << mode;
      EXPECT_LE(std::abs(tau[1]), 20.0) << mode;
      at_limit += std::abs(tau[0]) == 60.0 || std::abs(tau[1]) == 20.0;
    }
    EXPECT_GT(at_limit, 5) << mode;
    const SimulationResult free = RunWith("nnbsmc", {"sim.mode=" + mode});
    EXPECT_NE(free.trajectory.q.back(), r.trajectory.q.back()) << mode;
  }
  // No limit (0) is the paper's scenario, byte for byte.
  const SimulationResult zero = RunWith("nnbtsmc", {"plant.tau_max=0,0"});
  const SimulationResult paper = RunWith("nnbtsmc", {});
  EXPECT_EQ(zero.trajectory.q, paper.trajectory.q);
  EXPECT_EQ(zero.summary.stats.steps, paper.summary.stats.steps);
}

// Anti-windup: with the weights frozen while a joint saturates they stay smaller than when the
// law integrates on an error the torque cannot act on, in both modes; and the continuous-time
// freeze (faded in over the last 2 % below the limit, so that ż stays continuous) runs without
// the step-size collapse an abrupt freeze causes.
TEST(Actuator, FreezingTheWeightsWhileSaturatedStopsWindup) {
  for (const std::string mode : {"continuous", "sampled"}) {
    const std::vector<std::string> base = {"plant.tau_max=60,20", "sim.mode=" + mode};
    auto with = [&](const std::string& policy) {
      std::vector<std::string> s = base;
      s.push_back("controller.saturated_adaptation=" + policy);
      return RunWith("nnbsmc", s);
    };
    const SimulationResult frozen = with("freeze");
    const SimulationResult integrating = with("integrate");
    ASSERT_TRUE(frozen.summary.ok) << mode << ": " << frozen.summary.message;
    ASSERT_TRUE(integrating.summary.ok) << mode << ": " << integrating.summary.message;
    EXPECT_LT(MaxWeightNorm(frozen.trajectory, 0), MaxWeightNorm(integrating.trajectory, 0))
        << mode;
  }
}

// The committed practical scenario loads with --config, and the committed GA gains of the
// linear surface track in it (they lose link 2 at 1 kHz without the limit: RMS₂ ≈ 0.9 rad).
TEST(Actuator, PracticalScenarioTakesTheGainsFiles) {
  const std::string dir = std::string(SMCLAB_SOURCE_DIR) + "/data/";
  const SimulationResult r =
      RunWith("nnbsmc", {}, {dir + "gains/nnbsmc.ini", dir + "scenarios/practical.ini"});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  const std::size_t from = r.trajectory.size() / 10;  // t >= 2 s
  double sq1 = 0.0, sq2 = 0.0;
  for (std::size_t k = from; k < r.trajectory.size(); ++k) {
    sq1 += r.trajectory.e(k)[0] * r.trajectory.e(k)[0];
    sq2 += r.trajectory.e(k)[1] * r.trajectory.e(k)[1];
    EXPECT_LE(std::abs(r.trajectory.tau[k][0]), 150.0);
  }
  const double n = static_cast<double>(r.trajectory.size() - from);
  EXPECT_LT(std::sqrt(sq1 / n), 0.01);
  EXPECT_LT(std::sqrt(sq2 / n), 0.01);
}

// Every gains file in data/gains/practical/ (the knees of the constrained practical fronts,
// one per surface) tracks in the practical scenario as docs/practical.md requires: RMS over t >= 2
// s at most 0.01 rad per link, and a whole-run RMS₁+RMS₂ within 1.25× of the same gains in
// continuous time (the paper scenario, each preset's own switching).
TEST(Actuator, PracticalGainsTrackInThePracticalScenario) {
  const std::string dir = std::string(SMCLAB_SOURCE_DIR) + "/data/";
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "gains/practical")) {
    if (e.path().extension() != ".ini") continue;
    ++files;
    const std::string gains = e.path().string();
    const std::string preset = e.path().stem().string();
    const exp::RunResult p = exp::Execute(
        exp::BuildRun(exp::ResolveConfig(preset, {gains, dir + "scenarios/practical.ini"}, {})));
    const exp::RunResult c = exp::Execute(exp::BuildRun(exp::ResolveConfig(preset, {gains}, {})));
    ASSERT_TRUE(p.sim.summary.ok && c.sim.summary.ok) << gains;
    EXPECT_LE(p.metrics.joint[0].rms_window, 0.01) << gains;
    EXPECT_LE(p.metrics.joint[1].rms_window, 0.01) << gains;
    const double rp = p.metrics.joint[0].rms + p.metrics.joint[1].rms;
    const double rc = c.metrics.joint[0].rms + c.metrics.joint[1].rms;
    EXPECT_LE(rp, 1.25 * rc) << gains;
  }
  EXPECT_EQ(files, 3);  // nnbsmc, nnbtsmc, nnbbtsmc
}

}  // namespace
}  // namespace smclab::sim
