// A serial arm's dynamics by spatial-vector recursions (Featherstone 2008): RNEA for the
// inverse dynamics, CRBA for M(q). Spatial vectors are [angular; linear], motion vectors at the
// body frame's origin, forces as [moment about the origin; force].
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

// Named, not anonymous: RobotModel::Frames holds placements.
namespace detail {

/// A body frame relative to its parent: p_parent = R p_body + p. Motion vectors go from the
/// parent's coordinates to the body's as ω_b = Rᵀω, v_b = Rᵀ(v − p × ω); forces back as
/// n_p = R n + p × (R f), f_p = R f (Featherstone's X and X*ᵀ, kept as R and p).
struct Placement {
  Mat3 R;
  Vec3 p;
  Vec6 Motion(const Vec6& m) const {
    Vec6 out;
    out.head<3>() = R.transpose() * m.head<3>();
    out.tail<3>() = R.transpose() * (m.tail<3>() - p.cross(m.head<3>()));
    return out;
  }
  /// The z moment of ForceToParent(f) alone: (R n + p × R f)_z.
  double MomentZToParent(const Vec6& f) const {
    const double fx = R.row(0).dot(f.tail<3>()), fy = R.row(1).dot(f.tail<3>());
    return R.row(2).dot(f.head<3>()) + p.x() * fy - p.y() * fx;
  }
  Vec6 ForceToParent(const Vec6& f) const {
    Vec6 out;
    out.tail<3>() = R * f.tail<3>();
    out.head<3>() = R * f.head<3>() + p.cross(out.tail<3>());
    return out;
  }
};

}  // namespace detail

using detail::Placement;

