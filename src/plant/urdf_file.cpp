// The URDF reader: urdfdom parses, smclab judges. Every value is checked as the DH reader checks
// its own (finite, in range, a usable inertia), the tree is walked once without recursion (a
// link with two parents, a loop, a branch are refused naming their links and joints), and what
// the file leaves open is decided out loud (docs/robots.md, "URDF as you find it").
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "robot_file_internal.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/suggest.hpp"

namespace smclab::plant::detail {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Iso = Eigen::Isometry3d;

/// The heaviest link smclab believes [kg]: an industrial arm's heaviest is a few hundred.
constexpr double kMaxLinkMass = 1e5;

std::string Num(double x) { return core::ShortestNumber(x); }

Iso FromUrdf(const urdf::Pose& p) {
  Iso T = Iso::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return T;
}

bool Finite(const urdf::Pose& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) &&
         std::isfinite(p.position.z) && std::isfinite(p.rotation.x) &&
         std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z) && std::isfinite(p.rotation.w);
}

/// An inertial's inertia matrix about its centre of mass, in its own frame [kg m²].
Mat3 InertiaOf(const urdf::Inertial& in) {
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return I;
}

/// A value the file must give as a finite number >= 0.
void RequireNonNegative(const std::string& path, const std::string& key, double value,
                        const std::string& allowed = "must be a finite number >= 0") {
  if (!(value >= 0.0) || !std::isfinite(value)) BadModelValue(path, key, Num(value), allowed);
}

/// How many times `tag` opens in the text: the size cap, judged before urdfdom parses.
long CountTags(const std::string& text, const std::string& tag) {
  long n = 0;
  for (std::size_t at = text.find(tag); at != std::string::npos; at = text.find(tag, at + 1)) {
    const char next = at + tag.size() < text.size() ? text[at + tag.size()] : '>';
    if (next == ' ' || next == '>' || next == '/' || next == '\t' || next == '\n') ++n;
  }
  return n;
}

/// The numbers the file gives, as it gives them: urdfdom reads a value it cannot parse ("nan",
/// "1e400", "0.1.2") as 0 in places, so every numeric attribute smclab uses is checked in the
/// text first (a finite number, or three of them for xyz and rpy), naming its line.
void CheckNumbers(const std::string& path, const std::string& text) {
  static const std::set<std::string> kNumeric = {
      "ixx",      "ixy",        "ixz",    "iyy",    "iyz",      "izz",
      "value",    "lower",      "upper",  "effort", "velocity", "damping",
      "friction", "multiplier", "offset", "xyz",    "rpy"};
  for (std::size_t at = text.find("=\""); at != std::string::npos; at = text.find("=\"", at + 2)) {
    std::size_t b = at;
    while (b > 0 && (std::isalnum(static_cast<unsigned char>(text[b - 1])) || text[b - 1] == '_')) {
      --b;
    }
    const std::string name = text.substr(b, at - b);
    if (!kNumeric.count(name)) continue;
    const std::size_t end = text.find('"', at + 2);
    if (end == std::string::npos) return;  // urdfdom refuses the file
    const std::string value = text.substr(at + 2, end - at - 2);
    std::size_t k = 0, count = 0;
    bool ok = true;
    while (ok) {
      while (k < value.size() && std::isspace(static_cast<unsigned char>(value[k]))) ++k;
      if (k == value.size()) break;
      double x = 0.0;
      const auto [p, ec] = std::from_chars(value.data() + k, value.data() + value.size(), x);
      ok = ec == std::errc() && std::isfinite(x) &&
           (p == value.data() + value.size() || std::isspace(static_cast<unsigned char>(*p)));
      k = static_cast<std::size_t>(p - value.data());
      ++count;
    }
    const std::size_t want = name == "xyz" || name == "rpy" ? 3 : 1;
    if (!ok || count != want) {
      const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
      BadModelValue(path, "line " + std::to_string(line) + ": " + name, value,
                    want == 3 ? "must be three finite numbers" : "must be a finite number");
    }
  }
}

