// The law registry (include/smclab/control/law.hpp): a law added by one file and one
// registration (super_twisting_law.cpp, registered in this binary only) is a preset, has keys,
// genes and warnings, simulates, tunes and benchmarks as the built-in laws do.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "../exp/small_tune.hpp"
#include "smclab/control/controller_spec.hpp"
#include "smclab/control/law.hpp"
#include "smclab/core/error.hpp"
#include "smclab/exp/bench.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/exp/tune.hpp"

namespace smclab::control {
namespace {

namespace fs = std::filesystem;

TEST(LawRegistry, ARegisteredLawIsAPresetWithKeysAndGenes) {
  const auto presets = Presets();
  EXPECT_TRUE(std::any_of(presets.begin(), presets.end(),
                          [](const Preset& p) { return p.name == "super-twisting"; }));
  const core::ParamSpec* k1 = exp::AllParams().Find("super-twisting.k1");
  ASSERT_NE(k1, nullptr);
  EXPECT_EQ(k1->default_value, "5");
  const core::Config c = exp::ResolveConfig("super-twisting", {}, {"super-twisting.k1=3,4"});
  const ControllerSpec spec = ControllerSpecFromConfig(c);
  EXPECT_EQ(spec.kind, "super-twisting");
  EXPECT_EQ(spec.values.Get("k1")[1], 4.0);
  std::vector<std::string> names;
  for (const Gene& g : DeclareGenes(spec)) names.push_back(g.name);
  EXPECT_EQ(names, (std::vector<std::string>{"Lambda_1", "Lambda_2", "Kv_1", "Kv_2", "k1_1", "k1_2",
                                             "k2_1", "k2_2"}));
  // A gene writes the typed value the factory reads.
  ControllerSpec tuned = spec;
  DeclareGenes(spec)[5].Write(7.5, &tuned);
  EXPECT_EQ(tuned.values.Get("k1")[1], 7.5);
  EXPECT_EQ(DeclareGenes(spec)[5].Read(tuned), 7.5);
}

TEST(LawRegistry, KeysOfAnotherLawAreWarnedAbout) {
  const core::Config a = exp::ResolveConfig("nnbsmc", {}, {"super-twisting.k1=3"});
  const auto wa = UnusedControllerKeys(a, ControllerSpecFromConfig(a));
  ASSERT_EQ(wa.size(), 1u);
  EXPECT_EQ(wa[0], "super-twisting.k1 = '3' (--set) is not used with controller.kind = nn-smc");
  const core::Config b = exp::ResolveConfig("super-twisting", {}, {"controller.Kv=3"});
  const auto wb = UnusedControllerKeys(b, ControllerSpecFromConfig(b));
  ASSERT_EQ(wb.size(), 1u);
  EXPECT_EQ(wb[0], "controller.Kv = '3' (--set) is not used with controller.kind = super-twisting");
  const core::Config own = exp::ResolveConfig("super-twisting", {}, {"super-twisting.Kv=3"});
  EXPECT_TRUE(UnusedControllerKeys(own, ControllerSpecFromConfig(own)).empty());
}

TEST(LawRegistry, BadDefinitionsAreRefused) {
  const auto law = [] {
    LawDefinition l;
    l.kind = "my-law";
    l.params = {
        {"k", "1", "-", "a gain", true, core::Range::Positive(), GeneBounds{0.1, 10, true}}};
    l.make = [](const std::string&, const LawValues&, const plant::Scenario&) {
      return std::unique_ptr<Controller>();
    };
    return l;
  };
  const auto refused = [](LawDefinition l, const std::string& part) {
    try {
      RegisterLaw(std::move(l));
      ADD_FAILURE() << "accepted; expected '" << part << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  LawDefinition dup = law();
  dup.kind = "super-twisting";
  refused(dup, "already registered");
  LawDefinition section = law();
  section.kind = "sim";
  refused(section, "section of smclab's own keys");
  LawDefinition caps = law();
  caps.kind = "MyLaw";
  refused(caps, "lower-case");
  LawDefinition bad_default = law();
  bad_default.params[0].default_value = "-1";
  refused(bad_default, "the default of 'k', '-1', must be");
  LawDefinition bad_gene = law();
  bad_gene.params[0].gene = GeneBounds{-1.0, 10.0, false};
  refused(bad_gene, "gene bounds of 'k'");
  LawDefinition preset = law();
  preset.presets = {{"nnbsmc", "clash", {}}};
  refused(preset, "preset 'nnbsmc' is already registered");
  LawDefinition no_factory = law();
  no_factory.make = nullptr;
  refused(no_factory, "no factory");
  EXPECT_THROW(FindLaw("no-such-law"), core::ConfigError);
}

// The reserved list is what the parameter registry holds (a new section must be added to it).
TEST(LawRegistry, ReservedSectionsAreTheRegistrysOwn) {
  std::set<std::string> sections;
  for (const core::ParamSpec& s : exp::AllParams().specs()) {
    const std::string section = s.key.substr(0, s.key.find('.'));
    bool is_law = false;
    for (const auto& l : Laws()) is_law = is_law || l->kind == section;
    if (!is_law) sections.insert(section);
  }
  const auto& reserved = ReservedSections();
  EXPECT_EQ(sections, std::set<std::string>(reserved.begin(), reserved.end()));
}

// Every preset of every law simulates the paper's scenario to the end, tracking (the same
// check for the built-in laws and the registered one).
class EveryPreset : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryPreset, SimulatesAndTracks) {
  // A law that needs a model file's arm runs the PUMA's scenario (LawDefinition::needs_model).
  std::vector<std::string> files;
  if (PresetNeedsModel(GetParam())) files = {"data/scenarios/puma560.ini"};
  const core::Config c = exp::ResolveConfig(GetParam(), files, {"sim.T=4"});
  const exp::RunResult r = exp::Execute(exp::BuildRun(c));
  ASSERT_TRUE(r.sim.summary.ok) << r.sim.summary.message;
  ASSERT_TRUE(r.has_metrics);
  for (const auto& j : r.metrics.joint) {
    EXPECT_TRUE(std::isfinite(j.rms));
    EXPECT_LT(j.rms_window, 0.05);  // after the transient (metrics.window_start, 2 s)
  }
}

std::vector<std::string> PresetNames() {
  std::vector<std::string> names;
  for (const Preset& p : Presets()) names.push_back(p.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllLaws, EveryPreset, ::testing::ValuesIn(PresetNames()),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// The registered law tunes (its genes through the GA and the refinement, a verdict, a gains
// file under its own section that runs as tuned) and benchmarks.
TEST(LawRegistry, ARegisteredLawTunesAndBenchmarks) {
  const fs::path dir = fs::temp_directory_path() / "smclab_law_registry";
  fs::remove_all(dir);
  fs::create_directories(dir);
  exp::TuneRequest r = testing::SmallTuneRequest("super-twisting", dir / "g.ini");
  r.set = {"sim.T=0.5"};
  r.population = 6;
  const exp::TuneReport rep = exp::Tune(r);
  ASSERT_TRUE(rep.written);
  std::ifstream in(dir / "g.ini");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("[super-twisting]"), std::string::npos) << ss.str();
  const core::Config tuned =
      exp::ResolveConfig("super-twisting", {(dir / "g.ini").string()}, {"sim.T=0.5"});
  EXPECT_NE(tuned.Origin("super-twisting.Kv"), "default");

  std::ofstream(dir / "suite.csv")
      << "name,preset,gains,sets,what\n"
      << "STA,super-twisting,-,-,test law\n"
      << "STAGA,super-twisting," << (dir / "g.ini").string() << ",-,test law tuned\n";
  exp::BenchRequest b;
  b.suite = (dir / "suite.csv").string();
  b.seeds = 1;
  b.profiles = {"constant"};
  b.switching = {"smooth", "sampled"};
  b.set = {"sim.T=0.5"};
  const exp::BenchResult res = exp::RunBench(b);
  ASSERT_EQ(res.summary.size(), 4u);  // no robust term of the simulator's: none + sampled each
  for (const exp::BenchRun& run : res.runs) EXPECT_TRUE(run.ok) << run.config << run.status;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace smclab::control
