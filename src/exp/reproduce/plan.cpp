// The reproduction planned: its rows, where their gains come from, their configurations.
#include <filesystem>

#include "internal.hpp"
#include "smclab/core/error.hpp"
#include "smclab/exp/run.hpp"

namespace smclab::exp::repro {

namespace fs = std::filesystem;

std::string RetunedPath(const ReproduceOptions& opt, const std::string& committed_relative) {
  const std::string prefix = "data/gains/";
  const std::string rel = committed_relative.rfind(prefix, 0) == 0
                              ? committed_relative.substr(prefix.size())
                              : fs::path(committed_relative).filename().string();
  return opt.out + "/gains/" + rel;
}

Plan PlanRows(const ReproduceOptions& opt, const std::string& rows_csv,
              const std::string& paper_csv) {
  Plan plan;
  plan.rows = LoadRows(plant::ResolveDataPath(rows_csv),
                       paper_csv.empty() ? "" : plant::ResolveDataPath(paper_csv));
  plan.gains_path.resize(plan.rows.size());
  for (std::size_t i = 0; i < plan.rows.size(); ++i) {
    const RowSpec& row = plan.rows[i];
    if (row.gains.empty()) continue;
    const std::string committed = plant::ResolveDataPath(row.gains);
    if (!fs::exists(committed)) {
      throw core::InputError("gains file '" + row.gains + "' for row " + row.name +
                             " is missing (run smclab reproduce --retune, or smclab tune)");
    }
    plan.gains_path[i] = opt.retune ? RetunedPath(opt, row.gains) : committed;
  }
  return plan;
}

core::Config RowConfig(const Plan& plan, std::size_t i, const ReproduceOptions& opt,
                       const std::vector<std::string>& extra, bool with_gains) {
  std::vector<std::string> files;
  if (with_gains && !plan.gains_path[i].empty()) files.push_back(plan.gains_path[i]);
  files.insert(files.end(), plan.scenario_files.begin(), plan.scenario_files.end());
  std::vector<std::string> sets = plan.rows[i].sets;
  sets.insert(sets.end(), opt.set.begin(), opt.set.end());
  sets.insert(sets.end(), extra.begin(), extra.end());
  return ResolveConfig(plan.rows[i].preset, files, sets);
}

Practical PlanPractical(const ReproduceOptions& opt) {
  Practical p;
  p.plan = PlanRows(opt, "data/reproduce_practical_rows.csv", "");
  p.continuous = p.plan;
  p.plan.scenario_files = {plant::ResolveDataPath(kPracticalScenario)};
  return p;
}

}  // namespace smclab::exp::repro
