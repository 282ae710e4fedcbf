// smclab.robot(path): an n-joint arm's model as Python sees it — M(q), C(q, q̇)q̇, g(q) and the
// forward dynamics as NumPy arrays, computed by the same recursions the simulator uses.
#include "robot.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>

#include "smclab/core/error.hpp"
#include "smclab/exp/robot.hpp"
#include "smclab/plant/cartesian_reference.hpp"
#include "smclab/plant/robot_model.hpp"

namespace py = pybind11;

namespace smclab::python {

namespace {

/// A NumPy vector as a joint vector of the model's size, or ValueError naming the argument.
VecN Joints(const plant::RobotModel& m, const Eigen::VectorXd& v, const char* name) {
  if (v.size() != m.num_joints()) {
    throw py::value_error(std::string(name) + ": " + std::to_string(v.size()) +
                          " values, the model has " + std::to_string(m.num_joints()) + " joints");
  }
  return v;
}

/// A body named by its 0-based index or by its joint's name, or ValueError naming `frame`.
int BodyIndex(const plant::RobotModel& m, const py::object& frame) {
  const auto& bodies = m.description().bodies;
  if (py::isinstance<py::str>(frame)) {
    const std::string name = frame.cast<std::string>();
    for (std::size_t i = 0; i < bodies.size(); ++i)
      if (bodies[i].name == name) return static_cast<int>(i);
    throw py::value_error("frame: '" + name + "' is not one of the arm's joints");
  }
  if (py::isinstance<py::int_>(frame) && !py::isinstance<py::bool_>(frame)) {
    const long i = frame.cast<long>();
    if (i >= 0 && i < m.num_joints()) return static_cast<int>(i);
    throw py::value_error("frame: " + std::to_string(i) + " is not a body index 0 to " +
                          std::to_string(m.num_joints() - 1));
  }
  throw py::value_error("frame: must be None (the tool), a body index or a joint name");
}

/// The model's dynamics: M, C, g, friction, forward and inverse dynamics.
void DefineDynamics(py::class_<plant::RobotModel>& cls) {
  using plant::RobotModel;
  cls.def_property_readonly("num_joints", &RobotModel::num_joints)
      .def_property_readonly("name", [](const RobotModel& r) { return r.description().name; })
      .def_property_readonly("joint_names",
                             [](const RobotModel& r) {
                               std::vector<std::string> out;
                               for (const auto& b : r.description().bodies) out.push_back(b.name);
                               return out;
                             })
      .def(
          "mass_matrix",
          [](const RobotModel& r, const Eigen::VectorXd& q) {
            return Eigen::MatrixXd(r.MassMatrix(Joints(r, q, "q")));
          },
          py::arg("q"), "M(q), the rotors' G^2 Jm included [kg m^2]")
      .def(
          "coriolis",
          [](const RobotModel& r, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
            return Eigen::VectorXd(r.Coriolis(Joints(r, q, "q"), Joints(r, qd, "qd")));
          },
          py::arg("q"), py::arg("qd"), "the vector C(q, qd) qd [N m]")
      .def(
          "gravity",
          [](const RobotModel& r, const Eigen::VectorXd& q) {
            return Eigen::VectorXd(r.Gravity(Joints(r, q, "q")));
          },
          py::arg("q"), "g(q): the torque that holds the arm still [N m]")
      .def(
          "friction",
          [](const RobotModel& r, const Eigen::VectorXd& qd) {
            return Eigen::VectorXd(r.Friction(Joints(r, qd, "qd")));
          },
          py::arg("qd"), "F(qd): viscous and Coulomb friction at the joints [N m]")
      .def(
          "forward_dynamics",
          [](const RobotModel& r, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
             const Eigen::VectorXd& tau) {
            return Eigen::VectorXd(
                r.ForwardDynamics(Joints(r, q, "q"), Joints(r, qd, "qd"), Joints(r, tau, "tau")));
          },
          py::arg("q"), py::arg("qd"), py::arg("tau"),
          "qdd = M^-1 (tau - C qd - g - F(qd)) [rad/s^2]")
      .def(
          "coriolis_matrix",
          [](const RobotModel& r, const Eigen::VectorXd& q_in, const Eigen::VectorXd& qd_in) {
            // C q̇ is exactly quadratic in q̇ with the Christoffel symbols Γ_ijk (symmetric in
            // j, k) as its coefficients, so polarisation gives the Christoffel C exactly:
            // C_ij = Σ_k Γ_ijk q̇_k = ½ [c(q̇ + e_j) − c(q̇) − c(e_j)]_i — the C with Ṁ − 2C skew.
            const VecN q = Joints(r, q_in, "q"), qd = Joints(r, qd_in, "qd");
            const int n = r.num_joints();
            const VecN c0 = r.Coriolis(q, qd);
            Eigen::MatrixXd C(n, n);
            for (int j = 0; j < n; ++j) {
              VecN e = VecN::Zero(n);
              e[j] = 1.0;
              C.col(j) = Eigen::VectorXd(0.5 * (r.Coriolis(q, qd + e) - c0 - r.Coriolis(q, e)));
            }
            return C;
          },
          py::arg("q"), py::arg("qd"),
          "C(q, qd), the Christoffel form (C qd = coriolis(q, qd); dM/dt - 2C skew) [N m s]")
      .def(
          "inverse_dynamics",
          [](const RobotModel& r, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
             const Eigen::VectorXd& qdd) {
            return Eigen::VectorXd(
                r.InverseDynamics(Joints(r, q, "q"), Joints(r, qd, "qd"), Joints(r, qdd, "qdd")));
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"),
          "tau = M(q) qdd + C(q, qd) qd + g(q), friction excluded (RNEA) [N m]");
}

/// The model's kinematics: poses, Jacobians, manipulability, inverse kinematics.
void DefineKinematics(py::class_<plant::RobotModel>& cls) {
  using plant::RobotModel;
  cls.def(
         "fkine",
         [](const RobotModel& r, const Eigen::VectorXd& q, py::object frame) {
           const VecN qq = Joints(r, q, "q");
           if (frame.is_none()) return Eigen::Matrix4d(r.ToolPose(qq).matrix());
           return Eigen::Matrix4d(r.LinkPose(qq, BodyIndex(r, frame)).matrix());
         },
         py::arg("q"), py::arg("frame") = py::none(),
         "the 4x4 pose in the base frame of the tool frame (frame=None) or of a body, by its "
         "0-based index or its joint's name [m]")
      .def(
          "jacobian",
          [](const RobotModel& r, const Eigen::VectorXd& q, const std::string& axes) {
            if (axes != "base" && axes != "tool") {
              throw py::value_error("axes: '" + axes + "' is not one of base, tool");
            }
            return Eigen::MatrixXd(r.Jacobian(Joints(r, q, "q"), axes == "tool"
                                                                     ? RobotModel::Axes::kTool
                                                                     : RobotModel::Axes::kBase));
          },
          py::arg("q"), py::arg("axes") = "base",
          "the tool frame's 6 x n geometric Jacobian [v; w] in the base's or the tool's axes")
      .def(
          "jacobian_dot_qd",
          [](const RobotModel& r, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
            return Eigen::VectorXd(r.JacobianDotTimesQd(Joints(r, q, "q"), Joints(r, qd, "qd")));
          },
          py::arg("q"), py::arg("qd"),
          "dJ/dt qd in the base's axes (the tool's twist rate at qdd = 0)")
      .def(
          "manipulability",
          [](const RobotModel& r, const Eigen::VectorXd& q) {
            return r.Manipulability(Joints(r, q, "q"));
          },
          py::arg("q"), "Yoshikawa's sqrt(det(J J^T)), 0 at a singular pose")
      .def(
          "ik",
          [](const RobotModel& r, const Eigen::Matrix4d& T, const Eigen::VectorXd& q0,
             bool orientation) {
            VecN lo(r.num_joints()), hi(r.num_joints());
            for (int i = 0; i < r.num_joints(); ++i) {
              lo[i] = r.description().bodies[static_cast<std::size_t>(i)].q_min;
              hi[i] = r.description().bodies[static_cast<std::size_t>(i)].q_max;
            }
            Eigen::Isometry3d target;
            target.matrix() = T;
            const plant::IkSolution s =
                plant::InverseKinematics(r, target, Joints(r, q0, "q0"), lo, hi, orientation);
            return py::make_tuple(Eigen::VectorXd(s.q), s.residual);
          },
          py::arg("T"), py::arg("q0"), py::arg("orientation") = true,
          "joint angles whose fkine is T (4x4, world frame; its position only without "
          "orientation), by Levenberg-Marquardt from q0 within the joint limits: (q, residual)");
}
}  // namespace

void DefineRobot(py::module_& m) {
  using plant::RobotModel;
  py::class_<RobotModel> cls(m, "Robot", "An n-joint arm's rigid-body model (smclab.robot(path)).");
  DefineDynamics(cls);
  DefineKinematics(cls);
  m.def(
      "robot",
      [](const std::string& path, const std::vector<std::string>& sets) {
        try {
          return RobotModel(exp::ModelDescription(path, sets));
        } catch (const core::FieldError& e) {  // the keyword here is "sets"
          throw py::value_error("sets: '" + e.value() + "' " + e.allowed());
        }
      },
      py::arg("path"), py::arg("sets") = std::vector<std::string>{});
}

}  // namespace smclab::python
