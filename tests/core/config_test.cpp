#include "smclab/core/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/suggest.hpp"
#include "test_files.hpp"

namespace smclab::core {
namespace {

ParamRegistry MakeRegistry() {
  ParamRegistry r;
  r.Add({"a.x", "1", "m", "x"});
  r.Add({"a.v", "1,2", "-", "pair"});
  r.Add({"b.list", "", "-", "list"});
  r.Add({"b.n", "3", "-", "int"});
  return r;
}

using smclab::testing::WriteTemp;

TEST(Config, DefaultsThenFilesInOrderThenSetWins) {
  const ParamRegistry reg = MakeRegistry();
  Config c(reg);
  EXPECT_EQ(c.GetDouble("a.x"), 1.0);
  EXPECT_EQ(c.Origin("a.x"), "default");
  const auto f1 = WriteTemp("smclab_cfg1.ini", "[a]\nx = 2\n[b]\nn = 5\n");
  const auto f2 = WriteTemp("smclab_cfg2.ini", "[a]\nx = 3\n");
  c.MergeIniFile(f1);
  c.MergeIniFile(f2);
  EXPECT_EQ(c.GetDouble("a.x"), 3.0);
  EXPECT_EQ(c.GetInt("b.n", 0, 10), 5);
  c.MergeAssignment("a.x=4.5");
  EXPECT_EQ(c.GetDouble("a.x"), 4.5);
  EXPECT_EQ(c.Origin("a.x"), "--set");
}

TEST(Config, UnknownKeyIsNamed) {
  const ParamRegistry reg = MakeRegistry();
  Config c(reg);
  try {
    c.MergeAssignment("a.nope=1");
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "a.nope");
    EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
  }
  const auto f = WriteTemp("smclab_cfg3.ini", "[a]\ny = 2\n");
  EXPECT_THROW(c.MergeIniFile(f), ConfigError);
}

TEST(Config, DuplicateKeyInOneFileIsRejected) {
  const ParamRegistry reg = MakeRegistry();
  Config c(reg);
  const auto f = WriteTemp("smclab_cfg4.ini", "[a]\nx = 2\nx = 3\n");
  try {
    c.MergeIniFile(f);
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "a.x");
    EXPECT_NE(std::string(e.what()).find("twice"), std::string::npos);
  }
}

TEST(Config, MissingFileAndSyntaxErrorAreInputErrors) {
  const ParamRegistry reg = MakeRegistry();
  Config c(reg);
  EXPECT_THROW(c.MergeIniFile("/nonexistent/smclab.ini"), InputError);
  const auto f = WriteTemp("smclab_cfg5.ini", "[a\nx = 2\n");
  EXPECT_THROW(c.MergeIniFile(f), InputError);
}

TEST(Config, StrictNumbers) {
  const ParamRegistry reg = MakeRegistry();
  Config c(reg);
  for (const char* bad : {"1.5x", "", "nan", "inf", "1e999", "0x", "--1"}) {
    c.Set("a.x", bad, "test");
    EXPECT_THROW(c.GetDouble("a.x"), ConfigError) << bad;
  }
  c.Set("a.x", " 2.5 ", "test");
  EXPECT_EQ(c.GetDouble("a.x"), 2.5);
  c.Set("a.x", "+3", "test");
  EXPECT_EQ(c.GetDouble("a.x"), 3.0);
  c.Set("b.n", "2.5", "test");
  EXPECT_THROW(c.GetInt("b.n", 0, 10), ConfigError);
  c.Set("b.n", "11", "test");
  EXPECT_THROW(c.GetInt("b.n", 0, 10), ConfigError);
}

TEST(Config, RangeMessageNamesKeyValueAndAllowed) {
  const ParamRegistry reg = MakeRegistry();
  Config c(reg);
  c.Set("a.x", "1.5", "test");
  try {
    c.GetDouble("a.x", Range::OpenUnit());
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "key 'a.x' = '1.5': must be a number in (0, 1)");
  }
}

