#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace smclab::tune {

/// The processes of one run: MPI_COMM_WORLD when smclab was started by mpirun or srun (and built
/// with MPI), else this process alone. Work is dealt dynamically — rank 0 hands the next item to
/// whichever thread of whichever rank is free, so ranks that drew cheap candidates do not idle
/// while another finishes a 100× dearer one — and every rank ends up with every result by
/// index, so ranks that run the same deterministic algorithm (the GA, NSGA-II) stay in lockstep
/// and the results do not depend on the number of ranks or threads. Only rank 0 writes files
/// and prints.
class Cluster {
 public:
  /// Starts MPI when the environment says a launcher started us (OMPI_COMM_WORLD_SIZE from
  /// mpirun, PMIX_RANK or PMI_SIZE from srun); otherwise a cluster of one. Throws
  /// std::runtime_error when launched for several ranks by a binary built without MPI. Call once,
  /// from main.
  static void Init(int* argc, char*** argv);
  static void Finalize();
  static const Cluster& Get();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  bool root() const { return rank_ == 0; }

  /// Computes f(i, record) for items of 0..n−1 dealt to this rank, on `threads` local threads
  /// (record: `width` doubles), then gives every rank the n × width results in item order. Returns
  /// false on every rank when any rank's *stop was set (the results are then incomplete). With one
  /// process this is ParallelFor.
  bool MapAll(int n, int width, int threads, const std::function<void(int, double*)>& f,
              std::vector<double>* all, const std::atomic<bool>* stop) const;
  /// Logical OR of `flag` over the ranks.
  bool AnyOf(bool flag) const;
  /// What this build supports, for --help and error messages: "MPI (Open MPI ...)" or "no MPI".
  static std::string Describe();

 private:
  int rank_{0};
  int size_{1};
};

}  // namespace smclab::tune
