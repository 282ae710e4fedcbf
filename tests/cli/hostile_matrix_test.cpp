// The hostile-input matrix (docs/reliability.md): the same generic cases applied to every file
// input and every output of every command. A new input or output is one line in its table.
// Every case ends with an exit code in {0, 2, 3, 4, 128 + signal} — never 1, an internal error —
// and a refusal writes nothing: no file of the new result, no folder the command created.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <map>
#include <thread>

#include "cli_util.hpp"

namespace smclab::testing {
namespace {

// --- inputs ------------------------------------------------------------------------------------

/// A file input of a command: `args` with {F} for the file and {O} for the output folder,
/// `valid` a content the command accepts, `output` one of the command's outputs (relative to
/// {O}) to give as the input in the "same path as an output" case ("" where it writes none).
struct Input {
  std::string name, args, valid, output;
};

std::string SourceFile(const std::string& rel) { return Slurp(fs::path(SMCLAB_SOURCE_DIR) / rel); }

const char* kSimArgs =
    "simulate --controller pd-gravity --set sim.T=0.2 --set metrics.window_start=0.1 --quiet ";
const char* kTuneArgs =
    "tune --controller nnbsmc --set sim.T=0.2 --set metrics.window_start=0.1 --population 4 "
    "--generations 1 --refine none --quiet ";

std::vector<Input> Inputs() {
  const std::string suite =
      "name,preset,gains,sets,what\nPD,pd-gravity,-,sim.T=0.2 metrics.window_start=0.1,pd\n";
  return {
      {"simulate_config", std::string(kSimArgs) + "--config {F} --out {O}", "[sim]\nT = 0.2\n",
       "metrics.json"},
      {"simulate_mass_table", std::string(kSimArgs) + "--set mass.table={F} --out {O}",
       "t,m1,m2\n0,1,3\n10,1,3\n", "timeseries.csv"},
      {"simulate_reference_table",
       std::string(kSimArgs) + "--set ref.kind=table --set ref.table={F} --out {O}",
       "t,q1,q2\n0,0,0\n1,0.1,0.1\n2,0,0\n", "timeseries.csv"},
      {"robot_model", "robot --model {F}", SourceFile("data/robots/two_link_paper.ini"), ""},
      {"tune_config", std::string(kTuneArgs) + "--holdout-seeds 0 --config {F} --out {O}/g.ini",
       "[sim]\nT = 0.2\n", "g.history.json"},
      {"tune_scenarios", std::string(kTuneArgs) + "--scenarios {F} --out {O}/g.ini",
       "set,first_seed,seeds,profiles,configs\ntrain,1,1,-,-\n", "g.checkpoint.json"},
      {"bench_suite",
       "bench --seeds 1 --profiles constant --switching exact --no-plots --quiet --suite {F} "
       "--out {O}",
       suite, "bench.csv"},
      {"bench_config",
       "bench --configs pd-gravity --seeds 1 --profiles constant --switching exact --no-plots "
       "--quiet --set sim.T=0.2 --set metrics.window_start=0.1 --config {F} --out {O}",
       "[sim]\nT = 0.2\n", "bench.md"},
      {"workprec_mass_table",
       "workprec --cases smooth --methods erk --rtols 1e-3 --repeats 1 --no-plots --quiet "
       "--set sim.T=0.2 --set mass.table={F} --out {O}",
       "t,m1,m2\n0,1,3\n10,1,3\n", "workprec.csv"},
  };
}

enum class Hostile { kFolder, kFifo, kDevZero, kOversize, kCrlf, kNul, kNotUtf8, kOutput };
const char* Name(Hostile h) {
  switch (h) {
    case Hostile::kFolder:
      return "folder";
    case Hostile::kFifo:
      return "fifo";
    case Hostile::kDevZero:
      return "dev_zero";
    case Hostile::kOversize:
      return "oversize";
    case Hostile::kCrlf:
      return "crlf";
    case Hostile::kNul:
      return "nul";
    case Hostile::kNotUtf8:
      return "not_utf8";
    default:
      return "an_output";
  }
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = s.find(from, at)) != std::string::npos; at += to.size()) {
    s.replace(at, from.size(), to);
  }
  return s;
}

