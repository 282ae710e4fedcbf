#pragma once

#include <array>
#include <utility>

namespace smclab::sim {

/// Counters of one run, summed over every integrator and re-initialisation. Free of SUNDIALS, so
/// that what reads a run's cost (exp/, cli/, bench/) does not include the solver's headers.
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

/// Every field by the name outputs give it (metrics.json's "solver"), in their order: the one
/// list that the sum, the JSON and the printed summary go through.
inline constexpr std::array<std::pair<const char*, long SolverStats::*>, 15> kSolverCounters{{
    {"steps", &SolverStats::steps},
    {"rhs_evals", &SolverStats::rhs_evals},
    {"jac_rhs_evals", &SolverStats::jac_rhs_evals},
    {"jac_evals", &SolverStats::jac_evals},
    {"lin_setups", &SolverStats::lin_setups},
    {"err_test_fails", &SolverStats::err_test_fails},
    {"nonlin_iters", &SolverStats::nonlin_iters},
    {"nonlin_conv_fails", &SolverStats::nonlin_conv_fails},
    {"root_evals", &SolverStats::root_evals},
    {"restarts", &SolverStats::restarts},
    {"events", &SolverStats::events},
    {"events_robust", &SolverStats::events_robust},
    {"events_coulomb", &SolverStats::events_coulomb},
    {"method_switches", &SolverStats::method_switches},
    {"stiffness_rhs_evals", &SolverStats::stiffness_rhs_evals},
}};
inline constexpr std::array<std::pair<const char*, double SolverStats::*>, 5> kSolverTimes{{
    {"t_explicit", &SolverStats::t_explicit},
    {"t_stiff", &SolverStats::t_stiff},
    {"t_sliding1", &SolverStats::t_sliding1},
    {"t_sliding2", &SolverStats::t_sliding2},
    {"t_sliding_both", &SolverStats::t_sliding_both},
}};

inline SolverStats& SolverStats::operator+=(const SolverStats& o) {
  for (const auto& [name, field] : kSolverCounters) this->*field += o.*field;
  for (const auto& [name, field] : kSolverTimes) this->*field += o.*field;
  return *this;
}

}  // namespace smclab::sim
