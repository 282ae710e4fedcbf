// The arm as a KDL chain, and KDL's dynamics solvers over it (the reference for RobotModel).
#include "smclab/plant/robot_kdl.hpp"

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

namespace smclab::plant {

namespace {

KDL::Vector ToKdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

KDL::Frame ToKdl(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    ToKdl(T.translation()));
}

KDL::Chain MakeChain(const RobotDescription& d) {
  KDL::Chain chain;
  for (const RobotBody& b : d.bodies) {
    // The joint's origin and axis in the parent's frame; the tip at q = 0 is before · after.
    const KDL::Joint joint(b.name, ToKdl(b.before.translation()), ToKdl(b.before.linear() * b.axis),
                           KDL::Joint::RotAxis, 1.0, 0.0, b.G * b.G * b.Jm);
    const Eigen::Matrix3d& I = b.inertia;
    const KDL::RigidBodyInertia inertia(
        b.mass, ToKdl(b.com),
        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
    chain.addSegment(KDL::Segment(b.name, joint, ToKdl(b.before * b.after), inertia));
  }
  return chain;
}

KDL::JntArray ToKdl(const VecN& v) {
  KDL::JntArray a(static_cast<unsigned>(v.size()));
  a.data = v;
  return a;
}

VecN FromKdl(const KDL::JntArray& a) { return a.data; }

}  // namespace

/// The chain with the tool frame as a last, fixed and massless segment (for kinematics).
KDL::Chain WithTool(const RobotDescription& d) {
  KDL::Chain chain = MakeChain(d);
  chain.addSegment(KDL::Segment("tool", KDL::Joint(KDL::Joint::None), ToKdl(d.tool)));
  return chain;
}

struct RobotKdl::Impl {
  explicit Impl(const RobotDescription& d)
      : chain(MakeChain(d)),
        tooled(WithTool(d)),
        dyn(chain, ToKdl(d.gravity)),
        id(chain, ToKdl(d.gravity)),
        fd(chain, ToKdl(d.gravity)),
        fk(tooled),
        jac(tooled),
        jacdot(tooled) {}
  KDL::Chain chain;
  KDL::Chain tooled;
  mutable KDL::ChainDynParam dyn;
  mutable KDL::ChainIdSolver_RNE id;
  mutable KDL::ChainFdSolver_RNE fd;
  mutable KDL::ChainFkSolverPos_recursive fk;
  mutable KDL::ChainJntToJacSolver jac;
  mutable KDL::ChainJntToJacDotSolver jacdot;
};

RobotKdl::RobotKdl(const RobotDescription& d) : impl_(std::make_unique<Impl>(d)) {}
RobotKdl::~RobotKdl() = default;

int RobotKdl::num_joints() const { return static_cast<int>(impl_->chain.getNrOfJoints()); }

MatN RobotKdl::MassMatrix(const VecN& q) const {
  KDL::JntSpaceInertiaMatrix H(static_cast<unsigned>(q.size()));
  impl_->dyn.JntToMass(ToKdl(q), H);
  return H.data;
}

VecN RobotKdl::Coriolis(const VecN& q, const VecN& qd) const {
  KDL::JntArray c(static_cast<unsigned>(q.size()));
  impl_->dyn.JntToCoriolis(ToKdl(q), ToKdl(qd), c);
  return FromKdl(c);
}

VecN RobotKdl::Gravity(const VecN& q) const {
  KDL::JntArray g(static_cast<unsigned>(q.size()));
  impl_->dyn.JntToGravity(ToKdl(q), g);
  return FromKdl(g);
}

VecN RobotKdl::InverseDynamics(const VecN& q, const VecN& qd, const VecN& qdd) const {
  KDL::JntArray tau(static_cast<unsigned>(q.size()));
  const KDL::Wrenches none(impl_->chain.getNrOfSegments(), KDL::Wrench::Zero());
  impl_->id.CartToJnt(ToKdl(q), ToKdl(qd), ToKdl(qdd), none, tau);
  return FromKdl(tau);
}

VecN RobotKdl::ForwardDynamics(const VecN& q, const VecN& qd, const VecN& tau) const {
  KDL::JntArray qdd(static_cast<unsigned>(q.size()));
  const KDL::Wrenches none(impl_->chain.getNrOfSegments(), KDL::Wrench::Zero());
  impl_->fd.CartToJnt(ToKdl(q), ToKdl(qd), ToKdl(tau), none, qdd);
  return FromKdl(qdd);
}

Eigen::Isometry3d RobotKdl::ToolPose(const VecN& q) const {
  KDL::Frame F;
  impl_->fk.JntToCart(ToKdl(q), F);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = F.M(r, c);
    T.translation()[r] = F.p[r];
  }
  return T;
}

Eigen::MatrixXd RobotKdl::Jacobian(const VecN& q) const {
  KDL::Jacobian J(static_cast<unsigned>(q.size()));
  impl_->jac.JntToJac(ToKdl(q), J);
  return J.data;
}

Eigen::Matrix<double, 6, 1> RobotKdl::JacobianDotTimesQd(const VecN& q, const VecN& qd) const {
  KDL::JntArrayVel v(ToKdl(q), ToKdl(qd));
  KDL::Twist t;
  impl_->jacdot.JntToJacDot(v, t);
  Eigen::Matrix<double, 6, 1> out;
  for (int i = 0; i < 6; ++i) out[i] = t(i);
  return out;
}

}  // namespace smclab::plant
