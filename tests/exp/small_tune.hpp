#pragma once
// A tuning small enough for a test: a 4-candidate GA of 2 generations, a 4-evaluation
// refinement and one held-out seed on 2 threads (tests/exp/, tests/control/).
#include <filesystem>
#include <string>

#include "smclab/exp/tune.hpp"

namespace smclab::testing {

inline exp::TuneRequest SmallTuneRequest(const std::string& controller,
                                         const std::filesystem::path& out) {
  exp::TuneRequest r;
  r.controller = controller;
  r.set = {"sim.T=0.3"};
  r.population = 4;
  r.generations = 2;
  r.seed = 5;
  r.refine = tune::RefineMethod::kSbplx;
  r.refine_evals = 4;
  r.holdout_seeds = 1;
  r.threads = 2;
  r.out = out.string();
  return r;
}

}  // namespace smclab::testing
