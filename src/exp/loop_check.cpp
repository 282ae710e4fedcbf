// The sampled velocity loop against T_s, before a sampled run (docs/design.md §3, "Gains across
// arms"): with τ held over T_s, q̇_{k+1} ≈ (I + T_s M⁻¹ D) q̇_k, D = ∂τ/∂q̇ of the law at the
// start; the loop is unstable where an eigenvalue leaves the unit circle.
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <vector>

#include "smclab/core/format.hpp"
#include "smclab/exp/run.hpp"

namespace smclab::exp {

namespace {

/// Points on the reference path the check looks at, besides the start.
constexpr int kPathPoints = 64;

/// τ of the law at (t, q, q̇), its states at their initial values, the robust sign held at 0
/// (the relay's own cycle is not the velocity loop's).
VecN TorqueAt(const RunSetup& setup, double t, const VecN& q, const VecN& qd) {
  const plant::Scenario& sc = setup.scenario;
  const control::Controller& law = *setup.controller;
  control::ControlInput in;
  in.t = t;
  in.q = q;
  in.qdot = qd;
  in.ref = sc.reference->Eval(t);
  in.masses = sc.masses->At(t);
  in.friction = VecN::Zero(sc.num_joints());
  in.robust_sign = VecN::Zero(sc.num_joints());
  std::vector<double> x(static_cast<std::size_t>(law.num_states())), xdot(x.size());
  law.SetInitialStates(x);
  control::ControlOutput out;
  law.Calc(in, x, xdot, &out);
  return out.tau;
}

/// The sampled velocity loop at one state: D = ∂τ/∂q̇ by central differences, M⁻¹ and the
/// spectral radius of I + T_s M⁻¹ D.
struct LoopAt {
  Eigen::MatrixXd D, Minv;
  double rho{0.0};
  Eigen::VectorXd mode;  ///< |components| of the eigenvector of the largest |eigenvalue|
};

LoopAt Loop(const RunSetup& setup, double t, const VecN& q, const VecN& qd) {
  const plant::Scenario& sc = setup.scenario;
  const int n = sc.num_joints();
  LoopAt l;
  l.D.resize(n, n);
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(qd[j]));
    VecN up = qd, down = qd;
    up[j] += h;
    down[j] -= h;
    const VecN d = (TorqueAt(setup, t, q, up) - TorqueAt(setup, t, q, down)) / (2.0 * h);
    for (int i = 0; i < n; ++i) l.D(i, j) = d[i];
  }
  l.Minv = Eigen::MatrixXd(sc.arm->MassMatrix(q, sc.masses->At(t)).topLeftCorner(n, n)).inverse();
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n) + setup.sim.Ts * l.Minv * l.D;
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(A, true);
  Eigen::Index k = 0;
  l.rho = eig.eigenvalues().cwiseAbs().maxCoeff(&k);
  l.mode = eig.eigenvectors().col(k).cwiseAbs();
  return l;
}

/// "joint 1 (a) and joint 3 (c)": the joints with at least a third of the mode's largest part.
std::string ModeJoints(const plant::Scenario& sc, const Eigen::VectorXd& mode) {
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i < mode.size(); ++i) {
    if (mode[i] >= mode.maxCoeff() / 3.0) names.push_back(sc.JointLabel(static_cast<int>(i)));
  }
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    s += (i == 0 ? "" : (i + 1 == names.size() ? " and " : ", ")) + names[i];
  }
  return s;
}

}  // namespace

std::vector<std::string> SampledLoopWarnings(const RunSetup& setup) {
  if (setup.sim.mode != sim::SimOptions::Mode::kSampled) return {};
  const plant::Scenario& sc = setup.scenario;
  const int n = sc.num_joints();
  const double Ts = setup.sim.Ts;
  // The start, then the reference path (q = q_d(t), q̇ = q̇_d(t)): an arm whose inertia changes
  // along the path (two axes that align) can lose the loop where the start keeps it.
  double t = 0.0;
  LoopAt l = Loop(setup, 0.0, sc.q0, sc.qd0);
  for (int k = 1; k <= kPathPoints && !(l.rho >= 1.0); ++k) {
    t = setup.sim.t_final * k / kPathPoints;
    const plant::RefSample r = sc.reference->Eval(t);
    l = Loop(setup, t, r.q, r.qd);
  }
  if (!(l.rho >= 1.0)) return {};
  std::string joints;
  for (int i = 0; i < n; ++i) {
    const double r = -l.D(i, i) * Ts * l.Minv(i, i);  // the joint alone: K T_s / m_i
    if (r >= 2.0) {
      joints += (joints.empty() ? "" : "; ") + sc.JointLabel(i) + ": gain " +
                core::FormatNumber("%.3g", -l.D(i, i)) + " N m s/rad on " +
                core::FormatNumber("%.3g", 1.0 / l.Minv(i, i)) +
                " kg m^2, gain*Ts/m = " + core::FormatNumber("%.3g", r);
    }
  }
  const std::string where =
      t == 0.0 ? "at the start"
               : "on the reference path at t = " + core::FormatNumber("%.4g", t) + " s";
  return {"the sampled velocity loop is unstable at sim.Ts = " + core::FormatNumber("%g", Ts) +
          " s: the largest |eigenvalue| of I + Ts M^-1 dtau/dqdot " + where + " is " +
          core::FormatNumber("%.3g", l.rho) +
          " (stable below 1; a joint alone below gain*Ts/m = 2)" +
          (joints.empty() ? " through the joints' coupling (the unstable motion is mostly " +
                                ModeJoints(sc, l.mode) + ")"
                          : " — " + joints) +
          ". Lower the law's velocity gain there (controller.Kv; controller.gain_scale = "
          "inertia scales a preset's) or sim.Ts (docs/design.md, \"Gains across arms\")"};
}

}  // namespace smclab::exp
