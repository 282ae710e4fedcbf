// The controller benchmark: the matrix it plans, its determinism over threads, the Pareto flags,
// and bad input refused before any run.
#include "smclab/exp/bench.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "smclab/core/error.hpp"
#include "smclab/exp/run.hpp"

namespace smclab::exp {
namespace {

BenchRequest Tiny() {
  BenchRequest s;
  s.configs = {"NNBSMC", "NNBBTSMCWGA", "pd-gravity"};
  s.seeds = 2;
  s.profiles = {"constant", "sinusoid"};
  s.switching = {"exact", "smooth", "sampled"};
  s.set = {"sim.T=1"};
  return s;
}

TEST(Bench, PlansTheMatrixAndCollapsesOptionsWithoutARobustTerm) {
  const std::vector<BenchTask> tasks = PlanBench(Tiny());
  // NNBSMC: 3 options; NNBBTSMCWGA (no robust term) and pd-gravity (baseline): none + sampled.
  EXPECT_EQ(tasks.size(), (3u + 2u + 2u) * 2u * 2u);
  int none = 0;
  for (const BenchTask& t : tasks) {
    if (t.switching == "none") {
      ++none;
      EXPECT_NE(t.config, "NNBSMC");
    }
    EXPECT_EQ(t.sets.back(), "noise.seed=" + std::to_string(t.seed));
  }
  EXPECT_EQ(none, 2 * 4);
}

// The actuator-limit and sample-time axes: every option × limit, "sampled" × sample times, each
// a label of its own carrying its settings; the defaults add nothing (the committed benchmark's
// bytes are unchanged, compared by hand).
TEST(Bench, ActuatorLimitAndSampleTimeAreAxesOfTheMatrix) {
  BenchRequest s = Tiny();
  s.configs = {"NNBSMC"};
  s.seeds = 1;
  s.profiles = {"constant"};
  s.switching = {"smooth", "sampled"};
  s.tau_max = {"", "60,20"};
  s.ts = {1e-3, 2e-3};
  const std::vector<BenchTask> tasks = PlanBench(s);
  std::vector<std::string> labels;
  for (const BenchTask& t : tasks) labels.push_back(t.switching);
  EXPECT_EQ(labels, (std::vector<std::string>{"smooth", "smooth tau_max=60/20", "sampled",
                                              "sampled tau_max=60/20", "sampled Ts=0.002",
                                              "sampled Ts=0.002 tau_max=60/20"}));
  auto has = [](const BenchTask& t, const std::string& set) {
    return std::find(t.sets.begin(), t.sets.end(), set) != t.sets.end();
  };
  EXPECT_TRUE(has(tasks[1], "plant.tau_max=60,20"));
  EXPECT_FALSE(has(tasks[0], "plant.tau_max=60,20"));
  EXPECT_TRUE(has(tasks[5], "sim.Ts=0.002"));
  EXPECT_TRUE(has(tasks[5], "plant.tau_max=60,20"));
  s.tau_max = {"-5,1"};
  EXPECT_THROW(PlanBench(s), core::ConfigError);
  s.tau_max = {};
  EXPECT_THROW(PlanBench(s), core::FieldError);
  s.tau_max = {""};
  s.ts = {1e-3, 0.0};
  EXPECT_THROW(PlanBench(s), core::FieldError);
}

std::string Csv(const BenchResult& r) {
  std::ostringstream os;
  for (const BenchRun& b : r.runs) {
    os << b.config << b.switching << b.profile << b.seed << b.ok;
    for (double x : metrics::MetricValues(&b.m)) os << ',' << x;
    os << ',' << b.steps << ',' << b.rhs << '\n';
  }
  return os.str();
}

TEST(Bench, SameResultsOnOneAndTwoThreadsAndParetoIsConsistent) {
  BenchRequest one = Tiny();
  one.threads = 1;
  BenchRequest two = Tiny();
  two.threads = 2;
  const BenchResult a = RunBench(one), b = RunBench(two);
  ASSERT_EQ(a.runs.size(), 28u);
  EXPECT_EQ(Csv(a), Csv(b));
  for (const BenchRun& run : a.runs) {
    EXPECT_TRUE(run.ok) << run.config << " " << run.switching << " " << run.status;
    EXPECT_GT(run.m.joint[0].rms, 0.0);
    EXPECT_GT(run.steps, 0);
  }
  ASSERT_EQ(a.summary.size(), 7u);
  int front = 0;
  for (const BenchSummary& s : a.summary) {
    EXPECT_EQ(s.runs, 4) << s.config;
    front += s.pareto ? 1 : 0;
    // A point on the front is dominated by nobody; one off the front by somebody.
    const double ys = 0.5 * (s.rms[0] + s.rms[1]);  // the paper's arm: two joints
    bool dominated = false;
    for (const BenchSummary& o : a.summary) {
      const double yo = 0.5 * (o.rms[0] + o.rms[1]);
      if (&o != &s && o.mode == s.mode && o.ts == s.ts && yo <= ys && o.tv <= s.tv &&
          (yo < ys || o.tv < s.tv)) {
        dominated = true;
      }
    }
    EXPECT_EQ(s.pareto, !dominated) << s.config << " " << s.switching;
  }
  EXPECT_GE(front, 1);
  // Smoothing the robust term lowers the switching rate of sgn(s) (the chattering it causes).
  const BenchSummary* exact = nullptr;
  const BenchSummary* smooth = nullptr;
  for (const BenchSummary& s : a.summary) {
    if (s.config == "NNBSMC" && s.switching == "exact") exact = &s;
    if (s.config == "NNBSMC" && s.switching == "smooth") smooth = &s;
  }
  ASSERT_TRUE(exact && smooth);
  EXPECT_GT(exact->events, smooth->events);
}

// On a sampled scenario every row runs sampled at the scenario's T_s (or the --ts axis), says
// so, and no row is a copy of another; options with no sampled meaning are refused.
// With no suite and no profiles given, a bench takes its arm's defaults: the paper's suite and
// four mass profiles on the paper's arm; on an arm from a model file the rows that take any arm
// and its configured profile (the paper arm's tuned gains do not fit a 7-joint arm).
TEST(Bench, AnArmTakesItsOwnSuiteAndProfileByDefault) {
  BenchRequest paper;
  const BenchRequest p = WithArmDefaults(paper);
  EXPECT_EQ(p.suite, "data/bench_suite.csv");
  EXPECT_EQ(p.profiles, (std::vector<std::string>{"constant", "payload", "heavy", "sinusoid"}));
  BenchRequest arm;
  arm.config = {"data/scenarios/gen3.ini"};
  arm.seeds = 1;
  const BenchRequest a = WithArmDefaults(arm);
  EXPECT_EQ(a.suite, "data/bench_suite_arm.csv");
  EXPECT_EQ(a.profiles, std::vector<std::string>{"configured"});
  const std::vector<BenchTask> tasks = PlanBench(arm);
  ASSERT_FALSE(tasks.empty());
  for (const BenchTask& t : tasks) EXPECT_EQ(t.joints, 7) << t.config;
  BenchRequest given = arm;  // what is given stays given
  given.suite = "data/bench_suite_puma560.csv";
  EXPECT_EQ(WithArmDefaults(given).suite, "data/bench_suite_puma560.csv");
}

// A suite row's own settings complete its preset: on an arm from a model file its gains are
// read per unit of inertia as the preset's are (the arm suite's Kv = 500 for the non-singular
// surface, as given, puts the Gen3's 0.0006 kg m^2 wrist at gain*Ts/m = 92 and holds three
// joints at their torque limits); on the paper's arm they are the values as written.
TEST(Bench, ARowsOwnGainsAreReadAsItsPresetsOnAnArm) {
  const std::vector<std::string> row = {"controller.surface=nonsingular-terminal",
                                        "controller.Kv=500", "controller.beta=5",
                                        "controller.gamma=1.5"};
  const auto loop_warnings = [](const RunSetup& s) {
    return std::count_if(s.warnings.begin(), s.warnings.end(), [](const std::string& w) {
      return w.find("sampled velocity loop") != std::string::npos;
    });
  };
  const std::vector<std::string> gen3 = {"data/scenarios/gen3.ini"};
  EXPECT_EQ(loop_warnings(BuildRun(ResolveConfig("nnbtsmc", "NNBNTSMC", row, gen3, {}))), 0);
  EXPECT_EQ(loop_warnings(BuildRun(ResolveConfig("nnbtsmc", gen3, row))), 1);
  const core::Config paper_row = ResolveConfig("nnbtsmc", "NNBNTSMC", row, {}, {});
  const core::Config paper_set = ResolveConfig("nnbtsmc", {}, row);
  EXPECT_EQ(paper_row.values(), paper_set.values());
  EXPECT_EQ(paper_row.Origin("controller.Kv"), "preset nnbtsmc + NNBNTSMC");
}

TEST(Bench, ASampledScenarioRunsEveryRowInItsTimeModel) {
  BenchRequest s;
  s.suite = "data/bench_suite_puma560.csv";
  s.config = {"data/scenarios/puma560.ini"};
  s.configs = {"NNBSMC", "pd-gravity"};
  s.seeds = 1;
  s.profiles = {"configured"};
  s.set = {"sim.T=0.4"};
  const std::vector<BenchTask> tasks = PlanBench(s);
  std::vector<std::string> labels;
  for (const BenchTask& t : tasks) {
    labels.push_back(t.config + " " + t.switching);
    EXPECT_EQ(t.mode, "sampled");
    EXPECT_EQ(t.ts, 1e-3);
    EXPECT_EQ(std::count(t.sets.begin(), t.sets.end(), "sim.mode=continuous"), 0);
  }
  EXPECT_EQ(labels, (std::vector<std::string>{"NNBSMC exact", "NNBSMC smooth", "NNBSMC sat",
                                              "pd-gravity none"}));
  const BenchResult r = RunBench(s, tasks);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    EXPECT_EQ(r.runs[i].mode, "sampled");
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_NE(metrics::MetricValues(&r.runs[i].m, 6), metrics::MetricValues(&r.runs[j].m, 6))
          << r.runs[i].switching << " and " << r.runs[j].switching << " are one run";
    }
  }
  const auto [runs_csv, summary_csv] = BenchCsvTables(r);
  EXPECT_EQ(summary_csv.rfind("config,switching,mode,Ts,", 0), 0u);
  EXPECT_NE(BenchMarkdown(s, r).find("| NNBSMC | exact | sampled 1 ms |"), std::string::npos);
  s.ts = {2e-3};
  EXPECT_EQ(PlanBench(s).front().switching, "exact Ts=0.002");
  for (const char* option : {"relay", "sampled"}) {
    s.switching = {option};
    try {
      (void)PlanBench(s);
      ADD_FAILURE() << option << " accepted";
    } catch (const core::FieldError& e) {
      EXPECT_EQ(e.field(), "switching");
      EXPECT_NE(std::string(e.what()).find("sim.mode = sampled"), std::string::npos) << e.what();
    }
  }
}

