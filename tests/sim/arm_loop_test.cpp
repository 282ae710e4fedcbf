// The closed loop over the plant seam (docs/design.md §9): an arm from a model file runs through
// the same integrator, events, controllers and metrics as the paper's arm.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "sim_test_util.hpp"
#include "smclab/control/controller_spec.hpp"
#include "smclab/core/error.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/metrics/metrics.hpp"
#include "smclab/sim/simulate.hpp"

namespace smclab::sim {
namespace {

using smclab::testing::MakeSetup;

exp::RunSetup FromFiles(const std::string& preset, const std::vector<std::string>& files,
                        const std::vector<std::string>& sets = {}) {
  return exp::BuildRun(exp::ResolveConfig(preset, files, sets));
}

// The paper's arm written as a DH file (data/robots/two_link_paper.ini: point masses at the link
// ends, its friction, constant masses) gives the paper's run through the general path — RNEA,
// CRBA, Cholesky, the n-joint stick-slip solve — with the exact signs of the robust term and of
// Coulomb friction as events: the same closed loop to integration accuracy.
TEST(ArmLoop, ThePaperArmAsAModelFileGivesThePaperRun) {
  const std::vector<std::string> common = {"sim.T=6", "controller.switching=sign",
                                           "switch.mode=filippov"};
  std::vector<std::string> paper = common, file = common;
  paper.push_back("mass.profile=constant");
  file.push_back("plant.model=data/robots/two_link_paper.ini");
  file.push_back("controller.gain_scale=none");  // the paper's gains as written, on its arm
  const exp::RunSetup a = MakeSetup("nnbtsmc", paper);
  const exp::RunSetup b = MakeSetup("nnbtsmc", file);
  EXPECT_FALSE(a.scenario.arm->name() == b.scenario.arm->name());
  const SimulationResult ra = Simulate(a.scenario, *a.controller, a.sim);
  const SimulationResult rb = Simulate(b.scenario, *b.controller, b.sim);
  ASSERT_TRUE(ra.summary.ok) << ra.summary.message;
  ASSERT_TRUE(rb.summary.ok) << rb.summary.message;
  EXPECT_GT(rb.summary.stats.events, 10);  // the switches were events on both
  ASSERT_EQ(ra.trajectory.size(), rb.trajectory.size());
  double most = 0.0;
  for (std::size_t k = 0; k < ra.trajectory.size(); ++k) {
    most = std::max(most, (ra.trajectory.q[k] - rb.trajectory.q[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(most, 1e-4);
  const metrics::Metrics ma = metrics::ComputeMetrics(ra.trajectory, {});
  const metrics::Metrics mb = metrics::ComputeMetrics(rb.trajectory, {});
  for (int j = 0; j < 2; ++j) EXPECT_NEAR(ma.joint[j].rms, mb.joint[j].rms, 1e-3 * ma.joint[j].rms);
  EXPECT_TRUE(ra.trajectory.has_masses());
  EXPECT_FALSE(rb.trajectory.has_masses());  // a model file's masses do not vary
}

// The unforced, frictionless 7-joint Panda (its model has no drive friction) keeps its energy
// through the closed loop: the seam adds nothing that is not the arm's.
TEST(ArmLoop, TheUnforcedPandaKeepsItsEnergy) {
  exp::RunSetup s = MakeSetup(
      "nnbsmc", {"plant.model=data/robots/panda.ini", "ref.kind=sinusoid", "noise.kind=off",
                 "plant.q0=0,-0.3,0,-2,0,1.8,0.8", "plant.qd0=0.5", "sim.T=2", "solver.rtol=1e-11",
                 "solver.atol=1e-12", "solver.method=bdf"});
  const smclab::testing::ZeroController zero(7);
  const SimulationResult r = Simulate(s.scenario, zero, s.sim);
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  const plant::Manipulator& arm = *s.scenario.arm;
  const auto energy = [&](std::size_t k) {
    return arm.KineticEnergy(r.trajectory.q[k], r.trajectory.qd[k], {}) +
           arm.PotentialEnergy(r.trajectory.q[k], {});
  };
  const double e0 = energy(0);
  double drift = 0.0, motion = 0.0;
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    drift = std::max(drift, std::abs(energy(k) - e0));
    motion = std::max(motion, (r.trajectory.q[k] - r.trajectory.q[0]).norm());
  }
  EXPECT_GT(motion, 0.1);  // it moved: the check is not of a resting arm
  EXPECT_LT(drift, 1e-6 * (1.0 + std::abs(e0)));
}

// Everything a run reports is sized by the arm: the CSV's columns, the metrics per joint.
TEST(ArmLoop, OutputsAreSizedByTheArm) {
  exp::RunSetup s = MakeSetup(
      "nnbsmc", {"plant.model=data/robots/puma560.ini", "ref.kind=sinusoid", "sim.T=0.5"});
  const SimulationResult r = Simulate(s.scenario, *s.controller, s.sim);
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  EXPECT_EQ(r.trajectory.joints(), 6);
  const std::string header = r.trajectory.CsvHeader();
  EXPECT_EQ(header.rfind("t,q1,q2,q3,q4,q5,q6,qd1,", 0), 0u) << header;
  EXPECT_NE(header.find(",taud6,W1,W2,W3,W4,W5,W6\n"), std::string::npos) << header;
  EXPECT_EQ(header.find("m1"), std::string::npos);
  const metrics::Metrics m = metrics::ComputeMetrics(r.trajectory, {});
  EXPECT_EQ(m.joint.size(), 6u);
  EXPECT_EQ(metrics::MetricColumns(6).size(), 13u * 6u + 1u);
  EXPECT_EQ(r.tracking.Rms().size(), 6);
  EXPECT_NEAR(r.tracking.Rms()[5], m.joint[5].rms, 1e-15);
}

// Keys of the paper's arm are refused for a model file, with the key and why.
TEST(ArmLoop, ThePaperArmsKeysAreRefusedForAModelFile) {
  for (const std::string key : {"plant.a1=2", "mass.profile=constant", "plant.Fc=0"}) {
    try {
      MakeSetup("nnbsmc", {"plant.model=data/robots/puma560.ini", "ref.kind=sinusoid", key});
      ADD_FAILURE() << key << " was accepted";
    } catch (const core::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key.substr(0, key.find('='))), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(MakeSetup("nnbsmc", {"plant.model=data/robots/puma560.ini"}), core::ConfigError)
      << "ref.kind=paper is two joints";
  EXPECT_THROW(MakeSetup("nnbsmc", {"plant.model=data/robots/puma560.ini", "ref.kind=sinusoid",
                                    "controller.Kv=1,2"}),
               core::ConfigError)
      << "two gains for six joints";
}

// The paper's time-varying mass for any arm: a payload at the flange, m_p(t), with the profile
// kinds of the paper's arm. Its steps are breakpoints (the solver stops there), the CSV records
// it (mp), the arm feels it, and each arm refuses the other's mass keys.
TEST(ArmLoop, APayloadVariesInTime) {
  const std::vector<std::string> base = {"plant.model=data/robots/puma560.ini", "ref.kind=sinusoid",
                                         "sim.T=3", "noise.kind=off"};
  std::vector<std::string> steps = base;
  for (const char* k : {"payload.profile=steps", "payload.mass=1", "payload.step_times=1,2",
                        "payload.step_masses=4,0.5"}) {
    steps.push_back(k);
  }
  const exp::RunSetup a = MakeSetup("nnbsmc", base), b = MakeSetup("nnbsmc", steps);
  const SimulationResult ra = Simulate(a.scenario, *a.controller, a.sim);
  const SimulationResult rb = Simulate(b.scenario, *b.controller, b.sim);
  ASSERT_TRUE(ra.summary.ok && rb.summary.ok) << rb.summary.message;
  EXPECT_FALSE(ra.trajectory.has_payload());
  ASSERT_TRUE(rb.trajectory.has_payload());
  EXPECT_NE(rb.trajectory.CsvHeader().find(",taud6,mp,W1,"), std::string::npos);
  EXPECT_EQ(rb.trajectory.m[500].payload, 1.0);   // t = 0.5 s
  EXPECT_EQ(rb.trajectory.m[1000].payload, 4.0);  // t = 1 s: from the step on
  EXPECT_EQ(rb.trajectory.m[2500].payload, 0.5);
  EXPECT_GE(rb.summary.stats.restarts, ra.summary.stats.restarts + 2);  // stopped at both steps
  double differs = 0.0;
  for (std::size_t k = 0; k < ra.trajectory.size(); ++k) {
    differs = std::max(differs, (ra.trajectory.tau[k] - rb.trajectory.tau[k]).norm());
  }
  EXPECT_GT(differs, 1.0);  // holding 4 kg more takes torque
  for (const std::string key : {"payload.profile=constant", "payload.mass=2"}) {
    EXPECT_THROW(MakeSetup("nnbsmc", {key}), core::ConfigError) << key << " on the paper's arm";
  }
  std::vector<std::string> bad = base;
  bad.push_back("payload.profile=sinusoid");
  bad.push_back("payload.sin_amp=2");  // larger than the mean mass, 1 kg
  EXPECT_THROW(MakeSetup("nnbsmc", bad), core::ConfigError);
}

// The committed scenario and NN-SMC gains track every joint of each arm to 0.01 rad RMS after
// the transient (t >= 2 s), over the scenario's whole run, as gains a robot would take
// (docs/tune.md): under 1 % of the run at a torque limit, the torque's variation under 10 τ_max
// per second on every joint.
TEST(ArmLoop, CommittedGainsTrackEveryJoint) {
  for (const std::string arm : {"puma560", "panda"}) {
    for (const std::string law : {"nnbsmc", "nnbtsmc"}) {
      const std::string root = SMCLAB_SOURCE_DIR;
      const std::string gains = root + "/data/gains/" + arm + "/" + law + ".ini";
      // As the file's "use:" line runs them: with the request's settings that are no gene
      // (the terminal gains were tuned with controller.switching = tanh).
      std::vector<std::string> sets;
      std::ifstream in(gains);
      for (std::string line; std::getline(in, line);) {
        if (line.rfind("# use:", 0) != 0) continue;
        std::istringstream words(line);
        for (std::string w, prev; words >> w; prev = w) {
          if (prev == "--set") sets.push_back(w);
        }
      }
      const exp::RunSetup s =
          FromFiles(law, {root + "/data/scenarios/" + arm + ".ini", gains}, sets);
      const SimulationResult r = Simulate(s.scenario, *s.controller, s.sim);
      ASSERT_TRUE(r.summary.ok) << arm << " " << law << ": " << r.summary.message;
      const metrics::Metrics m = metrics::ComputeMetrics(r.trajectory, s.metrics);
      for (std::size_t j = 0; j < m.joint.size(); ++j) {
        EXPECT_LE(m.joint[j].rms_window, 0.01) << arm << " " << law << " joint " << j + 1;
        EXPECT_LT(m.joint[j].sat_share, 0.01) << arm << " " << law << " joint " << j + 1;
        EXPECT_LE(m.joint[j].tv_per_s, 10.0 * s.scenario.tau_max[static_cast<int>(j)])
            << arm << " " << law << " joint " << j + 1;
      }
    }
  }
}

// Gains that mean the same on any arm: every built-in preset, with its hand gains and no per-arm
// editing, tracks the PUMA 560, the Panda, the UR5e and the Kinova Gen3 at 1 kHz sampled within
// the arms' torque limits — no sampled-loop warning, under 1 % of the run at a limit, the window
// RMS within 1e-2 rad but in the cells docs/robots.md's table names with their reasons.
// controller.gain_scale = none (the paper arm's gains as written) is what the check warns about.
TEST(ArmLoop, EveryPresetTracksEveryArmSampled) {
  // The cells of docs/robots.md's table above 1e-2 rad, each with the reason the table gives,
  // at 1.25 times the RMS it states; every other cell is held to 1e-2.
  const std::map<std::string, double> beyond = {
      {"puma560 pd-gravity", 1.9e-2},   {"puma560 computed-torque", 1.9e-2},
      {"panda nnbbtsmc", 1.4e-2},       {"ur5e nnbbtsmc", 3.0e-2},
      {"ur5e computed-torque", 1.4e-2}, {"gen3 nnbsmc", 1.8e-2},
      {"gen3 nnbtsmc", 1.9e-2},         {"gen3 nnbbtsmc", 3.4e-2}};
  for (const char* arm : {"puma560", "panda", "ur5e", "gen3"}) {
    const std::string scenario = std::string("data/scenarios/") + arm + ".ini";
    for (const char* preset : {"nnbsmc", "nnbtsmc", "nnbbtsmc", "pd-gravity", "computed-torque"}) {
      const exp::RunSetup s = FromFiles(preset, {scenario});
      for (const std::string& w : s.warnings) {
        EXPECT_EQ(w.find("sampled velocity loop"), std::string::npos) << arm << " " << preset;
      }
      ASSERT_EQ(s.sim.mode, SimOptions::Mode::kSampled);
      const exp::RunResult r = exp::Execute(s);
      ASSERT_TRUE(r.sim.summary.ok) << arm << " " << preset << ": " << r.sim.summary.message;
      const auto cell = beyond.find(std::string(arm) + " " + preset);
      const double bound = cell != beyond.end() ? cell->second : 1e-2;
      for (std::size_t j = 0; j < r.metrics.joint.size(); ++j) {
        const metrics::JointMetrics& m = r.metrics.joint[j];
        EXPECT_LT(m.sat_share, 0.01) << arm << " " << preset << " joint " << j + 1;
        EXPECT_LE(m.rms_window, bound) << arm << " " << preset << " joint " << j + 1;
      }
    }
  }
  const exp::RunSetup raw =
      FromFiles("nnbsmc", {"data/scenarios/panda.ini"}, {"controller.gain_scale=none"});
  ASSERT_FALSE(raw.warnings.empty());
  EXPECT_NE(raw.warnings.back().find("sampled velocity loop is unstable"), std::string::npos);
  EXPECT_NE(raw.warnings.back().find("joint 7"), std::string::npos) << raw.warnings.back();
}

// The sampled-loop check looks along the reference path, not only at the start: the Gen3 with
// its shoulder about Kinova's 15 degrees (the committed scenario's centre moved to 0.7 rad for
// this) passes q2 = 0, where joints 1 and 3 align; the warning names the time and the two joints.
TEST(ArmLoop, TheSampledLoopCheckFollowsTheReferencePath) {
  const std::string home =
      "0, 0.2617993877991494, 3.141592653589793, -2.2689280275926285, 0, "
      "0.9599310885968813, 1.5707963267948966";
  const exp::RunSetup s =
      FromFiles("nnbsmc", {"data/scenarios/gen3.ini"}, {"plant.q0=" + home, "ref.centre=" + home});
  std::string warning;
  for (const std::string& w : s.warnings) {
    if (w.find("sampled velocity loop") != std::string::npos) warning = w;
  }
  ASSERT_FALSE(warning.empty());
  EXPECT_NE(warning.find("on the reference path at t = 7."), std::string::npos) << warning;
  EXPECT_NE(warning.find("joint 1 (joint_1) and joint 3 (joint_3)"), std::string::npos) << warning;
  // At the start alone it is stable: a run of 1 s stays inside the safe part of the path.
  const exp::RunSetup early = FromFiles("nnbsmc", {"data/scenarios/gen3.ini"},
                                        {"plant.q0=" + home, "ref.centre=" + home, "sim.T=1"});
  for (const std::string& w : early.warnings) {
    EXPECT_EQ(w.find("sampled velocity loop"), std::string::npos) << w;
  }
}

// The scaling itself: the paper's arm keeps its gains; a model-file arm's preset gains are read
// per unit of each joint's effective inertia (b per unit of its disturbance bound); gains the
// user gives stay as given.
TEST(ArmLoop, PresetGainsAreReadPerUnitOfInertia) {
  const exp::RunSetup paper = MakeSetup("nnbsmc", {});
  EXPECT_EQ(paper.warnings.size(), 0u);
  const core::Config c = exp::ResolveConfig("nnbsmc", {"data/scenarios/puma560.ini"}, {});
  const exp::RunSetup puma = exp::BuildRun(c);
  const VecN m = control::EffectiveInertia(puma.scenario);
  // With the scenario's heaviest payload (2.5 kg from t = 5 s): between the inertia with the
  // other joints free and with them held.
  const MatN M = puma.scenario.arm->MassMatrix(puma.scenario.q0, puma.scenario.masses->At(6.0));
  const Eigen::MatrixXd Minv = Eigen::MatrixXd(M.topLeftCorner(6, 6)).inverse();
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(m[i], M(i, i) * (1.0 + 1e-12));
    EXPECT_GE(m[i], (1.0 - 1e-12) / Minv(i, i));
    EXPECT_NEAR(m[i], std::sqrt(M(i, i) / Minv(i, i)), 1e-12 * m[i]);
  }
  control::ControllerSpec spec = control::ControllerSpecFromConfig(c, 6);
  control::ControllerSpec scaled = spec;
  control::ScalePresetGains(c, puma.scenario, &scaled);
  for (int i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(scaled.nn.Kv[i], spec.nn.Kv[i] * m[i]);
    EXPECT_DOUBLE_EQ(scaled.nn.b[i], spec.nn.b[i] * puma.scenario.disturbance.params().BoundOf(i));
  }
  const core::Config given =
      exp::ResolveConfig("nnbsmc", {"data/scenarios/puma560.ini"}, {"controller.Kv=7"});
  control::ControllerSpec kept = control::ControllerSpecFromConfig(given, 6);
  control::ScalePresetGains(given, puma.scenario, &kept);
  EXPECT_EQ(kept.nn.Kv[3], 7.0);
  EXPECT_NE(kept.nn.b[3], spec.nn.b[3]) << "b still the preset's, so read per unit";
}

// plant.joint_limits: warn goes on and says where; stop ends the run at the located crossing,
// with its own status; a q0 outside the limits is refused.
TEST(ArmLoop, JointLimitsWarnStopAndRefuse) {
  const std::vector<std::string> far = {"ref.amp=2", "sim.T=4"};
  exp::RunResult warn = exp::Execute(FromFiles("nnbsmc", {"data/scenarios/puma560.ini"}, far));
  ASSERT_TRUE(warn.sim.summary.ok) << warn.sim.summary.message;
  ASSERT_FALSE(warn.notes.empty());
  EXPECT_NE(warn.notes.front().find("went beyond its"), std::string::npos) << warn.notes.front();
  double excess = 0.0;
  for (const auto& j : warn.metrics.joint) excess = std::max(excess, j.limit_excess);
  EXPECT_GT(excess, 0.05);
  std::vector<std::string> stop_sets = far;
  stop_sets.push_back("plant.joint_limits=stop");
  const exp::RunSetup stop_setup = FromFiles("nnbsmc", {"data/scenarios/puma560.ini"}, stop_sets);
  const exp::RunResult stop = exp::Execute(stop_setup);
  EXPECT_EQ(stop.sim.summary.status, RunStatus::kJointLimit);
  EXPECT_LT(stop.sim.summary.t_end, 4.0);
  EXPECT_NE(stop.sim.summary.message.find("reached its"), std::string::npos);
  // The run ended on a limit: some joint's last state is at it, to the root's tolerance.
  const Trajectory& tr = stop.sim.trajectory;
  const plant::Scenario& sc = stop_setup.scenario;
  double closest = 1e9;
  for (int j = 0; j < 6; ++j) {
    closest = std::min(
        {closest, std::abs(tr.q.back()[j] - sc.q_max[j]), std::abs(tr.q.back()[j] - sc.q_min[j])});
  }
  EXPECT_LT(closest, 0.05) << "the last output point is within one grid step of the limit";
  EXPECT_THROW(FromFiles("nnbsmc", {"data/scenarios/puma560.ini"}, {"plant.q0=0,0.5,-1,0,3,0"}),
               core::ConfigError);
}

}  // namespace
}  // namespace smclab::sim
