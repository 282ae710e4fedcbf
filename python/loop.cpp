// The closed loop ż = f(t, z) of a configuration, z = [q, q̇, x], as the simulator evaluates it
// (sim::ClosedLoop::CalcRhs) with the discrete state derived from t and z: the disturbance's
// interval and the mass profile's piece at t, and every exact sign (robust term, Coulomb
// friction) taken at z itself. The simulator never steps across a sign's jump or a breakpoint;
// a user's integrator should not either: `breakpoints` are the times where f jumps in t, and
// the switch values (`switch_values`, whose zeros are the sign jumps in z) are the event
// functions to stop at.
#include "loop.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "smclab/sim/closed_loop.hpp"
#include "views.hpp"

namespace py = pybind11;

namespace smclab::python {
namespace {

class LoopFunctions {
 public:
  explicit LoopFunctions(Prepared p)
      : p_(std::make_unique<Prepared>(std::move(p))),
        loop_(p_->setup().scenario, *p_->setup().controller, false, false),
        n_(loop_.num_states()) {
    if (p_->setup().sim.mode == sim::SimOptions::Mode::kSampled) {
      throw std::invalid_argument(
          "sim.mode = sampled: closed_loop is the continuous loop (a sampled controller holds "
          "its torque between samples, a state no f(t, z) has); use sim.mode = continuous");
    }
    for (sim::Channel c = 0; c < sim::kNumChannels; ++c) {
      if (loop_.IsHeld(c)) held_.push_back(c);
    }
  }

  int num_states() const { return n_; }
  int num_joints() const { return loop_.num_joints(); }

  std::vector<std::string> StateNames() const {
    std::vector<std::string> names;
    const int n = num_joints();
    for (int j = 0; j < n; ++j) names.push_back("q" + std::to_string(j + 1));
    for (int j = 0; j < n; ++j) names.push_back("dq" + std::to_string(j + 1));
    for (int i = 2 * n; i < n_; ++i) names.push_back("x" + std::to_string(i - 2 * n + 1));
    return names;
  }
  std::vector<std::string> SwitchNames() const {
    std::vector<std::string> names;
    for (sim::Channel c : held_) {
      names.push_back((sim::IsCoulomb(c) ? "dq" : "s") + std::to_string(sim::JointOf(c) + 1));
    }
    return names;
  }

  Eigen::VectorXd Z0() const {
    Eigen::VectorXd z(n_);
    loop_.SetInitialState(z.data());
    return z;
  }
  Eigen::VectorXd Rhs(double t, const Eigen::VectorXd& z) const {
    Check(z);
    Eigen::VectorXd zdot(n_);
    if (!loop_.CalcRhs(t, z.data(), SegmentAt(t, z.data()), zdot.data())) {
      zdot.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    return zdot;
  }
  /// ∂f/∂z by central differences, h_i = ε^(1/3) max(1, |z_i|), the discrete state held at z's.
  Eigen::MatrixXd Jacobian(double t, const Eigen::VectorXd& z) const {
    Check(z);
    const sim::SegmentState seg = SegmentAt(t, z.data());
    Eigen::MatrixXd J(n_, n_);
    Eigen::VectorXd zp = z, zm = z, fp(n_), fm(n_);
    const double h0 = std::cbrt(std::numeric_limits<double>::epsilon());
    for (int i = 0; i < n_; ++i) {
      const double h = h0 * std::max(1.0, std::abs(z[i]));
      zp[i] = z[i] + h;
      zm[i] = z[i] - h;
      loop_.CalcRhs(t, zp.data(), seg, fp.data());
      loop_.CalcRhs(t, zm.data(), seg, fm.data());
      J.col(i) = (fp - fm) / (2.0 * h);
      zp[i] = zm[i] = z[i];
    }
    return J;
  }
  /// ∂f/∂τ_ext for a torque added to the plant's: [0; M(q)⁻¹; 0] (n_states × joints).
  Eigen::MatrixXd InputMatrix(double t, const Eigen::VectorXd& z) const {
    Check(z);
    const int n = num_joints();
    const sim::SegmentState seg = SegmentAt(t, z.data());
    const control::ControlInput in = loop_.MakeInput(t, z.data(), seg);
    const MatN M = p_->setup().scenario.arm->MassMatrix(in.q, in.masses);
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n_, n);
    B.block(n, 0, n, n) = Eigen::MatrixXd(M).inverse();
    return B;
  }
  Eigen::VectorXd SwitchValues(double t, const Eigen::VectorXd& z) const {
    Check(z);
    Eigen::VectorXd v(static_cast<Eigen::Index>(held_.size()));
    for (std::size_t i = 0; i < held_.size(); ++i) {
      v[static_cast<Eigen::Index>(i)] = loop_.SwitchValue(held_[i], t, z.data());
    }
    return v;
  }
  /// Where f jumps in t up to sim.T: the disturbance's samples and the mass profile's breaks.
  std::vector<double> Breakpoints() const {
    std::vector<double> b;
    const plant::Scenario& sc = p_->setup().scenario;
    const double T = p_->setup().sim.t_final;
    if (sc.disturbance.has_breakpoints()) {
      for (long k = 1; sc.disturbance.BreakTime(k) < T; ++k)
        b.push_back(sc.disturbance.BreakTime(k));
    }
    for (double t : sc.masses->breakpoints()) {
      if (t > 0.0 && t < T) b.push_back(t);
    }
    std::sort(b.begin(), b.end());
    b.erase(std::unique(b.begin(), b.end()), b.end());
    return b;
  }
  double t_final() const { return p_->setup().sim.t_final; }
  double dt_out() const { return p_->setup().sim.dt_out; }
  std::pair<double, double> Tolerances() const {
    return {p_->setup().sim.solver.rtol, p_->setup().sim.solver.atol};
  }
  py::dict Model(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
    const int n = num_joints();
    if (q.size() != n || qd.size() != n) {
      throw std::invalid_argument("q and qd must have " + std::to_string(n) + " values each");
    }
    const plant::Manipulator& arm = *p_->setup().scenario.arm;
    const plant::Masses m = p_->setup().scenario.masses->At(t);
    const VecN qv = q, qdv = qd;
    return py::dict(py::arg("M") = Eigen::MatrixXd(arm.MassMatrix(qv, m)),
                    py::arg("Cqd") = Eigen::VectorXd(arm.Coriolis(qv, qdv, m)),
                    py::arg("g") = Eigen::VectorXd(arm.Gravity(qv, m)));
  }

