// The committed reproduction (data/reproduction/, written by `smclab reproduce --out
// data/reproduction`) is what the command produces, and the paper's qualitative claims that our
// full run confirms are held here, so a change that breaks them fails CI.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "smclab/exp/reproduce.hpp"

namespace smclab::exp {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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

TEST(Reproduction, CommittedNumbersAreWhatTheCommandProduces) {
  const fs::path out = fs::temp_directory_path() / "smclab_repro_full";
  fs::remove_all(out);
  ReproduceOptions o;
  o.out = out.string();
  o.plots = false;
  o.threads = 2;
  o.progress = false;
  Reproduce(o);
  EXPECT_EQ(Slurp(out / "table3.csv"), Slurp(kCommitted / "table3.csv"));
  EXPECT_EQ(Slurp(out / "table3.md"), Slurp(kCommitted / "table3.md"));
}

}  // namespace
}  // namespace smclab::exp
