#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

namespace smclab::tune {

/// One candidate's objectives (all minimised) and its constraint violation: 0 when feasible,
/// > 0 by how much it is not (e.g. a run that failed: 1 + the unfinished share of T).
struct MultiEvaluation {
  std::vector<double> objectives;
  double violation{0.0};
};
using MultiObjective = std::function<MultiEvaluation(const std::vector<double>& u)>;

/// Deb's constrained domination (Deb 2000; Deb, Pratap, Agarwal & Meyarivan, IEEE TEVC 2002): a
/// feasible candidate dominates an infeasible one; of two infeasible ones the smaller violation
/// dominates; of two feasible ones, Pareto dominance (no objective worse, one better).
bool Dominates(const MultiEvaluation& a, const MultiEvaluation& b);

/// Fast non-dominated sort: fronts of indices, the first the non-dominated set. Deterministic:
/// within a front, indices in increasing order.
std::vector<std::vector<int>> NonDominatedSort(const std::vector<MultiEvaluation>& e);

/// Crowding distance of each member of `front` (same order): infinite at each objective's
/// extremes, else the sum over objectives of the normalised gap between its neighbours.
std::vector<double> CrowdingDistance(const std::vector<MultiEvaluation>& e,
                                     const std::vector<int>& front);

/// Hypervolume dominated by `points` (minimisation) up to `reference`, for 1, 2 or 3 objectives
/// (exact: a sweep in 2-D, slices of 2-D sweeps in 3-D). Points not strictly better than the
/// reference in every objective add nothing.
double Hypervolume(const std::vector<std::vector<double>>& points,
                   const std::vector<double>& reference);

/// NSGA-II on [0, 1]^d: binary tournaments by (rank, crowding), SBX crossover and polynomial
/// mutation, elitist (μ + λ) survival by fronts and crowding. Every random draw is keyed by
/// (seed, generation, purpose) and evaluations are written back by index, so the result is the
/// same for any thread count.
struct Nsga2Options {
  int population{64};  ///< Even, >= 4.
  int generations{60};
  double crossover_prob{0.9};
  double sbx_eta{15.0};
  double mutation_prob{-1.0};  ///< Per gene; < 0 means 1/d.
  double poly_eta{20.0};
  std::uint64_t seed{1};
  int threads{1};
  /// Hypervolume reference point (one value per objective) for the per-generation history;
  /// empty = none recorded.
  std::vector<double> reference;
  /// Evaluates a batch into *out by index; returns false when stopped (the batch is then
  /// dropped). Empty: ParallelFor on `threads`, honouring the stop flag. The tuning sets it to
  /// deal each generation over MPI ranks (tune::Cluster).
  std::function<bool(const std::vector<std::vector<double>>& xs, std::vector<MultiEvaluation>* out)>
      evaluate_batch;
  /// Throws std::invalid_argument naming the option.
  void Validate() const;
};

struct Nsga2Result {
  std::vector<std::vector<double>> population;  ///< The last population, in survival order.
  std::vector<MultiEvaluation> evaluations;     ///< Of `population`.
  std::vector<int> front;                       ///< Indices of its non-dominated feasible members.
  std::vector<double> hypervolume;  ///< Per generation, of the front (with a reference point).
  int generations_run{0};
  long evaluations_count{0};
  bool interrupted{false};
};

/// Runs NSGA-II; *stop ends it after the evaluations in flight (the last complete generation is
/// returned). `on_generation(g, result)` after each generation. With `resume` (a result of an
/// earlier run with the same options, e.g. read back from a checkpoint) it continues after that
/// result's last generation and ends where the uninterrupted run would.
Nsga2Result RunNsga2(const MultiObjective& objective, int dims, const Nsga2Options& options,
                     const std::atomic<bool>* stop = nullptr,
                     const std::function<void(int, const Nsga2Result&)>& on_generation = {},
                     const Nsga2Result* resume = nullptr);

}  // namespace smclab::tune