/// Makes the hostile file for `h` and returns its path ("" when the case does not apply).
std::string MakeHostile(const Input& in, Hostile h, const fs::path& dir, const fs::path& out) {
  const fs::path f = dir / "input";
  switch (h) {
    case Hostile::kFolder:
      fs::create_directories(f);
      return f.string();
    case Hostile::kFifo:
      return ::mkfifo(f.c_str(), 0644) == 0 ? f.string() : "";
    case Hostile::kDevZero:
      return "/dev/zero";
    case Hostile::kOversize: {
      std::ofstream o(f);
      const std::string line(1023, '#');
      for (int i = 0; i < 17 * 1024; ++i) o << line << "\n";  // 17 MiB of comment lines
      return f.string();
    }
    case Hostile::kCrlf:
      std::ofstream(f, std::ios::binary) << Replace(in.valid, "\n", "\r\n");
      return f.string();
    case Hostile::kNul:
      std::ofstream(f, std::ios::binary) << in.valid << std::string(1, '\0') << "\n";
      return f.string();
    case Hostile::kNotUtf8:
      std::ofstream(f, std::ios::binary) << in.valid << "# caf\xe9 \xff\xfe\n";
      return f.string();
    case Hostile::kOutput: {
      if (in.output.empty()) return "";
      fs::create_directories(out);
      std::ofstream(out / in.output, std::ios::binary) << in.valid;
      return (out / in.output).string();
    }
  }
  return "";
}

struct InputCase {
  Input input;
  Hostile hostile;
};
void PrintTo(const InputCase& c, std::ostream* os) {
  *os << c.input.name << "/" << Name(c.hostile);
}

class HostileInput : public ::testing::TestWithParam<InputCase> {};

TEST_P(HostileInput, ExitsCleanlyAndWritesNothingWhenRefused) {
  const InputCase& c = GetParam();
  const fs::path dir = FreshDir("hostile_in");
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  const std::string file = MakeHostile(c.input, c.hostile, dir, out);
  if (file.empty()) GTEST_SKIP() << "does not apply";
  const std::string before = c.hostile == Hostile::kOutput ? Slurp(file) : "";
  const std::string args =
      Replace(Replace(c.input.args, "{F}", "'" + file + "'"), "{O}", out.string());
  // A FIFO nobody writes would block a reader for ever: the command must not open it.
  const Outcome r = RunSmclab(args, "timeout 60 ");
  switch (c.hostile) {
    case Hostile::kCrlf:  // read as LF
      EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
      break;
    case Hostile::kNotUtf8:  // kept as it is: a comment, or a cell refused by its reader
      EXPECT_TRUE(r.code == 0 || r.code == 2) << args << "\n" << r.err;
      break;
    default:
      EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
      EXPECT_EQ(Lines(r.err), 1) << r.err;
      break;
  }
  if (r.code == 2) {
    // Nothing of a result: no output folder, or (an input given at an output's path) that
    // input unchanged and alone there.
    if (c.hostile == Hostile::kOutput) {
      EXPECT_EQ(Slurp(file), before) << "the input was overwritten";
      EXPECT_NE(r.err.find("one of this run's"), std::string::npos) << r.err;
      int files = 0;
      for (const auto& e : fs::recursive_directory_iterator(out)) files += e.is_regular_file();
      EXPECT_EQ(files, 1) << "a refused run wrote into " << out;
    } else {
      EXPECT_FALSE(fs::exists(out)) << "a refused run created " << out;
    }
  }
  fs::remove_all(dir);
}

