// CVODE behind the Integrator interface: a thin adapter over CvodeSolver.
#include <cstring>
#include <limits>

#include "cvode_handles.hpp"
#include "integrator_factories.hpp"
#include "smclab/sim/integrator.hpp"

namespace smclab::sim {

namespace {

class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(const SolverOptions& o, OdeSystem* system, int n, int num_roots, double t0,
                  const double* z0)
      : system_(system), n_(n), y_(n, ctx_) {
    std::memcpy(y_.data(), z0, sizeof(double) * static_cast<std::size_t>(n));
    solver_ = std::make_unique<CvodeSolver>(ctx_, o, &CvodeIntegrator::Rhs, this, t0, y_.get(),
                                            num_roots, &CvodeIntegrator::Roots);
  }

  AdvanceResult Advance(double tout, double* z, double* t) override {
    const int flag = solver_->Advance(tout, y_.get(), t);
    std::memcpy(z, y_.data(), sizeof(double) * static_cast<std::size_t>(n_));
    if (flag < 0) {
      failure_.flag = flag;
      failure_.head = "CVODE " + CvodeFlagName(flag);
      failure_.detail = solver_->last_error();
      return AdvanceResult::kFailure;
    }
    if (flag == CV_ROOT_RETURN) return AdvanceResult::kRoot;
    // CVODE says CV_SUCCESS, not CV_TSTOP_RETURN, when tout is the stop time.
    if (flag == CV_TSTOP_RETURN || *t >= t_stop_ - TimeTolerance(t_stop_)) {
      return AdvanceResult::kReachedStop;
    }
    return AdvanceResult::kReachedOutput;
  }
  void SetStopTime(double t_stop) override {
    t_stop_ = t_stop;
    solver_->SetStopTime(t_stop);
  }
  void SetRootDirection(const int* dirs) override {
    solver_->SetRootDirection(const_cast<int*>(dirs));  // CVODE copies them
  }
  void GetRootInfo(int* found) const override { solver_->GetRootInfo(found); }
  void ReInit(double t0, const double* z0, SolverStats* total) override {
    std::memcpy(y_.data(), z0, sizeof(double) * static_cast<std::size_t>(n_));
    solver_->ReInit(t0, y_.get(), total);
  }
  void Collect(SolverStats* total) const override { solver_->Collect(total); }
  const IntegratorFailure& failure() const override { return failure_; }
  long StepsSinceInit() const override {
    long n = 0;
    CVodeGetNumSteps(solver_->mem(), &n);
    return n;
  }

 private:
  static int Rhs(double t, N_Vector y, N_Vector ydot, void* self) {
    // A non-finite derivative is a recoverable failure: CVODE retries with a smaller step and
    // reports CV_REPTD_RHSERR if it keeps happening.
    return static_cast<CvodeIntegrator*>(self)->system_->Rhs(t, N_VGetArrayPointer(y),
                                                             N_VGetArrayPointer(ydot))
               ? 0
               : 1;
  }
  static int Roots(double t, N_Vector y, double* g, void* self) {
    static_cast<CvodeIntegrator*>(self)->system_->Roots(t, N_VGetArrayPointer(y), g);
    return 0;
  }

  OdeSystem* system_;
  int n_;
  SunContext ctx_;
  SerialVector y_;
  std::unique_ptr<CvodeSolver> solver_;
  IntegratorFailure failure_;
  double t_stop_{std::numeric_limits<double>::infinity()};
};

}  // namespace

std::unique_ptr<Integrator> MakeCvodeIntegrator(const SolverOptions& options, OdeSystem* system,
                                                int num_states, int num_roots, double t0,
                                                const double* z0) {
  return std::make_unique<CvodeIntegrator>(options, system, num_states, num_roots, t0, z0);
}

std::unique_ptr<Integrator> MakeIntegrator(const SolverOptions& options, OdeSystem* system,
                                           int num_states, int num_roots, double t0,
                                           const double* z0) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  if (options.is_cvode()) {
    return std::make_unique<CvodeIntegrator>(options, system, num_states, num_roots, t0, z0);
  }
  if (options.method == SolverOptions::Method::kErk) {
    return MakeErkIntegrator(options, system, num_states, num_roots, t0, z0);
  }
  if (options.method == SolverOptions::Method::kAuto) {
    return MakeAutoIntegrator(options, system, num_states, num_roots, t0, z0);
  }
  return MakeOdeintIntegrator(options, system, num_states, num_roots, t0, z0);
}

}  // namespace smclab::sim
