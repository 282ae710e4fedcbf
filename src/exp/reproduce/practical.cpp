// The practical part's judgements: which rows track, and the fronts against the GA.
#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "internal.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/csv.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/parallel.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/exp/tune.hpp"
#include "smclab/tune/nsga2.hpp"

namespace smclab::exp::repro {

namespace fs = std::filesystem;

double PracticalRatio(const Practical& p, std::size_t i) {
  const auto& a = p.res[i].m;
  const auto& b = p.cont[i].m;
  return (a.joint[0].rms + a.joint[1].rms) / (b.joint[0].rms + b.joint[1].rms);
}

bool PracticalTracks(const Practical& p, std::size_t i) {
  const RowResult& r = p.res[i];
  return r.has_metrics && p.cont[i].has_metrics && r.summary.ok &&
         r.m.joint[0].rms_window <= kPracticalWindowRms &&
         r.m.joint[1].rms_window <= kPracticalWindowRms && PracticalRatio(p, i) <= kPracticalRatio;
}

namespace {

/// A front as its files hold it: the members' objectives (rms, chatter) and the knee flags
/// from <stem>.pareto.csv, the reference point from its history.
struct Front {
  std::vector<tune::MultiEvaluation> members;
  std::vector<bool> knee;
  std::vector<double> reference;
};

Front ReadFront(const std::string& csv_path, const std::string& hist_path) {
  const std::string text = core::ReadTextFile(csv_path, "front");
  const std::string header = text.substr(0, text.find('\n'));
  const core::NumericTable t = core::ParseNumericCsv(text, csv_path, core::SplitFields(header));
  auto col = [&](const std::string& name) {
    const auto it = std::find(t.header.begin(), t.header.end(), name);
    if (it == t.header.end()) {
      throw core::InputError("front '" + csv_path + "': no column '" + name + "'");
    }
    return static_cast<std::size_t>(it - t.header.begin());
  };
  const std::size_t c_rms = col("rms"), c_ch = col("chatter"), c_knee = col("knee");
  const nlohmann::json h = nlohmann::json::parse(core::ReadTextFile(hist_path, "history"));
  if (h.at("objectives").get<std::vector<std::string>>() !=
      std::vector<std::string>{"rms", "chatter"}) {
    throw core::InputError("front '" + csv_path +
                           "': the practical part compares fronts of objectives rms,chatter");
  }
  Front f;
  f.reference = h.at("reference").get<std::vector<double>>();
  for (const auto& r : t.rows) {
    f.members.push_back({{r[c_rms], r[c_ch]}, 0.0});
    f.knee.push_back(r[c_knee] == 1.0);
  }
  return f;
}

/// The GA's last population and its refined best (its gains file), in unit space.
std::vector<std::vector<double>> GaPoints(const std::string& preset, const std::string& ga_ini,
                                          const std::vector<control::Gene>& genes) {
  const std::string ga_ckpt = CheckpointPathFor(ga_ini);
  std::vector<std::vector<double>> us;
  const nlohmann::json cp = nlohmann::json::parse(core::ReadTextFile(ga_ckpt, "checkpoint"));
  for (const auto& x : cp.at("population")) us.push_back(x.get<std::vector<double>>());
  // The GA's unit space is its own genes' (its history records them): decoded there and encoded
  // in the front's, so that other default bounds do not move its points. A history written
  // before genes were recorded is read in the front's genes.
  const std::string hist = HistoryPathFor(ga_ini);
  const nlohmann::json h = nlohmann::json::parse(core::ReadTextFile(hist, "history"));
  if (h.contains("genes")) {
    const nlohmann::json& ga_genes = h.at("genes");
    if (ga_genes.size() != genes.size()) {
      throw core::InputError("history '" + hist + "': " + std::to_string(ga_genes.size()) +
                             " genes, the front's tuning has " + std::to_string(genes.size()));
    }
    for (auto& u : us) {
      for (std::size_t k = 0; k < genes.size() && k < u.size(); ++k) {
        core::GeneSpec g = genes[k];
        g.lo = ga_genes[k].at("lo").get<double>();
        g.hi = ga_genes[k].at("hi").get<double>();
        g.log = ga_genes[k].at("log").get<bool>();
        u[k] = genes[k].Encode(g.Decode(u[k]));
      }
    }
  }
  const control::ControllerSpec spec =
      control::ControllerSpecFromConfig(ResolveConfig(preset, {ga_ini}, {}));
  std::vector<double> best;
  for (const control::Gene& g : genes) best.push_back(g.Encode(g.Read(spec)));
  us.push_back(best);
  for (const auto& u : us) {
    bool inside = u.size() == genes.size();
    for (double x : u) inside = inside && x >= 0.0 && x <= 1.0;
    if (!inside) {
      throw core::InputError("GA checkpoint '" + ga_ckpt + "': a member is not " +
                             std::to_string(genes.size()) + " genes in [0, 1]");
    }
  }
  return us;
}

/// The GA's points scored in the front's objectives and constraints, into fc and points.
void ScoreGa(const TuningProblem& problem, const std::vector<std::vector<double>>& us,
             const Front& front, const ReproduceOptions& opt, FrontComparison* fc,
             std::vector<FrontPoint>* points) {
  std::vector<tune::MultiEvaluation> ge(us.size());
  if (!core::ParallelFor(
          static_cast<int>(us.size()), opt.threads,
          [&](int k) { ge[k] = problem.EvaluateObjectives(us[k]); }, opt.stop)) {
    throw core::Interrupted("stopped while scoring the GA against the front of " + fc->row +
                            "; no table, report or figure written");
  }
  std::vector<std::vector<double>> feasible;
  for (std::size_t k = 0; k < ge.size(); ++k) {
    const bool ok = ge[k].violation <= 0.0;
    points->push_back({fc->row, "ga", static_cast<int>(k), ge[k].objectives[0], ge[k].objectives[1],
                       k + 1 == ge.size(), ok});
    if (ok) feasible.push_back(ge[k].objectives);
    if (!(ge[k].objectives[0] >= fc->ga_rms)) {
      fc->ga_rms = ge[k].objectives[0];
      fc->ga_chatter = ge[k].objectives[1];
    }
    // Of the feasible GA points, those a front member Pareto-dominates (an infeasible one is
    // dominated by every feasible point by definition: not counted, it says nothing).
    bool dominated = false;
    for (const auto& f : front.members) dominated = dominated || (ok && tune::Dominates(f, ge[k]));
    fc->ga_dominated += dominated ? 1 : 0;
  }
  fc->ga_points = static_cast<int>(ge.size());
  fc->ga_feasible = static_cast<int>(feasible.size());
  fc->hv_ga = tune::Hypervolume(feasible, front.reference);
}

}  // namespace

std::vector<FrontComparison> CompareFronts(const Practical& p, const ReproduceOptions& opt,
                                           std::vector<FrontPoint>* points) {
  std::vector<FrontComparison> out;
  for (std::size_t i = 0; i < p.plan.rows.size(); ++i) {
    const RowSpec& row = p.plan.rows[i];
    const std::string& gains = p.plan.gains_path[i];
    if (gains.empty()) continue;
    const TunePaths paths(gains);
    if (!fs::exists(paths.front_csv) || !fs::exists(paths.history)) continue;  // not a knee
    const Front front = ReadFront(paths.front_csv, paths.history);
    FrontComparison fc;
    fc.row = row.name;
    fc.preset = row.preset;
    fc.gains = row.gains;
    std::vector<std::vector<double>> objectives;
    for (std::size_t k = 0; k < front.members.size(); ++k) {
      const auto& o = front.members[k].objectives;
      objectives.push_back(o);
      points->push_back({row.name, "nsga2", static_cast<int>(k), o[0], o[1], front.knee[k], true});
      if (!(o[0] >= fc.front_rms)) {
        fc.front_rms = o[0];
        fc.front_chatter = o[1];
      }
    }
    fc.members = static_cast<int>(front.members.size());
    fc.hv_front = tune::Hypervolume(objectives, front.reference);
    // The GA's results, scored like the front's candidates.
    const std::string ga_ini =
        plant::ResolveDataPath(std::string(kPracticalGaDir) + "/" + row.preset + ".ini");
    if (!opt.set.empty()) {
      fc.skipped = "--set changes the scenarios the front was scored on";
    } else if (!fs::exists(ga_ini) || !fs::exists(CheckpointPathFor(ga_ini))) {
      fc.skipped = "no GA tuning in " + std::string(kPracticalGaDir);
    }
    if (fc.skipped.empty()) {
      const TuningProblem problem(PlanTune(RecordedRequest(gains)).spec);
      ScoreGa(problem, GaPoints(row.preset, ga_ini, problem.genes()), front, opt, &fc, points);
    }
    out.push_back(fc);
  }
  return out;
}

}  // namespace smclab::exp::repro
