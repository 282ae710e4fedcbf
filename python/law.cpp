// A Python law behind control::Controller (law.hpp): every call converts q, q̇, the reference
// and the states to NumPy arrays (copies), calls the law with the GIL held and reads τ (and ẋ)
// back, checking their sizes. A law that raises stores its exception here and returns NaN from
// then on, so the integrator fails the run at its next step (never an exception thrown through
// SUNDIALS' C frames); RethrowLawError re-raises it on the caller's thread.
#include "law.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <tuple>

#include "smclab/control/law.hpp"
#include "smclab/core/format.hpp"

namespace py = pybind11;

namespace smclab::python {
namespace {

std::mutex g_error_mu;
std::exception_ptr g_error;  // the first a Python law raised (guarded by g_error_mu)
bool g_failed = false;

void StoreError(std::exception_ptr e) {
  std::lock_guard<std::mutex> lock(g_error_mu);
  if (!g_error) g_error = std::move(e);
  g_failed = true;
}

bool Failed() {
  std::lock_guard<std::mutex> lock(g_error_mu);
  return g_failed;
}

/// The GIL for a call into a law, the thread's Python thread state kept between calls:
/// pybind11 deletes a thread state it created once its last gil_scoped_acquire ends, and
/// creating it again for every right-hand side cost more than the law's call. The state is
/// deleted when the thread ends.
class Gil {
 public:
  Gil() {
    struct Keeper {
      bool kept{false};
      ~Keeper() {
        if (!kept || !Py_IsInitialized()) return;
        py::gil_scoped_acquire last;
        last.dec_ref();  // the reference kept below; `last` deletes the state as it ends
      }
    };
    thread_local Keeper keeper;
    if (!keeper.kept) {
      acquire_.inc_ref();
      keeper.kept = true;
    }
  }

 private:
  py::gil_scoped_acquire acquire_;
};

/// What a law receives as `ref`: the desired q, q̇, q̈ at t.
struct Reference {
  py::array_t<double> q, qd, qdd;
};

py::array_t<double> Array(const double* p, Eigen::Index n) {
  return py::array_t<double>(static_cast<py::ssize_t>(n), p);
}

VecN ToVec(const py::handle& obj, int n, const char* what, const std::string& law) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 1 || a.size() != n) {
    throw py::value_error("law '" + law + "': " + what + " must be a sequence of " +
                          std::to_string(n) + " numbers, got " + std::string(py::repr(obj)));
  }
  VecN v(n);
  for (int i = 0; i < n; ++i) v[i] = a.at(i);
  return v;
}

class PythonLaw final : public control::Controller {
 public:
  PythonLaw(const std::string& name, py::object law, int joints, int states)
      : Controller(name, joints, states, core::SwitchKind::kNone),
        law_(std::move(law)),
        has_surface_(py::hasattr(law_, "surface")),
        has_initial_(py::hasattr(law_, "initial_states")) {}
  ~PythonLaw() override {
    Gil gil;
    law_ = py::object();
  }

 private:
  void DoCalc(const control::ControlInput& in, std::span<const double> x, std::span<double> xdot,
              control::ControlOutput* out) const override {
    const int n = num_joints();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out->tau = VecN::Constant(n, nan);
    out->s = Surface(in);
    if (Failed()) {
      std::fill(xdot.begin(), xdot.end(), nan);
      return;
    }
    Gil gil;
    try {
      const py::object ref = Ref(in);
      if (num_states() == 0) {
        out->tau = ToVec(law_(in.t, Array(in.q.data(), n), Array(in.qdot.data(), n), ref), n,
                         "the torque", name());
        return;
      }
      const py::object r = law_(in.t, Array(in.q.data(), n), Array(in.qdot.data(), n), ref,
                                Array(x.data(), static_cast<Eigen::Index>(x.size())));
      const auto pair = py::reinterpret_borrow<py::object>(r);
      if (!py::isinstance<py::tuple>(pair) || py::len(pair) != 2) {
        throw py::value_error("law '" + name() + "': with states, return (tau, xdot), got " +
                              std::string(py::repr(pair)));
      }
      out->tau = ToVec(pair[py::int_(0)], n, "the torque", name());
      const VecN xd = ToVec(pair[py::int_(1)], num_states(), "xdot", name());
      for (int i = 0; i < num_states(); ++i) xdot[static_cast<std::size_t>(i)] = xd[i];
    } catch (...) {
      StoreError(std::current_exception());
      out->tau = VecN::Constant(n, nan);
      std::fill(xdot.begin(), xdot.end(), nan);
    }
  }
  VecN DoCalcSurface(const control::ControlInput& in) const override { return Surface(in); }
  void DoSetInitialStates(std::span<double> x) const override {
    std::fill(x.begin(), x.end(), 0.0);
    if (!has_initial_) return;
    Gil gil;
    const VecN x0 = ToVec(law_.attr("initial_states")(), num_states(), "initial_states()", name());
    for (int i = 0; i < num_states(); ++i) x[static_cast<std::size_t>(i)] = x0[i];
  }