/// urdfdom reports through console_bridge, to stderr by default; the parse keeps its first
/// error for the one line smclab prints instead.
class KeepFirstError final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first.empty()) first = text;
  }
  std::string first;
};

/// One link's inertial, checked: finite, mass in [0, 1e5] kg, a usable inertia.
void CheckLink(const std::string& path, const urdf::Link& link, std::vector<std::string>* notes) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  const std::string key = "link '" + link.name + "' inertial";
  if (!(in.mass >= 0.0 && in.mass <= kMaxLinkMass)) {
    BadModelValue(path, key + " mass", Num(in.mass),
                  "must be a finite number in [0, " + Num(kMaxLinkMass) + "] kg");
  }
  if (!Finite(in.origin)) BadModelValue(path, key + " origin", "", "must be finite numbers");
  const Mat3 I = InertiaOf(in);
  if (std::string why = InertiaProblem(I); !why.empty()) {
    BadModelValue(path, key + " inertia",
                  Num(in.ixx) + " " + Num(in.iyy) + " " + Num(in.izz) + " " + Num(in.ixy) + " " +
                      Num(in.ixz) + " " + Num(in.iyz),
                  why);
  }
  if (std::string why = InertiaNote(I); !why.empty()) {
    notes->push_back("robot model '" + path + "': link '" + link.name + "': " + why);
  }
}

/// One joint's values, checked; a revolute joint's placeholder limits (0, 0: common exporter
/// output) are read as no limit, with a note.
void CheckJoint(const std::string& path, const urdf::Joint& j) {
  const std::string key = "joint '" + j.name + "'";
  if (!Finite(j.parent_to_joint_origin_transform)) {
    BadModelValue(path, key + " origin", "", "must be finite numbers");
  }
  if (j.type != urdf::Joint::FIXED) {
    const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
    if (!axis.allFinite() || !(axis.norm() > 0.0)) {
      BadModelValue(path, key + " axis", Num(j.axis.x) + " " + Num(j.axis.y) + " " + Num(j.axis.z),
                    "must be a finite non-zero vector");
    }
  }
  if (j.limits) {
    const urdf::JointLimits& l = *j.limits;
    if (!std::isfinite(l.lower) || !std::isfinite(l.upper)) {
      BadModelValue(path, key + " limit lower/upper", Num(l.lower) + "/" + Num(l.upper),
                    "must be finite numbers");
    }
    if (l.lower > l.upper) {
      BadModelValue(path, key + " limit lower/upper", Num(l.lower) + "/" + Num(l.upper),
                    "must have lower <= upper");
    }
    const std::string none = "must be a finite number >= 0 (0: no limit stated)";
    RequireNonNegative(path, key + " limit effort", l.effort, none);
    RequireNonNegative(path, key + " limit velocity", l.velocity, none);
  }
  if (j.dynamics) {
    RequireNonNegative(path, key + " dynamics damping", j.dynamics->damping);
    RequireNonNegative(path, key + " dynamics friction", j.dynamics->friction);
  }
}

/// The tree as smclab walks it: every link's parent joint, the links in breadth-first order
/// from the root, and whether a link's subtree has a joint that moves.
struct Tree {
  const urdf::ModelInterface* model{nullptr};
  std::map<std::string, const urdf::Joint*> parent;  ///< child link → its joint
  std::vector<const urdf::Link*> order;              ///< breadth-first from the root
  std::map<std::string, bool> moves;                 ///< link → a moving joint below it
};

const urdf::Link& Child(const Tree& t, const urdf::Joint& j) {
  return *t.model->getLink(j.child_link_name);
}

/// Is the joint a moving joint of the arm (not fixed, not locked)?
bool Moves(const urdf::Joint& j, const ModelOptions& opt) {
  if (j.type == urdf::Joint::FIXED) return false;
  for (const auto& [name, value] : opt.lock) {
    if (name == j.name) return false;
  }
  return true;
}

