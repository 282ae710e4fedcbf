// A tuning request: its one field list read and written as JSON and as a command line, and the
// same request giving the same files whoever runs it — exp::Tune (what the command and the
// Python module call) and reproduce's --retune (exp::Retune, from what a gains file records).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "small_tune.hpp"
#include "smclab/core/error.hpp"
#include "smclab/exp/checkpoint.hpp"
#include "smclab/exp/tune.hpp"
#include "test_files.hpp"

namespace smclab::exp {
namespace {

namespace fs = std::filesystem;

using smclab::testing::Slurp;

/// A gains file without its header: the values that were tuned.
std::string Body(const std::string& ini) {
  std::istringstream is(ini);
  std::string line, out;
  while (std::getline(is, line)) {
    if (line.rfind('#', 0) != 0) out += line + "\n";
  }
  return out;
}

TuneRequest Small(const fs::path& out) { return testing::SmallTuneRequest("nnbsmc", out); }

TEST(TuneRequest, RoundTripsThroughJsonAndTheCommandLine) {
  TuneRequest r = Small("g.ini");
  r.algorithm = TuneAlgorithm::kNsga2;
  r.objectives = {Objective::kRms, Objective::kChatter};
  r.constraint = {{Objective::kRms, 0.15}, {Objective::kRmsWindow, 0.009}};
  r.bound = {"Kv=1:400"};
  r.train_profiles = {"table", "constant"};
  r.aggregate = Aggregate::kWorst;
  r.w_chatter = 1e-3;
  const std::string json = TuneRequestJson(r);
  const TuneRequest back = TuneRequestFromJson(json, "test");
  EXPECT_EQ(TuneRequestJson(back), json);
  // Only what decides what is found is recorded: not where it goes nor on how many threads.
  EXPECT_EQ(json.find("\"out\""), std::string::npos);
  EXPECT_EQ(json.find("\"threads\""), std::string::npos);
  EXPECT_NE(json.find("\"population\":4"), std::string::npos) << json;
  // The command line names the non-default fields, quoted where a shell needs it.
  const std::string line = TuneCommandLine(r);
  EXPECT_EQ(line.rfind("smclab tune --controller nnbsmc --set sim.T=0.3 --algorithm nsga2", 0), 0u)
      << line;
  EXPECT_NE(line.find("--constraint 'rms<=0.15'"), std::string::npos) << line;
  EXPECT_NE(line.find("--train-profiles table,constant"), std::string::npos) << line;
  EXPECT_EQ(line.substr(line.size() - 12), " --out g.ini") << line;
}

TEST(TuneRequest, RefusesWhatItDoesNotKnowNamingTheField) {
  const auto refused = [](const std::string& json) {
    try {
      TuneRequestFromJson(json, "src");
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refused("{\"populaton\": 4}"), "request 'src': unknown field 'populaton'");
  EXPECT_EQ(refused("{\"population\": \"many\"}"),
            "request 'src': population 'many': must be an integer");
  EXPECT_NE(refused("{\"refine\": \"lbfgs\"}").find("refine 'lbfgs': must be one of"),
            std::string::npos);
  EXPECT_NE(refused("{\"seed\": -1}").find("must be an unsigned integer"), std::string::npos);
  EXPECT_NE(refused("[1]").find("not a JSON object"), std::string::npos);
}

// The same request, three ways: a tuning, the retune of its gains file from the request its
// history records, and the retune of a gains file that records only its command line (written
// before requests were recorded). The values tuned, the history and the checkpoint are the
// same bytes.
TEST(TuneRequest, RetuningAGainsFileGivesItsBytes) {
  const fs::path dir = fs::temp_directory_path() / "smclab_retune";
  fs::remove_all(dir);
  fs::create_directories(dir / "old");
  const TuneReport a = Tune(Small(dir / "a.ini"));
  ASSERT_TRUE(a.written);
  Retune((dir / "a.ini").string(), (dir / "b.ini").string(), 1, false);
  for (const char* f : {".history.json", ".checkpoint.json"}) {
    EXPECT_EQ(Slurp(dir / ("b" + std::string(f))), Slurp(dir / ("a" + std::string(f)))) << f;
  }
  EXPECT_EQ(Body(Slurp(dir / "b.ini")), Body(Slurp(dir / "a.ini")));
  // An older gains file: the command line alone (no history beside it).
  fs::copy_file(dir / "a.ini", dir / "old" / "a.ini");
  Retune((dir / "old" / "a.ini").string(), (dir / "c.ini").string(), 2, false);
  EXPECT_EQ(Body(Slurp(dir / "c.ini")), Body(Slurp(dir / "a.ini")));
  EXPECT_EQ(Slurp(dir / "c.history.json"), Slurp(dir / "a.history.json"));
  // NSGA-II: the front and its members as well.
  TuneRequest n = Small(dir / "n.ini");
  n.algorithm = TuneAlgorithm::kNsga2;
  n.objectives = {Objective::kRms, Objective::kChatter};
  n.refine = TuneRequest{}.refine;  // the GA's refinement is refused with NSGA-II
  n.refine_evals = TuneRequest{}.refine_evals;
  n.plots = false;
  ASSERT_TRUE(Tune(n).written);
  Retune((dir / "n.ini").string(), (dir / "m.ini").string(), 1, false);
  EXPECT_EQ(Slurp(dir / "m.pareto.csv"), Slurp(dir / "n.pareto.csv"));
  EXPECT_EQ(Slurp(dir / "m.history.json"), Slurp(dir / "n.history.json"));
  EXPECT_EQ(Body(Slurp(dir / "m.ini")), Body(Slurp(dir / "n.ini")));
  fs::remove_all(dir);
}

// Exact early termination, end to end: a tuning whose candidates stop as soon as they provably
// cannot matter writes the same gains, history and checkpoint, byte for byte, as one that runs
// every candidate to the end — on the default scenario sets and on a weighted cost.
TEST(TuneRequest, EarlyTerminationGivesTheSameFiles) {
  const fs::path dir = fs::temp_directory_path() / "smclab_early_stop";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* weight : {"0", "1e-3"}) {
    TuneRequest r = Small(dir / "a.ini");
    r.train_seeds.reset();
    r.holdout_seeds.reset();  // the default scenario sets
    r.generations = 4;
    r.population = 10;
    r.w_chatter = std::stod(weight);
    ASSERT_TRUE(Tune(r).written);
    r.out = (dir / "b.ini").string();
    r.early_stop = false;
    ASSERT_TRUE(Tune(r).written);
    for (const char* f : {".history.json", ".checkpoint.json"}) {
      EXPECT_EQ(Slurp(dir / ("a" + std::string(f))), Slurp(dir / ("b" + std::string(f))))
          << f << " w_chatter " << weight;
    }
    EXPECT_EQ(Body(Slurp(dir / "a.ini")), Body(Slurp(dir / "b.ini")));
  }
  fs::remove_all(dir);
}

// The tuning says which runs its result needs (TuneHooks::on_required, what
// bench/tune_floor.cpp prices): each ranked GA member once (a later generation's elites are
// copies, not run), each refinement point, each held-out scenario; every reported cost is the
// problem's own for that point, to the bit, and asking changes no file.
TEST(TuneRequest, ReportsEveryRunItsResultNeeds) {
  const fs::path dir = fs::temp_directory_path() / "smclab_required_runs";
  fs::remove_all(dir);
  fs::create_directories(dir);
  TuneRequest r = Small(dir / "a.ini");
  std::vector<RequiredRun> runs;
  TuneHooks hooks;
  hooks.on_required = [&runs](const RequiredRun& run) { runs.push_back(run); };
  const TuneReport report = Tune(r, hooks);
  ASSERT_TRUE(report.written);
  long ga = 0, refine = 0, held = 0;
  for (const RequiredRun& run : runs) {
    ga += run.from == RequiredRun::From::kGa;
    refine += run.from == RequiredRun::From::kRefinement;
    held += run.from == RequiredRun::From::kHeldOut;
  }
  // The last generation's reports are its ranked members (a finite cost) past the elites'
  // copies, in order, with their genes and costs.
  const int elitism = PlanTune(r).ga.elitism;
  const tune::GaState& last = report.state;
  std::vector<const RequiredRun*> in_last;
  for (const RequiredRun& run : runs) {
    if (run.from == RequiredRun::From::kGa && run.generation == last.generation)
      in_last.push_back(&run);
  }
  std::size_t k = 0;
  for (std::size_t i = static_cast<std::size_t>(elitism); i < last.population.size(); ++i) {
    if (!std::isfinite(last.cost[i])) continue;
    ASSERT_LT(k, in_last.size());
    EXPECT_EQ(in_last[k]->u, last.population[i]);
    EXPECT_EQ(in_last[k]->cost, last.cost[i]);
    ++k;
  }
  EXPECT_EQ(k, in_last.size());
  EXPECT_EQ(last.generation, 1);
  EXPECT_GE(ga, 2);
  EXPECT_EQ(refine, report.refine.evaluations);
  EXPECT_EQ(held, 1);
  const Tuning tuning(r);
  for (const RequiredRun& run : runs) {
    if (run.from == RequiredRun::From::kHeldOut) {
      EXPECT_EQ(run.u, report.refine.x);
      continue;
    }
    EXPECT_EQ(run.scenarios.size(), tuning.problem().spec().Training().size());
    EXPECT_EQ(tuning.problem().Evaluate(run.u).cost, run.cost);
  }
  r.out = (dir / "b.ini").string();
  ASSERT_TRUE(Tune(r).written);
  EXPECT_EQ(Slurp(dir / "a.history.json"), Slurp(dir / "b.history.json"));
  EXPECT_EQ(Body(Slurp(dir / "a.ini")), Body(Slurp(dir / "b.ini")));
  fs::remove_all(dir);
}

// The held-out verdict: gains pass when the held-out mean stays within the factor of the
// training score and no held-out run fails; they fail, written and marked, when held-out runs
// fail (here a blow-up bound no held-out run can keep) — the report, the header and the history
// say so.
TEST(TuneRequest, AVerdictIsGivenOnTheHeldOutScenarios) {
  const fs::path dir = fs::temp_directory_path() / "smclab_verdict";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const TuneReport ok = Tune(Small(dir / "ok.ini"));
  EXPECT_EQ(ok.verdict.outcome, TuneVerdict::Outcome::kPass) << ok.verdict.reason;
  EXPECT_NE(Slurp(dir / "ok.ini").find("# verdict: pass: held-out mean"), std::string::npos);
  // Held out on scenarios whose runs all blow up (a state bound of 0.5 rad/s).
  std::ofstream(dir / "tight.ini") << "[sim]\nblowup = 0.5\n";
  std::ofstream(dir / "sets.csv") << "set,first_seed,seeds,profiles,configs\ntrain,1,1,-,-\n"
                                  << "holdout,9,2,-," << (dir / "tight.ini").string() << "\n";
  TuneRequest r = Small(dir / "bad.ini");
  r.train_seeds.reset();
  r.holdout_seeds.reset();
  r.scenarios = (dir / "sets.csv").string();
  const TuneReport bad = Tune(r);
  EXPECT_TRUE(bad.written);
  EXPECT_EQ(bad.verdict.outcome, TuneVerdict::Outcome::kFail);
  EXPECT_EQ(bad.verdict.failed, 2);
  EXPECT_NE(bad.verdict.reason.find("2 of 2 held-out scenarios failed (blow-up 2)"),
            std::string::npos)
      << bad.verdict.reason;
  EXPECT_NE(Slurp(dir / "bad.ini").find("# verdict: FAIL:"), std::string::npos);
  EXPECT_NE(Slurp(dir / "bad.history.json").find("\"outcome\": \"fail\""), std::string::npos);
  // The history lists the scenarios that ran: the set's seeds and profiles, its files by name.
  const auto h = nlohmann::json::parse(Slurp(dir / "bad.history.json")).at("result");
  EXPECT_EQ(h.at("training_scenarios"),
            nlohmann::json::parse(R"([{"seed":1,"profile":"-","configs":[]}])"));
  EXPECT_EQ(h.at("holdout").at("scenarios"),
            nlohmann::json::parse(R"([{"seed":9,"profile":"-","configs":["tight.ini"]},
                                      {"seed":10,"profile":"-","configs":["tight.ini"]}])"));
  EXPECT_EQ(h.at("holdout").at("per_scenario").size(), 2u);
  // No held-out scenarios: no verdict.
  TuneRequest none = Small(dir / "none.ini");
  none.holdout_seeds = 0;
  EXPECT_EQ(Tune(none).verdict.outcome, TuneVerdict::Outcome::kNone);
  fs::remove_all(dir);
}

// With no seed, profile or scenario option a tuning trains and holds out on the committed
// default sets, which share neither a seed nor a profile; any seed option means seeds × profiles.
TEST(TuneRequest, DefaultsToTheCommittedScenarioSets) {
  TuneRequest r;
  r.controller = "nnbsmc";
  const TunePlan plan = PlanTune(r);
  EXPECT_EQ(plan.spec.scenarios_file, kDefaultScenarios);
  const auto train = plan.spec.Training(), held = plan.spec.HeldOut();
  EXPECT_GE(train.size(), 4u);
  EXPECT_GE(held.size(), 10u);
  for (const ScenarioSpec& h : held) {
    for (const ScenarioSpec& t : train) {
      EXPECT_NE(h.seed, t.seed);
      EXPECT_NE(h.profile, t.profile);
    }
  }
  r.train_seeds = 1;  // the paper's single-seed GA
  const TunePlan one = PlanTune(r);
  EXPECT_TRUE(one.spec.scenarios_file.empty());
  EXPECT_EQ(one.spec.Training().size(), 1u);
  EXPECT_EQ(one.spec.HeldOut().size(), 10u);
  r.scenarios = "data/scenarios/tuning_practical.csv";
  EXPECT_THROW(PlanTune(r), std::invalid_argument);  // one or the other
  // An arm from a model file takes the arm's set (no mass profiles: its masses are the file's).
  TuneRequest arm;
  arm.controller = "nnbsmc";
  arm.config = {"data/scenarios/ur5e.ini"};
  EXPECT_EQ(PlanTune(arm).spec.scenarios_file, kDefaultArmScenarios);
}

// The gains file's "use:" line runs the gains as they were tuned: the request's files and its
// settings that are no gene (the surface), not a --set the tuned value overwrote.
TEST(TuneRequest, TheUseLineRunsTheGainsAsTuned) {
  TuneRequest r;
  r.controller = "nnbtsmc";
  r.config = {"a b.ini"};
  r.set = {"controller.surface=nonsingular-terminal", "controller.Kv = 40", "sim.T=3"};
  EXPECT_EQ(SimulateCommandLine(r, {"controller.Kv", "controller.beta"}, "g.ini"),
            "smclab simulate --controller nnbtsmc --config 'a b.ini' --config g.ini "
            "--set controller.surface=nonsingular-terminal --set sim.T=3");
}

TEST(TuneRequest, AGainsFileThatRecordsNothingIsRefused) {
  const fs::path dir = fs::temp_directory_path() / "smclab_retune_none";
  fs::create_directories(dir);
  std::ofstream(dir / "g.ini") << "[controller]\nKv = 40\n";
  EXPECT_THROW(RecordedRequest((dir / "g.ini").string()), core::InputError);
  std::ofstream(dir / "h.ini") << "# command: smclab tune --controller nnbsmc --bogus 3\n";
  EXPECT_THROW(RecordedRequest((dir / "h.ini").string()), core::InputError);
  fs::remove_all(dir);
}

// A checkpoint cannot lie: one whose stored scores were edited and re-sealed (the seal is a
// checksum anyone can recompute) is refused on --resume, because its best (the GA) or its front
// (NSGA-II) is scored again and does not match. The untouched one resumes.
TEST(TuneRequest, AResealedCheckpointIsScoredAgainAndRefused) {
  const fs::path dir = fs::temp_directory_path() / "smclab_resealed";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto reseal = [](const fs::path& path,
                         const std::function<void(nlohmann::ordered_json&)>& edit) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(Slurp(path));
    j.erase("checksum");
    edit(j);
    const std::string fingerprint = j["fingerprint"].get<std::string>();
    std::ofstream(path) << SealedJson(j, fingerprint);
  };
  TuneRequest ga = Small(dir / "g.ini");
  ga.refine = tune::RefineMethod::kNone;
  ga.holdout_seeds = 0;
  ASSERT_TRUE(Tune(ga).written);
  ga.resume = true;
  EXPECT_NO_THROW(Tuning{ga});  // as written: its best scores what it says
  reseal(dir / "g.checkpoint.json", [](nlohmann::ordered_json& j) { j["best_cost"] = 1e-4; });
  try {
    Tuning{ga};
    ADD_FAILURE() << "a re-sealed best cost was trusted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stored best cost (1e-04) is not what its genes score"),
              std::string::npos)
        << e.what();
  }

  TuneRequest ns = Small(dir / "n.ini");
  ns.algorithm = TuneAlgorithm::kNsga2;
  ns.objectives = {Objective::kRms, Objective::kChatter};
  ns.refine = TuneRequest{}.refine;  // the GA's refinement is refused with NSGA-II
  ns.refine_evals = TuneRequest{}.refine_evals;
  ns.holdout_seeds = 0;
  ns.plots = false;
  ASSERT_TRUE(Tune(ns).written);
  ns.resume = true;
  EXPECT_NO_THROW(Tuning{ns});
  reseal(dir / "n.checkpoint.json", [](nlohmann::ordered_json& j) {
    for (auto& e : j["evaluated"]) e["objectives"][0] = 1e-9;  // "rms 1e-9" for every member
  });
  try {
    Tuning{ns};
    ADD_FAILURE() << "a re-sealed front was trusted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("objective 1 (1e-09) is not what its genes score"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

// The fingerprint is a frozen format (docs/formats.md, "Fingerprint"): every committed gains file
// — GA and NSGA-II, the paper's arm and the n-joint ones — names in its header the fingerprint
// its recorded request gives today. A change in what goes into it, or in how a request reaches
// it, would orphan every checkpoint written before; this is where it shows.
TEST(TuneRequest, CommittedGainsCarryTheFingerprintTheirRequestGives) {
  const fs::path root = fs::path(SMCLAB_SOURCE_DIR) / "data" / "gains";
  const fs::path out = fs::temp_directory_path() / "smclab_fingerprints" / "g.ini";
  int checked = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const fs::path& p = entry.path();
    if (p.extension() != ".ini" || p.parent_path().extension() == ".pareto") continue;
    std::string header;
    for (const std::string& line : GainsComments(p.string())) {
      const auto at = line.find("fingerprint ");
      if (at != std::string::npos) header = line.substr(at + 12, line.find(',', at) - at - 12);
    }
    ASSERT_FALSE(header.empty()) << p;
    TuneRequest r = RecordedRequest(p.string());
    r.out = out.string();
    EXPECT_EQ(Tuning(r).fingerprint(), header) << p;
    ++checked;
  }
  EXPECT_GE(checked, 13);
}

}  // namespace
}  // namespace smclab::exp
