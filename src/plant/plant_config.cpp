#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "smclab/core/data_path.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/plant/cartesian_reference.hpp"
#include "smclab/plant/robot_file.hpp"
#include "smclab/plant/robot_model.hpp"
#include "smclab/plant/scenario.hpp"

#ifndef SMCLAB_SOURCE_DIR
#define SMCLAB_SOURCE_DIR "."
#endif

namespace smclab::plant {

using core::ConfigError;
using core::Range;

/// Masses (links, payload) in (0, 1e4] kg and breakpoints from 1e-9 s: MassProfile's limits.
const Range kMassRange{0.0, MassProfile::kMaxMass, true, false};
const Range kBreakRange{MassProfile::kMinBreakTime, 1e6, false, false};
/// A payload may be 0 kg (an empty gripper that then picks).
const Range kPayloadRange{0.0, MassProfile::kMaxMass, false, false};

void RegisterPlantParams(core::ParamRegistry* r) {
  r->Add({"plant.model", "paper", "-",
          "the arm: paper (the paper's two-link arm, plant.a1 ... plant.Fc) or a model file, "
          "a DH table (.ini) or a URDF (.urdf), e.g. data/robots/puma560.ini (docs/robots.md)"});
  r->Add(
      {"plant.gravity", "", "m/s^2",
       "model file: gravity x,y,z in the world frame (\"\": the file's; a URDF's is 0,0,-9.81)"});
  r->Add({"plant.base", "", "m,rad",
          "model file: the base's pose in the world, x,y,z,roll,pitch,yaw (URDF's rpy; \"\": "
          "the identity); gravity is turned into the base frame"});
  r->Add({"plant.tool", "", "m,rad",
          "model file: the tool frame in the tip's frame (the last body's; a URDF's tip link), "
          "x,y,z,roll,pitch,yaw; payload.com is measured in it"});
  r->Add({"plant.tip", "", "-",
          "URDF: the link the arm ends at (a tree is accepted when it is named: the chain from "
          "the root to it)"});
  r->Add({"plant.lock", "", "rad",
          "model file: joints held at a value and merged rigidly, name=value,... (a URDF "
          "prismatic joint's value in m)"});
  r->Add({"plant.armature", "", "kg*m^2",
          "model file: rotor inertia added to M's diagonal, one value or one per joint (after "
          "plant.lock)"});
  r->Add({"plant.a1", "1", "m", "length of link 1 (paper Table 1)"});
  r->Add({"plant.a2", "1", "m", "length of link 2 (paper Table 1)"});
  r->Add({"plant.g", "9.8", "m/s^2", "gravitational acceleration (paper Table 1)"});
  r->Add({"plant.Fv", "1", "N*m*s/rad", "viscous friction coefficient F_v, (12)"});
  r->Add({"plant.Fc", "2", "N*m", "Coulomb friction torque F_c, (12)"});
  r->Add({"plant.coulomb", "sign", "-",
          "Coulomb switching sgn(qdot): sign (event-located, exact) | sat | tanh | sigmoid"});
  r->Add({"plant.coulomb_eps", "1e-3", "rad/s", "width of a smooth Coulomb switch"});
  // The defaults "0,0" are the paper's arm's; for an arm of n joints they mean 0 on every joint.
  r->Add({"plant.q0", "0,0", "rad",
          "initial joint angles q(0), one value or one per joint (paper: 0)"});
  r->Add({"plant.qd0", "0,0", "rad/s", "initial joint velocities qdot(0) (paper: 0)"});
  r->Add({"plant.joint_limits", "warn", "-",
          "at a model's position limit: warn (a warning and the metrics limit_excess, "
          "limit_time) | stop (the run ends there, status joint-limit) | enforce (a "
          "mechanical stop: inelastic impact, the joint held until the net torque pulls it "
          "back); plant.q0 outside is refused"});
  r->Add({"plant.tau_max", "0,0", "N*m",
          "actuator limit per joint: the plant receives clamp(tau, -tau_max, tau_max); 0 = none "
          "(paper); model = the model file's limits. data/scenarios/practical.ini: 150,65 "
          "(twice the largest static gravity load)"});
  r->Add({"mass.profile", "table", "-",
          "link-mass profile m(t): table | constant | sinusoid | steps (paper Fig. 3 is lost; "
          "the default table is our assumption)"});
  r->Add({"mass.table", "data/mass_profile_default.csv", "-",
          "CSV 't,m1,m2' for profile=table, piecewise linear (relative paths also tried "
          "against the smclab source folder)"});
  r->Add({"mass.m1", "0.8", "kg", "m1 for constant/sinusoid (mean)/steps (initial); Lewis"});
  r->Add({"mass.m2", "2.3", "kg", "m2 for constant/sinusoid (mean)/steps (initial); Lewis"});
  r->Add({"mass.sin_amp", "0,1", "kg", "sinusoid amplitudes A1,A2: m_i + A_i sin(2 pi f t)"});
  r->Add({"mass.sin_freq", "0.1", "Hz", "sinusoid frequency f"});
  r->Add({"mass.step_times", "5,12.5", "s", "steps: times at which the masses jump"});
  r->Add({"mass.step_m1", "1.0,0.8", "kg", "steps: m1 from each step time on"});
  r->Add({"mass.step_m2", "3.3,2.3", "kg", "steps: m2 from each step time on"});
  r->Add({"payload.profile", "none", "-",
          "payload m_p(t) at the flange of an arm from a model file (the paper's m(t) for any "
          "arm): none | constant | sinusoid | steps | table"});
  r->Add({"payload.mass", "1", "kg", "payload: constant, sinusoid mean, steps' initial mass"});
  r->Add({"payload.sin_amp", "0.5", "kg", "payload sinusoid: m_p + A sin(2 pi f t)"});
  r->Add({"payload.sin_freq", "0.1", "Hz", "payload sinusoid: frequency f"});
  r->Add({"payload.step_times", "5,12.5", "s", "payload steps: times at which m_p jumps"});
  r->Add({"payload.step_masses", "2,0.5", "kg", "payload steps: m_p from each step time on"});
  r->Add({"payload.table", "", "-", "payload table: CSV 't,mp', piecewise linear"});
  r->Add(
      {"payload.com", "0,0,0", "m", "payload: its position in the flange's (last body's) frame"});
  r->Add({"noise.kind", "held", "-",
          "disturbance tau_d shape: held (zero-order hold) | linear | off (paper: bounded "
          "random noise, no spectrum given)"});
  r->Add({"noise.bound", "1", "N*m",
          "|tau_d,i| <= bound, one value or one per joint (paper Table 2: 1)"});
  r->Add({"noise.rate", "10", "Hz", "disturbance samples per second (Simulink's 0.1 s)"});
  r->Add({"noise.seed", "1", "-", "seed of the disturbance generator (unsigned integer)"});
  r->Add({"ref.kind", "paper", "-",
          "reference: paper (Table 2, two joints) | setpoint | sinusoid (per joint, "
          "ref.centre + ref.amp sin(ref.omega t + ref.phase)) | quintic (plant.q0 to "
          "ref.setpoint over ref.duration, at rest at both ends, as the toolbox's jtraj) | table "
          "(ref.table) | cartesian (the tool's path ref.path, by inverse kinematics; a model "
          "file's arm)"});
  r->Add({"ref.setpoint", "1.5707963267948966,0", "rad",
          "set point for ref.kind=setpoint, the end pose for quintic"});
  r->Add({"ref.centre", "0", "rad", "sinusoid: centre per joint"});
  r->Add({"ref.amp", "0.5", "rad", "sinusoid: amplitude per joint"});
  r->Add({"ref.omega", "0.5", "rad/s", "sinusoid: angular frequency per joint"});
  r->Add({"ref.phase", "0", "rad", "sinusoid: phase per joint"});
  r->Add({"ref.duration", "2", "s", "quintic: duration of the motion"});
  r->Add({"ref.table", "", "-",
          "table: CSV 't,q1..qn' of poses, interpolated with continuous q, qdot, qddot (at rest "
          "at the first and last rows, held before and after)"});
  r->Add({"ref.path", "line", "-",
          "cartesian: line (from the tool's pose at plant.q0 to ref.to over ref.duration) | "
          "circle (about ref.circle_centre, axis ref.circle_normal, at ref.circle_rate) | "
          "waypoints (ref.waypoints); the orientation held but between waypoints"});
  r->Add({"ref.to", "", "m", "cartesian line: the end position x,y,z in the world frame"});
  r->Add({"ref.circle_centre", "", "m", "cartesian circle: a point x,y,z on its axis (world)"});
  r->Add({"ref.circle_normal", "0,0,1", "-", "cartesian circle: its axis (world)"});
  r->Add({"ref.circle_rate", "0.5", "rad/s", "cartesian circle: the angular rate about the axis"});
  r->Add({"ref.waypoints", "", "-",
          "cartesian waypoints: CSV 't,x,y,z' or 't,x,y,z,qw,qx,qy,qz' (world frame), quintic "
          "at rest at each"});
  r->Add({"ref.orientation", "track", "-",
          "cartesian: track (the tool's pose, 6 joints or more) | free (its position only)"});
  r->Add({"ref.ik_dt", "0.005", "s",
          "cartesian: the grid the inverse kinematics is solved on (quintic Hermite between)"});
}

std::string ResolveDataPath(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::path(path).is_absolute() || fs::exists(path, ec)) return path;
  const std::string shipped = core::DataFile(path, path);  // installed, else the source tree
  return shipped.empty() ? path : shipped;
}