Tree Walk(const std::string& path, const urdf::ModelInterface& model, const ModelOptions& opt) {
  Tree t;
  t.model = &model;
  for (const auto& [name, joint] : model.joints_) {
    const auto [it, fresh] = t.parent.emplace(joint->child_link_name, joint.get());
    if (!fresh) {
      throw core::InputError("robot model '" + path + "': link '" + joint->child_link_name +
                             "' is the child of joints '" + it->second->name + "' and '" + name +
                             "': a closed loop; smclab's arms are serial chains");
    }
  }
  std::set<std::string> seen{model.getRoot()->name};
  t.order.push_back(model.getRoot().get());
  for (std::size_t k = 0; k < t.order.size(); ++k) {
    for (const auto& j : t.order[k]->child_joints) {
      if (seen.insert(j->child_link_name).second) t.order.push_back(&Child(t, *j));
    }
  }
  if (t.order.size() != model.links_.size()) {
    std::string away;
    for (const auto& [name, link] : model.links_) {
      if (!seen.count(name)) away += (away.empty() ? "'" : ", '") + name + "'";
      if (away.size() > 200) break;
    }
    throw core::InputError("robot model '" + path + "': links " + away +
                           " cannot be reached from the root '" + model.getRoot()->name +
                           "': their joints form a closed loop");
  }
  for (auto it = t.order.rbegin(); it != t.order.rend(); ++it) {
    bool m = false;
    for (const auto& j : (*it)->child_joints)
      m = m || Moves(*j, opt) || t.moves[j->child_link_name];
    t.moves[(*it)->name] = m;
  }
  return t;
}

/// The chain's joints from the root: to `tip` when one is named, else down the one branch
/// that moves (a second one is refused, naming the link and both joints).
std::vector<const urdf::Joint*> ChainJoints(const std::string& path, const Tree& t,
                                            const ModelOptions& opt) {
  std::vector<const urdf::Joint*> chain;
  if (!opt.tip.empty()) {
    if (!t.model->getLink(opt.tip)) {
      std::vector<std::string> names;
      for (const auto& [name, link] : t.model->links_) names.push_back(name);
      BadModelValue(path, "plant.tip", opt.tip,
                    "is not a link of the file" + core::DidYouMean(opt.tip, names));
    }
    for (std::string at = opt.tip; t.parent.count(at);) {
      chain.insert(chain.begin(), t.parent.at(at));
      at = t.parent.at(at)->parent_link_name;
    }
    return chain;
  }
  for (const urdf::Link* link = t.model->getRoot().get();;) {
    const urdf::Joint* next = nullptr;
    for (const auto& j : link->child_joints) {
      if (!Moves(*j, opt) && !t.moves.at(j->child_link_name)) continue;
      if (next != nullptr) {
        throw core::InputError("robot model '" + path + "': link '" + link->name +
                               "' branches into joints '" + next->name + "' and '" + j->name +
                               "' that both lead to moving joints; name the link the arm ends "
                               "at (plant.tip) to take one branch");
      }
      next = j.get();
    }
    if (next == nullptr) return chain;
    chain.push_back(next);
    link = &Child(t, *next);
  }
}

/// The lock value of a joint, if it is locked.
const double* LockValue(const urdf::Joint& j, const ModelOptions& opt) {
  for (const auto& [name, value] : opt.lock) {
    if (name == j.name) return &value;
  }
  return nullptr;
}

/// A joint's placement in its parent link's frame at its held value: the origin, then the
/// locked motion (a rotation about the axis, or a translation along it).
Iso Held(const std::string& path, const urdf::Joint& j, const ModelOptions& opt) {
  Iso T = FromUrdf(j.parent_to_joint_origin_transform);
  const double* v = LockValue(j, opt);
  if (v == nullptr) return T;
  const Vec3 axis = Vec3(j.axis.x, j.axis.y, j.axis.z).normalized();
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return T * Iso(Eigen::AngleAxisd(*v, axis));
    case urdf::Joint::PRISMATIC:
      return T * Iso(Eigen::Translation3d(*v * axis));
    default:
      BadModelValue(path, "plant.lock", j.name + "=" + Num(*v),
                    "locks revolute, continuous and prismatic joints only");
  }
}

