// Gains a controller does not use are reported (docs/reliability.md): a key set by the user that
// the law reads but ignores would otherwise look like a tuning knob that does nothing.
#include <gtest/gtest.h>

#include "smclab/control/controller_spec.hpp"
#include "smclab/exp/run.hpp"

namespace smclab::control {
namespace {

std::vector<std::string> Unused(const std::string& preset, const std::vector<std::string>& sets) {
  const core::Config c = exp::ResolveConfig(preset, {}, sets);
  return UnusedControllerKeys(c, ControllerSpecFromConfig(c));
}

TEST(UnusedKeys, NamesWhatTheLawIgnoresAndNothingElse) {
  // The presets and their own values: nothing to say.
  for (const char* p : {"nnbsmc", "nnbtsmc", "nnbbtsmc", "pd-gravity", "computed-torque"}) {
    EXPECT_TRUE(Unused(p, {}).empty()) << p;
  }
  EXPECT_EQ(Unused("nnbsmc", {"controller.Kp=5"}),
            std::vector<std::string>{
                "controller.Kp = '5' (--set) is not used with controller.kind = nn-smc"});
  EXPECT_EQ(Unused("pd-gravity", {"controller.Kv=3", "controller.Kp=100"}),
            std::vector<std::string>{
                "controller.Kv = '3' (--set) is not used with controller.kind = pd-gravity"});
  EXPECT_EQ(Unused("nnbsmc", {"controller.phi=0.5"}),
            std::vector<std::string>{"controller.phi = '0.5' (--set) is not used with "
                                     "controller.surface = linear"});
  EXPECT_EQ(Unused("nnbtsmc", {"controller.lambda=2"}),
            std::vector<std::string>{"controller.lambda = '2' (--set) is not used with "
                                     "controller.surface = terminal"});
  EXPECT_TRUE(Unused("nnbbtsmc", {"controller.lambda=2", "controller.phi=0.6"}).empty());
  EXPECT_EQ(Unused("nnbsmc", {"controller.switching=sign", "controller.eps=0.01"}),
            std::vector<std::string>{"controller.eps = '0.01' (--set) is not used with "
                                     "controller.switching = sign (no smoothing width)"});
  EXPECT_TRUE(Unused("nnbsmc", {"controller.switching=sat", "controller.eps=0.01"}).empty());
  EXPECT_EQ(Unused("nnbsmc", {"controller.switching=none", "controller.b=3"}),
            std::vector<std::string>{"controller.b = '3' (--set) is not used with "
                                     "controller.switching = none (no robust term)"});
  EXPECT_EQ(Unused("nnbsmc", {"controller.centres=-1,0,1", "controller.spread=2"}),
            std::vector<std::string>{"controller.spread = '2' (--set) is not used with "
                                     "controller.centres (explicit centres)"});
  EXPECT_EQ(Unused("nnbsmc", {"controller.widths=1,2,3,4,5,6,7", "controller.width=4"}),
            std::vector<std::string>{"controller.width = '4' (--set) is not used with "
                                     "controller.widths (one width per neuron)"});
  // The non-singular terminal surface has β and γ, not Λ and φ; the others have no β or γ.
  EXPECT_EQ(Unused("nnbtsmc", {"controller.surface=nonsingular-terminal", "controller.phi=0.6",
                               "controller.beta=3"}),
            std::vector<std::string>{"controller.phi = '0.6' (--set) is not used with "
                                     "controller.surface = nonsingular-terminal"});
  EXPECT_EQ(Unused("nnbtsmc", {"controller.gamma=1.2"}),
            std::vector<std::string>{"controller.gamma = '1.2' (--set) is not used with "
                                     "controller.surface = terminal"});
  // Keys outside controller.* are not the law's to judge.
  EXPECT_TRUE(Unused("nnbsmc", {"sim.T=2", "plant.Fv=0"}).empty());
}

TEST(UnusedKeys, GainsFilesAndWarningsInTheRunRecord) {
  // A gains file's origin is its path; its keys that a --set makes meaningless are named.
  const core::Config c =
      exp::ResolveConfig("nnbsmc", {std::string(SMCLAB_SOURCE_DIR) + "/data/gains/nnbsmc.ini"},
                         {"controller.switching=sign"});
  const exp::RunSetup setup = exp::BuildRun(c);
  ASSERT_EQ(setup.warnings.size(), 1u);
  EXPECT_NE(setup.warnings[0].find("controller.eps = '"), std::string::npos);
  EXPECT_NE(setup.warnings[0].find("data/gains/nnbsmc.ini) is not used"), std::string::npos);
  // And in metrics.json; a run with nothing to say has no "warnings" key (bytes unchanged).
  exp::RunResult none;
  EXPECT_NE(exp::MetricsJson(c, setup, none).find("\"warnings\": ["), std::string::npos);
  const core::Config plain = exp::ResolveConfig("nnbsmc", {}, {});
  EXPECT_EQ(exp::MetricsJson(plain, exp::BuildRun(plain), none).find("warnings"),
            std::string::npos);
}

}  // namespace
}  // namespace smclab::control
