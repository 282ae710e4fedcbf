// The committed reproduction (data/reproduction/, written by `smclab reproduce --out
// data/reproduction`; a frozen format, docs/formats.md) is what the command produces, and the
// paper's qualitative claims that our full run confirms are held here, so a change that breaks them
// fails CI.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "smclab/exp/reproduce.hpp"
#include "test_files.hpp"

namespace smclab::exp {
namespace {

namespace fs = std::filesystem;

using smclab::testing::Slurp;

/// table3.csv as row → column → text.
std::map<std::string, std::map<std::string, std::string>> ReadTable(const std::string& text) {
  std::map<std::string, std::map<std::string, std::string>> out;
  std::istringstream is(text);
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& s) {
    std::vector<std::string> v;
    std::string item;
    std::istringstream ls(s);
    while (std::getline(ls, item, ',')) v.push_back(item);
    if (!s.empty() && s.back() == ',') v.emplace_back();
    return v;
  };
  while (std::getline(is, line)) {
    const auto cells = split(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    for (std::size_t i = 0; i < cells.size() && i < header.size(); ++i) {
      out[cells[0]][header[i]] = cells[i];
    }
  }
  return out;
}

const fs::path kCommitted = fs::path(SMCLAB_SOURCE_DIR) / "data" / "reproduction";

class CommittedReproduction : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { table_ = ReadTable(Slurp(kCommitted / "table3.csv")); }
  static double V(const std::string& row, const std::string& col) {
    return std::stod(table_.at(row).at(col));
  }
  static std::map<std::string, std::map<std::string, std::string>> table_;
};
std::map<std::string, std::map<std::string, std::string>> CommittedReproduction::table_;

TEST_F(CommittedReproduction, HasEveryRowWithThePapersValues) {
  EXPECT_EQ(table_.size(), 11u);
  EXPECT_EQ(V("NNBSMC", "paper_rms1"), 0.103);
  EXPECT_EQ(V("NNBTSMCWGA", "paper_rms2"), 5.7179e-4);
  for (const auto& [row, cols] : table_) EXPECT_EQ(cols.at("status"), "ok") << row;
}

TEST_F(CommittedReproduction, TerminalGaBelowLinearGaBelowLinearHandOnLink1) {
  EXPECT_LT(V("NNBTSMCWGA", "rms1"), V("NNBSMCWGA", "rms1"));
  EXPECT_LT(V("NNBSMCWGA", "rms1"), V("NNBSMC", "rms1"));
  EXPECT_LT(V("NNBTSMCWGA", "rms2"), V("NNBSMCWGA", "rms2"));
  // Real differences, not noise: apart by more than 2σ over the held-out seeds.
  EXPECT_GT(V("NNBSMCWGA", "rms1_mean") - V("NNBTSMCWGA", "rms1_mean"),
            2 * std::max(V("NNBSMCWGA", "rms1_std"), V("NNBTSMCWGA", "rms1_std")));
}

TEST_F(CommittedReproduction, ProposedControllersReachTheTrajectoryWithinASecond) {
  EXPECT_LT(V("NNBTSMCWGA", "reach"), 1.0);
  EXPECT_LT(V("NNBBTSMCWGA", "reach"), 1.0);
}

TEST_F(CommittedReproduction, GaImprovesOnHandGains) {
  for (const auto& [hand, ga] : std::vector<std::pair<std::string, std::string>>{
           {"NNBSMC", "NNBSMCWGA"}, {"NNBTSMC", "NNBTSMCWGA"}, {"NNBBTSMC", "NNBBTSMCWGA"}}) {
    EXPECT_LT(V(ga, "rms1") + V(ga, "rms2"), V(hand, "rms1") + V(hand, "rms2")) << ga;
  }
  EXPECT_LT(V("NNBSMCWGA", "rms1"), V("NNBSMC", "rms1"));
}

TEST_F(CommittedReproduction, TerminalControllerChattersBacksteppingDoesNot) {
  const double tsmc = V("NNBTSMCWGA", "tv1") + V("NNBTSMCWGA", "tv2");
  const double btsmc = V("NNBBTSMCWGA", "tv1") + V("NNBBTSMCWGA", "tv2");
  EXPECT_GT(tsmc, 3.0 * btsmc);
  // And it holds over the held-out seeds, not only on seed 1.
  EXPECT_GT(V("NNBTSMCWGA", "tv2_mean") - 2 * V("NNBTSMCWGA", "tv2_std"),
            V("NNBBTSMCWGA", "tv2_mean") + 2 * V("NNBBTSMCWGA", "tv2_std"));
}

TEST_F(CommittedReproduction, PaperBoundsCannotReachThePapersTerminalRms) {
  // Erratum E3: under Λ, φ ∈ (0, 1) ideal sliding alone gives RMS_1 >= 0.0898 rad.
  EXPECT_GT(V("NNBTSMCWGA-paper-bounds", "rms1"), 0.0898);
  EXPECT_GT(V("NNBTSMCWGA-paper-bounds", "rms1"), V("NNBTSMCWGA", "paper_rms1"));
}

// The claims are data judged by one function: every check must hold to confirm, some to be
// partly confirmed; a factor scales the other row's value, a bound replaces it; a missing row
// (NaN) makes its check fail, never pass.
TEST(Claims, OneFunctionJudgesThemFromTheirChecks) {
  const std::map<std::string, double> v = {
      {"A/rms1", 1.0}, {"B/rms1", 2.0}, {"A/tv", 10.0}, {"B/tv", 3.0}, {"A/reach", 0.5}};
  const MetricLookup value = [&](const std::string& row, const std::string& metric) {
    const auto it = v.find(row + "/" + metric);
    return it == v.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
  };
  using R = Relation;
  const Claim both{
      "", "", "", {{"A", "rms1", R::kLess, 1, "B", 0}, {"A", "reach", R::kLess, 1, "", 1}}};
  EXPECT_EQ(CheckClaim(both, value).outcome, ClaimOutcome::kConfirmed);
  const Claim one{
      "", "", "", {{"A", "rms1", R::kLess, 1, "B", 0}, {"A", "reach", R::kLess, 1, "", 0.1}}};
  const ClaimVerdict partly = CheckClaim(one, value);
  EXPECT_EQ(partly.outcome, ClaimOutcome::kPartly);
  EXPECT_TRUE(partly.checks[0].holds);
  EXPECT_FALSE(partly.checks[1].holds);
  EXPECT_EQ(partly.checks[1].rhs, 0.1);
  // 10 > 3 × 3 holds, 10 > 4 × 3 does not.
  EXPECT_EQ(CheckClaim({"", "", "", {{"A", "tv", R::kGreater, 3, "B", 0}}}, value).outcome,
            ClaimOutcome::kConfirmed);
  EXPECT_EQ(CheckClaim({"", "", "", {{"A", "tv", R::kGreater, 4, "B", 0}}}, value).outcome,
            ClaimOutcome::kNotConfirmed);
  EXPECT_EQ(CheckClaim({"", "", "", {{"A", "rms1", R::kLess, 1, "missing", 0}}}, value).outcome,
            ClaimOutcome::kNotConfirmed);
  EXPECT_EQ(CheckClaim({"", "", "", {{"missing", "rms1", R::kGreater, 1, "", -1}}}, value).outcome,
            ClaimOutcome::kNotConfirmed);
}

// The paper's claims judged on the committed numbers give what the committed report says.
TEST_F(CommittedReproduction, PaperClaimsOnTheCommittedNumbers) {
  const MetricLookup value = [](const std::string& row, const std::string& metric) {
    if (metric == "rms") return V(row, "rms1") + V(row, "rms2");
    if (metric == "tv") return V(row, "tv1") + V(row, "tv2");
    return V(row, metric);
  };
  const std::vector<Claim>& claims = PaperClaims();
  ASSERT_EQ(claims.size(), 4u);
  const std::string report = Slurp(kCommitted / "report.md");
  const char* words[] = {"**confirmed**", "**partly**", "**not confirmed**"};
  for (std::size_t i = 0; i < claims.size(); ++i) {
    const ClaimVerdict verdict = CheckClaim(claims[i], value);
    const std::string line_start = std::to_string(i + 1) + ". **\"" + claims[i].quote + "\"**";
    const auto at = report.find(line_start);
    ASSERT_NE(at, std::string::npos) << claims[i].quote;
    const std::string line = report.substr(at, report.find('\n', at) - at);
    EXPECT_NE(line.find(words[static_cast<int>(verdict.outcome)]), std::string::npos) << line;
  }
}

TEST(Reproduction, CommittedNumbersAreWhatTheCommandProduces) {
  const fs::path out = fs::temp_directory_path() / "smclab_repro_full";
  fs::remove_all(out);
  ReproduceRequest o;
  o.out = out.string();
  o.plots = false;
  o.threads = 2;
  Reproduce(o);
  EXPECT_EQ(Slurp(out / "table3.csv"), Slurp(kCommitted / "table3.csv"));
  EXPECT_EQ(Slurp(out / "table3.md"), Slurp(kCommitted / "table3.md"));
  for (const char* f : {"practical.csv", "practical_fronts.csv", "practical_comparison.csv"}) {
    EXPECT_EQ(Slurp(out / f), Slurp(kCommitted / f)) << f;
  }
}

// The practical part's committed numbers: every row whose gains were tuned for the practical
// scenario tracks there (RMS over t >= 2 s <= 0.01 per link, whole run within 1.25× of its
// continuous-time value), the paper-scenario GA gains do not, and each surface's front holds at
// least ten members and a larger hypervolume than the weighted-sum GA's results in the same
// objectives.
TEST(CommittedPractical, TunedRowsTrackAndFrontsBeatTheGa) {
  const auto rows = ReadTable(Slurp(kCommitted / "practical.csv"));
  for (const char* row : {"NNBSMCWGA", "NNBTSMCWGA", "NNBBTSMCWGA"}) {
    ASSERT_TRUE(rows.count(row)) << row;
    EXPECT_EQ(rows.at(row).at("tracks"), "1") << row;
    EXPECT_LE(std::stod(rows.at(row).at("rms_window1")), 0.01) << row;
    EXPECT_LE(std::stod(rows.at(row).at("rms_window2")), 0.01) << row;
    EXPECT_LE(std::stod(rows.at(row).at("ratio")), 1.25) << row;
  }
  for (const char* row :
       {"NNBSMCWGA-paper-gains", "NNBTSMCWGA-paper-gains", "NNBBTSMCWGA-paper-gains"}) {
    EXPECT_EQ(rows.at(row).at("tracks"), "0") << row;
  }
  const auto fronts = ReadTable(Slurp(kCommitted / "practical_comparison.csv"));
  EXPECT_EQ(fronts.size(), 3u);
  for (const auto& [row, f] : fronts) {
    EXPECT_GE(std::stoi(f.at("members")), 10) << row;
    EXPECT_EQ(f.at("skipped"), "") << row;
    EXPECT_GT(std::stod(f.at("hv_front")), std::stod(f.at("hv_ga"))) << row;
  }
}

}  // namespace
}  // namespace smclab::exp
