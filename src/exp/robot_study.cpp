// `smclab robot` as a study: a model file read and evaluated at a pose
// (include/smclab/exp/robot.hpp).
#include "smclab/core/format.hpp"
#include "smclab/exp/robot.hpp"
#include "smclab/plant/robot_file.hpp"

namespace smclab::exp {

const core::FieldList<RobotRequest>& RobotRequestFields() {
  using R = RobotRequest;
  static const core::FieldList<R> fields({
      core::ValueField("model", "model,m", "a DH table (.ini, docs/robots.md) or a URDF (.urdf)",
                       &R::model),
      core::NumbersField("q", "q", "joint angles [rad], comma-separated (default: all 0)", &R::q),
  });
  return fields;
}

RobotReport DescribeRobot(const RobotRequest& request) {
  if (request.model.empty()) {
    throw core::FieldError("model", "", "is required (e.g. data/robots/puma560.ini)");
  }
  const plant::RobotModel m(plant::ReadRobotFile(request.model));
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
  return r;
}

}  // namespace smclab::exp
