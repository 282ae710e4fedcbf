#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "smclab/core/names.hpp"
#include "smclab/tune/ga.hpp"

namespace smclab::tune {

/// Bounded derivative-free local methods of NLopt used to refine the GA's best.
enum class RefineMethod { kNone, kBobyqa, kSbplx, kNelderMead, kCobyla };

inline constexpr core::NameTable<RefineMethod, 5> kRefineMethodNames{
    {{RefineMethod::kBobyqa, "bobyqa"},
     {RefineMethod::kSbplx, "sbplx"},
     {RefineMethod::kNelderMead, "neldermead"},
     {RefineMethod::kCobyla, "cobyla"},
     {RefineMethod::kNone, "none"}}};

/// "bobyqa|sbplx|neldermead|cobyla|none"; throws core::ConfigError("--refine", name, ...).
RefineMethod ParseRefineMethod(const std::string& name);
const char* ToString(RefineMethod method);

struct RefineResult {
  std::vector<double> x;  ///< Best point seen (unit space); the start if nothing was better.
  double cost{0};         ///< Its cost: never above the start's.
  long evaluations{0};
  bool improved{false};
  std::string status;  ///< NLopt's outcome, e.g. "NLOPT_MAXEVAL_REACHED".
};

/// Minimises `objective` over [0, 1]^d from x0 (whose cost is cost0) with at most max_evals
/// evaluations; the initial step is 0.05 per coordinate. Keeps the best point seen, so it never
/// returns worse than its start. *stop ends it early (NLopt's force-stop).
RefineResult Refine(const Objective& objective, const std::vector<double>& x0, double cost0,
                    RefineMethod method, int max_evals, const std::atomic<bool>* stop = nullptr);

}  // namespace smclab::tune