std::string PathOfKey(const core::Config& c, const std::string& key) {
  namespace fs = std::filesystem;
  const std::string& value = c.GetString(key);
  const std::string& origin = c.Origin(key);
  std::error_code ec;
  const bool from_file = origin != "default" && origin != "--set" &&
                         origin.rfind("preset", 0) != 0 && fs::is_regular_file(origin, ec);
  std::string looked;
  if (from_file && !value.empty() && !fs::path(value).is_absolute()) {
    const fs::path beside = fs::path(origin).parent_path() / value;
    if (fs::exists(beside, ec)) return beside.string();
    looked = "beside " + origin + " (" + beside.string() + "), ";
  }
  const std::string found = ResolveDataPath(value);
  if (value.empty() || fs::exists(found, ec)) return found;
  const std::string data = core::DataDirectory();
  throw ConfigError(key, value,
                    "names no file" + (from_file ? " (set in " + origin + ")" : std::string()) +
                        ": looked " + looked + "in the working folder" +
                        (data.empty() ? "" : ", in " + data) + " and in the source tree");
}

namespace {

std::uint64_t GetSeed(const core::Config& c, const std::string& key) {
  const std::string& v = c.GetString(key);
  std::uint64_t x = 0;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc() || p != v.data() + v.size()) {
    throw ConfigError(key, v, "must be an unsigned integer (0 to 18446744073709551615)");
  }
  return x;
}