 private:
  void Check(const Eigen::VectorXd& z) const {
    if (z.size() != n_) {
      throw std::invalid_argument("z must have " + std::to_string(n_) + " values (q, qd, x), not " +
                                  std::to_string(z.size()));
    }
  }
  /// The discrete state at (t, z): the interval and the piece holding t, each held sign the
  /// sign of its switch value at z (+1 at exactly 0).
  sim::SegmentState SegmentAt(double t, const double* z) const {
    const plant::Scenario& sc = p_->setup().scenario;
    sim::SegmentState seg;
    if (sc.disturbance.has_breakpoints()) {
      seg.noise_k = static_cast<long>(std::floor(t * sc.disturbance.params().rate));
      while (seg.noise_k > 0 && sc.disturbance.BreakTime(seg.noise_k) > t) --seg.noise_k;
      while (sc.disturbance.BreakTime(seg.noise_k + 1) <= t) ++seg.noise_k;
      seg.noise_k = std::max(0L, seg.noise_k);
    }
    seg.mass_piece = sc.masses->PieceAt(t);
    for (sim::Channel c : held_) {
      seg.mode[static_cast<std::size_t>(c)] = loop_.SwitchValue(c, t, z) < 0.0 ? -1.0 : 1.0;
    }
    return seg;
  }

  std::unique_ptr<Prepared> p_;  // the scenario and controller the loop points into
  sim::ClosedLoop loop_;
  int n_;
  std::vector<sim::Channel> held_;
};

}  // namespace

void DefineLoop(py::module_& m) {
  py::class_<LoopFunctions>(m, "ClosedLoop")
      .def_property_readonly("num_states", &LoopFunctions::num_states)
      .def_property_readonly("num_joints", &LoopFunctions::num_joints)
      .def_property_readonly("state_names", &LoopFunctions::StateNames)
      .def_property_readonly("switch_names", &LoopFunctions::SwitchNames)
      .def_property_readonly("z0", &LoopFunctions::Z0)
      .def_property_readonly("t_final", &LoopFunctions::t_final)
      .def_property_readonly("dt_out", &LoopFunctions::dt_out)
      .def_property_readonly("tolerances", &LoopFunctions::Tolerances)
      .def_property_readonly("breakpoints", &LoopFunctions::Breakpoints)
      .def("rhs", &LoopFunctions::Rhs, py::arg("t"), py::arg("z"))
      .def("jacobian", &LoopFunctions::Jacobian, py::arg("t"), py::arg("z"))
      .def("input_matrix", &LoopFunctions::InputMatrix, py::arg("t"), py::arg("z"))
      .def("switch_values", &LoopFunctions::SwitchValues, py::arg("t"), py::arg("z"))
      .def("model", &LoopFunctions::Model, py::arg("t"), py::arg("q"), py::arg("qd"));
  m.def(
      "closed_loop",
      [](const std::string& controller, const std::vector<std::string>& files,
         const std::vector<std::string>& sets) {
        return LoopFunctions(Prepare(controller, files, sets));
      },
      py::arg("controller"), py::arg("files"), py::arg("sets"));
}

}  // namespace smclab::python
