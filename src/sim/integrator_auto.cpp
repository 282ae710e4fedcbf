// solver.method = auto: ARKODE's explicit Dormand-Prince 5(4) while its steps are limited by
// accuracy, CVODE BDF while they are limited by stability, decided during the run (the idea of
// LSODA, Petzold 1983, and of DifferentialEquations.jl's AutoTsit5(Rosenbrock23())), with the
// hybrid driver's events and stop times unchanged.
//
// Stiffness test. Every kCheckSteps internal steps (and at a restart that falls due) the spectral
// radius ρ of ∂f/∂z at the current point is estimated by a few power iterations on difference
// quotients, J v ≈ (f(t, z + δv) − f(t, z))/δ, in the tolerance-weighted norm (the perturbation is
// one tolerance unit). The explicit step h is stability-limited when h·ρ approaches the edge of
// Dormand-Prince's stability region (≈ 3.3 on the negative real axis): at h·ρ > kStiffHRho the
// explicit method is losing to a stiff one. Back from BDF when BDF's own (accuracy-limited) steps
// would be stable for the explicit method with margin, h_BDF·ρ < kNonStiffHRho. Consecutive
// votes are needed either way (three to BDF, two back), so a single estimate cannot make the run
// ping-pong.
//
// A switch happens at an output time (the state there is the method's interpolant, within its
// tolerance) or at a restart (exact state). The estimates' RHS evaluations are counted in
// rhs_evals and, separately, in stiffness_rhs_evals; switches and simulated time per method are in
// the solver statistics.
#include <algorithm>
#include <cmath>
#include <vector>

#include "cvode_handles.hpp"
#include "integrator_factories.hpp"
#include "smclab/sim/integrator.hpp"

namespace smclab::sim {

namespace {

/// Internal steps between two stiffness estimates: explicit steps are cheap (the estimate costs
/// kPowerIterations + 1 RHS evaluations, 2 % of 40 explicit steps), BDF's are not.
constexpr long kCheckStepsExplicit = 40;
constexpr long kCheckStepsStiff = 20;
constexpr int kPowerIterations = 5;    ///< Difference-quotient Jacobian-vector products each.
constexpr double kStiffHRho = 1.6;     ///< Explicit mean h·ρ above this votes for BDF.
constexpr double kNonStiffHRho = 1.0;  ///< BDF's mean h·ρ below this votes for explicit.
constexpr long kMinStiffSteps = 20;    ///< BDF steps before its step size is judged.
constexpr int kVotesToStiff = 3;       ///< Consecutive votes needed to switch to BDF,
constexpr int kVotesToExplicit = 2;    ///< ... and back.

class AutoIntegrator final : public Integrator {
 public:
  AutoIntegrator(const SolverOptions& o, OdeSystem* system, int n, int num_roots, double t0,
                 const double* z0)
      : options_(o),
        system_(system),
        n_(n),
        num_roots_(num_roots),
        f0_(static_cast<std::size_t>(n)),
        f1_(f0_.size()),
        v_(f0_.size()),
        w_(f0_.size()),
        dirs_(static_cast<std::size_t>(num_roots), 0),
        t_last_(t0),
        t_check_(t0) {
    options_.method = SolverOptions::Method::kBdf;  // what the stiff side is built with
    erk_ = MakeErkIntegrator(o, system, n, num_roots, t0, z0);
    active_ = erk_.get();
  }

  AdvanceResult Advance(double tout, double* z, double* t) override {
    const AdvanceResult res = active_->Advance(tout, z, t);
    (stiff_ ? acc_.t_stiff : acc_.t_explicit) += *t - t_last_;
    t_last_ = *t;
    CountSteps();
    if (res == AdvanceResult::kReachedOutput && steps_since_check_ >= CheckSteps()) {
      Decide(*t, z);
    }
    return res;
  }
  void SetStopTime(double t_stop) override {
    t_stop_ = t_stop;
    has_stop_ = true;
    active_->SetStopTime(t_stop);
  }
  void SetRootDirection(const int* dirs) override {
    std::copy(dirs, dirs + num_roots_, dirs_.begin());
    has_dirs_ = true;
    active_->SetRootDirection(dirs);
  }
  void GetRootInfo(int* found) const override { active_->GetRootInfo(found); }
  void ReInit(double t0, const double* z0, SolverStats* total) override {
    CountSteps();
    seen_ = 0;
    if (steps_since_check_ >= CheckSteps() && Decide(t0, z0)) {
      total->restarts += 1;  // the switch restarted the other method at this breakpoint
    } else {
      active_->ReInit(t0, z0, total);
    }
    *total += acc_;
    acc_ = SolverStats();
  }
  void Collect(SolverStats* total) const override {
    *total += acc_;
    active_->Collect(total);
  }
  const IntegratorFailure& failure() const override { return active_->failure(); }
  long StepsSinceInit() const override { return active_->StepsSinceInit(); }

