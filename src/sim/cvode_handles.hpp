#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include <string>

#include "smclab/sim/options.hpp"
#include "smclab/sim/solver_stats.hpp"

namespace smclab::sim {

/// Throws std::runtime_error("<call> failed: <CVODE flag name>") when flag < 0. For setup calls;
/// the outcome of CVode() itself is data (IntegrationSummary), never an exception.
void CheckCvodeFlag(int flag, const char* call);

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
