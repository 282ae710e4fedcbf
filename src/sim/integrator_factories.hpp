#pragma once

// The integrators behind MakeIntegrator (include/smclab/sim/integrator.hpp), one per source
// file; private to the sim module. Each is started at (t0, z0) with validated options.
#include <memory>

#include "smclab/sim/integrator.hpp"

namespace smclab::sim {

/// CVODE BDF or Adams (integrator_cvode.cpp).
std::unique_ptr<Integrator> MakeCvodeIntegrator(const SolverOptions& options, OdeSystem* system,
                                                int num_states, int num_roots, double t0,
                                                const double* z0);
/// ARKODE ERKStep (integrator_arkode.cpp).
std::unique_ptr<Integrator> MakeErkIntegrator(const SolverOptions& options, OdeSystem* system,
                                              int num_states, int num_roots, double t0,
                                              const double* z0);
/// solver.method = auto (integrator_auto.cpp).
std::unique_ptr<Integrator> MakeAutoIntegrator(const SolverOptions& options, OdeSystem* system,
                                               int num_states, int num_roots, double t0,
                                               const double* z0);
/// The Boost.Odeint peers (integrator_odeint.cpp).
std::unique_ptr<Integrator> MakeOdeintIntegrator(const SolverOptions& options, OdeSystem* system,
                                                 int num_states, int num_roots, double t0,
                                                 const double* z0);

}  // namespace smclab::sim