/// Adds a link's inertial, its frame at T in the body's frame, to the body.
void AddLink(RobotBody* body, const urdf::Link& link, const Iso& T) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  AddRigid(body, in.mass, Vec3::Zero(), InertiaOf(in), T * FromUrdf(in.origin));
}

/// Merges what hangs from `link` (its frame at T in the body's frame) into the body, every
/// link at its joints' held values (locked, or zero), except the subtree through `skip`; a null
/// body (links fixed to the base) takes nothing. Returns the moving joints it held at zero.
std::vector<std::string> MergeBelow(const std::string& path, const Tree& t, const ModelOptions& opt,
                                    const urdf::Link& link, const Iso& T, const urdf::Joint* skip,
                                    RobotBody* body) {
  std::vector<std::string> held;
  std::vector<std::pair<const urdf::Joint*, Iso>> stack;
  for (const auto& j : link.child_joints) {
    if (j.get() != skip) stack.emplace_back(j.get(), T);
  }
  while (!stack.empty()) {
    const auto [j, parent_at] = stack.back();
    stack.pop_back();
    if (Moves(*j, opt)) held.push_back(j->name);
    const Iso at = parent_at * Held(path, *j, opt);
    const urdf::Link& child = Child(t, *j);
    if (body != nullptr) AddLink(body, child, at);
    for (const auto& k : child.child_joints) stack.emplace_back(k.get(), at);
  }
  return held;
}

std::string List(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < 8; ++i) {
    out += (i ? ", '" : "'") + names[i] + "'";
  }
  if (names.size() > 8) out += " and " + std::to_string(names.size() - 8) + " more";
  return out;
}

/// A moving joint of the chain as a body: placement, axis, limits, drive. Mimic joints are
/// refused: smclab does not couple joints.
RobotBody JointBody(const std::string& path, const urdf::Joint& j, const Iso& before,
                    std::vector<std::string>* notes) {
  if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS) {
    throw core::InputError("robot model '" + path + "': joint '" + j.name +
                           "' is not revolute; smclab's arms have revolute joints (hold it with "
                           "plant.lock = " +
                           j.name + "=value, or end the chain before it with plant.tip)");
  }
  if (j.mimic) {
    throw core::InputError("robot model '" + path + "': joint '" + j.name + "' mimics joint '" +
                           j.mimic->joint_name +
                           "'; smclab does not couple joints (hold it with plant.lock = " + j.name +
                           "=value, or end the chain before it with plant.tip)");
  }
  RobotBody b;
  b.name = j.name;
  b.before = before;
  b.axis = Vec3(j.axis.x, j.axis.y, j.axis.z).normalized();
  if (j.limits) {
    const urdf::JointLimits& l = *j.limits;
    if (j.type == urdf::Joint::REVOLUTE && l.lower == 0.0 && l.upper == 0.0) {
      notes->push_back("robot model '" + path + "': joint '" + j.name +
                       "' has limits lower = upper = 0 (an exporter's placeholder): read as no "
                       "position limit");
    } else if (j.type == urdf::Joint::REVOLUTE && l.lower == l.upper) {
      BadModelValue(path, "joint '" + j.name + "' limit lower/upper",
                    Num(l.lower) + "/" + Num(l.upper),
                    "must have lower < upper (a joint that cannot move: plant.lock it)");
    } else if (j.type == urdf::Joint::REVOLUTE) {
      b.q_min = l.lower;
      b.q_max = l.upper;
    }
    if (l.effort > 0.0) b.tau_max = l.effort;
    if (l.velocity > 0.0) b.qd_max = l.velocity;
  }
  if (j.dynamics) {
    b.B = j.dynamics->damping;
    b.Tc_pos = j.dynamics->friction;
    b.Tc_neg = -j.dynamics->friction;
  }
  return b;
}

}  // namespace

