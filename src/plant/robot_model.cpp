// A serial arm's dynamics by spatial-vector recursions (Featherstone 2008): RNEA for the
// inverse dynamics, CRBA for M(q), both in one frame for all bodies (as Pinocchio's, but the
// first joint's frame rather than the base's): spatial vectors are [angular; linear] at that
// frame's origin, forces as [moment about the origin; force].
#include "smclab/plant/robot_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <utility>

#include "smclab/core/error.hpp"

namespace smclab::plant {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

Mat3 Skew(const Vec3& v) {
  Mat3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace

// Named, not anonymous: RobotModel::Frames holds inertias.
namespace detail {

/// A frame in another: p_other = R p_frame + p.
struct Placement {
  Mat3 R;
  Vec3 p;
};

/// A rigid-body inertia at a frame's origin: mass m, first moment h = m c, rotational inertia
/// Io about the origin. I·[ω; v] = [Io ω + h × v; m v − h × ω].
struct Inertia {
  double m{0.0};
  Vec3 h{Vec3::Zero()};
  Mat3 Io{Mat3::Zero()};
  // Written out in scalars: Eigen's 3-vector expressions here compiled to stores of two lanes
  // and one read back as a pair, which the CPU cannot forward (a stall on every product).
  Vec6 operator*(const Vec6& a) const {
    const double w0 = a[0], w1 = a[1], w2 = a[2], v0 = a[3], v1 = a[4], v2 = a[5];
    Vec6 out;
    out[0] = Io(0, 0) * w0 + Io(0, 1) * w1 + Io(0, 2) * w2 + (h[1] * v2 - h[2] * v1);
    out[1] = Io(1, 0) * w0 + Io(1, 1) * w1 + Io(1, 2) * w2 + (h[2] * v0 - h[0] * v2);
    out[2] = Io(2, 0) * w0 + Io(2, 1) * w1 + Io(2, 2) * w2 + (h[0] * v1 - h[1] * v0);
    out[3] = m * v0 - (h[1] * w2 - h[2] * w1);
    out[4] = m * v1 - (h[2] * w0 - h[0] * w2);
    out[5] = m * v2 - (h[0] * w1 - h[1] * w0);
    return out;
  }
  /// The same body in X's outer frame (at its origin):
  /// Io' = R Io Rᵀ − [Rh]×[p]× − [p]×[Rh]× − m[p]×², h' = R h + m p.
  /// With [a]×[b]× = b aᵀ − (a·b) I the cross terms are rank-one updates:
  /// Io' = R Io Rᵀ + (2 p·Rh + m p·p) I − p Rhᵀ − Rh pᵀ − m p pᵀ.
  /// Io' is symmetric: its upper triangle is computed and mirrored.
  Inertia Moved(const Placement& X) const {
    const Mat3& R = X.R;
    const Vec3& p = X.p;
    const Vec3 Rh = R * h;
    const Vec3 h_p = Rh + m * p;
    const Mat3 RIo = R * Io;
    const double diag = 2.0 * p.dot(Rh) + m * p.squaredNorm();
    Mat3 Io_p;
    for (int r = 0; r < 3; ++r) {
      for (int c = r; c < 3; ++c) {
        const double x = RIo.row(r).dot(R.row(c)) - p[r] * h_p[c] - Rh[r] * p[c];
        Io_p(r, c) = Io_p(c, r) = r == c ? x + diag : x;
      }
    }
    return {m, h_p, Io_p};
  }
  void operator+=(const Inertia& o) {
    m += o.m;
    h += o.h;
    Io += o.Io;
  }
};

}  // namespace detail

using detail::Inertia;
using detail::Placement;

namespace {

/// v ×ₘ m (the motion cross product), in scalars as Inertia's product is.
Vec6 CrossMotion(const Vec6& v, const Vec6& m) {
  const double w0 = v[0], w1 = v[1], w2 = v[2], u0 = v[3], u1 = v[4], u2 = v[5];
  Vec6 out;
  out[0] = w1 * m[2] - w2 * m[1];
  out[1] = w2 * m[0] - w0 * m[2];
  out[2] = w0 * m[1] - w1 * m[0];
  out[3] = (w1 * m[5] - w2 * m[4]) + (u1 * m[2] - u2 * m[1]);
  out[4] = (w2 * m[3] - w0 * m[5]) + (u2 * m[0] - u0 * m[2]);
  out[5] = (w0 * m[4] - w1 * m[3]) + (u0 * m[1] - u1 * m[0]);
  return out;
}

/// v ×* f (the force cross product).
Vec6 CrossForce(const Vec6& v, const Vec6& f) {
  const double w0 = v[0], w1 = v[1], w2 = v[2], u0 = v[3], u1 = v[4], u2 = v[5];
  Vec6 out;
  out[0] = (w1 * f[2] - w2 * f[1]) + (u1 * f[5] - u2 * f[4]);
  out[1] = (w2 * f[0] - w0 * f[2]) + (u2 * f[3] - u0 * f[5]);
  out[2] = (w0 * f[1] - w1 * f[0]) + (u0 * f[4] - u1 * f[3]);
  out[3] = w1 * f[5] - w2 * f[4];
  out[4] = w2 * f[3] - w0 * f[5];
  out[5] = w0 * f[4] - w1 * f[3];
  return out;
}

/// A rotation taking the z axis to `axis` (unit): every joint turns about z in its own frame.
Mat3 ZToAxis(const Vec3& axis) {
  if (axis == Vec3::UnitZ()) return Mat3::Identity();
  return Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis).toRotationMatrix();
}

void Check(bool ok, const RobotDescription& d, int i, const std::string& what) {
  if (!ok) {
    throw core::InputError("robot model '" + d.source + "' joint " + std::to_string(i + 1) + " (" +
                           d.bodies[static_cast<std::size_t>(i)].name + "): " + what);
  }
}

void Validate(const RobotDescription& d) {
  const int n = static_cast<int>(d.bodies.size());
  if (n < 1 || n > kMaxJoints) {
    throw core::InputError("robot model '" + d.source + "': " + std::to_string(n) +
                           " revolute joints; 1 to " + std::to_string(kMaxJoints) + " allowed");
  }
  if (!d.gravity.allFinite()) {
    throw core::InputError("robot model '" + d.source + "': gravity must be finite");
  }
  for (int i = 0; i < n; ++i) {
    const RobotBody& b = d.bodies[static_cast<std::size_t>(i)];
    Check(b.before.matrix().allFinite() && b.after.matrix().allFinite(), d, i,
          "its placement must be finite numbers");
    Check(b.axis.allFinite() && std::abs(b.axis.norm() - 1.0) < 1e-9, d, i,
          "its axis must be a unit vector");
    Check(std::isfinite(b.mass) && b.mass >= 0.0, d, i, "mass must be a finite number >= 0");
    Check(b.com.allFinite(), d, i, "the centre of mass must be finite");
    Check(b.inertia.allFinite() && (b.inertia - b.inertia.transpose()).norm() <= 1e-12, d, i,
          "the inertia must be a finite symmetric matrix");
    const Vec3 l = Eigen::SelfAdjointEigenSolver<Mat3>(b.inertia).eigenvalues();
    const double tol = 1e-9 * std::max(1.0, l.cwiseAbs().maxCoeff());
    // Positive semi-definite, not necessarily a physical body's (the triangle inequality):
    // lumped models such as the toolbox's PUMA 560 give link 1 an inertia about its axis only.
    Check(l.minCoeff() >= -tol, d, i, "the inertia's principal moments must be >= 0");
    Check(std::isfinite(b.Jm) && b.Jm >= 0.0, d, i, "Jm must be a finite number >= 0");
    Check(std::isfinite(b.armature) && b.armature >= 0.0, d, i,
          "its armature must be a finite number >= 0");
    Check(!std::isnan(b.qd_max) && b.qd_max > 0.0, d, i, "its velocity limit must be > 0");
    Check(std::isfinite(b.G) && b.G != 0.0, d, i, "G must be a finite non-zero number");
    Check(std::isfinite(b.B) && b.B >= 0.0, d, i, "B must be a finite number >= 0");
    Check(std::isfinite(b.Tc_pos) && std::isfinite(b.Tc_neg) && b.Tc_pos >= 0.0 && b.Tc_neg <= 0.0,
          d, i, "Tc must be (Tc+ >= 0, Tc- <= 0), finite");
    Check(!std::isnan(b.q_min) && !std::isnan(b.q_max) && b.q_min < b.q_max, d, i,
          "its limits must have q_min < q_max");
    Check(!std::isnan(b.tau_max) && b.tau_max > 0.0, d, i, "tau_max must be > 0");
  }
}

}  // namespace

RobotModel::RobotModel(RobotDescription description) : d_(std::move(description)) {
  Validate(d_);
  if (!d_.payload_com.allFinite()) {
    throw core::InputError("robot model '" + d_.source +
                           "': the payload's position must be finite");
  }
  // Each body's constants are kept in its joint frame J_i, in which the joint turns about z:
  // J_i's placement is then a constant times Rz(q_i) and the joint's twist is J_i's z axis
  // through its origin (Place). With Q the rotation taking z to the axis, Rot(axis, q) = Q Rz(q)
  // Qᵀ, so body i's frame is B_i = J_i E_i, E_i = Qᵀ·after, and J_i = J_{i−1} T_i Rz(q_i) with T_i
  // = E_{i−1}·before·Q (E_{−1} = I: the base).
  Eigen::Isometry3d E_prev = Eigen::Isometry3d::Identity();
  for (const RobotBody& b : d_.bodies) {
    const Mat3 Q = ZToAxis(b.axis);
    Eigen::Isometry3d T = E_prev * b.before;
    T.linear() = T.linear() * Q;
    Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
    E.linear() = Q.transpose();
    E = E * b.after;
    const Vec3 c = E * b.com;  // the centre of mass and the inertia in J_i
    const Mat3 Ic = E.linear() * b.inertia * E.linear().transpose();
    const Mat3 cx = Skew(c);
    k_.push_back({T.linear(), T.translation(), b.mass, b.mass * c, Ic - b.mass * cx * cx,
                  b.G * b.G * b.Jm + b.armature, b.G * b.G * b.B, std::abs(b.G) * b.Tc_pos,
                  std::abs(b.G) * -b.Tc_neg});
    E_prev = E;
  }
  const Vec3 c = E_prev * d_.payload_com;
  const Mat3 px = Skew(c);
  payload_h_ = c;
  payload_Io_ = -px * px;
  // M must be positive definite where the arm is: a chain whose last bodies have no inertia
  // about their axes and no rotor (a massless wrist) has a singular M and no dynamics.
  const MatN M = MassMatrix(VecN::Zero(num_joints()));
  if (Eigen::LLT<MatN>(M).info() != Eigen::Success) {
    throw core::InputError("robot model '" + d_.source +
                           "': its mass matrix at q = 0 is not positive definite (a joint "
                           "moves no inertia: give its body an inertia about its axis or a "
                           "rotor Jm)");
  }
}

/// Per body at q, in the first joint's frame J_0 (any frame would do; in J_0 the first body's
/// inertia and twist are constants): the joint's motion subspace S (its unit twist) and the
/// body's inertia, the payload's included in the last; and the direction of gravity.
struct RobotModel::Frames {
  std::array<Vec6, kMaxJoints> S;
  std::array<Inertia, kMaxJoints> I;
  Vec3 gravity;
};

void RobotModel::Place(const VecN& q, double payload, Frames* frames, bool still) const {
  const int n = num_joints();
  Placement J{Mat3::Identity(), Vec3::Zero()};  // the joint frame J_i in J_0
  for (int i = 0; i < n; ++i) {
    const BodyConstants& k = k_[static_cast<std::size_t>(i)];
    const double c = std::cos(q[i]), s = std::sin(q[i]);
    Mat3 R;  // (A Rz(q_i)): J_i in J_{i−1}, or J_0 in the base
    R.col(0) = c * k.A.col(0) + s * k.A.col(1);
    R.col(1) = c * k.A.col(1) - s * k.A.col(0);
    R.col(2) = k.A.col(2);
    if (i == 0) {
      frames->gravity = R.transpose() * d_.gravity;
    } else {
      J.p += J.R * k.p;
      J.R = J.R * R;
    }
    // The joint turns about J_i's z axis through J_i's origin: S = [z; p × z].
    Vec6& S = frames->S[static_cast<std::size_t>(i)];
    S << J.R.col(2), J.p.cross(J.R.col(2));
    Inertia body{k.m, k.h, k.Io};
    if (i == n - 1 && payload != 0.0) {
      body += {payload, payload * payload_h_, payload * payload_Io_};
    }
    Inertia& I = frames->I[static_cast<std::size_t>(i)];
    if (i == 0) {
      I = body;
    } else if (still) {  // only the mass and the first moment act on a still arm
      I = {body.m, J.R * body.h + body.m * J.p, Mat3::Zero()};
    } else {
      I = body.Moved(J);
    }
  }
}

VecN RobotModel::Rnea(const VecN& q, const VecN& qd, const VecN& qdd, double gravity,
                      double payload) const {
  Frames frames;
  Place(q, payload, &frames);
  return Rnea(frames, qd, qdd, gravity);
}

VecN RobotModel::Rnea(const Frames& frames, const VecN& qd, const VecN& qdd, double gravity) const {
  const int n = num_joints();
  std::array<Vec6, kMaxJoints> f;
  // v_i = v_{i−1} + S_i q̇_i, a_i = a_{i−1} + S_i q̈_i + v_i ×ₘ S_i q̇_i (S_i is fixed in body
  // i, so Ṡ_i = v_i ×ₘ S_i); the base accelerates up, which puts gravity on every body.
  Vec6 v = Vec6::Zero(), a;
  a << Vec3::Zero(), -gravity * frames.gravity;
  for (int i = 0; i < n; ++i) {
    const Vec6& S = frames.S[static_cast<std::size_t>(i)];
    const Inertia& I = frames.I[static_cast<std::size_t>(i)];
    const Vec6 Sqd = S * qd[i];
    v += Sqd;
    a += S * qdd[i] + CrossMotion(v, Sqd);
    f[static_cast<std::size_t>(i)] = I * a + CrossForce(v, I * v);
  }
  VecN tau(n);
  for (int i = n - 1; i >= 0; --i) {
    tau[i] = f[static_cast<std::size_t>(i)].dot(frames.S[static_cast<std::size_t>(i)]);
    if (i > 0) f[static_cast<std::size_t>(i - 1)] += f[static_cast<std::size_t>(i)];
  }
  return tau;
}

MatN RobotModel::MassMatrix(const VecN& q, double payload) const {
  Frames frames;
  Place(q, payload, &frames);
  return Crba(frames);
}

void RobotModel::MassAndBias(const VecN& q, const VecN& qd, MatN* M, VecN* bias,
                             double payload) const {
  Frames frames;
  Place(q, payload, &frames);
  *M = Crba(frames);
  *bias = Rnea(frames, qd, VecN::Zero(num_joints()), 1.0);
}

MatN RobotModel::Crba(const Frames& frames) const {
  // The composite inertia of bodies i..n−1 is a plain sum in the one frame of Frames;
  // M_ij = S_jᵀ Ic_i S_i for j <= i, a dot product of joint j's twist with the composite's
  // force F_i = Ic_i S_i.
  const int n = num_joints();
  MatN M(n, n);
  Inertia Ic;
  for (int i = n - 1; i >= 0; --i) {
    Ic += frames.I[static_cast<std::size_t>(i)];
    const Vec6 F = Ic * frames.S[static_cast<std::size_t>(i)];
    M(i, i) =
        F.dot(frames.S[static_cast<std::size_t>(i)]) + k_[static_cast<std::size_t>(i)].armature;
    for (int j = 0; j < i; ++j) M(i, j) = M(j, i) = F.dot(frames.S[static_cast<std::size_t>(j)]);
  }
  return M;
}

VecN RobotModel::Coriolis(const VecN& q, const VecN& qd, double payload) const {
  return Rnea(q, qd, VecN::Zero(num_joints()), 0.0, payload);
}

VecN RobotModel::Gravity(const VecN& q, double payload) const {
  Frames frames;
  Place(q, payload, &frames, /*still=*/true);
  const VecN z = VecN::Zero(num_joints());
  return Rnea(frames, z, z, 1.0);
}

VecN RobotModel::Friction(const VecN& qd) const {
  VecN sign(num_joints());
  for (int i = 0; i < num_joints(); ++i) sign[i] = (qd[i] > 0.0) - (qd[i] < 0.0);
  return Friction(qd, sign);
}

VecN RobotModel::Friction(const VecN& qd, const VecN& c) const {
  VecN F(num_joints());
  for (int i = 0; i < num_joints(); ++i) {
    const BodyConstants& k = k_[static_cast<std::size_t>(i)];
    F[i] = k.viscous * qd[i] + (c[i] >= 0.0 ? k.coulomb_pos : k.coulomb_neg) * c[i];
  }
  return F;
}

VecN RobotModel::InverseDynamics(const VecN& q, const VecN& qd, const VecN& qdd,
                                 double payload) const {
  VecN tau = Rnea(q, qd, qdd, 1.0, payload);
  for (int i = 0; i < num_joints(); ++i) {
    tau[i] += k_[static_cast<std::size_t>(i)].armature * qdd[i];
  }
  return tau;
}

VecN RobotModel::ForwardDynamics(const VecN& q, const VecN& qd, const VecN& tau,
                                 double payload) const {
  MatN M;
  VecN bias;
  MassAndBias(q, qd, &M, &bias, payload);
  return SolveSpd(M, tau - bias - Friction(qd));
}

namespace {

/// SolveSpd for n = N: A = L Lᵀ over A's lower triangle, right-looking (after column k is
/// scaled, every entry of the trailing triangle takes its own independent update, column by
/// contiguous column), then L y = b and Lᵀ x = y in the same column order, with the diagonal's
/// reciprocals kept (n divisions instead of n(n + 1)/2 + 2n). The left-looking form's dot
/// products were one chain of dependent multiply-adds, so the solve waited on their latency
/// (a third of a 12-joint forward-dynamics call); here the chain is n steps long. With the
/// size a constant the compiler unrolls the loops, whose bookkeeping was most of the solve.
// Every loop below has a compile-time trip count; unrolled, the solve is straight-line code.
#define SMCLAB_UNROLL _Pragma("GCC unroll 16")

template <int N>
void SolveSpdFixed(const MatN& A_in, VecN& b_in) {
  Eigen::Matrix<double, N, N> L = A_in.template topLeftCorner<N, N>();
  Eigen::Matrix<double, N, 1> b = b_in.template head<N>();
  std::array<double, N> inv;
  SMCLAB_UNROLL for (int k = 0; k < N; ++k) {
    const double r = 1.0 / std::sqrt(L(k, k));  // NaN when A is not positive definite
    inv[static_cast<std::size_t>(k)] = r;
    SMCLAB_UNROLL for (int i = k + 1; i < N; ++i) L(i, k) *= r;
    SMCLAB_UNROLL for (int j = k + 1; j < N; ++j) {
      const double ljk = L(j, k);
      SMCLAB_UNROLL for (int i = j; i < N; ++i) L(i, j) -= L(i, k) * ljk;
    }
  }
  SMCLAB_UNROLL for (int k = 0; k < N; ++k) {
    const double y = b[k] * inv[static_cast<std::size_t>(k)];
    b[k] = y;
    SMCLAB_UNROLL for (int i = k + 1; i < N; ++i) b[i] -= L(i, k) * y;
  }
  SMCLAB_UNROLL for (int k = N - 1; k >= 0; --k) {
    const double x = b[k] * inv[static_cast<std::size_t>(k)];
    b[k] = x;
    SMCLAB_UNROLL for (int i = 0; i < k; ++i) b[i] -= L(k, i) * x;
  }
  b_in.template head<N>() = b;
}

#undef SMCLAB_UNROLL

template <std::size_t... I>
constexpr std::array<void (*)(const MatN&, VecN&), sizeof...(I)> SolveSpdTable(
    std::index_sequence<I...>) {
  return {&SolveSpdFixed<static_cast<int>(I) + 1>...};
}

constexpr auto kSolveSpd = SolveSpdTable(std::make_index_sequence<kMaxJoints>{});

}  // namespace

VecN SolveSpd(const MatN& A, VecN b) {
  const auto n = static_cast<std::size_t>(A.rows());
  if (n == 0) return b;
  kSolveSpd[n - 1](A, b);
  return b;
}

double RobotModel::KineticEnergy(const VecN& q, const VecN& qd, double payload) const {
  return 0.5 * qd.dot(MassMatrix(q, payload) * qd);
}

double RobotModel::PotentialEnergy(const VecN& q, double payload) const {
  double U = 0.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < num_joints(); ++i) {
    const RobotBody& b = d_.bodies[static_cast<std::size_t>(i)];
    T = T * b.Pose(q[i]);
    U -= b.mass * d_.gravity.dot(T * b.com);
  }
  if (payload != 0.0) U -= payload * d_.gravity.dot(T * d_.payload_com);
  return U;
}

}  // namespace smclab::plant
