#pragma once

#include <algorithm>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "smclab/core/config.hpp"
#include "smclab/core/names.hpp"
#include "smclab/core/switching.hpp"
#include "smclab/plant/disturbance.hpp"
#include "smclab/plant/mass_profile.hpp"
#include "smclab/plant/reference.hpp"
#include "smclab/plant/robot_model.hpp"
#include "smclab/plant/two_link_arm.hpp"

namespace smclab::plant {

/// What the plant does at a joint's position limit (plant.joint_limits; docs/robots.md): warn
/// (the run goes on; a warning names the joint and the first time, the metrics say how far and
/// how long) | stop (the run ends there, located as an event, status "joint-limit") | enforce
/// (a mechanical stop: the joint is held there by an inelastic impact, event-located, until the
/// net torque pulls it back; docs/design.md §3, "Joint stops").
enum class JointLimitMode { kWarn, kStop, kEnforce };
inline constexpr core::NameTable<JointLimitMode, 3> kJointLimitModeNames{
    {{JointLimitMode::kWarn, "warn"},
     {JointLimitMode::kStop, "stop"},
     {JointLimitMode::kEnforce, "enforce"}}};

/// Everything on the plant's side of a run: arm, m(t), τ_d(t), reference, Coulomb switching,
/// initial state. Immutable and shareable across threads. Per-joint values have the arm's size
/// n (the paper's arm by default, n = 2).
struct Scenario {
  std::shared_ptr<const Manipulator> arm{std::make_shared<TwoLinkArm>(ArmParams{})};
  int num_joints() const { return arm->num_joints(); }
  std::shared_ptr<const MassProfile> masses;
  Disturbance disturbance{DisturbanceParams{}};
  std::shared_ptr<const Reference> reference;
  bool payload{false};  ///< masses is a payload m_p(t) (an arm from a model file, payload.*).
  core::SwitchKind coulomb{core::SwitchKind::kSign};  ///< sgn(q̇) of (12), event-located.
  double coulomb_eps{1e-3};  ///< Width ε of a smooth Coulomb switch [rad/s].
  VecN q0{ZeroJoints()};     ///< q(0) [rad]; the paper's is 0.
  VecN qd0{ZeroJoints()};    ///< q̇(0) [rad/s]; the paper's is 0.
  /// Actuator limit per joint [N·m]: the plant receives clamp(τ, −τ_max, τ_max); 0 = no limit
  /// (the paper's scenario). See docs/practical.md.
  VecN tau_max{ZeroJoints()};
  /// The joints as the model states them: names and position limits (∓inf where none), and
  /// what happens at a limit.
  std::vector<std::string> joint_names{};
  VecN q_min{VecN::Constant(2, -std::numeric_limits<double>::infinity())};
  VecN q_max{VecN::Constant(2, std::numeric_limits<double>::infinity())};
  JointLimitMode joint_limits{JointLimitMode::kWarn};
  bool has_position_limits() const {
    return q_min.array().isFinite().any() || q_max.array().isFinite().any();
  }
  /// "joint 6 (wrist_3_joint)", or "joint 1" where the model names none.
  std::string JointLabel(int i) const {
    const std::string k = "joint " + std::to_string(i + 1);
    if (static_cast<std::size_t>(i) >= joint_names.size()) return k;
    const std::string& name = joint_names[static_cast<std::size_t>(i)];
    return name.empty() || name == "joint" + std::to_string(i + 1) ? k : k + " (" + name + ")";
  }
  /// What building the arm decided that the user should know (a model file's placeholder
  /// limits, joints merged beyond the chain): warnings for the run.
  std::vector<std::string> notes{};
  bool saturates() const { return (tau_max.array() > 0.0).any(); }
  /// The torque the plant receives for a commanded τ.
  VecN Saturate(const VecN& tau) const {
    VecN out = tau;
    for (int i = 0; i < out.size(); ++i) {
      if (tau_max[i] > 0.0) out[i] = std::clamp(tau[i], -tau_max[i], tau_max[i]);
    }
    return out;
  }
};

/// Registers the keys plant.*, mass.*, noise.*, ref.* with their defaults.
void RegisterPlantParams(core::ParamRegistry* registry);
/// Builds the scenario from a resolved configuration; throws ConfigError/InputError.
Scenario ScenarioFromConfig(const core::Config& config);
/// The description of plant.model's file with the keys that change it: plant.tip, plant.lock
/// (as the file is read), plant.gravity, plant.base, plant.tool, plant.armature, payload.com.
/// Throws ConfigError/InputError; for plant.model = paper, a ConfigError.
RobotDescription DescriptionFromConfig(const core::Config& config);
/// The arm of plant.model: the paper's (plant.a1 ... plant.Fc) or a model file. A model file's
/// arm has its own lengths, masses, gravity and friction: the paper's keys set by the user are
/// refused, not ignored (ConfigError). What reading the file decided is in *notes.
std::shared_ptr<const Manipulator> ArmFromConfig(const core::Config& config,
                                                 std::vector<std::string>* notes);
/// The number of joints of the config's arm (plant.model): 2 for the paper's, else the model
/// file's (read for it).
int JointsFromConfig(const core::Config& config);

/// The file a key names (plant.model, mass.table, payload.table, ref.table): beside the INI
/// file that set it, as `include =` is, else as ResolveDataPath finds it. A file none of those
/// holds is refused (ConfigError) naming the key, the file that set it and where it looked.
std::string PathOfKey(const core::Config& config, const std::string& key);

/// Resolves a data file path: as given if it exists (absolute, or relative to the working
/// folder), else relative to the smclab source folder, else to the installed copy
/// (<prefix>/share/smclab, cmake --install) — so "data/..." works from anywhere.
std::string ResolveDataPath(const std::string& path);

}  // namespace smclab::plant
