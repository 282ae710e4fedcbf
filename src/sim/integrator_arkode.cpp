// SUNDIALS ARKODE's explicit Runge-Kutta stepper (ERKStep) behind the Integrator interface:
// Dormand-Prince 5(4) with ARKODE's own root finding (the same algorithm as CVODE's), stop times
// and Hermite dense output. A restart (ERKStepReset) keeps the step-size controller's step: a
// one-step method needs no history, so a breakpoint costs one step, not BDF's climb from order 1.
#include <arkode/arkode_erkstep.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "cvode_handles.hpp"
#include "integrator_factories.hpp"
#include "smclab/sim/integrator.hpp"

namespace smclab::sim {

namespace {

std::string ArkFlagName(int flag) {
  char* name = ERKStepGetReturnFlagName(flag);
  std::string out = name ? name : "unknown";
  std::free(name);
  return out;
}

void CheckArk(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string(call) + " failed: " + ArkFlagName(flag));
}

class ErkIntegrator final : public Integrator {
 public:
  ErkIntegrator(const SolverOptions& o, OdeSystem* system, int n, int num_roots, double t0,
                const double* z0)
      : system_(system), n_(n), num_roots_(num_roots), y_(n, ctx_) {
    std::memcpy(y_.data(), z0, sizeof(double) * static_cast<std::size_t>(n));
    mem_ = ERKStepCreate(&ErkIntegrator::Rhs, t0, y_.get(), ctx_);
    if (mem_ == nullptr) throw std::runtime_error("ERKStepCreate failed");
    try {
      CheckArk(ERKStepSetErrHandlerFn(mem_, &ErkIntegrator::ErrHandler, this),
               "ERKStepSetErrHandlerFn");
      CheckArk(ERKStepSetUserData(mem_, this), "ERKStepSetUserData");
      const ARKODE_ERKTableID table = o.erk_table == SolverOptions::ErkTable::kBogackiShampine
                                          ? ARKODE_BOGACKI_SHAMPINE_4_2_3
                                          : ARKODE_DORMAND_PRINCE_7_4_5;
      CheckArk(ERKStepSetTableNum(mem_, table), "ERKStepSetTableNum");
      CheckArk(ERKStepSStolerances(mem_, o.rtol, o.atol), "ERKStepSStolerances");
      // Cubic Hermite dense output (y and f at both ends of a step): ARKODE's default degree 5
      // costs two more RHS evaluations in every step that holds a grid point (15 instead of 6.5
      // per step on the paper run) for no accuracy that the grid can see: at rtol 1e-6 the
      // error is 1.2e-6 rad with degree 3 and 2.1e-6 with 5 (docs/speed.md).
      CheckArk(ERKStepSetInterpolantDegree(mem_, 3), "ERKStepSetInterpolantDegree");
      CheckArk(ERKStepSetMaxNumSteps(mem_, o.max_steps), "ERKStepSetMaxNumSteps");
      if (o.max_step > 0.0) CheckArk(ERKStepSetMaxStep(mem_, o.max_step), "ERKStepSetMaxStep");
      if (num_roots > 0) {
        CheckArk(ERKStepRootInit(mem_, num_roots, &ErkIntegrator::Roots), "ERKStepRootInit");
        CheckArk(ERKStepSetNoInactiveRootWarn(mem_), "ERKStepSetNoInactiveRootWarn");
      }
    } catch (...) {
      ERKStepFree(&mem_);
      throw;
    }
  }
  ~ErkIntegrator() override { ERKStepFree(&mem_); }
  ErkIntegrator(const ErkIntegrator&) = delete;
  ErkIntegrator& operator=(const ErkIntegrator&) = delete;