  /// The law's surface(t, q, qd, ref) when it has one, else s = ė + e (Λ = 1/s): what the
  /// metrics' switching rate and the s columns show.
  VecN Surface(const control::ControlInput& in) const {
    const VecN e = in.ref.q - in.q;
    const VecN s = (in.ref.qd - in.qdot) + e;
    if (!has_surface_ || Failed()) return s;
    Gil gil;
    try {
      const int n = num_joints();
      return ToVec(
          law_.attr("surface")(in.t, Array(in.q.data(), n), Array(in.qdot.data(), n), Ref(in)), n,
          "surface()", name());
    } catch (...) {
      StoreError(std::current_exception());
      return VecN::Constant(num_joints(), std::numeric_limits<double>::quiet_NaN());
    }
  }
  py::object Ref(const control::ControlInput& in) const {
    const int n = num_joints();
    return py::cast(Reference{Array(in.ref.q.data(), n), Array(in.ref.qd.data(), n),
                              Array(in.ref.qdd.data(), n)});
  }

  py::object law_;
  bool has_surface_;
  bool has_initial_;
};

/// A reference from Python: (q, qd, qdd) = fn(t).
class PythonReference final : public plant::Reference {
 public:
  PythonReference(py::object fn, int joints) : fn_(std::move(fn)), n_(joints) {}
  ~PythonReference() override {
    Gil gil;
    fn_ = py::object();
  }
  plant::RefSample Eval(double t) const override {
    plant::RefSample r;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.q = r.qd = r.qdd = VecN::Constant(n_, nan);
    if (Failed()) return r;
    Gil gil;
    try {
      const py::object out = fn_(t);
      if (!py::isinstance<py::tuple>(out) || py::len(out) != 3) {
        throw py::value_error("reference: return (q, qd, qdd) at t, got " +
                              std::string(py::repr(out)));
      }
      r.q = ToVec(out[py::int_(0)], n_, "q", "reference");
      r.qd = ToVec(out[py::int_(1)], n_, "qd", "reference");
      r.qdd = ToVec(out[py::int_(2)], n_, "qdd", "reference");
    } catch (...) {
      StoreError(std::current_exception());
      r.q = r.qd = r.qdd = VecN::Constant(n_, nan);
    }
    return r;
  }
  std::string name() const override { return "python"; }

 private:
  py::object fn_;
  int n_;
};

/// One parameter as Python describes it: (name, default, unit, help, per_joint, gene lo, gene
/// hi, log); the gene bounds None when the parameter is not tuned.
using ParamTuple = std::tuple<std::string, double, std::string, std::string, bool,
                              std::optional<double>, std::optional<double>, bool>;

void Register(const std::string& kind, const std::string& summary, py::object factory,
              const std::vector<ParamTuple>& params, const std::string& preset_description) {
  control::LawDefinition law;
  law.kind = kind;
  law.summary = summary;
  for (const auto& [name, def, unit, help, per_joint, lo, hi, log] : params) {
    control::LawParam p;
    p.name = name;
    p.default_value = core::FormatNumber("%.17g", def);
    p.unit = unit.empty() ? "-" : unit;
    p.help = help.empty() ? "parameter of the Python law " + kind : help;
    p.per_joint = per_joint;
    if (lo && hi) p.gene = control::GeneBounds{*lo, *hi, log};
    law.params.push_back(p);
  }
  law.presets = {{kind, preset_description, {}}};
  // The factory is called with the GIL held (from whichever thread builds the controller) as
  // factory(joints, **values); the law it returns is kept by the controller.
  auto shared = std::make_shared<py::object>(std::move(factory));
  law.make = [shared, params](const std::string& name, const control::LawValues& values,
                              const plant::Scenario& scenario) {
    Gil gil;
    const int n = scenario.num_joints();
    py::dict kwargs;
    for (const auto& p : params) {
      const std::string& pname = std::get<0>(p);
      const VecN& v = values.Get(pname);
      if (std::get<4>(p)) {
        kwargs[py::str(pname)] = Array(v.data(), v.size());
      } else {
        kwargs[py::str(pname)] = v[0];
      }
    }
    py::object obj = (*shared)(n, **kwargs);
    int states = 0;
    if (py::hasattr(obj, "num_states")) states = obj.attr("num_states").cast<int>();
    if (states < 0 || states > 100000) {
      throw std::invalid_argument("law '" + name + "': num_states must be in [0, 100000], not " +
                                  std::to_string(states));
    }
    return std::unique_ptr<control::Controller>(
        std::make_unique<PythonLaw>(name, std::move(obj), n, states));
  };
  control::RegisterLaw(std::move(law));
}

}  // namespace

std::shared_ptr<const plant::Reference> MakePythonReference(py::object fn, int joints) {
  if (!PyCallable_Check(fn.ptr())) throw py::type_error("reference: a callable ref(t) is needed");
  return std::make_shared<PythonReference>(std::move(fn), joints);
}

void RethrowLawError() {
  std::exception_ptr e;
  {
    std::lock_guard<std::mutex> lock(g_error_mu);
    e = g_error;
    g_error = nullptr;
    g_failed = false;
  }
  if (e) std::rethrow_exception(e);
}

void DefineLaws(py::module_& m) {
  py::class_<Reference>(m, "Reference", "the desired q, qd, qdd at t, as NumPy arrays")
      .def_readonly("q", &Reference::q)
      .def_readonly("qd", &Reference::qd)
      .def_readonly("qdd", &Reference::qdd)
      .def("__repr__", [](const Reference& r) {
        return "Reference(q=" + std::string(py::repr(r.q)) + ", qd=" + std::string(py::repr(r.qd)) +
               ", qdd=" + std::string(py::repr(r.qdd)) + ")";
      });
  m.def("register_law", &Register, py::arg("kind"), py::arg("summary"), py::arg("factory"),
        py::arg("params"), py::arg("preset_description"));
  m.def("clear_law_error", [] {
    try {
      RethrowLawError();
    } catch (...) {
    }
  });
}

}  // namespace smclab::python
