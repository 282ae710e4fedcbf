// The task-space sliding-mode law (docs/laws.md, "task-smc"): the surface in the tool's
// Cartesian error, the control through the operational-space inertia and Jᵀ, null-space damping
// for a redundant arm. It reads the arm's kinematics and dynamics from the model file
// (plant::Manipulator::model()): a law can reach both.
#include <Eigen/Cholesky>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "smclab/control/law.hpp"
#include "smclab/core/error.hpp"
#include "smclab/plant/robot_model.hpp"

namespace smclab::control {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using TaskM = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using TaskJ = plant::TaskJacobian;
using TaskV = plant::TaskVector;

/// With the tool's task error e = [p_d − p; log(R_d Rᵀ)] (m = 6 rows, or the 3 of the position),
/// ė = ẋ_d − J q̇, the surface s = ė + Λ e and ẍ_r = ẍ_d + Λ ė:
///   τ = Jᵀ Λ_x (ẍ_r − J̇ q̇ + K_d s + K_s tanh(s/ε)) + C q̇ + g − Nᵀ D_n q̇,
/// Λ_x = (J M⁻¹ Jᵀ)⁻¹ and N = I − M⁻¹ Jᵀ Λ_x J (dynamically consistent, so the damping does not
/// reach the tool). With the model exact, ṡ = −K_d s − K_s tanh(s/ε): the gains are rates and
/// accelerations, the same on any arm. The model has no payload (the law does not know m_p(t))
/// and no friction; the desired motion comes from the joint reference through the kinematics
/// (x_d = FK(q_d), ẋ_d = J(q_d) q̇_d, ẍ_d = J(q_d) q̈_d + J̇(q_d) q̇_d), so a joint or a Cartesian
/// reference serves. The orientation error's rate is taken as ω_d − ω (first order in e).
class TaskSpaceSmc final : public Controller {
 public:
  TaskSpaceSmc(const std::string& name, const LawValues& v,
               std::shared_ptr<const plant::Manipulator> arm, const plant::RobotModel& model)
      : Controller(name, model.num_joints(), 0, core::SwitchKind::kNone),
        arm_(std::move(arm)),
        model_(model),
        rows_(v.Scalar("orientation") > 0.5 ? 6 : 3),
        Lambda_(v.Scalar("Lambda")),
        Kd_(v.Scalar("Kd")),
        Ks_(v.Scalar("Ks")),
        eps_(v.Scalar("eps")),
        Dn_(v.Scalar("Dn")) {
    if (model.num_joints() < rows_) {
      throw core::ConfigError("task-smc.orientation", rows_ == 6 ? "1" : "0",
                              "tracks the tool's pose with 6 joints or more; the arm has " +
                                  std::to_string(model.num_joints()) +
                                  " (task-smc.orientation = 0 tracks the position)");
    }
  }

 private:
  /// The task error e and its rate ė at the input, in the base's axes; J at q.
  void Errors(const ControlInput& in, TaskV* e, TaskV* ed, TaskV* xdd_d, TaskJ* J) const {
    const Eigen::Isometry3d T = model_.ToolPose(in.q), Td = model_.ToolPose(in.ref.q);
    const plant::Jacobian6 Jq = model_.Jacobian(in.q), Jd = model_.Jacobian(in.ref.q);
    const Vec6 err = plant::PoseError(Td, T);
    const Vec6 rate = Jd * in.ref.qd - Jq * in.qdot;
    const Vec6 acc = Jd * in.ref.qdd + model_.JacobianDotTimesQd(in.ref.q, in.ref.qd);
    *e = err.head(rows_);
    *ed = rate.head(rows_);
    *xdd_d = acc.head(rows_);
    *J = Jq.topRows(rows_);
  }

  void DoCalc(const ControlInput& in, std::span<const double>, std::span<double>,
              ControlOutput* out) const override {
    TaskV e, ed, xdd_d;
    TaskJ J;
    Errors(in, &e, &ed, &xdd_d, &J);
    const TaskV s = ed + Lambda_ * e;
    MatN M;
    VecN bias;
    model_.MassAndBias(in.q, in.qdot, &M, &bias);
    const Eigen::LLT<MatN> llt(M);
    const MatN MinvJt = llt.solve(MatN(J.transpose()));
    const TaskM Lx = TaskM(J * MinvJt).inverse();
    TaskV sw(rows_);
    for (int i = 0; i < rows_; ++i) sw[i] = std::tanh(s[i] / eps_);
    const TaskV Jdqd = model_.JacobianDotTimesQd(in.q, in.qdot).head(rows_);
    const TaskV F = Lx * (xdd_d + Lambda_ * ed - Jdqd + Kd_ * s + Ks_ * sw);
    // Nᵀ τ0 = τ0 − Jᵀ Λ_x J M⁻¹ τ0 for τ0 = −D_n q̇.
    const VecN tau0 = -Dn_ * in.qdot;
    const VecN null = tau0 - J.transpose() * (Lx * (MinvJt.transpose() * tau0));
    out->tau = J.transpose() * F + bias + null;
    out->s = plant::MinimumNormSolve(J, s);  // the task surface seen in the joints
  }

  VecN DoCalcSurface(const ControlInput& in) const override {
    TaskV e, ed, xdd_d;
    TaskJ J;
    Errors(in, &e, &ed, &xdd_d, &J);
    return plant::MinimumNormSolve(J, ed + Lambda_ * e);
  }

  std::shared_ptr<const plant::Manipulator> arm_;  ///< Owns model_.
  const plant::RobotModel& model_;
  int rows_;
  double Lambda_, Kd_, Ks_, eps_, Dn_;
};

}  // namespace

LawDefinition TaskSpaceSmcLaw() {
  LawDefinition law;
  law.kind = "task-smc";
  law.summary =
      "task-space sliding mode: the surface in the tool's Cartesian error, operational-space "
      "inertia, null-space damping (an arm from a model file)";
  using core::Range;
  law.params = {
      {"Lambda", "60", "1/s", "slope of the task surface s = e' + Lambda e", false,
       Range::Positive(), GeneBounds{1.0, 100.0, true}},
      {"Kd", "150", "1/s", "reaching rate: s' = -Kd s - Ks tanh(s/eps)", false, Range::Positive(),
       GeneBounds{1.0, 200.0, true}},
      {"Ks", "2", "m/s^2", "robust reaching acceleration (rad/s^2 in the orientation rows)", false,
       Range::NonNegative(), GeneBounds{0.0, 5.0, false}},
      {"eps", "0.01", "m/s", "width of tanh(s/eps)", false, Range::Positive(), {}},
      {"Dn", "2", "N*m*s/rad", "null-space damping of a redundant arm", false, Range::NonNegative(),
       GeneBounds{0.0, 20.0, false}},
      {"orientation",
       "1",
       "-",
       "1 tracks the tool's pose (6 joints or more), 0 its position",
       false,
       Range::Closed(0.0, 1.0),
       {}},
  };
  law.presets = {{"task-smc",
                  "task-space sliding mode through the operational-space inertia (a model "
                  "file's arm)",
                  {{"controller.kind", "task-smc"}}}};
  law.needs_model = true;
  law.make = [](const std::string& name, const LawValues& v, const plant::Scenario& sc) {
    const plant::RobotModel* model = sc.arm->model();
    if (model == nullptr) {
      throw core::ConfigError("controller.kind", "task-smc",
                              "needs an arm from a model file (plant.model): the paper's arm has "
                              "no tool frame");
    }
    return std::unique_ptr<Controller>(std::make_unique<TaskSpaceSmc>(name, v, sc.arm, *model));
  };
  return law;
}

}  // namespace smclab::control