  AdvanceResult Advance(double tout, double* z, double* t) override {
    const int flag = ERKStepEvolve(mem_, tout, y_.get(), t, ARK_NORMAL);
    std::memcpy(z, y_.data(), sizeof(double) * static_cast<std::size_t>(n_));
    if (flag < 0) {
      failure_.flag = flag;
      failure_.head = "ARKODE " + ArkFlagName(flag);
      failure_.detail = last_error_;
      return AdvanceResult::kFailure;
    }
    if (flag == ARK_ROOT_RETURN) return AdvanceResult::kRoot;
    if (flag == ARK_TSTOP_RETURN || *t >= t_stop_ - TimeTolerance(t_stop_)) {
      return AdvanceResult::kReachedStop;
    }
    return AdvanceResult::kReachedOutput;
  }
  void SetStopTime(double t_stop) override {
    t_stop_ = t_stop;
    CheckArk(ERKStepSetStopTime(mem_, t_stop), "ERKStepSetStopTime");
  }
  void SetRootDirection(const int* dirs) override {
    CheckArk(ERKStepSetRootDirection(mem_, const_cast<int*>(dirs)), "ERKStepSetRootDirection");
  }
  void GetRootInfo(int* found) const override {
    CheckArk(ERKStepGetRootInfo(mem_, found), "ERKStepGetRootInfo");
  }
  void ReInit(double t0, const double* z0, SolverStats* total) override {
    Collect(total);
    total->restarts += 1;
    base_ = Counters();
    // Start the new segment at the step the controller would have taken next (a one-step
    // method carries no other history); ARKODE clips it to the stop time.
    double h = 0.0;
    ERKStepGetCurrentStep(mem_, &h);
    if (h > 0.0 && std::isfinite(h)) CheckArk(ERKStepSetInitStep(mem_, h), "ERKStepSetInitStep");
    std::memcpy(y_.data(), z0, sizeof(double) * static_cast<std::size_t>(n_));
    CheckArk(ERKStepReset(mem_, t0, y_.get()), "ERKStepReset");
  }
  void Collect(SolverStats* total) const override {
    // ERKStepReset keeps ARKODE's counters; report the differences since the last restart.
    const Counts now = Counters();
    total->steps += now.steps - base_.steps;
    total->rhs_evals += now.rhs - base_.rhs;
    total->err_test_fails += now.etf - base_.etf;
    total->root_evals += now.g - base_.g;
  }
  long StepsSinceInit() const override { return Counters().steps - base_.steps; }
  const IntegratorFailure& failure() const override { return failure_; }

 private:
  struct Counts {
    long steps{0}, rhs{0}, etf{0}, g{0};
  };
  Counts Counters() const {
    Counts c;
    ERKStepGetNumSteps(mem_, &c.steps);
    ERKStepGetNumRhsEvals(mem_, &c.rhs);
    ERKStepGetNumErrTestFails(mem_, &c.etf);
    if (num_roots_ > 0) ERKStepGetNumGEvals(mem_, &c.g);
    return c;
  }
  static int Rhs(double t, N_Vector y, N_Vector ydot, void* self) {
    // Not finite: recoverable, ARKODE retries with a smaller step.
    return static_cast<ErkIntegrator*>(self)->system_->Rhs(t, N_VGetArrayPointer(y),
                                                           N_VGetArrayPointer(ydot))
               ? 0
               : 1;
  }
  static int Roots(double t, N_Vector y, double* g, void* self) {
    static_cast<ErkIntegrator*>(self)->system_->Roots(t, N_VGetArrayPointer(y), g);
    return 0;
  }
  static void ErrHandler(int code, const char* module, const char* function, char* msg,
                         void* self) {
    static_cast<ErkIntegrator*>(self)->last_error_ = std::string(module ? module : "ARKODE") + "/" +
                                                     (function ? function : "?") + " (" +
                                                     ArkFlagName(code) + "): " + (msg ? msg : "");
  }

  OdeSystem* system_;
  int n_;
  int num_roots_;
  SunContext ctx_;
  SerialVector y_;
  void* mem_{nullptr};
  Counts base_;
  IntegratorFailure failure_;
  std::string last_error_;
  double t_stop_{std::numeric_limits<double>::infinity()};
};

}  // namespace

std::unique_ptr<Integrator> MakeErkIntegrator(const SolverOptions& options, OdeSystem* system,
                                              int num_states, int num_roots, double t0,
                                              const double* z0) {
  return std::make_unique<ErkIntegrator>(options, system, num_states, num_roots, t0, z0);
}

}  // namespace smclab::sim
