#pragma once
// smclab.closed_loop: the closed loop as functions (python/loop.cpp, docs/python.md "The loop
// as a function"), for scipy's solve_ivp, python-control or a user's own integrator.

#include <pybind11/pybind11.h>

namespace smclab::python {

/// Defines smclab._core.ClosedLoop and smclab._core.closed_loop(controller, files, sets).
void DefineLoop(pybind11::module_& m);

}  // namespace smclab::python
