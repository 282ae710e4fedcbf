#pragma once
// smclab.problem: a tuning problem for any optimiser (python/problem.cpp, docs/python.md
// "Bring your own optimiser"): the pygmo problem protocol over exp::TuningProblem.

#include <pybind11/pybind11.h>

namespace smclab::python {

/// Defines smclab._core.Problem and smclab._core.problem(request_json).
void DefineProblem(pybind11::module_& m);

}  // namespace smclab::python
