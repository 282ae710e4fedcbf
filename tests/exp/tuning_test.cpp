#include "smclab/exp/tuning.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/exp/checkpoint.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/exp/tune.hpp"

namespace smclab::exp {
namespace {

namespace fs = std::filesystem;

TuneSpec Spec(const std::string& preset, std::vector<std::string> sets = {}) {
  TuneSpec s;
  s.preset = preset;
  s.sets = std::move(sets);
  return s;
}

TEST(TuningProblem, BlowUpCandidateIsPenalisedNotFatal) {
  const TuningProblem p(Spec("nnbsmc", {"sim.T=1", "sim.blowup=0.5"}));
  const tune::Evaluation e = p.Evaluate(p.BaseGenes());
  EXPECT_TRUE(e.failed);
  EXPECT_TRUE(std::isfinite(e.cost));
  EXPECT_GT(e.cost, 10.0);  // penalty·(1 + unfinished share)
  EXPECT_LT(e.cost, 20.0);
}

// The genes that end on a bound of the box are named, with the bound and which one; a gene
// inside it (or just inside the tolerance) is not.
TEST(TuningProblem, GenesOnABoundAreNamed) {
  const TuningProblem p(Spec("nnbsmc", {"sim.T=1"}));
  std::vector<double> u(p.genes().size(), 0.5);
  EXPECT_EQ(OnBoundsLine(p, u), "");
  u[0] = 1.0;
  u[1] = 1e-7;
  u[2] = 1e-5;  // inside: not on a bound
  const std::string line = OnBoundsLine(p, u);
  EXPECT_EQ(line.rfind("on a bound: 2 of " + std::to_string(u.size()) + " genes (", 0), 0u) << line;
  EXPECT_NE(line.find(p.genes()[0].name + " = " + core::FormatNumber("%.6g", p.genes()[0].hi) +
                      " (upper)"),
            std::string::npos)
      << line;
  EXPECT_NE(line.find(p.genes()[1].name + " = " + core::FormatNumber("%.6g", p.genes()[1].lo) +
                      " (lower)"),
            std::string::npos)
      << line;
  EXPECT_EQ(line.find(p.genes()[2].name + " ="), std::string::npos) << line;
  EXPECT_NE(line.find("docs/practical.md"), std::string::npos);
}

TEST(TuningProblem, BaseGenesReproduceTheBaseConfiguration) {
  // (Gains inside the default bounds: the preset's b and φ lie below them and would be clamped.)
  const std::vector<std::string> sets = {"sim.T=2", "controller.b=6", "controller.phi=0.8"};
  const TuningProblem p(Spec("nnbtsmc", sets));
  bool failed = true;
  const double via_genes = p.ScenarioCost(p.BaseGenes(), 1, &failed);
  EXPECT_FALSE(failed);
  std::vector<std::string> run = sets;
  run.push_back("noise.seed=1");
  const RunSetup s = BuildRun(ResolveConfig("nnbtsmc", {}, run));
  const RunResult r = Execute(s);
  EXPECT_NEAR(via_genes, r.metrics.joint[0].rms + r.metrics.joint[1].rms, 1e-9);
}

// A candidate is scored through the typed path (Gene::Write into the base spec, MakeController
// on the prepared scenario); the gains file the tuner would write for it, read back by the same
// text path `simulate --config` takes, gives the same cost bit for bit — at interior points of
// every gene (log and linear scales, per-joint and scalar), for three controller kinds, with a
// weighted cost too.
TEST(TuningProblem, TypedScoringEqualsTheGainsFileReadBack) {
  const std::string ini =
      (std::filesystem::temp_directory_path() / "smclab_typed_gains.ini").string();
  for (const auto& [preset, weights] : std::vector<std::pair<std::string, bool>>{
           {"nnbtsmc", false}, {"nnbbtsmc", true}, {"pd-gravity", false}}) {
    TuneSpec spec = Spec(preset, {"sim.T=2"});
    if (weights) spec.w_chatter = 1e-3;
    const TuningProblem p(spec);
    std::vector<double> u(p.genes().size());
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = 0.1 + 0.8 * std::fmod(0.37 * (i + 1), 1.0);
    bool failed = true;
    const double typed = p.ScenarioCost(u, 5, &failed);
    ASSERT_FALSE(failed) << preset;
    { std::ofstream(ini) << GainsIni(p, u, {"test"}); }
    const RunSetup s = BuildRun(ResolveConfig(preset, {ini}, {"sim.T=2", "noise.seed=5"}));
    const RunResult r = Execute(s);
    ASSERT_TRUE(r.has_metrics) << preset;
    double text = r.metrics.joint[0].rms + r.metrics.joint[1].rms;
    if (weights) text += 1e-3 * (r.metrics.joint[0].tv_per_s + r.metrics.joint[1].tv_per_s);
    EXPECT_EQ(typed, text) << preset;
    // And the typed spec holds exactly what the file says.
    const control::ControllerSpec from_file =
        control::ControllerSpecFromConfig(ResolveConfig(preset, {ini}, {}));
    for (std::size_t i = 0; i < u.size(); ++i) {
      EXPECT_EQ(p.genes()[i].Read(p.SpecAt(u)), p.genes()[i].Read(from_file))
          << preset << " " << p.genes()[i].name;
      EXPECT_EQ(p.genes()[i].Read(p.SpecAt(u)), p.genes()[i].Decode(u[i]));
    }
  }
  std::filesystem::remove(ini);
}

// Scenario sets from a file: each line is seeds × profiles with its configuration files; the
// mean and the worst aggregate are the mean and the maximum of the per-scenario costs computed
// one by one; a scenario file's controller options reach the controller (the typed path builds
// each scenario's own spec); bad lines name the file, line and field.
TEST(TuningProblem, ScenarioSetsFromAFileAggregateByMeanOrWorst) {
  const fs::path dir = fs::temp_directory_path() / "smclab_scenarios";
  fs::create_directories(dir);
  { std::ofstream(dir / "limit.ini") << "[plant]\ntau_max = 60,20\n"; }
  {
    std::ofstream(dir / "windup.ini")
        << "[plant]\ntau_max = 60,20\n[controller]\nsaturated_adaptation = integrate\n";
  }
  const std::string csv = (dir / "sets.csv").string();
  {
    std::ofstream(csv) << "# comment\nset,first_seed,seeds,profiles,configs\n"
                          "train,3,2,table constant,-\n"
                          "train,3,1,-,"
                       << (dir / "limit.ini").string()
                       << "\n"
                          "train,3,1,-,"
                       << (dir / "windup.ini").string()
                       << "\n"
                          "holdout,900,2,-,-\n";
  }
  const ScenarioSets sets = LoadScenarioSets(csv);
  ASSERT_EQ(sets.train.size(), 6u);  // 2 seeds × 2 profiles, then two single scenarios
  EXPECT_EQ(sets.train[1].seed, 4u);
  EXPECT_EQ(sets.train[2].profile, "constant");
  EXPECT_EQ(sets.holdout.size(), 2u);
  TuneSpec spec = Spec("nnbsmc", {"sim.T=1"});
  spec.scenarios_file = csv;
  spec.train_scenarios = sets.train;
  spec.holdout_scenarios = sets.holdout;
  const TuningProblem mean(spec);
  spec.aggregate = Aggregate::kWorst;
  const TuningProblem worst(spec);
  const std::vector<double> u = mean.BaseGenes();
  const Score each = mean.ScoreOnScenarios(u, sets.train);
  double sum = 0.0, max = 0.0;
  for (double c : each.per_scenario) {
    sum += c;
    max = std::max(max, c);
  }
  EXPECT_EQ(mean.Evaluate(u).cost, sum / 6.0);
  EXPECT_EQ(worst.Evaluate(u).cost, max);
  EXPECT_EQ(each.worst, max);
  // The two limited scenarios differ only by the adaptation policy their file sets.
  EXPECT_NE(each.per_scenario[4], each.per_scenario[5]);
  // A held-out scenario that is also a training one is refused.
  spec.holdout_scenarios = {sets.train[0]};
  EXPECT_THROW(TuningProblem{spec}, std::invalid_argument);
  for (const auto& [text, expect] : std::vector<std::pair<std::string, std::string>>{
           {"set,first_seed,seeds,profiles,configs\ntest,1,1,-,-\n", "line 2: set 'test'"},
           {"set,first_seed,seeds,profiles,configs\ntrain,1,0,-,-\n", "line 2: seeds '0'"},
           {"set,first_seed,seeds,profiles,configs\ntrain,-1,1,-,-\n", "first_seed '-1'"},
           {"seed,profile\ntrain,1,1,-,-\n", "line 1: the header"},
           {"set,first_seed,seeds,profiles,configs\nholdout,1,1,-,-\n", "no train line"}}) {
    { std::ofstream(csv) << text; }
    try {
      LoadScenarioSets(csv);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

// The objectives the tracking criteria are made of: rms_window is the larger link's RMS over the
// window of the run simulate makes, rms_spread the largest over the smallest scenario rms —
// independent of --aggregate — and a constraint on either makes a candidate infeasible.
TEST(TuningProblem, WindowRmsAndSpreadObjectivesAreTheRunsMetrics) {
  TuneSpec spec = Spec("nnbsmc", {"sim.T=2", "metrics.window_start=1"});
  spec.train_seeds = {1, 2};
  spec.objectives = {Objective::kRms, Objective::kRmsWindow, Objective::kRmsSpread};
  const TuningProblem mean(spec);
  spec.aggregate = Aggregate::kWorst;
  const TuningProblem worst(spec);
  const std::vector<double> u = mean.BaseGenes();
  // The candidate's gains as the file the tuner writes (decoded genes: the base values to the
  // last bit or so), run the way simulate runs it.
  const std::string ini = (fs::temp_directory_path() / "smclab_window_gains.ini").string();
  { std::ofstream(ini) << GainsIni(mean, u, {"test"}); }
  double rms[2], win[2];
  for (int k = 0; k < 2; ++k) {
    const RunResult r = Execute(BuildRun(ResolveConfig(
        "nnbsmc", {ini},
        {"sim.T=2", "metrics.window_start=1", "noise.seed=" + std::to_string(k + 1)})));
    ASSERT_TRUE(r.has_metrics);
    rms[k] = r.metrics.joint[0].rms + r.metrics.joint[1].rms;
    win[k] = std::max(r.metrics.joint[0].rms_window, r.metrics.joint[1].rms_window);
  }
  ASSERT_NE(rms[0], rms[1]);
  const tune::MultiEvaluation m = mean.EvaluateObjectives(u);
  const tune::MultiEvaluation w = worst.EvaluateObjectives(u);
  ASSERT_EQ(m.objectives.size(), 3u);
  EXPECT_EQ(m.objectives[1], (win[0] + win[1]) / 2);
  EXPECT_EQ(w.objectives[1], std::max(win[0], win[1]));
  const double spread = std::max(rms[0], rms[1]) / std::min(rms[0], rms[1]);
  EXPECT_EQ(m.objectives[2], spread);
  EXPECT_EQ(w.objectives[2], spread);
  EXPECT_EQ(m.violation, 0.0);
  spec.constraints = {{Objective::kRmsSpread, 0.5 * (1.0 + spread)}};
  EXPECT_GT(TuningProblem(spec).EvaluateObjectives(u).violation, 0.0);
  spec.constraints = {{Objective::kRmsWindow, 2.0 * std::max(win[0], win[1])}};
  EXPECT_EQ(TuningProblem(spec).EvaluateObjectives(u).violation, 0.0);
  fs::remove(ini);
}

// The score-only run (no trajectory, tracking sums on the grid) gives simulate's metric exactly,
// smooth and with located sign events, for a training score and a weighted one alike.
TEST(TuningProblem, ScoreOnlyRunEqualsTheFullRunsMetricBitForBit) {
  for (const std::string sw : {"tanh", "sign"}) {
    const std::vector<std::string> sets = {"sim.T=2", "controller.switching=" + sw};
    const TuningProblem p(Spec("nnbtsmc", sets));
    bool failed = true;
    const double score = p.ScenarioCost(p.BaseGenes(), 7, &failed);
    ASSERT_FALSE(failed);
    std::vector<std::string> full_sets = sets;
    full_sets.push_back("noise.seed=7");
    for (const std::string& a : p.Assignments(p.BaseGenes())) full_sets.push_back(a);
    RunSetup s = BuildRun(ResolveConfig("nnbtsmc", {}, full_sets));
    const RunResult full = Execute(s);
    EXPECT_EQ(score, full.metrics.joint[0].rms + full.metrics.joint[1].rms) << sw;
    s.sim.record_trajectory = false;
    const sim::SimulationResult lean = sim::Simulate(s.scenario, *s.controller, s.sim);
    EXPECT_EQ(lean.trajectory.size(), 0u);
    EXPECT_EQ(lean.tracking.n, static_cast<long>(full.sim.trajectory.size()) - 1);
    EXPECT_EQ(lean.tracking.Rms()[0], full.metrics.joint[0].rms) << sw;
    EXPECT_EQ(lean.tracking.Rms()[1], full.metrics.joint[1].rms) << sw;
    EXPECT_EQ(lean.summary.stats.steps, full.sim.summary.stats.steps) << sw;
  }
}

TEST(TuningProblem, AFewGenerationsBeatTheHandDefaultsOfNnbtsmc) {
  const TuningProblem p(Spec("nnbtsmc", {"sim.T=3", "switch.max_events=20000"}));
  const double hand = p.Evaluate(p.BaseGenes()).cost;
  tune::GaOptions o;
  o.population = 8;
  o.generations = 3;
  o.threads = 2;
  const tune::GaResult r =
      tune::RunGa([&](const std::vector<double>& u) { return p.Evaluate(u); },
                  static_cast<int>(p.genes().size()), o, {}, {}, {p.BaseGenes()});
  EXPECT_LT(r.state.best_cost, hand);
}

TEST(TuningProblem, BoundsAreCheckedAgainstTheParameterDomain) {
  auto with = [](std::vector<std::string> b) {
    TuneSpec s = Spec("nnbtsmc");
    s.bounds = std::move(b);
    return TuningProblem(s);
  };
  EXPECT_NO_THROW(with({"Kv=1:400", "phi1=0.1:0.9"}));
  // Held by value: genes() of a temporary dangled here (found by the ASan build, .ci/sanitize).
  const TuningProblem p = with({"Kv=2:300"});
  const auto& g = p.genes();
  EXPECT_EQ(g[0].lo, 2.0);
  EXPECT_EQ(g[1].hi, 300.0);
  EXPECT_THROW(with({"phi=0:1.2"}), std::invalid_argument);   // φ ∈ (0, 1)
  EXPECT_THROW(with({"Kv=5:5"}), std::invalid_argument);      // lo >= hi
  EXPECT_THROW(with({"Kv=-1:5"}), std::invalid_argument);     // K_v > 0
  EXPECT_THROW(with({"lambda=0:1"}), std::invalid_argument);  // not a terminal-surface gene
  EXPECT_THROW(with({"Kv=1"}), std::invalid_argument);        // malformed
}

// The limits before work cannot change a score, so they are not part of a tuning's fingerprint:
// raising one to let a large run start must not orphan its checkpoint, and adding them did not
// change the fingerprints of checkpoints written before they existed (checked against the
// build of 902a6f1: same fingerprint for the same command). Any key that can change a score does.
TEST(TuningProblem, LimitsAreNotPartOfTheFingerprint) {
  const auto fingerprint = [](const std::vector<std::string>& extra) {
    TuneRequest r;
    r.controller = "nnbsmc";
    r.set = {"sim.T=1"};
    r.train_seeds = 1;  // what the command meant before the default scenario sets
    r.set.insert(r.set.end(), extra.begin(), extra.end());
    const TunePlan plan = PlanTune(r);
    return TuningProblem(plan.spec).Fingerprint(plan.ga);
  };
  const std::string base = fingerprint({});
  // The value the build of 3465908 gave `smclab tune --controller nnbsmc --set sim.T=1`: the
  // fingerprint is a frozen format (docs/formats.md).
  EXPECT_EQ(base, "db9ef8b97b33e4fb");
  EXPECT_EQ(fingerprint({"sim.max_rows=3e7"}), base);
  EXPECT_EQ(fingerprint({"sim.max_restarts=1e9"}), base);
  EXPECT_NE(fingerprint({"sim.dt_out=2e-3"}), base);
  EXPECT_NE(fingerprint({"noise.rate=20"}), base);
}

// A scenario set's fingerprint holds what its files set, not their paths: the same files in
// another folder (a clone elsewhere) give the same fingerprint, an edited file another. (It held
// the resolved paths, absolute when run from outside the repository.)
TEST(TuningProblem, ScenarioFingerprintIsTheFilesContentNotTheirPath) {
  const fs::path root = fs::temp_directory_path() / "smclab_scenario_fp";
  const auto fingerprint = [&](const std::string& folder, const std::string& tau) {
    const fs::path dir = root / folder;
    fs::create_directories(dir);
    std::ofstream(dir / "limit.ini") << "[plant]\ntau_max = " << tau << "\n";
    std::ofstream(dir / "sets.csv") << "set,first_seed,seeds,profiles,configs\ntrain,3,2,-,"
                                    << (dir / "limit.ini").string() << "\nholdout,9,1,-,-\n";
    TuneRequest r;
    r.controller = "nnbsmc";
    r.set = {"sim.T=1"};
    r.scenarios = (dir / "sets.csv").string();
    const TunePlan plan = PlanTune(r);
    return TuningProblem(plan.spec).Fingerprint(plan.ga);
  };
  const std::string a = fingerprint("a", "60,20");
  EXPECT_EQ(fingerprint("elsewhere/b", "60,20"), a);
  EXPECT_NE(fingerprint("c", "60,25"), a);
}

TEST(Checkpoint, RoundTripsAndRefusesAnotherConfiguration) {
  tune::GaState s;
  s.generation = 0;
  s.population = {{0.1, 0.2}, {0.3, 0.123456789012345678}};
  s.cost = {1.0, 0.5};
  s.failed = {0, 1};
  s.best_x = {0.3, 0.123456789012345678};
  s.best_cost = 0.5;
  s.evaluations = 7;
  s.history.push_back({0, 1, 2, 3, 1, 7, 0.5});
  const CheckpointShape shape{2, 2, 5};
  const auto path = (std::filesystem::temp_directory_path() / "smclab_ckpt.json").string();
  std::ofstream(path) << CheckpointJson(s, "abc");
  const tune::GaState r = ReadCheckpoint(path, "abc", shape);
  EXPECT_EQ(r.population, s.population);  // bit-exact doubles
  EXPECT_EQ(r.cost, s.cost);
  EXPECT_EQ(r.failed, s.failed);
  EXPECT_EQ(r.history.size(), 1u);
  EXPECT_THROW(ReadCheckpoint(path, "xyz", shape), core::InputError);
  std::ofstream(path) << "{\"format\": ";
  EXPECT_THROW(ReadCheckpoint(path, "abc", shape), core::InputError);
  EXPECT_THROW(ReadCheckpoint("/nonexistent/ckpt.json", "abc", shape), core::InputError);
  std::filesystem::remove(path);
}

// A checkpoint is untrusted input. Edited by hand, it fails its checksum (a stored cost would
// otherwise go into the gains file's header as the training score); written by smclab but not
// fitting this run — fewer genes than the controller (read past the end of a vector before),
// another population, a generation out of range, a non-finite cost, a gene outside the unit
// cube — it is refused naming the field.
TEST(Checkpoint, RefusesAnEditedOrIllFittingCheckpointNamingTheField) {
  const auto path = (std::filesystem::temp_directory_path() / "smclab_ckpt_bad.json").string();
  auto state = [] {
    tune::GaState s;
    s.generation = 1;
    s.population = {{0.1, 0.2}, {0.3, 0.4}};
    s.cost = {1.0, 0.5};
    s.failed = {0, 0};
    s.best_x = {0.3, 0.4};
    s.best_cost = 0.5;
    s.stall_count = 1;
    s.evaluations = 4;
    s.history = {{0, 1, 1, 1, 0, 2, 0}, {1, 0.5, 0.7, 1, 0, 4, 0}};
    return s;
  };
  const CheckpointShape shape{2, 2, 5};
  auto expect_refused = [&](const std::string& text, const std::string& field) {
    { std::ofstream(path) << text; }
    try {
      ReadCheckpoint(path, "abc", shape);
      ADD_FAILURE() << "accepted, expected: " << field;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  { std::ofstream(path) << CheckpointJson(state(), "abc"); }
  EXPECT_NO_THROW(ReadCheckpoint(path, "abc", shape));
  // Edited by hand: the best cost made smaller.
  std::string text = CheckpointJson(state(), "abc");
  const auto at = text.find("\"best_cost\": 0.5");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string("\"best_cost\": 0.5").size(), "\"best_cost\": 0.001");
  expect_refused(text, "checksum does not match");
  std::string unsealed = CheckpointJson(state(), "abc");
  unsealed.erase(unsealed.find(",\n \"checksum\""), std::string::npos);
  expect_refused(unsealed + "}\n", "no checksum");
  // Sealed, but not this run's.
  tune::GaState s = state();
  s.population[1] = {0.3};
  expect_refused(CheckpointJson(s, "abc"), "field 'population' has a member of 1 genes");
  s = state();
  s.best_x = {0.3, 0.4, 0.5};
  expect_refused(CheckpointJson(s, "abc"), "field 'best_x' has a member of 3 genes");
  s = state();
  s.population.push_back({0.5, 0.5});
  expect_refused(CheckpointJson(s, "abc"), "field 'population' holds 3 members (population = 2)");
  s = state();
  s.generation = 7;
  expect_refused(CheckpointJson(s, "abc"), "field 'generation' is 7 (0 to 4");
  s = state();
  s.cost[0] = -1.0;
  expect_refused(CheckpointJson(s, "abc"), "field 'cost'");
  s = state();
  s.population[0][1] = 1.5;
  expect_refused(CheckpointJson(s, "abc"), "outside the unit cube");
  s = state();
  s.history.pop_back();
  expect_refused(CheckpointJson(s, "abc"), "field 'history' holds 1 generations");
  s = state();
  s.failed[0] = 2;
  expect_refused(CheckpointJson(s, "abc"), "field 'failed' holds 2");
  // Integers that are not: a float was truncated (1.5 read as generation 1, accepted), a literal
  // beyond 64 bits converted with undefined behaviour (fuzz_checkpoint's finding).
  const auto resealed = [&](const std::string& field, const nlohmann::ordered_json& value) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(CheckpointJson(state(), "abc"));
    j.erase("checksum");
    j[field] = value;
    return SealedJson(j, "abc");
  };
  expect_refused(resealed("generation", 1.5), "field 'generation' is 1.5 (an integer in");
  expect_refused(resealed("generation", 1.3333e36), "field 'generation' is 1.3333e+36");
  expect_refused(resealed("evaluations", "4"), "field 'evaluations' is \"4\"");
  expect_refused(resealed("failed", nlohmann::ordered_json::array({0, 0.5})),
                 "field 'failed' is 0.5");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace smclab::exp

namespace smclab::exp {
namespace {

TEST(TuningProblem, TrainingSetIsSeedsTimesMassProfiles) {
  TuneSpec s = Spec("nnbsmc", {"sim.T=6"});  // the default table's payload arrives at 5 s
  s.train_seeds = {1, 2};
  s.profiles = {"table", "constant"};
  const TuningProblem p(s);
  const std::vector<double> u = p.BaseGenes();
  double sum = 0.0;
  bool failed = false;
  for (const char* prof : {"table", "constant"}) {
    for (std::uint64_t seed : {1, 2}) sum += p.ScenarioCost(u, seed, &failed, prof);
  }
  EXPECT_NEAR(p.Evaluate(u).cost, sum / 4.0, 1e-15);
  // The constant profile is a different scenario from the table.
  EXPECT_NE(p.ScenarioCost(u, 1, &failed, "table"), p.ScenarioCost(u, 1, &failed, "constant"));
  EXPECT_EQ(p.ScoreOn(u, {7, 8, 9}).per_scenario.size(), 6u);
  s.profiles = {"fig3"};
  EXPECT_THROW(TuningProblem{s}, core::ConfigError);
}

}  // namespace
}  // namespace smclab::exp