enum class MassProfileKind { kTable, kConstant, kSinusoid, kSteps };
constexpr core::NameTable<MassProfileKind, 4> kMassProfileNames{
    {{MassProfileKind::kTable, "table"},
     {MassProfileKind::kConstant, "constant"},
     {MassProfileKind::kSinusoid, "sinusoid"},
     {MassProfileKind::kSteps, "steps"}}};
enum class ReferenceKind { kPaper, kSetpoint, kSinusoid, kQuintic, kTable, kCartesian };
constexpr core::NameTable<ReferenceKind, 6> kReferenceNames{
    {{ReferenceKind::kPaper, "paper"},
     {ReferenceKind::kSetpoint, "setpoint"},
     {ReferenceKind::kSinusoid, "sinusoid"},
     {ReferenceKind::kQuintic, "quintic"},
     {ReferenceKind::kTable, "table"},
     {ReferenceKind::kCartesian, "cartesian"}}};

std::shared_ptr<const MassProfile> MassesFromConfig(const core::Config& c) {
  const MassProfileKind kind =
      core::ParseName(kMassProfileNames, "mass.profile", c.GetString("mass.profile"));
  const Masses base{c.GetDouble("mass.m1", kMassRange), c.GetDouble("mass.m2", kMassRange)};
  if (kind == MassProfileKind::kTable) {
    const std::string& path = c.GetString("mass.table");
    if (path.empty()) throw ConfigError("mass.table", path, "must name a CSV file 't,m1,m2'");
    return TableMassProfile::FromCsv(PathOfKey(c, "mass.table"));
  }
  if (kind == MassProfileKind::kConstant) return std::make_shared<ConstantMassProfile>(base);
  if (kind == MassProfileKind::kSinusoid) {
    const Vec2 amp = c.GetVec2("mass.sin_amp", Range::Closed(0.0, MassProfile::kMaxMass));
    const double f = c.GetDouble("mass.sin_freq", Range::Positive());
    auto p = std::make_shared<SinusoidalMassProfile>(base, amp[0], amp[1], f);
    if (!(p->MinMass() > 0.0)) {
      throw ConfigError("mass.sin_amp", c.GetString("mass.sin_amp"),
                        "must be smaller than mass.m1 and mass.m2 (masses stay > 0)");
    }
    return p;
  }
  // MassProfileKind::kSteps
  const auto times = c.GetList("mass.step_times", kBreakRange);
  const auto m1 = c.GetList("mass.step_m1", kMassRange);
  const auto m2 = c.GetList("mass.step_m2", kMassRange);
  if (m1.size() != times.size() || m2.size() != times.size()) {
    throw ConfigError("mass.step_m1", c.GetString("mass.step_m1"),
                      "mass.step_m1 and mass.step_m2 must have one value per step time (" +
                          std::to_string(times.size()) + ")");
  }
  std::vector<Masses> values;
  for (std::size_t k = 0; k < times.size(); ++k) values.push_back({m1[k], m2[k]});
  return std::make_shared<StepMassProfile>(base, times, std::move(values));
}

