#include "cvode_handles.hpp"

#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <Eigen/LU>
#include <cstdlib>
#include <stdexcept>

namespace smclab::sim {

namespace {

/// A direct SUNLinearSolver on CVODE's dense matrix, factored with Eigen's partial-pivoting LU
/// (solver.linear = eigen-lu, the default). Same mathematics as SUNLinSol_Dense (LU with row
/// pivoting) in Eigen's blocked kernels. It was chosen when SUNDIALS was Debian's unoptimised
/// build, whose denseGETRF/GETRS were half of a run's instructions; against the optimised
/// build (.ci/build-sundials) SUNDIALS' own solver is now the cheaper one, 0.73–0.91× the run
/// (BM_NewtonSolve, docs/speed.md), and stays an option until the committed results are
/// regenerated with it. A zero pivot is reported as SUNLS_LUFACT_FAIL, a recoverable failure,
/// as the dense solver does.
struct EigenLuContent {
  Eigen::Index n;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  sunindextype last_flag{0};
};

EigenLuContent* Content(SUNLinearSolver s) { return static_cast<EigenLuContent*>(s->content); }

SUNLinearSolver NewEigenLuSolver(sunindextype n, SUNContext ctx) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (s == nullptr) return nullptr;
  s->content = new EigenLuContent{n, Eigen::PartialPivLU<Eigen::MatrixXd>(n)};
  s->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  s->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  s->ops->initialize = [](SUNLinearSolver) { return static_cast<int>(SUNLS_SUCCESS); };
  s->ops->setup = [](SUNLinearSolver ls, SUNMatrix A) {
    EigenLuContent* c = Content(ls);
    const sunindextype n = SUNDenseMatrix_Rows(A);
    // Factored from CVODE's column-major matrix as it is (PartialPivLU copies it once).
    c->lu.compute(Eigen::Map<const Eigen::MatrixXd>(SUNDenseMatrix_Data(A), n, n));
    const Eigen::MatrixXd& f = c->lu.matrixLU();
    for (sunindextype i = 0; i < n; ++i) {
      if (f(i, i) == 0.0) {
        c->last_flag = i + 1;
        return static_cast<int>(SUNLS_LUFACT_FAIL);
      }
    }
    c->last_flag = 0;
    return static_cast<int>(SUNLS_SUCCESS);
  };
  s->ops->solve = [](SUNLinearSolver ls, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    EigenLuContent* c = Content(ls);
    const Eigen::Index n = c->n;
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(x), n) =
        c->lu.solve(Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(b), n));
    return static_cast<int>(SUNLS_SUCCESS);
  };
  s->ops->lastflag = [](SUNLinearSolver ls) { return Content(ls)->last_flag; };
  s->ops->free = [](SUNLinearSolver ls) {
    if (ls == nullptr) return static_cast<int>(SUNLS_SUCCESS);
    delete Content(ls);
    ls->content = nullptr;
    SUNLinSolFreeEmpty(ls);
    return static_cast<int>(SUNLS_SUCCESS);
  };
  return s;
}

}  // namespace

std::string CvodeFlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string out = name ? name : "unknown";
  std::free(name);
  return out;
}

void CheckCvodeFlag(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string(call) + " failed: " + CvodeFlagName(flag));
}

SunContext::SunContext() {
  if (SUNContext_Create(nullptr, &ctx_) != 0 || ctx_ == nullptr) {
    throw std::runtime_error("SUNContext_Create failed");
  }
}
SunContext::~SunContext() { SUNContext_Free(&ctx_); }

SerialVector::SerialVector(sunindextype n, SUNContext ctx) : v_(N_VNew_Serial(n, ctx)) {
  if (v_ == nullptr) throw std::runtime_error("N_VNew_Serial failed");
}
SerialVector::~SerialVector() { N_VDestroy(v_); }

void CvodeSolver::ErrHandler(int code, const char* module, const char* function, char* msg,
                             void* self) {
  auto* solver = static_cast<CvodeSolver*>(self);
  solver->last_error_ = std::string(module ? module : "CVODE") + "/" + (function ? function : "?") +
                        " (" + CvodeFlagName(code) + "): " + (msg ? msg : "");
}

