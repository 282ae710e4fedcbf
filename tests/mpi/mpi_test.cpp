// smclab across MPI ranks (docs/cluster.md): `mpirun -np 2 smclab tune|bench` gives
// the bytes one process gives, and a rank that dies leaves the last complete checkpoint, from
// which --resume (without MPI) finishes the job. Loopback only, as root in CI.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../cli/cli_util.hpp"

namespace {

using namespace smclab::testing;

const std::string kMpirun = std::string(SMCLAB_MPIRUN) +
                            " -np 2 --allow-run-as-root --oversubscribe --mca btl self,tcp "
                            "--mca btl_tcp_if_include lo --mca oob_tcp_if_include lo ";

Outcome Mpi(const std::string& args) { return RunSmclab(args, kMpirun); }

TEST(Mpi, TuneOnTwoRanksGivesTheBytesOfOneProcess) {
  const fs::path dir = FreshDir("mpi_tune");
  fs::create_directories(dir);
  const std::string t =
      "tune --controller nnbsmc --set sim.T=1 --population 8 --generations 3 --refine-evals 6 "
      "--holdout-seeds 2 --threads 1 --quiet --out ";
  Outcome r = RunSmclab(t + (dir / "one.ini").string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = Mpi(t + (dir / "two.ini").string());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_EQ(GainsBody(Slurp(dir / "one.ini")), GainsBody(Slurp(dir / "two.ini")));
  EXPECT_EQ(Slurp(dir / "one.history.json"), Slurp(dir / "two.history.json"));
  EXPECT_EQ(Slurp(dir / "one.checkpoint.json"), Slurp(dir / "two.checkpoint.json"));
}

// NSGA-II across ranks: candidates dealt dynamically, results back by index — the front, the
// history and the checkpoint are the one process's bytes; rank 1 writes nothing.
TEST(Mpi, NsgaTwoOnTwoRanksGivesTheBytesOfOneProcess) {
  const fs::path dir = FreshDir("mpi_nsga2");
  fs::create_directories(dir);
  const std::string t =
      "tune --controller nnbsmc --set sim.T=1 --algorithm nsga2 --objectives rms,chatter "
      "--population 8 --generations 3 --holdout-seeds 2 --threads 2 --no-plots --quiet --out ";
  Outcome r = RunSmclab(t + (dir / "one.ini").string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = Mpi(t + (dir / "two.ini").string());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_EQ(GainsBody(Slurp(dir / "one.ini")), GainsBody(Slurp(dir / "two.ini")));
  EXPECT_EQ(Slurp(dir / "one.pareto.csv"), Slurp(dir / "two.pareto.csv"));
  EXPECT_EQ(Slurp(dir / "one.history.json"), Slurp(dir / "two.history.json"));
  const std::string c1 = Slurp(dir / "one.checkpoint.json"),
                    c2 = Slurp(dir / "two.checkpoint.json");
  ASSERT_FALSE(c1.empty());
  // The fingerprint is the same too: the checkpoints differ in nothing.
  EXPECT_EQ(c1, c2);
}

/// `bench ... --out` once in one process and once on two ranks: the same three files, whose
/// bench_runs.csv is returned.
std::string ExpectBenchBytesOnTwoRanks(const std::string& b, const std::string& name) {
  const fs::path one = FreshDir(name + "_one"), two = FreshDir(name + "_two");
  Outcome r = RunSmclab(b + one.string());
  EXPECT_EQ(r.code, 0) << r.err;
  r = Mpi(b + two.string());
  EXPECT_EQ(r.code, 0) << r.err << r.out;
  for (const char* f : {"bench_runs.csv", "bench.csv", "bench.md"}) {
    EXPECT_EQ(Slurp(one / f), Slurp(two / f)) << f;
  }
  return Slurp(two / "bench_runs.csv");
}

TEST(Mpi, BenchOnTwoRanksGivesTheBytesOfOneProcess) {
  const std::string runs = ExpectBenchBytesOnTwoRanks(
      "bench --configs NNBSMC,pd-gravity --seeds 2 --profiles constant,heavy --switching "
      "exact,smooth,sampled --set sim.T=1 --threads 1 --no-plots --quiet --out ",
      "mpi_bench");
  EXPECT_FALSE(runs.empty());
}

// An arm from a model file: its records carry the task-space metrics across ranks too.
TEST(Mpi, AnArmsBenchOnTwoRanksGivesTheBytesOfOneProcess) {
  const std::string runs = ExpectBenchBytesOnTwoRanks(
      "bench --config " + std::string(SMCLAB_SOURCE_DIR) +
          "/data/scenarios/puma560.ini --configs pd-gravity,computed-torque --seeds 2 --set "
          "sim.T=0.5 --threads 1 --no-plots --quiet --out ",
      "mpi_arm");
  EXPECT_NE(runs.find("task_orientation_max"), std::string::npos);
}

TEST(Mpi, OtherCommandsRefuseSeveralRanks) {
  const fs::path out = FreshDir("mpi_sim");
  const Outcome r = Mpi("simulate --controller nnbsmc --out " + out.string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("only tune and bench run across MPI ranks"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

/// PIDs of smclab processes whose command line holds `marker` and whose MPI rank is `rank`.
std::vector<pid_t> RankPids(const std::string& marker, int rank) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = Slurp(e.path() / "cmdline");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    if (cmd.find(marker) == std::string::npos || cmd.find("mpirun") != std::string::npos) continue;
    std::string env = Slurp(e.path() / "environ");
    std::replace(env.begin(), env.end(), '\0', '\n');
    if (env.find("OMPI_COMM_WORLD_RANK=" + std::to_string(rank) + "\n") != std::string::npos) {
      out.push_back(static_cast<pid_t>(std::stol(name)));
    }
  }
  return out;
}

TEST(Mpi, ARankThatDiesLeavesTheCheckpointAndResumeFinishes) {
  const fs::path dir = FreshDir("mpi_kill");
  fs::create_directories(dir);
  const std::string t =
      "tune --controller nnbsmc --set sim.T=1 --population 8 --generations 40 --refine none "
      "--holdout-seeds 0 --threads 1 --quiet --out ";
  const fs::path full = dir / "full.ini", part = dir / "part.ini";
  ASSERT_EQ(RunSmclab(t + full.string()).code, 0);
  // Start the MPI run in the background; kill rank 1 once generation 3 is on disk.
  const fs::path err = dir / "mpi.err";
  const std::string cmd = kMpirun + SMCLAB_BINARY + " " + t + part.string() + " 2>" + err.string() +
                          " >/dev/null; echo $? >" + (dir / "mpi.code").string();
  const pid_t sh = ::fork();
  if (sh == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  bool killed = false;
  for (int i = 0; i < 1500 && !killed; ++i) {
    if (Slurp(dir / "part.checkpoint.json").find("\"generation\": 2,") != std::string::npos) {
      for (pid_t p : RankPids(part.string(), 1)) killed = ::kill(p, SIGKILL) == 0 || killed;
    }
    if (!killed) ::usleep(10000);
  }
  int status = 0;
  ::waitpid(sh, &status, 0);
  ASSERT_TRUE(killed) << "rank 1 was not found or the run ended first";
  EXPECT_NE(Slurp(dir / "mpi.code"), "0\n");
  const std::string e = Slurp(err);
  EXPECT_NE(e.find("rank 1"), std::string::npos) << e;    // Open MPI names the rank that died
  EXPECT_NE(e.find("--resume"), std::string::npos) << e;  // rank 0 says what to do
  EXPECT_FALSE(fs::exists(part)) << "gains written by an unfinished run";
  const std::string ck = Slurp(dir / "part.checkpoint.json");
  ASSERT_FALSE(ck.empty());
  EXPECT_EQ(ck.back(), '\n');
  // --resume without MPI finishes the job, to the bytes of the uninterrupted run.
  const Outcome r = RunSmclab(t + part.string() + " --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(GainsBody(Slurp(part)), GainsBody(Slurp(full)));
  EXPECT_EQ(Slurp(dir / "part.history.json"), Slurp(dir / "full.history.json"));
}

}  // namespace