/// A per-joint plant key whose default is zero ("0,0", the paper's arm's): zero on each of the n
/// joints while it keeps its default.
VecN ZeroByDefault(const core::Config& c, const std::string& key, int n,
                   const Range& range = Range::Any()) {
  if (c.Origin(key) == "default") return VecN::Zero(n);
  return c.GetJoints(key, n, range);
}

std::vector<double> ToVector(const VecN& v) { return {v.data(), v.data() + v.size()}; }

/// x,y,z,roll,pitch,yaw as a pose (URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll)); "" = identity.
Eigen::Isometry3d PoseFromConfig(const core::Config& c, const std::string& key) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (c.GetString(key).empty()) return T;
  const std::vector<double> v = c.GetList(key);
  if (v.size() != 6) {
    throw ConfigError(key, c.GetString(key), "must be six numbers x,y,z,roll,pitch,yaw [m, rad]");
  }
  T.linear() = (Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

/// plant.lock: name=value,... in order.
std::vector<std::pair<std::string, double>> LocksFromConfig(const core::Config& c) {
  std::vector<std::pair<std::string, double>> out;
  const std::string& text = c.GetString("plant.lock");
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    const auto trim = [](std::string t) {
      const auto b = t.find_first_not_of(" \t"), e = t.find_last_not_of(" \t");
      return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
    };
    const std::string name = trim(item.substr(0, eq));
    double v = 0.0;
    std::size_t used = 0;
    bool ok = eq != std::string::npos && !name.empty();
    if (ok) {
      const std::string value = trim(item.substr(eq + 1));
      try {
        v = std::stod(value, &used);
      } catch (const std::exception&) {
        ok = false;
      }
      ok = ok && used == value.size() && std::isfinite(v);
    }
    if (!ok) {
      throw ConfigError("plant.lock", text,
                        "must be joint=value pairs, comma-separated (e.g. finger_joint1=0.04)");
    }
    out.emplace_back(name, v);
  }
  return out;
}

}  // namespace