std::vector<InputCase> InputCases() {
  std::vector<InputCase> out;
  for (const Input& in : Inputs()) {
    for (Hostile h : {Hostile::kFolder, Hostile::kFifo, Hostile::kDevZero, Hostile::kOversize,
                      Hostile::kCrlf, Hostile::kNul, Hostile::kNotUtf8, Hostile::kOutput}) {
      if (h == Hostile::kOutput && in.output.empty()) continue;  // writes nothing (robot)
      out.push_back({in, h});
    }
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Matrix, HostileInput, ::testing::ValuesIn(InputCases()),
                         [](const ::testing::TestParamInfo<InputCase>& info) {
                           return info.param.input.name + "_" + Name(info.param.hostile);
                         });

// --- outputs -----------------------------------------------------------------------------------

/// A command and its outputs (relative to {O}): each, made a folder beforehand, must stop the
/// command before any work with nothing of its result written.
struct Output {
  std::string name, args;
  std::vector<std::string> targets;
};

std::vector<Output> Outputs() {
  const std::string nsga2 =
      "tune --controller nnbsmc --algorithm nsga2 --objectives rms,chatter --population 4 "
      "--generations 1 --holdout-seeds 0 --set sim.T=0.2 --set metrics.window_start=0.1 --quiet "
      "--out {O}/g.ini";
  return {
      {"simulate", std::string(kSimArgs) + "--out {O}", {"timeseries.csv", "metrics.json"}},
      {"tune",
       std::string(kTuneArgs) + "--holdout-seeds 0 --out {O}/g.ini",
       {"g.ini", "g.history.json", "g.checkpoint.json"}},
      {"tune_nsga2", nsga2, {"g.pareto.csv", "g.pareto.png", "g.history.json"}},
      {"bench",
       "bench --configs pd-gravity --seeds 1 --profiles constant --switching exact --quiet "
       "--set sim.T=0.2 --set metrics.window_start=0.1 --out {O}",
       {"bench_runs.csv", "bench.csv", "bench.md", "pareto.png"}},
      {"workprec",
       "workprec --cases smooth --methods erk --rtols 1e-3 --repeats 1 --quiet --set sim.T=0.2 "
       "--out {O}",
       {"workprec.csv", "workprec.md", "workprec.png"}},
      {"reproduce",
       "reproduce --set sim.T=0.1 --seeds 1 --quiet --out {O}",
       {"table3.csv", "report.md", "practical.csv"}},
  };
}

struct OutputCase {
  Output output;
  std::string target;
};
void PrintTo(const OutputCase& c, std::ostream* os) { *os << c.output.name << " " << c.target; }

class HostileOutput : public ::testing::TestWithParam<OutputCase> {};

TEST_P(HostileOutput, AFolderAtATargetStopsTheCommandBeforeAnyWork) {
  const OutputCase& c = GetParam();
  const fs::path out = FreshDir("hostile_out");
  fs::create_directories(out / c.target);
  const Outcome r = RunSmclab(Replace(c.output.args, "{O}", out.string()), "timeout 120 ");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("is a folder"), std::string::npos) << r.err;
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (!e.is_directory()) left.push_back(e.path().string());
  }
  EXPECT_TRUE(left.empty()) << "written: " << left.front();
  fs::remove_all(out);
}

