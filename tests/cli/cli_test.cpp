// The smclab binary end to end: exit codes, one-line messages, and what is (not) written.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_util.hpp"

namespace {

using namespace smclab::testing;

TEST(Cli, HelpListAndUsage) {
  Outcome r = RunSmclab("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("simulate"), std::string::npos);
  r = RunSmclab("simulate --help");
  EXPECT_EQ(r.code, 0);
  for (const char* key : {"controller.phi", "solver.rtol", "mass.table", "switch.hysteresis",
                          "metrics.hf_cutoff", "noise.seed"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  }
  r = RunSmclab("list");
  EXPECT_EQ(r.code, 0);
  for (const char* p : {"nnbsmc", "nnbtsmc", "nnbbtsmc", "pd-gravity", "computed-torque"}) {
    EXPECT_NE(r.out.find(p), std::string::npos) << p;
  }
  r = RunSmclab("");
  EXPECT_EQ(r.code, 2);
  r = RunSmclab("frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(Lines(r.err), 1);
  r = RunSmclab("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("smclab 0.", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("(commit "), std::string::npos) << r.out;
}

TEST(Cli, SimulateWritesOutputsAndIsByteReproducible) {
  const fs::path a = FreshDir("ok_a"), b = FreshDir("ok_b");
  Outcome r = RunSmclab("simulate --controller nnbtsmc --set sim.T=2 --out " + a.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("RMS"), std::string::npos);
  r = RunSmclab("simulate --controller nnbtsmc --set sim.T=2 --quiet --out " + b.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  const std::string csv = Slurp(a / "timeseries.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,q1,q2,qd1,qd2,dq1,dq2,dqd1,dqd2,e1,e2,tau1,tau2,s1,s2,taud1,taud2,m1,m2,W1,W2");
  EXPECT_EQ(Lines(csv), 2002);  // header + 2001 grid points
  EXPECT_EQ(csv, Slurp(b / "timeseries.csv"));
  EXPECT_EQ(Slurp(a / "metrics.json"), Slurp(b / "metrics.json"));
  EXPECT_NE(Slurp(a / "metrics.json").find("\"status\": \"ok\""), std::string::npos);
}

TEST(Cli, ConfigFilesMergeInOrderAndSetWins) {
  const fs::path dir = FreshDir("cfg");
  fs::create_directories(dir);
  std::ofstream(dir / "a.ini") << "[sim]\nT = 1\n[noise]\nseed = 3\n";
  std::ofstream(dir / "b.ini") << "[noise]\nseed = 4\n";
  const Outcome r = RunSmclab("simulate --controller pd-gravity --config " +
                              (dir / "a.ini").string() + " --config " + (dir / "b.ini").string() +
                              " --set noise.seed=9 --quiet --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string j = Slurp(dir / "out" / "metrics.json");
  EXPECT_NE(j.find("\"seed\": \"9\""), std::string::npos);
  EXPECT_NE(j.find("\"t_end\": 1.0"), std::string::npos) << j.substr(0, 300);
}

TEST(Cli, UnwritableOutputFolder) {
  for (const std::string out : {"/proc/smclab_out", "/dev/null/out"}) {
    const Outcome r = RunSmclab("simulate --controller nnbsmc --set sim.T=0.1 --out " + out);
    EXPECT_EQ(r.code, 2) << out;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("output folder"), std::string::npos) << r.err;
  }
  // A file where the folder should be.
  const fs::path file = FreshDir("file");
  std::ofstream(file) << "x";
  const Outcome r = RunSmclab("simulate --controller nnbsmc --out " + file.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a folder"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(file), "x");
}

TEST(Cli, FailedRunExitsThreeAndSaysSoInMetrics) {
  const fs::path out = FreshDir("fail");
  const Outcome r =
      RunSmclab("simulate --controller nnbsmc --set sim.blowup=1 --out " + out.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("blow-up"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("at t = "), std::string::npos) << r.out;
  const std::string j = Slurp(out / "metrics.json");
  EXPECT_NE(j.find("\"status\": \"blow-up\""), std::string::npos);
  EXPECT_NE(j.find("\"complete\": false"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "timeseries.csv"));
}

}  // namespace

namespace {

TEST(Cli, TuneUnreadableCheckpoint) {
  const fs::path dir = FreshDir("tune_ckpt");
  fs::create_directories(dir);
  std::ofstream(dir / "g.checkpoint.json") << "\x01\x02 not json";
  const Outcome r =
      RunSmclab("tune --controller nnbsmc --resume --quiet --out " + (dir / "g.ini").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unreadable"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "g.ini"));
}

// A checkpoint edited by hand — a better "best cost" that would have gone into the gains file's
// header as the training score — is refused before any work, with one line; the gains file
// of the earlier run is left alone.
TEST(Cli, TuneResumeRefusesACheckpointEditedByHand) {
  const fs::path dir = FreshDir("tune_edited");
  const std::string t =
      "tune --controller nnbsmc --set sim.T=1 --population 4 --refine none "
      "--holdout-seeds 0 --quiet --out " +
      (dir / "g.ini").string();
  ASSERT_EQ(RunSmclab(t + " --generations 2").code, 0);
  const std::string gains = Slurp(dir / "g.ini");
  std::string ck = Slurp(dir / "g.checkpoint.json");
  const auto at = ck.find("\"best_cost\": ");
  ASSERT_NE(at, std::string::npos);
  const auto from = at + std::string("\"best_cost\": ").size();
  ck.replace(from, ck.find(',', from) - from, "0.001");
  { std::ofstream(dir / "g.checkpoint.json") << ck; }
  const Outcome r = RunSmclab(t + " --generations 3 --resume");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("checksum does not match"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(Slurp(dir / "g.ini"), gains);
}

/// Waits until process `pid` has a handler installed for `signo` (the SigCgt mask in
/// /proc/PID/status), so that a test's signal cannot arrive before the command can catch it.
bool WaitForHandler(pid_t pid, int signo) {
  for (int i = 0; i < 1000; ++i) {
    std::istringstream st(Slurp(fs::path("/proc") / std::to_string(pid) / "status"));
    std::string line;
    while (std::getline(st, line)) {
      if (line.rfind("SigCgt:", 0) == 0) {
        const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
        if (mask & (1ULL << (signo - 1))) return true;
      }
    }
    ::usleep(5000);
  }
  return false;
}

bool HasTemporaries(const fs::path& dir) {
  if (!fs::exists(dir)) return false;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  }
  return false;
}

// One writer per output: a second simulate into a folder another one is writing is refused at
// once with one line (exit 2) — two writers could leave one run's timeseries.csv beside the
// other's metrics.json; a tuning may not overwrite its own input; gains files that differ
// after their last dot keep separate histories.
TEST(Cli, OneWriterPerOutputAndNoOutputOverAnInput) {
  const fs::path out = FreshDir("one_writer");
  const pid_t first = Spawn({"simulate", "--controller", "nnbsmc", "--set", "sim.T=5000", "--set",
                             "sim.dt_out=0.05", "--quiet", "--out", out.string()});
  ASSERT_TRUE(WaitForHandler(first, SIGTERM));  // installed after the lock is taken
  const Outcome second =
      RunSmclab("simulate --controller nnbsmc --set sim.T=1 --out " + out.string());
  ::kill(first, SIGTERM);
  EXPECT_EQ(Wait(first), 143);
  EXPECT_EQ(second.code, 2) << second.err;
  EXPECT_NE(second.err.find("another smclab is writing it now"), std::string::npos) << second.err;
  EXPECT_EQ(Lines(second.err), 1);
  // Once the first is gone the folder is free again.
  EXPECT_EQ(
      RunSmclab("simulate --controller nnbsmc --set sim.T=1 --quiet --out " + out.string()).code,
      0);

  const fs::path dir = FreshDir("own_input");
  fs::create_directories(dir);
  { std::ofstream(dir / "g.ini") << "[controller]\nKv = 50,50\n"; }
  const Outcome r = RunSmclab("tune --controller nnbsmc --config " + (dir / "g.ini").string() +
                              " --set sim.T=1 --population 4 --generations 1 --quiet --out " +
                              (dir / "g.ini").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is one of this run's inputs"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(dir / "g.ini"), "[controller]\nKv = 50,50\n");

  const std::string t =
      "tune --controller nnbsmc --set sim.T=1 --population 4 --generations 1 --refine none "
      "--holdout-seeds 0 --quiet --out ";
  ASSERT_EQ(RunSmclab(t + (dir / "gains.v1").string()).code, 0);
  ASSERT_EQ(RunSmclab(t + (dir / "gains.v2").string() + " --seed 2").code, 0);
  EXPECT_TRUE(fs::exists(dir / "gains.v1.history.json"));
  EXPECT_TRUE(fs::exists(dir / "gains.v2.history.json"));
  EXPECT_TRUE(fs::exists(dir / "gains.v2.checkpoint.json"));
  EXPECT_FALSE(fs::exists(dir / "gains.history.json"));
}

// A path that is not UTF-8 (Linux paths are bytes) is recorded with U+FFFD in the JSON files
// instead of failing the run after it finished (exit 1, "invalid UTF-8 byte", before).
TEST(Cli, PathsThatAreNotUtf8AreRecordedNotFatal) {
  const fs::path dir = FreshDir("utf8");
  fs::create_directories(dir);
  const std::string ini = (dir /
                           "b\xff"
                           "d.ini")
                              .string();
  { std::ofstream(ini) << "[controller]\nKv = 5,5\n"; }
  const Outcome r = RunSmclab("simulate --controller nnbsmc --set sim.T=0.5 --quiet --config '" +
                              ini + "' --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(Slurp(dir / "out" / "metrics.json")
                .find("b\xEF\xBF\xBD"
                      "d.ini"),
            std::string::npos);
}

// A gain the controller does not use is a warning, not an error (the run is what it would be
// without it): on stderr of simulate and tune, and in metrics.json. --quiet does not hide it.
TEST(Cli, GainsTheControllerDoesNotUseAreWarnedAbout) {
  const fs::path dir = FreshDir("unused_gains");
  fs::create_directories(dir);
  const Outcome r = RunSmclab(
      "simulate --controller pd-gravity --set sim.T=0.2 --set metrics.window_start=0.1 --quiet "
      "--set controller.Kv=9 --out " +
      (dir / "out").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err,
            "smclab simulate: warning: controller.Kv = '9' (--set) is not used with "
            "controller.kind = pd-gravity\n");
  EXPECT_NE(Slurp(dir / "out" / "metrics.json").find("controller.Kv = '9' (--set) is not used"),
            std::string::npos);
  const Outcome t = RunSmclab(
      "tune --controller nnbsmc --set sim.T=0.2 --set controller.phi=0.3 --population 4 "
      "--generations 1 --holdout-seeds 0 --refine none --no-plots --quiet --out " +
      (dir / "g.ini").string());
  EXPECT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.err.find("smclab tune: warning: controller.phi = '0.3' (--set) is not used with "
                       "controller.surface = linear"),
            std::string::npos)
      << t.err;
}

// A front with no feasible member is a failed tuning, said in one line: no gains file, no front
// files (it did claim a knee "member -1" before).
TEST(Cli, NsgaTwoWithNothingFeasibleExitsThreeAndWritesNoGains) {
  const fs::path dir = FreshDir("tune_infeasible");
  fs::create_directories(dir);
  const Outcome r = RunSmclab(
      "tune --controller nnbsmc --set sim.T=1 --algorithm nsga2 --objectives rms,chatter "
      "--constraint 'rms_window<=1e-9' --population 4 --generations 1 --holdout-seeds 0 "
      "--no-plots --quiet --out " +
      (dir / "g.ini").string());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("no feasible candidate in 4 evaluations"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "g.ini"));
  EXPECT_FALSE(fs::exists(dir / "g.pareto.csv"));
  EXPECT_FALSE(fs::exists(dir / "g.history.json"));
}

// Progress belongs to the command line: in a log (stderr is a pipe here) a line per stage event
// with its count, nothing with --quiet; the results go to stdout either way.
TEST(Cli, ProgressLinesInALogAndNoneWhenQuiet) {
  const fs::path dir = FreshDir("tune_progress");
  const std::string common =
      "tune --controller nnbsmc --set sim.T=1 --population 4 --generations 2 --refine-evals 3 "
      "--holdout-seeds 1 --out " +
      (dir / "g.ini").string();
  Outcome r = RunSmclab(common);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("generation 1/2  best "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("generation 2/2  best "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("refine 0/3  bobyqa"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("held-out 0/1"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no redrawing outside a terminal";
  EXPECT_NE(r.out.find("tuned: GA best"), std::string::npos);
  r = RunSmclab(common + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  r = RunSmclab("workprec --cases smooth --methods erk --rtols 1e-4 --repeats 1 --no-plots --out " +
                (dir / "wp").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("run 1/1  smooth erk rtol=0.0001: err "), std::string::npos) << r.err;
  // Further repeats are passes over every point, counted with the first.
  r = RunSmclab("workprec --cases smooth --methods erk --rtols 1e-4 --repeats 2 --no-plots --out " +
                (dir / "wp2").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("run 2/2  timing pass 2 of 2"), std::string::npos) << r.err;
}

// Gains that fail on the held-out scenarios are written, marked as failing, and the command exits
// 3 with one line on stderr saying why, so that scripts and CI notice (quiet or not).
// A metrics window that starts at or after the end of the run holds the last output point only:
// said on stderr and in metrics.json for simulate; for tune only where its score uses it.
TEST(Cli, AWindowPastTheRunIsWarnedAbout) {
  const fs::path dir = FreshDir("window_warning");
  Outcome r = RunSmclab("simulate --controller nnbsmc --set sim.T=0.5 --quiet --out " +
                        (dir / "a").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("metrics.window_start = '2' (default) is not before sim.T = '0.5'"),
            std::string::npos)
      << r.err;
  EXPECT_NE(Slurp(dir / "a" / "metrics.json").find("is not before sim.T"), std::string::npos);
  r = RunSmclab(
      "simulate --controller nnbsmc --set sim.T=0.5 --set metrics.window_start=0.25 "
      "--quiet --out " +
      (dir / "b").string());
  EXPECT_EQ(r.err, "");
  const std::string tune =
      "tune --controller nnbsmc --set sim.T=0.3 --population 4 "
      "--generations 1 --refine none --holdout-seeds 1 --train-seeds 1 "
      "--quiet --out " +
      (dir / "g.ini").string();
  r = RunSmclab(tune);  // scored on the whole run's RMS: the window does not matter
  EXPECT_EQ(r.err.find("is not before sim.T"), std::string::npos) << r.err;
  r = RunSmclab(tune + " --w-chatter 1e-3");
  EXPECT_NE(r.err.find("is not before sim.T"), std::string::npos) << r.err;
}

TEST(Cli, TuneWhoseGainsFailHeldOutExitsThree) {
  const fs::path dir = FreshDir("tune_verdict");
  fs::create_directories(dir);
  std::ofstream(dir / "tight.ini") << "[sim]\nblowup = 0.5\n";
  std::ofstream(dir / "sets.csv") << "set,first_seed,seeds,profiles,configs\ntrain,1,1,-,-\n"
                                  << "holdout,9,2,-," << (dir / "tight.ini").string() << "\n";
  const Outcome r = RunSmclab(
      "tune --controller nnbsmc --set sim.T=0.3 --population 4 "
      "--generations 1 --refine none --quiet --scenarios " +
      (dir / "sets.csv").string() + " --out " + (dir / "g.ini").string());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("do not hold on held-out scenarios"), std::string::npos) << r.err;
  EXPECT_NE(Slurp(dir / "g.ini").find("# verdict: FAIL: "), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "g.ini.lock")) << "the lock file is removed with the lock";
  // The same tuning held out on scenarios it can run passes and exits 0.
  const Outcome ok = RunSmclab(
      "tune --controller nnbsmc --set sim.T=0.3 --population 4 "
      "--generations 1 --refine none --holdout-seeds 2 --out " +
      (dir / "h.ini").string());
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.out.find("  verdict: pass: "), std::string::npos) << ok.out;
}

TEST(Cli, TuneWritesGainsThatSimulateTakesAndResumeExtends) {
  const fs::path dir = FreshDir("tune_ok");
  const std::string common =
      "tune --controller nnbsmc --set sim.T=2 --population 6 --seed 4 "
      "--refine-evals 5 --holdout-seeds 2 --quiet ";
  Outcome r = RunSmclab(common + "--generations 3 --out " + (dir / "full.ini").string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = RunSmclab(common + "--generations 1 --out " + (dir / "part.ini").string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = RunSmclab(common + "--generations 3 --resume --out " + (dir / "part.ini").string());
  ASSERT_EQ(r.code, 0) << r.err;

  const std::string gains = Slurp(dir / "full.ini");
  EXPECT_EQ(GainsBody(gains), GainsBody(Slurp(dir / "part.ini")));
  EXPECT_NE(gains.find("[controller]"), std::string::npos);
  EXPECT_NE(Slurp(dir / "full.history.json").find("\"generations\""), std::string::npos);
  // The file's training score is what simulate gives with it.
  const auto at = gains.find("from 1): ") + 9;
  const double score = std::stod(gains.substr(at, gains.find('\n', at) - at));
  r = RunSmclab("simulate --controller nnbsmc --set sim.T=2 --config " +
                (dir / "full.ini").string() + " --out " + (dir / "sim").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string j = Slurp(dir / "sim" / "metrics.json");
  auto rms = [&](const std::string& joint) {
    const auto p = j.find("\"rms\": ", j.find("\"" + joint + "\"")) + 7;
    return std::stod(j.substr(p, j.find_first_of(",\n", p) - p));
  };
  EXPECT_NEAR(rms("joint1") + rms("joint2"), score, 1e-5 * score);
}

}  // namespace

namespace {

// SIGINT during `smclab tune`: the evaluations in flight finish, the best so far is written and
// marked, the exit code is 130, and --resume then ends where an uninterrupted run ends.
// A scheduler's SIGTERM, a closed terminal's SIGHUP: every long-running command stops at its
// next safe point like Ctrl-C, writes what Ctrl-C writes, leaves no temporaries, and exits with
// 128 + the signal.
TEST(Cli, StopSignalsEndEveryLongCommandCleanly) {
  {  // simulate: the run so far, marked incomplete
    const fs::path out = FreshDir("sig_sim");
    const pid_t pid = Spawn({"simulate", "--controller", "nnbsmc", "--set", "sim.T=5000", "--set",
                             "sim.dt_out=0.05", "--quiet", "--out", out.string()});
    ASSERT_TRUE(WaitForHandler(pid, SIGTERM));
    ::usleep(100000);
    ::kill(pid, SIGTERM);
    EXPECT_EQ(Wait(pid), 143);
    const std::string j = Slurp(out / "metrics.json");
    EXPECT_NE(j.find("\"status\": \"interrupted\""), std::string::npos) << j.substr(0, 300);
    EXPECT_NE(j.find("\"complete\": false"), std::string::npos);
    EXPECT_GT(Lines(Slurp(out / "timeseries.csv")), 2);
    EXPECT_FALSE(HasTemporaries(out));
  }
  {  // tune: the best so far, like SIGINT
    const fs::path dir = FreshDir("sig_tune");
    fs::create_directories(dir);
    const pid_t pid = Spawn({"tune", "--controller", "nnbsmc", "--set", "sim.T=2", "--population",
                             "8", "--generations", "400", "--refine", "none", "--holdout-seeds",
                             "0", "--threads", "2", "--quiet", "--out", (dir / "g.ini").string()});
    for (int i = 0; i < 600; ++i) {
      if (Slurp(dir / "g.checkpoint.json").find("\"generation\": 1,") != std::string::npos) break;
      ::usleep(20000);
    }
    ::kill(pid, SIGTERM);
    EXPECT_EQ(Wait(pid), 143);
    EXPECT_NE(Slurp(dir / "g.ini").find("INTERRUPTED: best so far"), std::string::npos);
    EXPECT_FALSE(HasTemporaries(dir));
  }
  {  // bench: a benchmark is the whole matrix, so nothing
    const fs::path out = FreshDir("sig_bench");
    const pid_t pid = Spawn(
        {"bench", "--seeds", "3", "--threads", "1", "--no-plots", "--quiet", "--out", out.string()},
        /*quiet_stderr=*/false);
    ASSERT_TRUE(WaitForHandler(pid, SIGHUP));
    ::usleep(200000);
    ::kill(pid, SIGHUP);
    EXPECT_EQ(Wait(pid), 129);
    EXPECT_FALSE(fs::exists(out / "bench.csv"));
    EXPECT_FALSE(fs::exists(out / "bench_runs.csv"));
    EXPECT_FALSE(HasTemporaries(out));
  }
  {  // workprec: nothing of a study that did not finish
    const fs::path out = FreshDir("sig_workprec");
    const pid_t pid = Spawn({"workprec", "--no-plots", "--quiet", "--out", out.string()});
    ASSERT_TRUE(WaitForHandler(pid, SIGTERM));
    ::usleep(200000);
    ::kill(pid, SIGTERM);
    EXPECT_EQ(Wait(pid), 143);
    EXPECT_FALSE(fs::exists(out / "workprec.csv"));
    EXPECT_FALSE(HasTemporaries(out));
  }
  {  // reproduce: no table, report or figure of a study that did not finish
    const fs::path out = FreshDir("sig_repro");
    const pid_t pid =
        Spawn({"reproduce", "--threads", "1", "--no-plots", "--quiet", "--out", out.string()});
    ASSERT_TRUE(WaitForHandler(pid, SIGTERM));
    ::usleep(200000);
    ::kill(pid, SIGTERM);
    EXPECT_EQ(Wait(pid), 143);
    EXPECT_FALSE(fs::exists(out / "report.md"));
    EXPECT_FALSE(fs::exists(out / "table3.csv"));
    EXPECT_FALSE(HasTemporaries(out));
  }
}

TEST(Cli, TuneSigintWritesBestSoFarAndResumeFinishes) {
  const fs::path dir = FreshDir("tune_sigint");
  fs::create_directories(dir);
  const std::vector<std::string> common = {"tune",    "--controller", "nnbsmc", "--set",
                                           "sim.T=2", "--population", "8",      "--generations",
                                           "40",      "--refine",     "none",   "--holdout-seeds",
                                           "0",       "--threads",    "2",      "--quiet"};
  auto spawn = [&](const std::string& out, bool resume) {
    std::vector<std::string> args = common;
    args.push_back("--out");
    args.push_back(out);
    if (resume) args.push_back("--resume");
    return Spawn(args, /*quiet_stderr=*/false);
  };
  auto wait_code = [](pid_t pid) { return Wait(pid); };
  const std::string part = (dir / "part.ini").string();
  const pid_t pid = spawn(part, false);
  // Interrupt once the third generation's checkpoint is on disk.
  for (int i = 0; i < 600; ++i) {
    const std::string ck = Slurp(dir / "part.checkpoint.json");
    if (ck.find("\"generation\": 2,") != std::string::npos) break;
    ::usleep(20000);
  }
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_code(pid), 130);
  const std::string gains = Slurp(dir / "part.ini");
  EXPECT_NE(gains.find("INTERRUPTED: best so far"), std::string::npos) << gains.substr(0, 200);
  EXPECT_NE(gains.find("[controller]"), std::string::npos);
  // The checkpoint is a complete one (it parses as the last complete generation).
  EXPECT_EQ(wait_code(spawn(part, true)), 0);
  EXPECT_EQ(wait_code(spawn((dir / "full.ini").string(), false)), 0);

  EXPECT_EQ(GainsBody(Slurp(dir / "part.ini")), GainsBody(Slurp(dir / "full.ini")));
  EXPECT_EQ(Slurp(dir / "part.ini").find("INTERRUPTED"), std::string::npos);
}

}  // namespace

namespace {

// One way in: the inputs that were read without the checks config files get — a --scenarios
// file and a --resume checkpoint — refuse a FIFO (it hung), /dev/zero (read to 2.1 GB), a folder
// (reported as "empty") and a NUL byte, at once with exit 2 and one line; a scenarios file with
// CRLF line ends reads as LF (the suite reader's policy).
TEST(Reliability, EveryInputFileGoesThroughTheOneOpener) {
  const fs::path dir = fs::temp_directory_path() / "smclab_one_way_in";
  fs::remove_all(dir);
  fs::create_directories(dir / "folder");
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const char with_nul[] = "set,first_seed,seeds,profiles,configs\0x";
  std::ofstream(dir / "nul.csv") << std::string(with_nul, sizeof with_nul - 1);
  const std::string tune =
      "tune --controller nnbsmc --set sim.T=0.2 --population 4 --generations 1 --refine none "
      "--quiet ";
  for (const std::string& bad :
       {fifo, std::string("/dev/zero"), (dir / "folder").string(), (dir / "nul.csv").string()}) {
    const Outcome r = RunSmclab(tune + "--scenarios " + bad + " --out " + (dir / "g.ini").string());
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("scenarios '" + bad + "'"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "g.ini"));
  }
  // A checkpoint that is a FIFO or a device, given to --resume.
  for (const std::string& bad : {fifo, std::string("/dev/zero")}) {
    fs::remove(dir / "h.checkpoint.json");
    fs::create_symlink(bad, dir / "h.checkpoint.json");
    const Outcome r = RunSmclab(tune + "--train-seeds 1 --holdout-seeds 1 --resume --out " +
                                (dir / "h.ini").string());
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  }
  std::ofstream(dir / "crlf.csv") << "set,first_seed,seeds,profiles,configs\r\ntrain,1,1,-,-\r\n"
                                  << "holdout,1001,1,-,-\r\n";
  const Outcome ok = RunSmclab(tune + "--scenarios " + (dir / "crlf.csv").string() + " --out " +
                               (dir / "c.ini").string());
  EXPECT_EQ(ok.code, 0) << ok.err;
  fs::remove_all(dir);
}

}  // namespace