CvodeSolver::CvodeSolver(SUNContext ctx, const SolverOptions& o, CVRhsFn rhs, void* user_data,
                         double t0, N_Vector y0, int num_roots, CVRootFn roots)
    : num_roots_(num_roots), bdf_(o.method == SolverOptions::Method::kBdf) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  mem_ = CVodeCreate(bdf_ ? CV_BDF : CV_ADAMS, ctx);
  if (mem_ == nullptr) throw std::runtime_error("CVodeCreate failed");
  try {
    CheckCvodeFlag(CVodeSetErrHandlerFn(mem_, &CvodeSolver::ErrHandler, this),
                   "CVodeSetErrHandlerFn");
    CheckCvodeFlag(CVodeInit(mem_, rhs, t0, y0), "CVodeInit");
    CheckCvodeFlag(CVodeSetUserData(mem_, user_data), "CVodeSetUserData");
    CheckCvodeFlag(CVodeSStolerances(mem_, o.rtol, o.atol), "CVodeSStolerances");
    CheckCvodeFlag(CVodeSetMaxNumSteps(mem_, o.max_steps), "CVodeSetMaxNumSteps");
    if (o.max_step > 0.0) CheckCvodeFlag(CVodeSetMaxStep(mem_, o.max_step), "CVodeSetMaxStep");
    if (o.max_order > 0) CheckCvodeFlag(CVodeSetMaxOrd(mem_, o.max_order), "CVodeSetMaxOrd");
    const sunindextype n = N_VGetLength(y0);
    if (bdf_) {
      A_ = SUNDenseMatrix(n, n, ctx);
      if (A_ == nullptr) throw std::runtime_error("SUNDenseMatrix failed");
      LS_ = o.linear == SolverOptions::LinearSolver::kDense ? SUNLinSol_Dense(y0, A_, ctx)
                                                            : NewEigenLuSolver(n, ctx);
      if (LS_ == nullptr) throw std::runtime_error("SUNLinSolNewEmpty failed");
      CheckCvodeFlag(CVodeSetLinearSolver(mem_, LS_, A_), "CVodeSetLinearSolver");
      // No Jacobian function: CVODE's difference-quotient approximation.
    } else {
      NLS_ = SUNNonlinSol_FixedPoint(y0, 0, ctx);
      if (NLS_ == nullptr) throw std::runtime_error("SUNNonlinSol_FixedPoint failed");
      CheckCvodeFlag(CVodeSetNonlinearSolver(mem_, NLS_), "CVodeSetNonlinearSolver");
    }
    if (num_roots > 0) {
      CheckCvodeFlag(CVodeRootInit(mem_, num_roots, roots), "CVodeRootInit");
      CheckCvodeFlag(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
    }
  } catch (...) {
    Release();
    throw;
  }
}

CvodeSolver::~CvodeSolver() { Release(); }

void CvodeSolver::Release() {
  if (mem_ != nullptr) CVodeFree(&mem_);
  if (LS_ != nullptr) SUNLinSolFree(LS_);
  if (A_ != nullptr) SUNMatDestroy(A_);
  if (NLS_ != nullptr) SUNNonlinSolFree(NLS_);
  mem_ = nullptr;
  LS_ = nullptr;
  A_ = nullptr;
  NLS_ = nullptr;
}

int CvodeSolver::Advance(double tout, N_Vector y, double* t_reached) {
  return CVode(mem_, tout, y, t_reached, CV_NORMAL);
}

void CvodeSolver::SetStopTime(double t_stop) {
  CheckCvodeFlag(CVodeSetStopTime(mem_, t_stop), "CVodeSetStopTime");
}

void CvodeSolver::SetRootDirection(int* dirs) {
  CheckCvodeFlag(CVodeSetRootDirection(mem_, dirs), "CVodeSetRootDirection");
}

void CvodeSolver::GetRootInfo(int* found) const {
  CheckCvodeFlag(CVodeGetRootInfo(mem_, found), "CVodeGetRootInfo");
}

void CvodeSolver::Collect(SolverStats* total) const {
  SolverStats s;
  CVodeGetNumSteps(mem_, &s.steps);
  CVodeGetNumRhsEvals(mem_, &s.rhs_evals);
  CVodeGetNumErrTestFails(mem_, &s.err_test_fails);
  CVodeGetNumNonlinSolvIters(mem_, &s.nonlin_iters);
  CVodeGetNumNonlinSolvConvFails(mem_, &s.nonlin_conv_fails);
  CVodeGetNumLinSolvSetups(mem_, &s.lin_setups);
  if (num_roots_ > 0) CVodeGetNumGEvals(mem_, &s.root_evals);
  if (bdf_) {
    CVodeGetNumJacEvals(mem_, &s.jac_evals);
    CVodeGetNumLinRhsEvals(mem_, &s.jac_rhs_evals);
  }
  *total += s;
}

void CvodeSolver::ReInit(double t0, N_Vector y0, SolverStats* total) {
  Collect(total);
  CheckCvodeFlag(CVodeReInit(mem_, t0, y0), "CVodeReInit");
  total->restarts += 1;
}

}  // namespace smclab::sim