std::vector<OutputCase> OutputCases() {
  std::vector<OutputCase> out;
  for (const Output& o : Outputs()) {
    for (const std::string& t : o.targets) out.push_back({o, t});
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Matrix, HostileOutput, ::testing::ValuesIn(OutputCases()),
                         [](const ::testing::TestParamInfo<OutputCase>& info) {
                           std::string t = info.param.output.name + "_" + info.param.target;
                           for (char& ch : t) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return t;
                         });

// Every CSV a command writes has as many fields in each row as in its header, and a finished
// command leaves no lock, temporary or staging folder beside its result.
TEST(HostileMatrix, EveryCsvIsRectangularAndNothingIsLeftBeside) {
  for (const Output& o : Outputs()) {
    if (o.name == "reproduce") continue;  // its tables: Cli.ReproduceShortHorizon...
    const fs::path out = FreshDir("rect_" + o.name);
    const Outcome r = RunSmclab(Replace(o.args, "{O}", out.string()) +
                                (o.name == "simulate" ? "" : " --no-plots"));
    ASSERT_EQ(r.code, 0) << o.name << ": " << r.err;
    int csvs = 0;
    for (const auto& e : fs::recursive_directory_iterator(out)) {
      const std::string name = e.path().filename().string();
      EXPECT_EQ(name.find(".lock"), std::string::npos) << e.path();
      EXPECT_EQ(name.find(".tmp."), std::string::npos) << e.path();
      EXPECT_EQ(name.find(".smclab-stage"), std::string::npos) << e.path();
      if (e.path().extension() != ".csv") continue;
      ++csvs;
      std::istringstream in(Slurp(e.path()));
      std::string line;
      std::size_t fields = 0, row = 0;
      while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        const std::size_t n = std::count(line.begin(), line.end(), ',') + 1;
        if (row++ == 0) fields = n;
        EXPECT_EQ(n, fields) << e.path() << " row " << row << ": " << line;
      }
    }
    if (o.name != "tune") {  // the GA writes INI and JSON
      EXPECT_GT(csvs, 0) << o.name;
    }
    fs::remove_all(out);
  }
}

// What an earlier or a killed writer left: a killed tune's temporaries and stage are removed when
// the next writer takes the lock; a rerun with a smaller front leaves no member of the larger
// one; `--out gdir/` (a folder's name) is refused before anything is created; a stopped command
// removes the output folder it created.
TEST(HostileMatrix, WhatEarlierAndKilledWritersLeftIsCleared) {
  const fs::path dir = FreshDir("left_behind");
  fs::create_directories(dir / ".smclab-stage.99999");
  std::ofstream(dir / ".smclab-stage.99999" / "g.ini") << "half";
  std::ofstream(dir / "g.ini.tmp.99999") << "half";
  std::ofstream(dir / "g.checkpoint.json.tmp.99998") << "half";
  const std::string nsga2 =
      "tune --controller nnbsmc --algorithm nsga2 --objectives rms,chatter --generations 2 "
      "--holdout-seeds 0 --set sim.T=0.3 --set metrics.window_start=0.1 --no-plots --quiet "
      "--out " +
      (dir / "g.ini").string();
  ASSERT_EQ(RunSmclab(nsga2 + " --population 12").code, 0);
  for (const char* f : {".smclab-stage.99999", "g.ini.tmp.99999", "g.checkpoint.json.tmp.99998"}) {
    EXPECT_FALSE(fs::exists(dir / f)) << f;
  }
  const auto members = [&] {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir / "g.pareto")) n += e.is_regular_file();
    return n;
  };
  const auto front_rows = [&] {
    return Lines(Slurp(dir / "g.pareto.csv")) - 1;  // the header
  };
  EXPECT_EQ(members(), front_rows());
  std::ofstream(dir / "g.pareto" / "member_99.ini") << "[controller]\n";
  ASSERT_EQ(RunSmclab(nsga2 + " --population 4 --seed 3").code, 0);
  EXPECT_EQ(members(), front_rows()) << "members of the earlier front were left";
  EXPECT_FALSE(fs::exists(dir / "g.pareto" / "member_99.ini"));

  const Outcome slash = RunSmclab(std::string(kTuneArgs) + "--out " + (dir / "gdir/").string());
  EXPECT_EQ(slash.code, 2) << slash.err;
  EXPECT_NE(slash.err.find("is a folder"), std::string::npos) << slash.err;
  EXPECT_FALSE(fs::exists(dir / "gdir"));

  const fs::path out = dir / "stopped";
  const pid_t pid = Spawn({"bench", "--seeds", "3", "--quiet", "--out", out.string()});
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  ::kill(pid, SIGTERM);
  EXPECT_EQ(Wait(pid), 143);
  EXPECT_FALSE(fs::exists(out)) << "a stopped bench left the folder it created";
  // A tuning stopped in its first generation: nothing to write, and its gains' new folder goes.
  const pid_t tune = Spawn({"tune", "--controller", "nnbsmc", "--population", "40", "--quiet",
                            "--out", (dir / "newdir" / "g.ini").string()});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(tune, SIGINT);
  EXPECT_EQ(Wait(tune), 130);
  EXPECT_FALSE(fs::exists(dir / "newdir")) << "a stopped tune left the folder it created";
  fs::remove_all(dir);
}

