#pragma once

#include <cmath>
#include <memory>
#include <string>

#include "smclab/sim/options.hpp"
#include "smclab/sim/solver_stats.hpp"

namespace smclab::sim {

/// Two instants closer than this (relative to max(1, |t|)) are the same instant: grid points,
/// breakpoints and sample times computed by different formulas meet within a few ulps.
inline double TimeTolerance(double t) { return 1e-10 * (std::abs(t) > 1.0 ? std::abs(t) : 1.0); }

/// The smooth piece of the hybrid closed loop that an integrator sees between two events or
/// breakpoints: ż = f(t, z) and the root functions g(t, z). Implemented by the simulation driver,
/// which holds the discrete state (SegmentState) fixed while an integrator runs.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  /// ż; false when ż is not finite.
  virtual bool Rhs(double t, const double* z, double* zdot) = 0;
  /// g(t, z), num_roots() values.
  virtual void Roots(double t, const double* z, double* g) = 0;
};

/// How a call to Integrator::Advance ended.
enum class AdvanceResult { kReachedOutput, kReachedStop, kRoot, kFailure };

/// Why an integrator gave up: a short head ("CVODE CV_TOO_MUCH_WORK", "dopri5: step budget") and
/// the solver's own detail text.
struct IntegratorFailure {
  int flag{0};
  std::string head;
  std::string detail;
};

/// One integration method behind the interface the hybrid driver (Simulate) uses, modelled on
/// CVODE's: CV_NORMAL output with a stop time that is never stepped across, directional root
/// finding on g with the root returned just past the crossing, and re-initialisation at events.
/// An integrator may step past the output time (not past the stop time) and interpolate.
class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Advances towards tout <= stop time; *t is where it stopped, z the state there.
  virtual AdvanceResult Advance(double tout, double* z, double* t) = 0;
  virtual void SetStopTime(double t_stop) = 0;
  /// Per root function: −1 reports only decreasing crossings, +1 only increasing, 0 both.
  virtual void SetRootDirection(const int* dirs) = 0;
  /// After AdvanceResult::kRoot: found[i] != 0 for each root function that crossed.
  virtual void GetRootInfo(int* found) const = 0;
  /// Restarts the method at (t0, z0) (after an event or a jump); adds the counters so far.
  virtual void ReInit(double t0, const double* z0, SolverStats* total) = 0;
  /// Adds the counters since the last (re)initialisation into *total.
  virtual void Collect(SolverStats* total) const = 0;
  /// After AdvanceResult::kFailure.
  virtual const IntegratorFailure& failure() const = 0;
  /// Internal steps since the last (re)initialisation.
  virtual long StepsSinceInit() const { return 0; }
};

/// The integrator options.method names, started at (t0, z0). Throws std::invalid_argument for
/// invalid options.
std::unique_ptr<Integrator> MakeIntegrator(const SolverOptions& options, OdeSystem* system,
                                           int num_states, int num_roots, double t0,
                                           const double* z0);

}  // namespace smclab::sim
