#pragma once

#include <atomic>
#include <string>

#include "smclab/core/config.hpp"
#include "smclab/core/names.hpp"
#include "smclab/core/progress.hpp"

namespace smclab::sim {

/// The smallest relative tolerance smclab takes: below it no method can meet the tolerance in
/// double precision (unit roundoff 2.2e-16; CVODE ends with CV_TOO_MUCH_ACC).
inline constexpr double kMinRtol = 1e-14;

/// Which option an IsValid refused, in parts: SimOptionsFromConfig echoes the key's text as
/// typed instead of `value` (the parsed number as it prints).
struct OptionViolation {
  std::string key, value, allowed;
};

/// Integrator settings. The production integrator is CVODE (SUNDIALS 6): BDF solved with Newton
/// and a dense direct linear solver with a difference-quotient Jacobian, or Adams with fixed-point
/// iteration (non-stiff). The Boost.Odeint peers run the same hybrid loop (same right-hand side,
/// stop times and event location) so that solvers can be compared side by side (bench/):
/// controlled Dormand-Prince 5(4) with dense output, Rosenbrock 4(3) (stiff, difference-quotient
/// Jacobian) with dense output, and classical RK4 at the fixed step `fixed_step`.
struct SolverOptions {
  /// kAuto: ARKODE's explicit Dormand-Prince 5(4) while its steps are limited by accuracy, CVODE
  /// BDF while they are limited by stability, switching within a run (src/sim/integrator_auto.cpp).
  /// kErk: ARKODE ERKStep, Dormand-Prince 5(4), alone.
  enum class Method { kBdf, kAdams, kDopri5, kRosenbrock4, kRk4, kErk, kAuto };
  Method method{Method::kAuto};
  double rtol{1e-6};        ///< Relative tolerance, in [kMinRtol, 1).
  double atol{1e-8};        ///< Absolute tolerance, every state.
  double max_step{0.0};     ///< Largest step [s]; 0 = no limit.
  long max_steps{5000};     ///< Largest number of steps between two outputs (CVODE's mxstep).
  int max_order{0};         ///< 0 = CVODE's default (5 for BDF, 12 for Adams); CVODE only.
  double fixed_step{1e-4};  ///< Step of Method::kRk4 [s]; shortened to land on stop times.
  /// Butcher table of kErk and of kAuto's explicit side (ARKODE ERKStep): Dormand–Prince 5(4)
  /// (7 stages, 6 RHS per step) or Bogacki–Shampine 3(2) (4 stages, 3 per step: cheaper where
  /// segments are as short as the step, e.g. a 1 kHz sampled-data loop). ARKODE's Verner 6(5)
  /// was tried and left out: on the paper run it took more steps than Dormand–Prince for a
  /// larger error (3.7e-5 rad against 1.2e-6 at rtol 1e-6).
  enum class ErkTable { kDormandPrince, kBogackiShampine };
  ErkTable erk_table{ErkTable::kDormandPrince};
  /// The direct solver of BDF's Newton systems (CVODE; auto's stiff side), on CVODE's dense
  /// matrix of the difference-quotient Jacobian: kEigenLu (Eigen's PartialPivLU, blocked: the
  /// default, whose bits the committed results are) or kDense (SUNDIALS' own SUNLinSol_Dense,
  /// unblocked, in place: 0.73–0.91× the run's time, docs/speed.md, "The Newton solve"). Both
  /// are Gaussian elimination with partial pivoting; they differ in the order of the sums, so in
  /// the last bits.
  enum class LinearSolver { kEigenLu, kDense };
  LinearSolver linear{LinearSolver::kEigenLu};
  bool is_cvode() const { return method == Method::kBdf || method == Method::kAdams; }
  /// False with the reason (field, value, allowed) when a value is out of range; `violation`,
  /// when given, receives the same in parts (the key, the value as it prints, what is allowed).
  bool IsValid(std::string* why, OptionViolation* violation = nullptr) const;
};

/// How an exact robust sign meets ideal sliding, and the guards (docs/design.md §3). kFilippov (the
/// default): where both sides' fields point into s_i = 0 the solution slides on it with the
/// equivalent control, events only at entry and exit. kHysteresis: a relay with a band δ and an
/// optional dwell, which chatters at a rate the band sets (a stated model of a relay). The event
/// budget applies to both.
struct SwitchGuard {
  enum class Mode { kFilippov, kHysteresis };
  Mode mode{Mode::kFilippov};
  double hysteresis{1e-3};  ///< kHysteresis: +1 flips when s falls below −δ [rad/s].
  double dwell{0.0};        ///< kHysteresis: minimum time between two flips of one switch [s].
  long max_events{200000};  ///< Run fails ("Zeno or chattering budget") past this many events.
  /// kFilippov: the run fails ("zeno") when more than zeno_events events fall within
  /// zeno_window seconds of simulated time, an accumulation of switchings that no
  /// continuous-time solution resolves (0 = off). The defaults sit ~3× above the densest
  /// committed Filippov run (docs/design.md §3).
  long zeno_events{1000};
  double zeno_window{1e-2};  ///< [s]
};

struct SimOptions {
  enum class Mode { kContinuous, kSampled };
  double t_final{20.0};  ///< T [s]; the paper's 20 s.
  double dt_out{1e-3};   ///< Output grid spacing [s]; metrics use this grid only.
  Mode mode{Mode::kContinuous};
  double Ts{1e-3};     ///< Controller sample time for Mode::kSampled [s].
  double blowup{1e6};  ///< A state entry beyond ±blowup ends the run as failed.
  /// Limits before work (docs/reliability.md): output rows sim.T / sim.dt_out (each holds 19
  /// doubles, 152 B, in memory: the default is about 3 GB) and scheduled restarts — controller
  /// samples sim.T / sim.Ts and disturbance samples sim.T · noise.rate, each a solver restart.
  double max_rows{2e7};
  double max_restarts{2e7};
  SolverOptions solver;
  SwitchGuard guard;
  /// False for a score-only run (tuning): nothing is recorded but the tracking sums on the same
  /// grid (SimulationResult::tracking), so the controller is not evaluated again at the grid
  /// points and no trajectory is stored. Not a configuration key.
  bool record_trajectory{true};
  /// Called with stage "time" (done = t, total = T) about every 1 % of T; empty = never. Not a
  /// configuration key.
  core::ProgressCallback progress;
  /// Set (by a signal handler) to end the run at the next output point with status
  /// `interrupted`, the trajectory so far kept; null = never. Not a configuration key.
  const std::atomic<bool>* stop{nullptr};
  bool IsValid(std::string* why, OptionViolation* violation = nullptr) const;
};

void RegisterSimParams(core::ParamRegistry* registry);
/// Throws ConfigError naming the key.
SimOptions SimOptionsFromConfig(const core::Config& config);

/// The configuration's names (solver.method, solver.erk_table, switch.mode, sim.mode), in the
/// order the "must be one of" messages list them.
inline constexpr core::NameTable<SolverOptions::Method, 7> kMethodNames{
    {{SolverOptions::Method::kAuto, "auto"},
     {SolverOptions::Method::kBdf, "bdf"},
     {SolverOptions::Method::kAdams, "adams"},
     {SolverOptions::Method::kErk, "erk"},
     {SolverOptions::Method::kDopri5, "dopri5"},
     {SolverOptions::Method::kRosenbrock4, "rosenbrock4"},
     {SolverOptions::Method::kRk4, "rk4"}}};
inline constexpr core::NameTable<SolverOptions::ErkTable, 2> kErkTableNames{
    {{SolverOptions::ErkTable::kDormandPrince, "dormand-prince"},
     {SolverOptions::ErkTable::kBogackiShampine, "bogacki-shampine"}}};
inline constexpr core::NameTable<SolverOptions::LinearSolver, 2> kLinearSolverNames{
    {{SolverOptions::LinearSolver::kEigenLu, "eigen-lu"},
     {SolverOptions::LinearSolver::kDense, "dense"}}};
inline constexpr core::NameTable<SwitchGuard::Mode, 2> kSwitchModeNames{
    {{SwitchGuard::Mode::kFilippov, "filippov"}, {SwitchGuard::Mode::kHysteresis, "hysteresis"}}};
inline constexpr core::NameTable<SimOptions::Mode, 2> kSimModeNames{
    {{SimOptions::Mode::kContinuous, "continuous"}, {SimOptions::Mode::kSampled, "sampled"}}};

inline const char* ToString(SolverOptions::Method m) { return core::NameOf(kMethodNames, m); }
inline const char* ToString(SolverOptions::ErkTable t) { return core::NameOf(kErkTableNames, t); }
inline const char* ToString(SolverOptions::LinearSolver l) {
  return core::NameOf(kLinearSolverNames, l);
}
inline const char* ToString(SimOptions::Mode m) { return core::NameOf(kSimModeNames, m); }
inline const char* ToString(SwitchGuard::Mode m) { return core::NameOf(kSwitchModeNames, m); }

}  // namespace smclab::sim
