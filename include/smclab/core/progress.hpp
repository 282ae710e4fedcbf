#pragma once

#include <atomic>
#include <functional>
#include <string>

namespace smclab::core {

/// One step of a long job as the library reports it, after Ceres' IterationCallback: the library
/// says what it finished and how much there is; the command line decides what that looks like
/// (a bar with an ETA on a terminal, plain lines in a log, nothing with --quiet). No library
/// code prints or asks whether stderr is a terminal.
struct ProgressEvent {
  std::string stage;   ///< What is counted: "generation", "refine", "run", "row", "case", "time".
  double done{0.0};    ///< Units of the stage finished (simulated seconds for "time").
  double total{0.0};   ///< Units in the stage; 0 when unknown.
  std::string detail;  ///< One line of what the step found, e.g. "best 0.0347  failures 3".
};

/// May be called from worker threads; the receiver serialises (the command line's printer does).
using ProgressCallback = std::function<void(const ProgressEvent&)>;

/// What a study (simulate, tune, bench, workprec, reproduce) is told while it runs, the same way
/// for all of them.
struct StudyHooks {
  /// Called as work finishes (rank 0 only under MPI); empty = silent.
  ProgressCallback progress;
  /// Set (a stop signal) to stop after the work in flight; what a study then writes, if
  /// anything, its report says. Null = never.
  const std::atomic<bool>* stop{nullptr};
};

}  // namespace smclab::core
