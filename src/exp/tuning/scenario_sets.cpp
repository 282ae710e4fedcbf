// Scenario sets: what a candidate is trained and held out on, as seeds × mass profiles or read
// from a --scenarios file.
#include <charconv>
#include <fstream>
#include <sstream>

#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/limits.hpp"
#include "smclab/exp/tuning.hpp"

namespace smclab::exp {

ScenarioSets LoadScenarioSets(const std::string& path, long max_runs) {
  // One way in (core::ReadTextFile): a regular text file up to 16 MiB without NUL bytes; CRLF
  // line ends read as LF, as the suite reader does.
  std::istringstream in(core::ReadTextFile(path, "scenarios"));
  ScenarioSets sets;
  std::string line;
  int n = 0;
  bool header = false;
  auto words = [](const std::string& text) {
    std::vector<std::string> out;
    std::istringstream is(text);
    std::string w;
    while (is >> w) out.push_back(w);
    if (out.size() == 1 && out[0] == "-") out.clear();
    return out;
  };
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    auto fail = [&](const std::string& why) {
      throw core::InputError("scenarios '" + path + "' line " + std::to_string(n) + ": " + why);
    };
    std::vector<std::string> cells;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!header) {
      if (line != "set,first_seed,seeds,profiles,configs") {
        fail("the header must be 'set,first_seed,seeds,profiles,configs'");
      }
      header = true;
      continue;
    }
    if (cells.size() != 5) fail("expected 5 fields set,first_seed,seeds,profiles,configs");
    std::vector<ScenarioSpec>* target = cells[0] == "train"     ? &sets.train
                                        : cells[0] == "holdout" ? &sets.holdout
                                                                : nullptr;
    if (target == nullptr) fail("set '" + cells[0] + "' must be train or holdout");
    std::uint64_t first = 0;
    int count = 0;
    const auto [p1, e1] =
        std::from_chars(cells[1].data(), cells[1].data() + cells[1].size(), first);
    const auto [p2, e2] =
        std::from_chars(cells[2].data(), cells[2].data() + cells[2].size(), count);
    if (e1 != std::errc() || p1 != cells[1].data() + cells[1].size()) {
      fail("first_seed '" + cells[1] + "' must be an unsigned integer");
    }
    if (e2 != std::errc() || p2 != cells[2].data() + cells[2].size() || count < 1 ||
        count > 100000) {
      fail("seeds '" + cells[2] + "' must be an integer in [1, 100000]");
    }
    std::vector<std::string> profiles = words(cells[3]);
    if (profiles.empty()) profiles.push_back("");
    std::vector<std::string> files;
    for (const std::string& f : words(cells[4])) files.push_back(plant::ResolveDataPath(f));
    // Limits before work: each set's scenarios against --max-runs, before they are made.
    core::CheckPlannedRuns(static_cast<double>(target->size()) +
                               static_cast<double>(count) * static_cast<double>(profiles.size()),
                           max_runs, "scenarios", path + " line " + std::to_string(n),
                           cells[0] + " scenarios: seeds × profiles summed over the lines");
    for (const std::string& p : profiles) {
      for (int k = 0; k < count; ++k) {
        target->push_back({first + static_cast<std::uint64_t>(k), p, files});
      }
    }
  }
  if (!header) throw core::InputError("scenarios '" + path + "': empty (no header)");
  if (sets.train.empty()) throw core::InputError("scenarios '" + path + "': no train line");
  return sets;
}

std::vector<ScenarioSpec> TuneSpec::SeedsTimesProfiles(
    const std::vector<std::uint64_t>& seeds) const {
  std::vector<ScenarioSpec> out;
  for (const std::string& p : profiles.empty() ? std::vector<std::string>{""} : profiles) {
    for (std::uint64_t seed : seeds) out.push_back({seed, p, {}});
  }
  return out;
}

std::vector<ScenarioSpec> TuneSpec::Training() const {
  return train_scenarios.empty() ? SeedsTimesProfiles(train_seeds) : train_scenarios;
}

std::vector<ScenarioSpec> TuneSpec::HeldOut() const {
  return scenarios_file.empty() ? SeedsTimesProfiles(holdout_seeds) : holdout_scenarios;
}

}  // namespace smclab::exp