 private:
  long CheckSteps() const { return stiff_ ? kCheckStepsStiff : kCheckStepsExplicit; }
  void CountSteps() {
    const long s = active_->StepsSinceInit();
    steps_since_check_ += s - seen_;
    if (stiff_) stiff_steps_ += s - seen_;
    seen_ = s;
  }

  /// Estimates ρ at (t, z), votes, and switches when the votes say so. True when it switched.
  bool Decide(double t, const double* z) {
    // The mean step over the window, not the next step: a step cut short by a stop time is
    // followed by a controller-grown one, and neither says what the method can sustain.
    const double h_mean = (t - t_check_) / static_cast<double>(std::max(1L, steps_since_check_));
    steps_since_check_ = 0;
    t_check_ = t;
    const double rho = SpectralRadius(t, z);
    if (!(rho >= 0.0)) return false;  // the estimate failed (non-finite f): keep the method
    bool vote = false;
    if (!stiff_) {
      vote = h_mean * rho > kStiffHRho;
    } else if (stiff_steps_ >= kMinStiffSteps) {
      vote = h_mean * rho < kNonStiffHRho;
    }
    votes_ = vote ? votes_ + 1 : 0;
    if (votes_ < (stiff_ ? kVotesToExplicit : kVotesToStiff)) return false;
    SwitchTo(!stiff_, t, z);
    return true;
  }

  void SwitchTo(bool stiff, double t, const double* z) {
    active_->Collect(&acc_);
    Integrator* next = nullptr;
    if (stiff && !bdf_) {
      bdf_ = MakeCvodeIntegrator(options_, system_, n_, num_roots_, t, z);
      next = bdf_.get();
    } else {
      next = stiff ? bdf_.get() : erk_.get();
      SolverStats stale;  // counted when this method was last switched away from
      next->ReInit(t, z, &stale);
    }
    if (has_stop_) next->SetStopTime(t_stop_);
    if (has_dirs_) next->SetRootDirection(dirs_.data());
    active_ = next;
    stiff_ = stiff;
    votes_ = 0;
    seen_ = 0;
    stiff_steps_ = 0;
    acc_.method_switches += 1;
  }

  /// ρ(∂f/∂z) at (t, z) by power iteration in the weighted norm; −1 when f is not finite.
  double SpectralRadius(double t, const double* z) {
    const std::size_t n = f0_.size();
    auto wnorm = [&](const std::vector<double>& x) {
      double acc = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double wi = x[i] / (options_.rtol * std::abs(z[i]) + options_.atol);
        acc += wi * wi;
      }
      return std::sqrt(acc / static_cast<double>(n));
    };
    Count(1);
    if (!system_->Rhs(t, z, f0_.data())) return -1.0;
    v_ = f0_;
    double nv = wnorm(v_);
    if (!(nv > 0.0) || !std::isfinite(nv)) {  // at rest: start from one tolerance unit each
      for (std::size_t i = 0; i < n; ++i) v_[i] = options_.rtol * std::abs(z[i]) + options_.atol;
      nv = 1.0;
    }
    double prev = 0.0, rho = 0.0;
    for (int k = 0; k < kPowerIterations; ++k) {
      for (std::size_t i = 0; i < n; ++i) w_[i] = z[i] + v_[i] / nv;  // ‖δv‖ = one unit
      Count(1);
      if (!system_->Rhs(t, w_.data(), f1_.data())) return -1.0;
      for (std::size_t i = 0; i < n; ++i) v_[i] = (f1_[i] - f0_[i]) * nv;  // ≈ J v, ‖v‖ = nv
      const double nu = wnorm(v_);
      if (!std::isfinite(nu)) return -1.0;
      const double ratio = nu / nv;
      // A complex pair makes single ratios oscillate; the mean of two converges to |λ|.
      rho = k == 0 ? ratio : std::sqrt(ratio * prev);
      prev = ratio;
      if (!(nu > 0.0)) return 0.0;
      nv = nu;
    }
    return rho;
  }
  void Count(long evals) {
    acc_.rhs_evals += evals;
    acc_.stiffness_rhs_evals += evals;
  }

  SolverOptions options_;
  OdeSystem* system_;
  int n_;
  int num_roots_;
  std::unique_ptr<Integrator> erk_;
  std::unique_ptr<Integrator> bdf_;
  Integrator* active_{nullptr};
  bool stiff_{false};
  std::vector<double> f0_, f1_, v_, w_;
  std::vector<int> dirs_;
  bool has_dirs_{false};
  bool has_stop_{false};
  double t_stop_{0.0};
  double t_last_;
  long seen_{0};
  long steps_since_check_{0};
  long stiff_steps_{0};
  double t_check_;  ///< Start of the current stiffness window.
  int votes_{0};
  SolverStats acc_;  ///< Counters not yet handed to the caller (estimates, switched-away method).
};

}  // namespace

std::unique_ptr<Integrator> MakeAutoIntegrator(const SolverOptions& options, OdeSystem* system,
                                               int num_states, int num_roots, double t0,
                                               const double* z0) {
  return std::make_unique<AutoIntegrator>(options, system, num_states, num_roots, t0, z0);
}

}  // namespace smclab::sim