TEST(Bench, BadInputIsRefusedNamingTheField) {
  auto key_of = [](BenchRequest s) {
    try {
      (void)PlanBench(s);
    } catch (const core::FieldError& e) {
      return e.field() + "=" + e.value();
    } catch (const core::ConfigError& e) {
      return e.key() + "=" + e.value();
    } catch (const core::InputError& e) {
      return std::string("input: ") + e.what();
    }
    return std::string("accepted");
  };
  BenchRequest s = Tiny();
  s.profiles = {"constant", "heavyy"};
  EXPECT_EQ(key_of(s), "profiles=heavyy");
  s = Tiny();
  s.switching = {"exact", "bang"};
  EXPECT_EQ(key_of(s), "switching=bang");
  s = Tiny();
  s.configs = {"NOPE"};
  EXPECT_EQ(key_of(s), "configs=NOPE");
  s = Tiny();
  s.seeds = 0;
  EXPECT_EQ(key_of(s), "seeds=0");
  s = Tiny();
  s.threads = -1;
  EXPECT_EQ(key_of(s), "threads=-1");
  s = Tiny();
  s.max_runs = 0;
  EXPECT_EQ(key_of(s), "max_runs=0");
  s = Tiny();
  s.set = {"controller.nope=1"};
  EXPECT_EQ(key_of(s).substr(0, 15), "controller.nope");
  s = Tiny();
  s.suite = "/nonexistent/suite.csv";
  EXPECT_EQ(key_of(s).substr(0, 6), "input:");
}

