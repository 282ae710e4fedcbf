// `smclab robot` as a study: a model file read and evaluated at a pose
// (include/smclab/exp/robot.hpp).
#include "smclab/core/format.hpp"
#include "smclab/exp/robot.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/plant/robot_file.hpp"
#include "smclab/plant/scenario.hpp"

namespace smclab::exp {

const core::FieldList<RobotRequest>& RobotRequestFields() {
  using R = RobotRequest;
  static const core::FieldList<R> fields({
      core::ValueField("model", "model,m", "a DH table (.ini, docs/robots.md) or a URDF (.urdf)",
                       &R::model),
      core::NumbersField("q", "q", "joint angles [rad], comma-separated (default: all 0)", &R::q),
      core::ListField("set", "set",
                      "key=value of the model's keys (plant.tip, plant.lock, plant.gravity, "
                      "plant.base, plant.tool, plant.armature)",
                      &R::set),
  });
  return fields;
}

plant::RobotDescription ModelDescription(const std::string& model,
                                         const std::vector<std::string>& set) {
  core::Config config(AllParams());
  config.Set("plant.model", model, "--model");
  for (const std::string& a : set) {
    const auto eq = a.find('=');
    const std::string key = eq == std::string::npos ? a : a.substr(0, eq);
    if (key.rfind("plant.", 0) != 0 && key != "payload.com") {
      throw core::FieldError("set", a,
                             "is not a key of the model (plant.tip, plant.lock, plant.gravity, "
                             "plant.base, plant.tool, plant.armature, payload.com)");
    }
    config.MergeAssignment(a);
  }
  return plant::DescriptionFromConfig(config);
}

RobotReport DescribeRobot(const RobotRequest& request) {
  if (request.model.empty()) {
    throw core::FieldError("model", "", "is required (e.g. data/robots/puma560.ini)");
  }
  const plant::RobotModel m(ModelDescription(request.model, request.set));
  RobotReport r;
  r.joints = m.num_joints();
  r.q = VecN::Zero(m.num_joints());
  if (!request.q.empty()) {
    if (static_cast<int>(request.q.size()) != m.num_joints()) {
      std::vector<std::string> shown;
      for (double x : request.q) shown.push_back(core::ShortestNumber(x));
      throw core::FieldError("q", core::JoinItems(shown),
                             "needs " + std::to_string(m.num_joints()) + " angles, one per joint");
    }
    for (int i = 0; i < m.num_joints(); ++i) r.q[i] = request.q[static_cast<std::size_t>(i)];
  }
  r.description = m.description();
  r.mass_matrix = m.MassMatrix(r.q);
  r.gravity = m.Gravity(r.q);
  r.tool_pose = m.ToolPose(r.q);
  r.jacobian = m.Jacobian(r.q);
  r.manipulability = m.Manipulability(r.q);
  return r;
}

}  // namespace smclab::exp
