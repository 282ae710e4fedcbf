#include "smclab/tune/cluster.hpp"

#include <cstdlib>
#include <stdexcept>

#include "smclab/tune/ga.hpp"

#ifdef SMCLAB_HAVE_MPI
#include <mpi.h>
#endif

namespace smclab::tune {

namespace {

Cluster g_cluster;
bool g_mpi_started = false;

/// The size a launcher announced, or 0 when none did.
int LauncherSize() {
  // Set by mpirun (Open MPI) and by srun --mpi=pmi2; not SLURM_NTASKS, which a batch script's
  // own shell has too, where smclab runs as one plain process.
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* v = std::getenv(var)) return std::atoi(v);
  }
  if (std::getenv("PMIX_RANK") != nullptr) return 1;  // PMIx without a size variable: ask MPI
  return 0;
}

#ifdef SMCLAB_HAVE_MPI
void Check(int rc, const char* call) {
  if (rc != MPI_SUCCESS) {
    char msg[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, msg, &len);
    throw std::runtime_error(std::string(call) + " failed: " + std::string(msg, len));
  }
}
#endif

}  // namespace

void Cluster::Init(int* argc, char*** argv) {
  const int announced = LauncherSize();
  if (announced == 0) return;
#ifdef SMCLAB_HAVE_MPI
  // A launcher started us; MPI_Init even for one rank, so mpirun -np 1 behaves like -np K.
  // Rank failures end the job (MPI_ERRORS_ARE_FATAL, mpirun's default): the survivors are
  // stopped by the launcher, and the checkpoint on disk is the last complete generation's.
  Check(MPI_Init(argc, argv), "MPI_Init");
  g_mpi_started = true;
  Check(MPI_Comm_rank(MPI_COMM_WORLD, &g_cluster.rank_), "MPI_Comm_rank");
  Check(MPI_Comm_size(MPI_COMM_WORLD, &g_cluster.size_), "MPI_Comm_size");
#else
  (void)argc;
  (void)argv;
  if (announced > 1) {
    throw std::runtime_error("started by an MPI launcher for " + std::to_string(announced) +
                             " ranks, but this smclab was built without MPI (install "
                             "libopenmpi-dev and rebuild, or run it without mpirun)");
  }
#endif
}

void Cluster::Finalize() {
#ifdef SMCLAB_HAVE_MPI
  if (g_mpi_started) {
    MPI_Finalize();
    g_mpi_started = false;
  }
#endif
}

const Cluster& Cluster::Get() { return g_cluster; }

std::string Cluster::Describe() {
#ifdef SMCLAB_HAVE_MPI
  char v[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(v, &len);
  std::string s(v, len);
  if (const auto nl = s.find_first_of(",\n"); nl != std::string::npos) s.resize(nl);
  return "MPI (" + s + ")";
#else
  return "no MPI";
#endif
}

bool Cluster::AnyOf(bool flag) const {
#ifdef SMCLAB_HAVE_MPI
  if (g_mpi_started && size_ > 1) {
    int in = flag ? 1 : 0, out = 0;
    Check(MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD), "MPI_Allreduce");
    return out != 0;
  }
#endif
  return flag;
}

bool Cluster::MapAll(int n, int width, int threads, const std::function<void(int, double*)>& f,
                     std::vector<double>* all, const std::atomic<bool>* stop) const {
  all->assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(width), 0.0);
  if (size_ == 1) {
    return ParallelFor(
        n, threads, [&](int i) { f(i, all->data() + static_cast<std::size_t>(i) * width); }, stop);
  }
#ifdef SMCLAB_HAVE_MPI
  // This rank's items, i = rank, rank + size, ...
  std::vector<int> mine;
  for (int i = rank_; i < n; i += size_) mine.push_back(i);
  std::vector<double> local(mine.size() * static_cast<std::size_t>(width));
  const bool complete = ParallelFor(
      static_cast<int>(mine.size()), threads,
      [&](int k) { f(mine[k], local.data() + static_cast<std::size_t>(k) * width); }, stop);
  if (AnyOf(!complete)) return false;
  std::vector<int> counts(size_), displs(size_);
  for (int r = 0, off = 0; r < size_; ++r) {
    const int items = r < n ? (n - r + size_ - 1) / size_ : 0;
    counts[r] = items * width;
    displs[r] = off;
    off += counts[r];
  }
  std::vector<double> gathered(static_cast<std::size_t>(n) * width);
  Check(MPI_Allgatherv(local.data(), static_cast<int>(local.size()), MPI_DOUBLE, gathered.data(),
                       counts.data(), displs.data(), MPI_DOUBLE, MPI_COMM_WORLD),
        "MPI_Allgatherv");
  // Back into item order: rank r's k-th record is item r + k·size.
  for (int r = 0; r < size_; ++r) {
    for (int k = 0; k * width < counts[r]; ++k) {
      const int item = r + k * size_;
      std::copy_n(gathered.data() + displs[r] + static_cast<std::size_t>(k) * width, width,
                  all->data() + static_cast<std::size_t>(item) * width);
    }
  }
  return true;
#else
  return false;
#endif
}

}  // namespace smclab::tune