RobotDescription ReadUrdf(const std::string& path, const std::string& text,
                          const ModelOptions& opt) {
  for (const char* tag : {"<link", "<joint"}) {
    if (const long n = CountTags(text, tag); n > kMaxUrdfElements) {
      throw core::InputError("robot model '" + path + "': " + std::to_string(n) + " " +
                             std::string(tag + 1) + " elements; smclab reads at most " +
                             std::to_string(kMaxUrdfElements));
    }
  }
  CheckNumbers(path, text);
  KeepFirstError errors;
  console_bridge::useOutputHandler(&errors);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  console_bridge::restorePreviousOutputHandler();
  if (!model || !model->getRoot()) {
    throw core::InputError("robot model '" + path + "': not a URDF urdfdom can read" +
                           (errors.first.empty() ? "" : " (" + errors.first + ")"));
  }
  // urdfdom links hold their children by shared_ptr: a file whose joints form a loop (refused
  // below) makes a cycle that would never be freed. Cut every link's child lists on the way out.
  struct CutCycles {
    const urdf::ModelInterface& m;
    ~CutCycles() {
      for (const auto& [name, link] : m.links_) {
        link->child_links.clear();
        link->child_joints.clear();
      }
    }
  } cut{*model};
  RobotDescription d;
  d.source = path;
  d.name = model->getName();
  for (const auto& [name, link] : model->links_) CheckLink(path, *link, &d.notes);
  for (const auto& [name, joint] : model->joints_) CheckJoint(path, *joint);
  for (const auto& [name, value] : opt.lock) {
    if (!model->getJoint(name)) {
      std::vector<std::string> names;
      for (const auto& [n, j] : model->joints_) names.push_back(n);
      BadModelValue(path, "plant.lock", name + "=" + Num(value),
                    "names no joint of the file" + core::DidYouMean(name, names));
    }
  }
  const Tree t = Walk(path, *model, opt);
  const std::vector<const urdf::Joint*> chain = ChainJoints(path, t, opt);
  d.root_link = model->getRoot()->name;
  d.tip_link = chain.empty() ? d.root_link : chain.back()->child_link_name;
  if (!opt.tip.empty()) d.tip_link = opt.tip;
  std::vector<std::string> held, left_out;
  Iso pending = Iso::Identity();  // from the last body's frame (or the base) to here
  const urdf::Link* link = model->getRoot().get();
  for (const urdf::Joint* j : chain) {
    RobotBody* body = d.bodies.empty() ? nullptr : &d.bodies.back();
    const auto off = MergeBelow(path, t, opt, *link, pending, j, body);  // off the chain here
    (body ? held : left_out).insert((body ? held : left_out).end(), off.begin(), off.end());
    const Iso origin = pending * Held(path, *j, opt);
    link = &Child(t, *j);
    if (!Moves(*j, opt)) {  // fixed or locked: the link rides on the body before it
      if (body != nullptr) AddLink(body, *link, origin);
      pending = origin;
      continue;
    }
    RobotBody b = JointBody(path, *j, origin, &d.notes);
    AddLink(&b, *link, Iso::Identity());
    d.bodies.push_back(std::move(b));
    pending = Iso::Identity();
  }
  if (!d.bodies.empty()) {  // what rides on the tip link
    const auto h = MergeBelow(path, t, opt, *link, pending, nullptr, &d.bodies.back());
    held.insert(held.end(), h.begin(), h.end());
    // A tip named beyond the last moving joint (a flange link on fixed joints): its frame is
    // where plant.tool and payload.com are measured.
    d.tool = pending;
  }
  if (!held.empty()) {
    d.notes.push_back("robot model '" + path + "': joint(s) " + List(held) + " beyond the chain" +
                      (opt.tip.empty() ? "" : " (plant.tip = " + opt.tip + ")") +
                      " held at 0 and merged into the body they ride on");
  }
  if (!left_out.empty()) {
    d.notes.push_back("robot model '" + path + "': joint(s) " + List(left_out) +
                      " are not on the chain to plant.tip = " + opt.tip +
                      " and do not move it: left out");
  }
  return d;
}

}  // namespace smclab::plant::detail