namespace {

/// A rigid-body inertia at a frame's origin: mass m, first moment h = m c, rotational inertia
/// Io about the origin. I·[ω; v] = [Io ω + h × v; m v − h × ω].
struct Inertia {
  double m{0.0};
  Vec3 h{Vec3::Zero()};
  Mat3 Io{Mat3::Zero()};
  Vec6 operator*(const Vec6& a) const {
    Vec6 out;
    out.head<3>() = Io * a.head<3>() + h.cross(a.tail<3>());
    out.tail<3>() = m * a.tail<3>() - h.cross(a.head<3>());
    return out;
  }
  /// The same body in the parent's coordinates (at the parent's origin):
  /// Io' = R Io Rᵀ − [Rh]×[p]× − [p]×[Rh]× − m[p]×², h' = R h + m p.
  /// With [a]×[b]× = b aᵀ − (a·b) I the cross terms are rank-one updates:
  /// Io' = R Io Rᵀ + (2 p·Rh + m p·p) I − p Rhᵀ − Rh pᵀ − m p pᵀ.
  /// Io' is symmetric: its upper triangle is computed and mirrored.
  Inertia InParent(const Placement& X) const {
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

/// v ×* f (the force cross product).
Vec6 CrossForce(const Vec6& v, const Vec6& f) {
  Vec6 out;
  out.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  out.tail<3>() = v.head<3>().cross(f.tail<3>());
  return out;
}

/// The body frame relative to its parent at joint angle q.
Eigen::Isometry3d JointPose(const RobotBody& b, double q) {
  return b.before * Eigen::AngleAxisd(q, b.axis) * b.after;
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
  // The recursions run in joint frames J_i, in which every joint turns about z, so that the
  // motion subspace is e_z and a projection S·f is one component. With Q the rotation taking z
  // to the axis, Rot(axis, q) = Q Rz(q) Qᵀ, so body i's frame is B_i = J_i E_i, E_i = Qᵀ·after,
  // and J_i = J_{i−1} T_i Rz(q_i) with T_i = E_{i−1}·before·Q (E_{−1} = I: the base).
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
                  b.G * b.G * b.Jm, b.G * b.G * b.B, std::abs(b.G) * b.Tc_pos,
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

struct RobotModel::Frames {
  std::array<Placement, kMaxJoints> X;
};

void RobotModel::Place(const VecN& q, Frames* frames) const {
  for (int i = 0; i < num_joints(); ++i) {
    const BodyConstants& k = k_[static_cast<std::size_t>(i)];
    Placement& X = frames->X[static_cast<std::size_t>(i)];
    const double c = std::cos(q[i]), s = std::sin(q[i]);
    X.R.col(0) = c * k.A.col(0) + s * k.A.col(1);  // A Rz(q)
    X.R.col(1) = c * k.A.col(1) - s * k.A.col(0);
    X.R.col(2) = k.A.col(2);
    X.p = k.p;
  }
}

VecN RobotModel::Rnea(const VecN& q, const VecN& qd, const VecN& qdd, double gravity,
                      double payload) const {
  Frames frames;
  Place(q, &frames);
  return Rnea(frames, qd, qdd, gravity, payload);
}

VecN RobotModel::Rnea(const Frames& frames, const VecN& qd, const VecN& qdd, double gravity,
                      double payload) const {
  const int n = num_joints();
  const std::array<Placement, kMaxJoints>& X = frames.X;
  std::array<Vec6, kMaxJoints> f;
  const Vec3 a_base = -gravity * d_.gravity;  // the base accelerates up: gravity on every body
  Vec6 vp, ap;
  for (int i = 0; i < n; ++i) {
    const BodyConstants& k = k_[static_cast<std::size_t>(i)];
    // v = X v_parent + e_z q̇, a = X a_parent + e_z q̈ + v ×ₘ e_z q̇ (the joint turns about z);
    // the base is still, so the first body's X v_parent is 0 and X a_parent is [0; Rᵀ a_base].
    Vec6 v, a;
    if (i == 0) {
      v.setZero();
      a << Vec3::Zero(), X[0].R.transpose() * a_base;
    } else {
      v = X[i].Motion(vp);
      a = X[i].Motion(ap);
    }
    v[2] += qd[i];
    a[2] += qdd[i];
    a[0] += v[1] * qd[i];
    a[1] -= v[0] * qd[i];
    a[3] += v[4] * qd[i];
    a[4] -= v[3] * qd[i];
    Inertia I{k.m, k.h, k.Io};
    if (i == n - 1 && payload != 0.0) I += {payload, payload * payload_h_, payload * payload_Io_};
    f[i] = I * a + CrossForce(v, I * v);
    vp = v;
    ap = a;
  }
  VecN tau(n);
  for (int i = n - 1; i >= 0; --i) {
    tau[i] = f[i][2];
    if (i > 0) f[i - 1] += X[i].ForceToParent(f[i]);
  }
  return tau;
}

MatN RobotModel::MassMatrix(const VecN& q, double payload) const {
  Frames frames;
  Place(q, &frames);
  return Crba(frames, payload);
}

void RobotModel::MassAndBias(const VecN& q, const VecN& qd, MatN* M, VecN* bias,
                             double payload) const {
  Frames frames;
  Place(q, &frames);
  *M = Crba(frames, payload);
  *bias = Rnea(frames, qd, VecN::Zero(num_joints()), 1.0, payload);
}

MatN RobotModel::Crba(const Frames& frames, double payload) const {
  const int n = num_joints();
  const std::array<Placement, kMaxJoints>& X = frames.X;
  std::array<Inertia, kMaxJoints> Ic;
  for (int i = 0; i < n; ++i) {
    const BodyConstants& k = k_[static_cast<std::size_t>(i)];
    Ic[i] = {k.m, k.h, k.Io};
  }
  if (payload != 0.0) Ic[n - 1] += {payload, payload * payload_h_, payload * payload_Io_};
  for (int i = n - 1; i > 0; --i) Ic[i - 1] += Ic[i].InParent(X[i]);
  MatN M(n, n);
  for (int i = 0; i < n; ++i) {
    // F = Ic e_z = [Io e_z; −h × e_z]; M_ij = e_zᵀ F carried to joint j's frame.
    Vec6 F;
    F << Ic[i].Io.col(2), -Ic[i].h.y(), Ic[i].h.x(), 0.0;
    M(i, i) = F[2] + k_[static_cast<std::size_t>(i)].armature;
    for (int j = i; j > 1; --j) {
      F = X[j].ForceToParent(F);
      M(i, j - 1) = M(j - 1, i) = F[2];
    }
    if (i > 0) M(i, 0) = M(0, i) = X[1].MomentZToParent(F);  // the last step needs F_z only
  }
  return M;
}

VecN RobotModel::Coriolis(const VecN& q, const VecN& qd, double payload) const {
  return Rnea(q, qd, VecN::Zero(num_joints()), 0.0, payload);
}

VecN RobotModel::Gravity(const VecN& q, double payload) const {
  const VecN z = VecN::Zero(num_joints());
  return Rnea(q, z, z, 1.0, payload);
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
    T = T * JointPose(b, q[i]);
    U -= b.mass * d_.gravity.dot(T * b.com);
  }
  if (payload != 0.0) U -= payload * d_.gravity.dot(T * d_.payload_com);
  return U;
}

std::vector<Eigen::Isometry3d> RobotModel::BodyPoses(const VecN& q) const {
  std::vector<Eigen::Isometry3d> out;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < num_joints(); ++i) {
    T = T * JointPose(d_.bodies[static_cast<std::size_t>(i)], q[i]);
    out.push_back(T);
  }
  return out;
}

}  // namespace smclab::plant
