#pragma once
// The campaign driver's inside (src/exp/tuning/): what the GA and NSGA-II share while they run —
// the stop flag, the map over threads or MPI ranks, progress, checkpoints — and the strategy
// interface each implements. Not part of the public API.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "smclab/core/output_set.hpp"
#include "smclab/exp/tune.hpp"
#include "smclab/tune/cluster.hpp"

namespace smclab::exp {

/// One run of a Tuning: what a strategy may use while it searches.
class Campaign {
 public:
  /// `outputs`: the tuning's declared files (rank 0; null on the other ranks).
  Campaign(const Tuning& tuning, const TuneHooks& hooks, std::string fingerprint,
           core::OutputSet* outputs);

  const Tuning& tuning() const { return tuning_; }
  const TuningProblem& problem() const { return tuning_.problem(); }
  const TunePlan& plan() const { return tuning_.plan(); }
  const TunePaths& paths() const { return tuning_.paths(); }
  const std::string& fingerprint() const { return fingerprint_; }
  const tune::Cluster& cluster() const { return cluster_; }
  bool root() const { return cluster_.root(); }
  /// The request as a command line, for the files' headers.
  std::string CommandLine() const { return TuneCommandLine(tuning_.request()); }
  /// How to run the gains written at `gains`, for the files' headers.
  std::string UseLine(const std::string& gains) const;

  /// The flag the search watches: the hooks' stop on one process; across MPI ranks one that is
  /// set on every rank together, at a gather, so that the ranks never disagree about a
  /// generation.
  const std::atomic<bool>* SearchStop() const;
  /// The caller's stop flag (a signal), as given.
  const std::atomic<bool>* UserStop() const { return hooks_.stop; }
  bool Stopped() const { return hooks_.stop != nullptr && hooks_.stop->load(); }
  /// f(i, record) for i < n, each filling `width` doubles, on the plan's threads or dealt over
  /// the MPI ranks; every rank gets all n records, in item order. False (and the search's stop
  /// set) when *stop was set before all were done.
  bool Map(int n, int width, const std::function<void(int, double*)>& f, std::vector<double>* all,
           const std::atomic<bool>* stop) const;
  /// Reports a run the result needs (TuneHooks::on_required), when the caller asked.
  void Required(const RequiredRun& run) const {
    if (hooks_.on_required) hooks_.on_required(run);
  }
  /// Rank 0 only; nothing without a progress hook.
  void Progress(const core::ProgressEvent& event) const;
  bool has_progress() const { return static_cast<bool>(hooks_.progress) && root(); }
  /// Rank 0 writes the checkpoint, atomically.
  void WriteCheckpoint(const std::string& text) const;
  /// Rank 0 writes the result: the files together, figures drawn from them (core::OutputSet).
  void WriteResult(const std::vector<std::pair<std::string, std::string>>& files,
                   const core::OutputSet::Draw& draw = {}) const;
  double Elapsed() const;

 private:
  const Tuning& tuning_;
  const TuneHooks& hooks_;
  std::string fingerprint_;
  core::OutputSet* outputs_;
  const tune::Cluster& cluster_;
  std::chrono::steady_clock::time_point t0_;
  mutable std::atomic<bool> collective_stop_{false};
};

/// A checkpoint cannot lie (docs/formats.md): its stored `what` (the GA's best cost, a front
/// member's objective), re-evaluated on resume, must be what the genes score now — to 1e-9
/// relative, both non-finite alike. Throws core::InputError naming the checkpoint otherwise.
void CheckStoredScore(const std::string& path, const std::string& what, double stored, double now);

/// A search a campaign runs: the GA (with its refinement) or NSGA-II.
class Tuning::Strategy {
 public:
  virtual ~Strategy() = default;
  /// The digest its checkpoints carry (docs/formats.md, "Fingerprint").
  virtual std::string Fingerprint() const = 0;
  /// Reads and checks its checkpoint for --resume, before any work; throws core::InputError.
  virtual void LoadCheckpoint(const std::string& path) = 0;
  /// The search, the held-out scores and (rank 0) the files.
  virtual void Run(const Campaign& campaign, TuneReport* report) const = 0;
};

std::unique_ptr<Tuning::Strategy> MakeGaStrategy(const Tuning& tuning);
std::unique_ptr<Tuning::Strategy> MakeNsga2Strategy(const Tuning& tuning);

/// "1 seed(s) from 1 x mass profiles ...", or "N scenarios of FILE": what a score was taken
/// over, for the gains files' headers.
std::string TrainingWhat(const TuneSpec& spec);

/// The GA's verdict: its refined best's training score against its held-out Score.
TuneVerdict JudgeScore(double training, const Score& held_out, double factor);
/// NSGA-II's: the knee's training objectives against its held-out ones (a violation >= 1 is a
/// failed run).
TuneVerdict JudgeObjectives(const std::vector<std::string>& names,
                            const tune::MultiEvaluation& training,
                            const tune::MultiEvaluation& held_out, int scenarios, double factor);
/// The verdict as the history records it.
std::string VerdictJson(const TuneVerdict& v);

/// The genes searched, with their bounds and scales, as a history records them: what the
/// unit-space points of its checkpoint mean (docs/formats.md, "History").
std::string GenesJson(const std::vector<control::Gene>& genes);
/// The scenarios as a JSON array of {seed, profile ("-" = the configured one), configs (file
/// names)}: what a
/// GA history records of its training and held-out runs (docs/formats.md).
std::string ScenariosJson(const std::vector<ScenarioSpec>& scenarios);
std::string HeldOutWhat(const TuneSpec& spec);

}  // namespace smclab::exp
