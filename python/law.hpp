#pragma once
// Control laws written in Python (docs/laws.md, "From Python"): a Python callable or class
// registered in the library's law registry (smclab/control/law.hpp) as any C++ law is, so that
// simulate, simulate_many, tune and bench run it through the same integrator, events and
// metrics. Each call into Python takes the GIL.

#include <pybind11/pybind11.h>

#include <memory>

#include "smclab/plant/reference.hpp"

namespace smclab::python {

/// _core.register_law and the Reference class a law receives.
void DefineLaws(pybind11::module_& m);

/// A reference trajectory from a Python callable `(q, qd, qdd) = ref(t)` for an arm of `joints`
/// joints (each an array of that size); a callable that raises makes the run fail and its call
/// re-raise (RethrowLawError), as a law's does.
std::shared_ptr<const plant::Reference> MakePythonReference(pybind11::object fn, int joints);

/// Rethrows (and forgets) the first exception a Python law raised since the last call, in any
/// run: a law that raises makes its run fail (the torque is NaN from then on), and the entry
/// point that ran it re-raises the law's own exception on the caller's thread.
void RethrowLawError();

}  // namespace smclab::python