RobotDescription DescriptionFromConfig(const core::Config& c) {
  const std::string& model = c.GetString("plant.model");
  if (model == "paper") {
    for (const char* key : {"plant.gravity", "plant.base", "plant.tool", "plant.tip", "plant.lock",
                            "plant.armature"}) {
      if (c.Origin(key) != "default") {
        throw ConfigError(key, c.GetString(key),
                          "is a key of an arm from a model file; the paper's arm "
                          "(plant.model = paper) has plant.g");
      }
    }
    throw ConfigError("plant.model", model, "is the paper's arm, not a model file");
  }
  ModelOptions options;
  options.tip = c.GetString("plant.tip");
  options.lock = LocksFromConfig(c);
  RobotDescription d = ReadRobotFile(PathOfKey(c, "plant.model"), options);
  if (!c.GetString("plant.gravity").empty()) {
    const std::vector<double> g = c.GetList("plant.gravity");
    if (g.size() != 3) {
      throw ConfigError("plant.gravity", c.GetString("plant.gravity"),
                        "must be three numbers x,y,z [m/s^2] in the world frame");
    }
    d.gravity = Eigen::Vector3d(g[0], g[1], g[2]);
  }
  d.base = PoseFromConfig(c, "plant.base");
  d.gravity = d.base.linear().transpose() * d.gravity;
  d.tool = d.tool * PoseFromConfig(c, "plant.tool");
  const int n = static_cast<int>(d.bodies.size());
  if (!c.GetString("plant.armature").empty() && n >= 1 && n <= kMaxJoints) {
    const VecN a = c.GetJoints("plant.armature", n, Range::NonNegative());
    for (int i = 0; i < n; ++i) d.bodies[static_cast<std::size_t>(i)].armature = a[i];
  }
  const std::vector<double> com = c.GetList("payload.com");
  if (com.size() != 3) {
    throw ConfigError("payload.com", c.GetString("payload.com"),
                      "must be three comma-separated numbers x,y,z [m]");
  }
  d.payload_com = d.tool * Eigen::Vector3d(com[0], com[1], com[2]);
  return d;
}

std::shared_ptr<const Manipulator> ArmFromConfig(const core::Config& c,
                                                 std::vector<std::string>* notes) {
  const std::string& model = c.GetString("plant.model");
  if (model == "paper") {
    ArmParams arm;
    arm.a1 = c.GetDouble("plant.a1", Range::Positive());
    arm.a2 = c.GetDouble("plant.a2", Range::Positive());
    arm.g = c.GetDouble("plant.g", Range::NonNegative());
    arm.Fv = c.GetDouble("plant.Fv", Range::NonNegative());
    arm.Fc = c.GetDouble("plant.Fc", Range::NonNegative());
    return std::make_shared<TwoLinkArm>(arm);
  }
  if (model.empty()) {
    throw ConfigError("plant.model", model, "must be paper or a model file (.ini DH table, .urdf)");
  }
  for (const char* key : {"plant.a1", "plant.a2", "plant.g", "plant.Fv", "plant.Fc"}) {
    if (c.Origin(key) != "default") {
      throw ConfigError(key, c.GetString(key),
                        "is a parameter of the paper's arm; plant.model = " + model +
                            " has its own (in the file)");
    }
  }
  RobotDescription d = DescriptionFromConfig(c);
  *notes = d.notes;
  return MakeChainArm(std::make_shared<RobotModel>(std::move(d)));
}