TEST(Config, Vec2AndLists) {
  const ParamRegistry reg = MakeRegistry();
  Config c(reg);
  EXPECT_EQ(c.GetVec2("a.v"), Vec2(1, 2));
  c.Set("a.v", "7", "test");
  EXPECT_EQ(c.GetVec2("a.v"), Vec2(7, 7));
  c.Set("a.v", "1,2,3", "test");
  EXPECT_THROW(c.GetVec2("a.v"), ConfigError);
  c.Set("a.v", "1,-2", "test");
  EXPECT_THROW(c.GetVec2("a.v", Range::Positive()), ConfigError);
  EXPECT_TRUE(c.GetList("b.list").empty());
  c.Set("b.list", "1, 2 ,3", "test");
  EXPECT_EQ(c.GetList("b.list"), (std::vector<double>{1, 2, 3}));
  c.Set("b.list", "1,,3", "test");
  EXPECT_THROW(c.GetList("b.list"), ConfigError);
}

TEST(Config, MalformedAssignment) {
  const ParamRegistry reg = MakeRegistry();
  Config c(reg);
  EXPECT_THROW(c.MergeAssignment("a.x"), FieldError);
  EXPECT_THROW(c.MergeAssignment("=3"), FieldError);
}

TEST(ParamRegistry, DuplicateRegistrationIsAProgrammingError) {
  ParamRegistry r;
  r.Add({"a", "1", "-", ""});
  EXPECT_THROW(r.Add({"a", "2", "-", ""}), std::logic_error);
}

}  // namespace
}  // namespace smclab::core

namespace smclab::core {
namespace {

// "Did you mean": the closest name within a typo's distance, ignoring case; nothing for a name
// far from every candidate.
TEST(Suggest, NamesTheClosestCandidateWithinATyposDistance) {
  const std::vector<std::string> presets = {"nnbsmc", "nnbtsmc", "nnbbtsmc", "pd-gravity"};
  EXPECT_EQ(DidYouMean("nnbsm", presets), " (did you mean 'nnbsmc'?)");
  EXPECT_EQ(DidYouMean("nbtsmc", presets), " (did you mean 'nnbtsmc'?)");
  EXPECT_EQ(DidYouMean("pd-gravtiy", presets), " (did you mean 'pd-gravity'?)");  // a swap
  EXPECT_EQ(DidYouMean("computed", presets), "");
  EXPECT_EQ(DidYouMean("", presets), "");
  EXPECT_EQ(CaseInsensitiveMatch("NNBSMC", presets), "nnbsmc");
  EXPECT_EQ(CaseInsensitiveMatch("NNBSMC", {"nnbsmc", "NnBsMc"}), "");  // ambiguous
  ParamRegistry r;
  r.Add({"sim.T", "20", "s", "horizon"});
  r.Add({"controller.Kv", "50", "-", "gain"});
  Config c(r);
  try {
    c.Set("controler.Kv", "3", "--set");
    FAIL() << "accepted an unknown key";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("(did you mean 'controller.Kv'?)"), std::string::npos)
        << e.what();
  }
  try {
    c.MergeIniText("[sim]\nt = 3\n", "f.ini");
    FAIL() << "accepted an unknown key";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("(did you mean 'sim.T'?)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace smclab::core

namespace smclab::core {
namespace {

// The lock file goes with the lock; while it is held a second writer is refused; a lock file a
// killed writer left is locked and removed in turn.
TEST(OutputLock, ItsFileIsRemovedWithTheLock) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "smclab_lock_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "g.ini").string();
  {
    OutputLock a = OutputLock::File(out);
    EXPECT_TRUE(std::filesystem::exists(out + ".lock"));
    EXPECT_THROW(OutputLock::File(out), InputError);
    OutputLock moved = std::move(a);
    EXPECT_THROW(OutputLock::File(out), InputError);
  }
  EXPECT_FALSE(std::filesystem::exists(out + ".lock"));
  std::ofstream(out + ".lock") << "";  // as a SIGKILLed writer leaves it
  { OutputLock b = OutputLock::File(out); }
  EXPECT_FALSE(std::filesystem::exists(out + ".lock"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace smclab::core
