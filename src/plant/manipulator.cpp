#include "smclab/plant/manipulator.hpp"

#include <cmath>
#include <limits>

#include "smclab/plant/robot_model.hpp"

namespace smclab::plant {

VecN Manipulator::InverseDynamics(const VecN& q, const VecN& qdot, const VecN& qdd,
                                  const Masses& m) const {
  return MassMatrix(q, m) * qdd + Coriolis(q, qdot, m) + Gravity(q, m);
}

void Manipulator::MassAndBias(const VecN& q, const VecN& qdot, const Masses& m, MatN* M,
                              VecN* bias) const {
  *M = MassMatrix(q, m);
  *bias = Coriolis(q, qdot, m) + Gravity(q, m);
}

VecN Manipulator::CalcAcceleration(const VecN& q, const VecN& qdot, const Masses& m,
                                   const VecN& tau, const VecN& friction, const VecN& tau_d) const {
  MatN M;
  VecN h;
  MassAndBias(q, qdot, m, &M, &h);
  return SolveSpd(M, tau - h - friction - tau_d);
}

VecN Manipulator::CalcAccelerationStickSlip(const VecN& q, const VecN& qdot, const Masses& m,
                                            const VecN& tau, const VecN& coulomb_switch,
                                            const JointFlags& stuck, const VecN& tau_d,
                                            VecN* stick_torque) const {
  const int n = num_joints();
  VecN c = coulomb_switch;
  for (int i = 0; i < n; ++i) {
    if (stuck[static_cast<std::size_t>(i)]) c[i] = 0.0;
  }
  std::array<int, kMaxJoints> free{};
  const int free_count = FlaggedJoints(stuck, n, false, &free);
  if (free_count == n) {
    if (stick_torque != nullptr) stick_torque->setZero(n);
    return CalcAcceleration(q, qdot, m, tau, Friction(qdot, c), tau_d);
  }
  // M q̈ = r + f with q̈_i = 0 and f_i the holding torque of each stuck joint i, f = 0 elsewhere:
  // the free rows give M_FF q̈_F = r_F, the stuck rows f_S = M_SF q̈_F − r_S. (With r as
  // τ − C q̇ − g − F − τ_d, f is the Coulomb torque the joint must supply, sign as in r.)
  MatN M;
  VecN h;
  MassAndBias(q, qdot, m, &M, &h);
  const VecN r = tau - h - Friction(qdot, c) - tau_d;
  VecN qdd = VecN::Zero(n);
  if (free_count > 0) {
    MatN Mff(free_count, free_count);
    VecN rf(free_count);
    for (int a = 0; a < free_count; ++a) {
      rf[a] = r[free[static_cast<std::size_t>(a)]];
      for (int b = 0; b < free_count; ++b) {
        Mff(a, b) = M(free[static_cast<std::size_t>(a)], free[static_cast<std::size_t>(b)]);
      }
    }
    const VecN qf = SolveSpd(Mff, rf);
    for (int a = 0; a < free_count; ++a) qdd[free[static_cast<std::size_t>(a)]] = qf[a];
  }
  if (stick_torque != nullptr) {
    stick_torque->setZero(n);
    for (int i = 0; i < n; ++i) {
      if (stuck[static_cast<std::size_t>(i)]) (*stick_torque)[i] = r[i] - M.row(i).dot(qdd);
    }
  }
  return qdd;
}

double Manipulator::KineticEnergy(const VecN& q, const VecN& qdot, const Masses& m) const {
  return 0.5 * qdot.dot(MassMatrix(q, m) * qdot);
}

JointRatings Manipulator::Ratings() const {
  const int n = num_joints();
  const double inf = std::numeric_limits<double>::infinity();
  JointRatings r{{},
                 VecN::Constant(n, -inf),
                 VecN::Constant(n, inf),
                 VecN::Constant(n, inf),
                 VecN::Constant(n, inf)};
  for (int i = 0; i < n; ++i) r.names.push_back("joint" + std::to_string(i + 1));
  return r;
}

namespace {

/// A RobotModel as a Manipulator; the drives' friction with the simulator's switch c in place of
/// sgn(q̇) (RobotModel::Friction).
class ChainArm final : public Manipulator {
 public:
  explicit ChainArm(std::shared_ptr<const RobotModel> model) : model_(std::move(model)) {
    for (const RobotBody& b : model_->description().bodies) {
      coulomb_ = coulomb_ || b.Tc_pos != 0.0 || b.Tc_neg != 0.0;
    }
  }
  int num_joints() const override { return model_->num_joints(); }
  std::string name() const override { return model_->description().name; }
  MatN MassMatrix(const VecN& q, const Masses& m) const override {
    return model_->MassMatrix(q, m.payload);
  }
  VecN Coriolis(const VecN& q, const VecN& qd, const Masses& m) const override {
    return model_->Coriolis(q, qd, m.payload);
  }
  VecN Gravity(const VecN& q, const Masses& m) const override {
    return model_->Gravity(q, m.payload);
  }
  VecN Friction(const VecN& qd, const VecN& c) const override { return model_->Friction(qd, c); }
  double CoulombLimit(int joint, double f) const override {
    const RobotBody& b = Body(joint);
    return std::abs(b.G) * (f >= 0.0 ? b.Tc_pos : -b.Tc_neg);
  }
  bool has_coulomb() const override { return coulomb_; }
  JointRatings Ratings() const override {
    JointRatings r = Manipulator::Ratings();
    for (int i = 0; i < num_joints(); ++i) {
      const RobotBody& b = Body(i);
      r.names[static_cast<std::size_t>(i)] = b.name;
      r.q_min[i] = b.q_min;
      r.q_max[i] = b.q_max;
      r.qd_max[i] = b.qd_max;
      r.tau_max[i] = b.tau_max;
    }
    return r;
  }
  VecN InverseDynamics(const VecN& q, const VecN& qd, const VecN& qdd,
                       const Masses& m) const override {
    return model_->InverseDynamics(q, qd, qdd, m.payload);
  }
  void MassAndBias(const VecN& q, const VecN& qd, const Masses& m, MatN* M,
                   VecN* bias) const override {
    model_->MassAndBias(q, qd, M, bias, m.payload);
  }
  double KineticEnergy(const VecN& q, const VecN& qd, const Masses& m) const override {
    return model_->KineticEnergy(q, qd, m.payload);
  }
  double PotentialEnergy(const VecN& q, const Masses& m) const override {
    return model_->PotentialEnergy(q, m.payload);
  }
  const RobotModel* model() const override { return model_.get(); }

 private:
  const RobotBody& Body(int i) const {
    return model_->description().bodies[static_cast<std::size_t>(i)];
  }
  std::shared_ptr<const RobotModel> model_;
  bool coulomb_{false};
};

}  // namespace

std::shared_ptr<const Manipulator> MakeChainArm(std::shared_ptr<const RobotModel> model) {
  return std::make_shared<ChainArm>(std::move(model));
}

}  // namespace smclab::plant