// A stop inside one of workprec's points: the run in flight ends at its next output point (a
// rosenbrock4 run at a tight tolerance took minutes and did not react), and nothing is written.
TEST(HostileMatrix, AStopInsideAWorkPrecisionPointEndsItAtOnce) {
  const fs::path out = FreshDir("stop_in_point");
  const pid_t pid =
      Spawn({"workprec", "--cases", "smooth", "--methods", "rosenbrock4", "--rtols", "1e-10",
             "--repeats", "1", "--no-plots", "--quiet", "--out", out.string()});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(pid, SIGINT);
  EXPECT_EQ(Wait(pid), 130);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_FALSE(fs::exists(out)) << "a stopped workprec left the folder it created";
}

/// The pid of a running `python3 .../experiments/SCRIPT` whose arguments name `dir`, or 0.
pid_t FindPlotChild(const std::string& script, const std::string& dir) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmd = Slurp(e.path() / "cmdline");
    if (cmd.find(script) != std::string::npos && cmd.find(dir) != std::string::npos) {
      return static_cast<pid_t>(std::stol(pid));
    }
  }
  return 0;
}

// A stop while figures are drawn: the plot child is ended, the command exits 128 + the signal
// with one line (no hint about matplotlib), and the earlier result is byte for byte as it was.
TEST(HostileMatrix, AStopWhileDrawingLeavesTheEarlierResult) {
  const struct {
    std::string name, script;
    std::vector<std::string> args;
  } cases[] = {
      {"bench",
       "plot_bench.py",
       {"bench", "--configs", "pd-gravity,NNBSMC", "--seeds", "1", "--profiles", "constant",
        "--switching", "exact", "--set", "sim.T=0.3", "--quiet", "--out"}},
      {"workprec",
       "plot_workprec.py",
       {"workprec", "--cases", "smooth", "--methods", "erk", "--rtols", "1e-3", "--repeats", "1",
        "--set", "sim.T=0.3", "--quiet", "--out"}},
  };
  for (const auto& c : cases) {
    const fs::path out = FreshDir("stop_plot_" + c.name);
    std::vector<std::string> args = c.args;
    args.push_back(out.string());
    ASSERT_EQ(Wait(Spawn(args)), 0) << c.name;
    std::map<std::string, std::string> before;
    for (const auto& e : fs::directory_iterator(out)) before[e.path().string()] = Slurp(e.path());
    // Run again with other settings (a different result) and stop it while it draws.
    args.insert(args.end() - 2, {"--set", "sim.dt_out=2e-3"});
    const pid_t pid = Spawn(args, /*quiet_stderr=*/true);
    pid_t child = 0;
    for (int i = 0; i < 3000 && child == 0; ++i) {
      child = FindPlotChild(c.script, out.string());
      if (child == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (child == 0) {
      Wait(pid);
      GTEST_SKIP() << c.name << ": the figure was drawn before the test could see its child";
    }
    ::kill(pid, SIGINT);
    EXPECT_EQ(Wait(pid), 130) << c.name;
    std::map<std::string, std::string> after;
    for (const auto& e : fs::directory_iterator(out)) after[e.path().string()] = Slurp(e.path());
    EXPECT_EQ(after, before) << c.name << ": the earlier result changed";
    fs::remove_all(out);
  }
}

}  // namespace
}  // namespace smclab::testing
