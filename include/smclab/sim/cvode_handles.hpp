#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include <string>

#include "smclab/sim/options.hpp"

namespace smclab::sim {

/// Throws std::runtime_error("<call> failed: <CVODE flag name>") when flag < 0. For setup calls;
/// the outcome of CVode() itself is data (IntegrationSummary), never an exception.
void CheckCvodeFlag(int flag, const char* call);

/// Counters of one CVODE run, summed over every re-initialisation.
struct SolverStats {
  long steps{0};                ///< Internal steps.
  long rhs_evals{0};            ///< RHS evaluations by the integrator.
  long jac_rhs_evals{0};        ///< RHS evaluations for difference-quotient Jacobians.
  long jac_evals{0};            ///< Jacobian evaluations.
  long lin_setups{0};           ///< Linear-solver setups (LU factorisations).
  long err_test_fails{0};       ///< Local error test failures.
  long nonlin_iters{0};         ///< Nonlinear (Newton / fixed-point) iterations.
  long nonlin_conv_fails{0};    ///< Nonlinear convergence failures.
  long root_evals{0};           ///< Root-function evaluations.
  long restarts{0};             ///< Re-initialisations (at events, breakpoints and samples).
  long events{0};               ///< Located sign flips (all switches).
  long events_robust{0};        ///< ... of sgn(s) in the robust term.
  long events_coulomb{0};       ///< ... of sgn(q̇) in Coulomb friction.
  long method_switches{0};      ///< solver.method=auto: switches between explicit and BDF.
  long stiffness_rhs_evals{0};  ///< ... RHS evaluations of its stiffness estimates (in rhs_evals).
  double t_explicit{0.0};       ///< ... simulated time integrated by the explicit method [s].
  double t_stiff{0.0};          ///< ... simulated time integrated by BDF [s].
  double t_sliding1{0.0};       ///< switch.mode=filippov: time sliding on s_1 = 0 [s].
  double t_sliding2{0.0};       ///< ... on s_2 = 0 [s].
  double t_sliding_both{0.0};   ///< ... on both at once [s].
  SolverStats& operator+=(const SolverStats& o);
};

/// SUNContext, owned.
class SunContext {
 public:
  SunContext();
  ~SunContext();
  SunContext(const SunContext&) = delete;
  SunContext& operator=(const SunContext&) = delete;
  operator SUNContext() const { return ctx_; }

 private:
  SUNContext ctx_{nullptr};
};

/// Serial N_Vector, owned.
class SerialVector {
 public:
  SerialVector(sunindextype n, SUNContext ctx);
  ~SerialVector();
  SerialVector(const SerialVector&) = delete;
  SerialVector& operator=(const SerialVector&) = delete;
  N_Vector get() const { return v_; }
  double* data() const { return N_VGetArrayPointer(v_); }

 private:
  N_Vector v_{nullptr};
};

/// CVODE memory with its matrix, linear and nonlinear solvers, owned. The last error message
/// CVODE reports is captured (not printed) and available through last_error().
class CvodeSolver {
 public:
  CvodeSolver(SUNContext ctx, const SolverOptions& options, CVRhsFn rhs, void* user_data, double t0,
              N_Vector y0, int num_roots, CVRootFn roots);
  ~CvodeSolver();
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;

  /// CVode(tout, CV_NORMAL); returns CVODE's flag.
  int Advance(double tout, N_Vector y, double* t_reached);
  void SetStopTime(double t_stop);
  void SetRootDirection(int* dirs);
  void GetRootInfo(int* found) const;
  /// Adds the counters since the last (re)initialisation into *total, then re-initialises.
  void ReInit(double t0, N_Vector y0, SolverStats* total);
  /// Adds the counters since the last (re)initialisation into *total.
  void Collect(SolverStats* total) const;

  const std::string& last_error() const { return last_error_; }
  void* mem() const { return mem_; }

 private:
  void Release();
  static void ErrHandler(int code, const char* module, const char* function, char* msg, void* self);
  void* mem_{nullptr};
  SUNMatrix A_{nullptr};
  SUNLinearSolver LS_{nullptr};
  SUNNonlinearSolver NLS_{nullptr};
  int num_roots_{0};
  bool bdf_{true};
  std::string last_error_;
};

/// CVODE's name of a return flag ("CV_TOO_MUCH_WORK").
std::string CvodeFlagName(int flag);

}  // namespace smclab::sim