namespace {

/// Three numbers x,y,z of a key.
Eigen::Vector3d Point(const core::Config& c, const std::string& key) {
  const std::vector<double> v = c.GetList(key);
  if (v.size() != 3) throw ConfigError(key, c.GetString(key), "must be three numbers x,y,z");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

/// ref.kind = cartesian: the tool's path from its pose at plant.q0, by inverse kinematics. A
/// pose the arm cannot take is a ConfigError of the key that put it there.
std::shared_ptr<const Reference> CartesianFromConfig(const core::Config& c,
                                                     const Manipulator& arm) {
  const RobotModel* model = arm.model();
  if (model == nullptr) {
    throw ConfigError("ref.kind", "cartesian", "needs an arm from a model file (plant.model)");
  }
  const int n = arm.num_joints();
  const VecN q0 = ZeroByDefault(c, "plant.q0", n);
  const Eigen::Isometry3d start = model->description().base * model->ToolPose(q0);
  const std::string& kind = c.GetString("ref.path");
  std::shared_ptr<const CartesianPath> path;
  std::string key;
  if (kind == "line") {
    key = "ref.to";
    path = std::make_shared<LinePath>(start, Point(c, key),
                                      c.GetDouble("ref.duration", Range::Positive()));
  } else if (kind == "circle") {
    key = "ref.circle_centre";
    const Eigen::Vector3d axis = Point(c, "ref.circle_normal");
    if (!(axis.norm() > 0.0)) {
      throw ConfigError("ref.circle_normal", c.GetString("ref.circle_normal"), "must not be 0");
    }
    path = std::make_shared<CirclePath>(start, Point(c, key), axis,
                                        c.GetDouble("ref.circle_rate", Range::Any()));
  } else if (kind == "waypoints") {
    key = "ref.waypoints";
    if (c.GetString(key).empty()) {
      throw ConfigError(key, "", "must name a CSV file 't,x,y,z' or 't,x,y,z,qw,qx,qy,qz'");
    }
    path = WaypointPath::FromCsv(PathOfKey(c, key), start);
  } else {
    throw ConfigError("ref.path", kind, "must be one of line, circle, waypoints");
  }
  InverseKinematicsOptions opt;
  opt.dt = c.GetDouble("ref.ik_dt", Range{0.0, 1.0, true, false});
  opt.t_final = c.GetDouble("sim.T", Range::Positive());
  const std::string& orientation = c.GetString("ref.orientation");
  if (orientation != "track" && orientation != "free") {
    throw ConfigError("ref.orientation", orientation, "must be track or free");
  }
  opt.orientation = orientation == "track";
  const JointRatings r = arm.Ratings();
  try {
    return CartesianReference(*model, *path, q0, r.q_min, r.q_max, opt);
  } catch (const core::InputError& e) {
    throw ConfigError(key, c.GetString(key),
                      std::string("gives a path the arm cannot follow: ") + e.what());
  }
}

/// The reference of ref.kind for the arm.
std::shared_ptr<const Reference> ReferenceFromConfig(const core::Config& c,
                                                     const Manipulator& arm) {
  const int n = arm.num_joints();
  const ReferenceKind kind = core::ParseName(kReferenceNames, "ref.kind", c.GetString("ref.kind"));
  switch (kind) {
    case ReferenceKind::kPaper:
      if (n != 2) {
        throw ConfigError("ref.kind", "paper",
                          "is the paper's two-joint reference; an arm of " + std::to_string(n) +
                              " joints takes setpoint, sinusoid, quintic, table or cartesian");
      }
      return std::make_shared<PaperReference>();
    case ReferenceKind::kSetpoint:
      return std::make_shared<SetpointReference>(c.GetJoints("ref.setpoint", n));
    case ReferenceKind::kSinusoid:
      return std::make_shared<SinusoidReference>(
          c.GetJoints("ref.centre", n), c.GetJoints("ref.amp", n),
          c.GetJoints("ref.omega", n, Range::NonNegative()), c.GetJoints("ref.phase", n));
    case ReferenceKind::kTable: {
      const std::string& path = c.GetString("ref.table");
      if (path.empty()) {
        throw ConfigError("ref.table", path,
                          "must name a CSV file 't,q1..q" + std::to_string(n) + "'");
      }
      return TableReference::FromCsv(PathOfKey(c, "ref.table"), n);
    }
    case ReferenceKind::kQuintic:
      return std::make_shared<QuinticReference>(ZeroByDefault(c, "plant.q0", n),
                                                c.GetJoints("ref.setpoint", n),
                                                c.GetDouble("ref.duration", Range::Positive()));
    case ReferenceKind::kCartesian:
      return CartesianFromConfig(c, arm);
  }
  return nullptr;
}

/// The payload m_p(t) of payload.*: the profile kinds of mass.* over one mass.
std::shared_ptr<const MassProfile> PayloadFromConfig(const core::Config& c) {
  const std::string& kind = c.GetString("payload.profile");
  if (kind == "none") return std::make_shared<ConstantMassProfile>(Masses{});
  const double mp = c.GetDouble("payload.mass", kPayloadRange);
  std::shared_ptr<const MassProfile> p;
  if (kind == "constant") {
    p = std::make_shared<ConstantMassProfile>(Masses{mp, mp});
  } else if (kind == "sinusoid") {
    const double a = c.GetDouble("payload.sin_amp", Range::NonNegative());
    if (!(a < mp)) {
      throw ConfigError("payload.sin_amp", c.GetString("payload.sin_amp"),
                        "must be smaller than payload.mass (the payload stays > 0)");
    }
    p = std::make_shared<SinusoidalMassProfile>(Masses{mp, mp}, a, a,
                                                c.GetDouble("payload.sin_freq", Range::Positive()));
  } else if (kind == "steps") {
    const auto times = c.GetList("payload.step_times", kBreakRange);
    const auto masses = c.GetList("payload.step_masses", kPayloadRange);
    if (masses.size() != times.size()) {
      throw ConfigError("payload.step_masses", c.GetString("payload.step_masses"),
                        "must have one value per step time (" + std::to_string(times.size()) + ")");
    }
    std::vector<Masses> values;
    for (double m : masses) values.push_back({m, m});
    p = std::make_shared<StepMassProfile>(Masses{mp, mp}, times, std::move(values));
  } else if (kind == "table") {
    const std::string& path = c.GetString("payload.table");
    if (path.empty()) throw ConfigError("payload.table", path, "must name a CSV file 't,mp'");
    p = TableMassProfile::PayloadFromCsv(PathOfKey(c, "payload.table"));
  } else {
    throw ConfigError("payload.profile", kind,
                      "must be one of none, constant, sinusoid, steps, table");
  }
  return std::make_shared<PayloadProfile>(p);
}

/// The masses m(t): the paper's arm's link masses (mass.*), or an arm from a model file's
/// payload (payload.*); the other arm's keys set by the user are refused, not ignored.
std::shared_ptr<const MassProfile> ProfileFor(const core::Config& c, const Manipulator& arm) {
  const char* other = arm.uses_masses() ? "payload." : "mass.";
  for (const auto& [key, value] : c.values()) {
    if (key.rfind(other, 0) == 0 && c.Origin(key) != "default") {
      throw ConfigError(key, value,
                        arm.uses_masses()
                            ? "is the payload of an arm from a model file; the paper's arm "
                              "(plant.model = paper) varies its link masses, mass.*"
                            : "is the paper's link-mass profile; the masses of plant.model = " +
                                  c.GetString("plant.model") +
                                  " are in the file, and its time-varying mass is a payload "
                                  "at the flange, payload.*");
    }
  }
  return arm.uses_masses() ? MassesFromConfig(c) : PayloadFromConfig(c);
}

/// plant.tau_max: per joint, or `model` (the model file's limits, from the arm already built;
/// none is infinite there).
VecN TorqueLimits(const core::Config& c, const Manipulator& arm, const std::string& model) {
  const int n = arm.num_joints();
  if (c.GetString("plant.tau_max") != "model") {
    return ZeroByDefault(c, "plant.tau_max", n, Range::NonNegative());
  }
  if (model == "paper") {
    throw ConfigError("plant.tau_max", "model", "needs a model file in plant.model");
  }
  const VecN rated = arm.Ratings().tau_max;
  VecN limit = VecN::Zero(n);
  for (int i = 0; i < n; ++i) limit[i] = std::isfinite(rated[i]) ? rated[i] : 0.0;
  return limit;
}

}  // namespace

int JointsFromConfig(const core::Config& c) {
  const std::string& model = c.GetString("plant.model");
  return model == "paper" ? 2 : static_cast<int>(DescriptionFromConfig(c).bodies.size());
}

Scenario ScenarioFromConfig(const core::Config& c) {
  DisturbanceParams noise;
  noise.kind = ParseDisturbanceKind("noise.kind", c.GetString("noise.kind"));
  const std::vector<double> bounds = c.GetList("noise.bound", Range::NonNegative());
  noise.bound = bounds.empty() ? 0.0 : bounds.front();
  noise.rate = c.GetDouble("noise.rate", Range{0.0, 1e6, true, false});
  noise.seed = GetSeed(c, "noise.seed");

  std::vector<std::string> notes;
  std::shared_ptr<const Manipulator> arm = ArmFromConfig(c, &notes);
  const int n = arm->num_joints();
  if (bounds.size() > 1)
    noise.joint_bound = ToVector(c.GetJoints("noise.bound", n, Range::NonNegative()));
  Scenario s{arm, ProfileFor(c, *arm), Disturbance(noise, n), ReferenceFromConfig(c, *arm)};
  s.notes = std::move(notes);
  s.payload = !arm->uses_masses() && c.GetString("payload.profile") != "none";
  s.coulomb = core::ParseSwitchKind("plant.coulomb", c.GetString("plant.coulomb"));
  if (s.coulomb == core::SwitchKind::kNone) {
    throw ConfigError("plant.coulomb", "none",
                      "must be one of " +
                          core::JoinNames(core::kSwitchKindNames, {core::SwitchKind::kNone}) +
                          " (set plant.Fc=0 to remove Coulomb friction)");
  }
  s.coulomb_eps = c.GetDouble("plant.coulomb_eps", Range::Positive());
  s.q0 = ZeroByDefault(c, "plant.q0", n);
  const JointRatings ratings = arm->Ratings();
  s.joint_names = ratings.names;
  s.q_min = ratings.q_min;
  s.q_max = ratings.q_max;
  s.joint_limits = core::ParseName(kJointLimitModeNames, "plant.joint_limits",
                                   c.GetString("plant.joint_limits"));
  for (int i = 0; i < n; ++i) {
    if (!(s.q0[i] >= s.q_min[i] && s.q0[i] <= s.q_max[i])) {
      throw ConfigError("plant.q0", c.GetString("plant.q0"),
                        "puts " + s.JointLabel(i) + " at " + core::ShortestNumber(s.q0[i]) +
                            " rad, outside its limits [" + core::ShortestNumber(s.q_min[i]) + ", " +
                            core::ShortestNumber(s.q_max[i]) + "] rad (the model file's)");
    }
  }
  s.qd0 = ZeroByDefault(c, "plant.qd0", n);
  s.tau_max = TorqueLimits(c, *arm, c.GetString("plant.model"));
  return s;
}

}  // namespace smclab::plant