// The suite file is user input (fuzz/fuzz_bench_suite.cpp explores it): every malformed line is
// refused naming the table, the line and what is wrong — before, a duplicated name silently
// merged two configurations in the summary, a CRLF file put a CR in every "what" cell, a '|'
// broke bench.md's table, and an unknown preset surfaced later as another message.
TEST(Bench, SuiteFileIsCheckedLineByLine) {
  const std::string head = "name,preset,gains,sets,what\n";
  auto refusal = [&](const std::string& body) {
    try {
      (void)ParseRows(head + body, "suite.csv");
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal("A,nnbsmc,-,-,x\nA,nnbtsmc,-,-,y\n"),
            "table 'suite.csv' line 3: name 'A' appears twice");
  EXPECT_EQ(refusal("A B,nnbsmc,-,-,x\n"),
            "table 'suite.csv' line 2: name 'A B' must be letters, digits and - _ . + only");
  EXPECT_EQ(refusal(",nnbsmc,-,-,x\n"),
            "table 'suite.csv' line 2: name '' must be letters, digits and - _ . + only");
  EXPECT_EQ(refusal("A,nnbsmcc,-,-,x\n").substr(0, 56),
            "table 'suite.csv' line 2: preset 'nnbsmcc' must be one o");
  EXPECT_EQ(refusal("A,nnbsmc,,-,x\n"), "table 'suite.csv' line 2: gains must be a file or '-'");
  EXPECT_EQ(refusal("A,nnbsmc,-,sim.T,x\n"),
            "table 'suite.csv' line 2: setting 'sim.T' must be key=value");
  EXPECT_EQ(refusal("A,nnbsmc,-,-,a | b\n"),
            "table 'suite.csv' line 2: what must not contain '|' (Markdown)");
  EXPECT_EQ(refusal(std::string("A,nnbsmc,-,-,x\0y\n", 18)),
            "table 'suite.csv' line 2: control character in the line");
  EXPECT_EQ(refusal("A,nnbsmc,-,-\n"),
            "table 'suite.csv' line 2: expected 5 fields name,preset,gains,sets,what");
  try {
    (void)ParseRows("name,preset,gains,what\n", "suite.csv");
    ADD_FAILURE() << "a wrong header was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("header must be"), std::string::npos);
  }
  // A CRLF file reads as its LF twin.
  const auto rows = ParseRows("# c\r\n" + std::string("name,preset,gains,sets,what\r\n") +
                                  "A,nnbsmc,-,sim.T=2 noise.seed=4,linear\r\n",
                              "suite.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].what, "linear");
  EXPECT_EQ(rows[0].sets, (std::vector<std::string>{"sim.T=2", "noise.seed=4"}));
  // The committed tables pass.
  for (const char* t :
       {"data/bench_suite.csv", "data/reproduce_rows.csv", "data/reproduce_practical_rows.csv",
        "data/bench_suite_arm.csv", "data/bench_suite_puma560.csv", "data/bench_suite_panda.csv"}) {
    EXPECT_NO_THROW((void)LoadRows(std::string(SMCLAB_SOURCE_DIR) + "/" + t, "")) << t;
  }
}

// An arm from a model file: the same matrix over its own scenario, every table sized by its
// joints, the paper's mass profiles refused for it (its masses do not vary), one arm per matrix.
TEST(Bench, AnArmFromAModelFile) {
  const std::string root = SMCLAB_SOURCE_DIR;
  BenchRequest s;
  s.suite = root + "/data/bench_suite_puma560.csv";
  s.config = {root + "/data/scenarios/puma560.ini"};
  s.configs = {"NNBSMCWGA", "pd-gravity"};
  s.seeds = 1;
  s.switching = {"smooth"};
  s.set = {"sim.T=0.5"};
  s.profiles = {"payload"};
  EXPECT_THROW(PlanBench(s), core::FieldError) << "a paper's mass profile, given, is refused";
  s.profiles = {};  // the arm's default: configured
  const BenchResult r = RunBench(s);
  EXPECT_EQ(r.joints, 6);
  ASSERT_EQ(r.summary.size(), 2u);
  for (const BenchSummary& row : r.summary) {
    EXPECT_EQ(row.failed, 0) << row.config;
    ASSERT_EQ(row.rms.size(), 6u);
    EXPECT_GT(row.rms[5], 0.0);
    // the tool's position error: a mean of the runs' own
    EXPECT_GT(row.task_position, 0.0);
    double sum = 0.0;
    int n = 0;
    for (const BenchRun& b : r.runs) {
      if (b.config != row.config) continue;
      ASSERT_TRUE(b.m.has_task);
      sum += b.m.task.position_rms;
      ++n;
    }
    EXPECT_DOUBLE_EQ(row.task_position, sum / n);
  }
  EXPECT_TRUE(r.task);
  const std::string md = BenchMarkdown(s, r);
  EXPECT_NE(md.find("| RMS6 [rad] |"), std::string::npos);
  EXPECT_NE(md.find("| tool RMS [mm] |"), std::string::npos);
  EXPECT_NE(md.find("summed over the joints"), std::string::npos);
  const std::string out = ::testing::TempDir() + "/bench_arm";
  s.out = out;
  s.plots = false;
  const BenchReport report = Bench(s);
  EXPECT_EQ(report.markdown, md);
  EXPECT_EQ(report.written.size(), 3u);
  std::ifstream f(out + "/bench.csv");
  std::string header;
  std::getline(f, header);
  EXPECT_NE(header.find(",rms6,rms6_sd,rms_worst_profile,task_position_rms,tv,"), std::string::npos)
      << header;
  std::ifstream g(out + "/bench_runs.csv");
  std::getline(g, header);
  EXPECT_NE(header.find(",limit_time6,effort,task_position_rms,task_position_max,"
                        "task_orientation_rms,task_orientation_max,steps,"),
            std::string::npos)
      << header;
}

}  // namespace
}  // namespace smclab::exp
