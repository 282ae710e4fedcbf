#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "smclab/core/progress.hpp"
#include "smclab/exp/tuning.hpp"
#include "smclab/tune/nsga2.hpp"

namespace smclab::exp {

/// How to run one multi-objective tuning (`smclab tune --algorithm nsga2`).
struct ParetoRunOptions {
  tune::Nsga2Options nsga2;
  std::string out;  ///< The knee point's gains INI; <stem>.pareto.csv, <stem>.pareto/ beside it.
  bool plots{true};
  bool resume{false};  ///< Continue from <stem>.checkpoint.json (written after every generation).
  std::string command_line;
  core::ProgressCallback progress;
  const std::atomic<bool>* stop{nullptr};
};

struct ParetoOutcome {
  tune::Nsga2Result result;
  std::vector<tune::MultiEvaluation> holdout;  ///< Per front member, on the held-out scenarios.
  int knee{-1};                                ///< Index into result.front.
  std::vector<double> reference;               ///< Hypervolume reference point.
  std::vector<double> hypervolume;             ///< Per generation.
  std::string csv_path, members_dir, history_path, checkpoint_path;
  bool interrupted{false};
  /// With an empty front (no candidate completed its runs and met the constraints): the
  /// smallest violation in the last population; nothing but the checkpoint was written.
  double least_violation{0.0};
  double wall_seconds{0.0};
};

/// The knee of a front: normalise each objective to [0, 1] over the front — its logarithm when
/// all its values are positive, since they span decades — and take the member closest
/// (Euclidean) to the ideal point (all zeros). Returns the position in `front`.
int KneePoint(const std::vector<tune::MultiEvaluation>& evaluations, const std::vector<int>& front);

/// NSGA-II over the problem's genes and objectives (TuneSpec::objectives), then every front
/// member scored on the held-out scenarios. Writes atomically: `out` (the knee's gains),
/// <stem>.pareto.csv (member, genes by name, objectives as named, held-out objectives, knee),
/// <stem>.pareto/member_K.ini (every member's gains), <stem>.history.json (per generation:
/// front size, hypervolume against the reference point — 1.1 × each objective's worst over the
/// feasible members of the first generation that has any (0 before it) — and evaluations) and, with
/// plots, <stem>.pareto.png. Interrupted: the last complete generation's front, marked as such. An
/// empty front (nothing feasible) writes none of these files; see ParetoOutcome::least_violation.
ParetoOutcome RunParetoTuning(const TuningProblem& problem, const ParetoRunOptions& options);

}  // namespace smclab::exp
