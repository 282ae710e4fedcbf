#include "smclab/exp/tuning.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "smclab/control/presets.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/json_text.hpp"
#include "smclab/core/random.hpp"
#include "smclab/exp/checkpoint_seal.hpp"
#include "smclab/exp/run.hpp"

namespace smclab::exp {

namespace {

void ApplyBound(const std::string& text, std::vector<control::Gene>* genes) {
  const auto eq = text.find('='), colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos) {
    throw std::invalid_argument("--bound '" + text + "': must be name=lo:hi, e.g. Kv=1:400");
  }
  const std::string name = text.substr(0, eq);
  const auto lo = core::ParseDouble(text.substr(eq + 1, colon - eq - 1));
  const auto hi = core::ParseDouble(text.substr(colon + 1));
  if (!lo || !hi) {
    throw std::invalid_argument("--bound '" + text + "': lo and hi must be finite numbers");
  }
  if (!(*lo < *hi)) {
    throw std::invalid_argument("--bound '" + text + "': lo must be below hi");
  }
  bool matched = false;
  std::string names;
  for (control::Gene& g : *genes) {
    names += (names.empty() ? "" : ", ") + g.name;
    const bool base_match = g.component >= 0 && g.name.substr(0, g.name.size() - 1) == name;
    if (g.name != name && !base_match) continue;
    matched = true;
    if (!g.domain.Contains(*lo) || !g.domain.Contains(*hi)) {
      throw std::invalid_argument("--bound '" + text + "': " + g.name + " (" + g.key +
                                  ") must be " + g.domain.Describe());
    }
    if (g.log && !(*lo > 0.0)) {
      throw std::invalid_argument("--bound '" + text + "': " + g.name +
                                  " is searched on a log scale, lo must be > 0");
    }
    g.lo = *lo;
    g.hi = *hi;
  }
  if (!matched) {
    throw std::invalid_argument("--bound '" + text + "': unknown gene '" + name +
                                "' for this controller (genes: " + names + ")");
  }
}

}  // namespace

ScenarioSets LoadScenarioSets(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::InputError("scenarios '" + path + "': cannot be opened for reading");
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

TuningProblem::TuningProblem(TuneSpec spec)
    : spec_(std::move(spec)), base_(ResolveConfig(spec_.preset, spec_.config_files, spec_.sets)) {
  base_spec_ = control::ControllerSpecFromConfig(base_);
  genes_ = control::DeclareGenes(base_spec_);
  for (const auto& b : spec_.bounds) ApplyBound(b, &genes_);
  if (spec_.train_seeds.empty()) throw std::invalid_argument("tuning needs a training seed");
  if (!(spec_.w_chatter >= 0.0) || !(spec_.w_effort >= 0.0) || !(spec_.penalty > 0.0)) {
    throw std::invalid_argument("--w-chatter and --w-effort must be >= 0, --penalty > 0");
  }
  BuildRun(base_);  // every key of the base configuration, not only the controller's
  train_ = BuildCases(spec_.Training());  // every profile and scenario file builds
  for (const ScenarioSpec& h : spec_.HeldOut()) {
    for (const Case& t : train_) {
      if (h == t.spec) {
        throw std::invalid_argument("held-out scenario (seed " + std::to_string(h.seed) +
                                    ") is also a training scenario");
      }
    }
  }
  // Both corners of the box and the base gains must build (catches a bad bound now).
  (void)control::MakeController(SpecAt(std::vector<double>(genes_.size(), 0.0)),
                                train_.front().scenario);
  (void)control::MakeController(SpecAt(std::vector<double>(genes_.size(), 1.0)),
                                train_.front().scenario);
  (void)control::MakeController(base_spec_, train_.front().scenario);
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

TuningProblem::Case TuningProblem::BuildCase(const ScenarioSpec& sc) const {
  std::vector<std::string> sets = spec_.sets;
  sets.push_back("noise.seed=" + std::to_string(sc.seed));
  if (!sc.profile.empty()) sets.push_back("mass.profile=" + sc.profile);
  std::vector<std::string> files = spec_.config_files;
  files.insert(files.end(), sc.files.begin(), sc.files.end());
  const core::Config config = ResolveConfig(spec_.preset, files, sets);
  Case c{sc, control::ControllerSpecFromConfig(config), plant::ScenarioFromConfig(config),
         sim::SimOptionsFromConfig(config), metrics::MetricsOptionsFromConfig(config)};
  // A scenario file may set controller keys (e.g. saturated_adaptation), not other genes.
  const std::vector<control::Gene> genes = control::DeclareGenes(c.controller);
  bool same = genes.size() == genes_.size();
  for (std::size_t i = 0; same && i < genes.size(); ++i) same = genes[i].name == genes_[i].name;
  if (!same) {
    throw core::InputError("scenario files '" + (sc.files.empty() ? "" : sc.files.front()) +
                           "': change the controller's genes (its kind, surface or switching); "
                           "a scenario may set the plant, the simulation and controller options");
  }
  return c;
}

std::vector<TuningProblem::Case> TuningProblem::BuildCases(
    const std::vector<ScenarioSpec>& scenarios) const {
  std::vector<Case> cases;
  for (const ScenarioSpec& sc : scenarios) cases.push_back(BuildCase(sc));
  return cases;
}

control::ControllerSpec TuningProblem::WithGenes(const std::vector<double>& u,
                                                 control::ControllerSpec spec) const {
  for (std::size_t i = 0; i < genes_.size(); ++i) genes_[i].Write(genes_[i].Decode(u[i]), &spec);
  return spec;
}

control::ControllerSpec TuningProblem::SpecAt(const std::vector<double>& u) const {
  return WithGenes(u, base_spec_);
}

std::vector<std::string> TuningProblem::Assignments(const std::vector<double>& u) const {
  std::map<std::string, std::pair<std::string, std::string>> pairs;  // key → (c0, c1)
  std::vector<std::string> out;
  for (std::size_t i = 0; i < genes_.size(); ++i) {
    const control::Gene& g = genes_[i];
    const std::string v = core::FormatNumber("%.17g", g.Decode(u[i]));
    if (g.component < 0) {
      out.push_back(g.key + "=" + v);
    } else {
      (g.component == 0 ? pairs[g.key].first : pairs[g.key].second) = v;
    }
  }
  for (const auto& [k, p] : pairs) out.push_back(k + "=" + p.first + "," + p.second);
  return out;
}

std::vector<double> TuningProblem::BaseGenes() const {
  std::vector<double> u;
  for (const control::Gene& g : genes_) u.push_back(g.Encode(g.Read(base_spec_)));
  return u;
}

double TuningProblem::CaseCost(const std::vector<double>& u, const Case& c, bool* failed,
                               std::string* status) const {
  const std::unique_ptr<control::Controller> controller =
      control::MakeController(WithGenes(u, c.controller), c.scenario);
  const double T = c.sim.t_final;
  sim::IntegrationSummary summary;
  bool scored = false;  // the run finished with at least one grid point to score
  double cost = 0.0;
  if (spec_.w_chatter == 0.0 && spec_.w_effort == 0.0) {
    // Score only: RMS1 + RMS2 from the tracking sums on the same grid, equal to simulate's
    // metric bit for bit, with no trajectory and no second controller evaluation per grid point.
    sim::SimOptions options = c.sim;
    options.record_trajectory = false;
    const sim::SimulationResult r = sim::Simulate(c.scenario, *controller, options);
    summary = r.summary;
    scored = r.summary.ok && r.tracking.n >= 1;
    const Vec2 rms = r.tracking.Rms();
    cost = rms[0] + rms[1];
  } else {
    const sim::SimulationResult r = sim::Simulate(c.scenario, *controller, c.sim);
    summary = r.summary;
    scored = r.summary.ok && r.trajectory.size() >= 2;
    if (scored) {
      const metrics::Metrics m = metrics::ComputeMetrics(r.trajectory, c.metrics);
      cost = m.joint[0].rms + m.joint[1].rms;
      cost += spec_.w_chatter * (m.joint[0].tv_per_s + m.joint[1].tv_per_s);
      cost += spec_.w_effort * m.effort;
    }
  }
  if (!scored) {
    *failed = true;
    if (status) *status = sim::ToString(summary.status);
    // Graded so that the GA still sees which failures got further.
    return spec_.penalty * (1.0 + (T - summary.t_end) / T);
  }
  if (!std::isfinite(cost)) {
    *failed = true;
    if (status) *status = "non-finite-cost";
    return 2.0 * spec_.penalty;
  }
  *failed = false;
  return cost;
}

tune::MultiEvaluation TuningProblem::CasesObjectives(const std::vector<double>& u,
                                                     const std::vector<Case>& cases) const {
  constexpr std::size_t kAll = kObjectiveNames.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<double, kAll> agg{};  // every objective, aggregated over the completed runs
  tune::MultiEvaluation e;
  int completed = 0;
  double rms_lo = 0.0, rms_hi = 0.0;  // for rms_spread
  for (const Case& c : cases) {
    const auto controller = control::MakeController(WithGenes(u, c.controller), c.scenario);
    const sim::SimulationResult r = sim::Simulate(c.scenario, *controller, c.sim);
    if (!r.summary.ok || r.trajectory.size() < 2) {
      const double T = c.sim.t_final;
      e.violation = std::max(e.violation, 1.0 + (T - r.summary.t_end) / T);
      continue;
    }
    const metrics::Metrics mt = metrics::ComputeMetrics(r.trajectory, c.metrics);
    std::array<double, kAll> v{};
    v[static_cast<int>(Objective::kRms)] = mt.joint[0].rms + mt.joint[1].rms;
    v[static_cast<int>(Objective::kChatter)] = mt.joint[0].tv_per_s + mt.joint[1].tv_per_s;
    v[static_cast<int>(Objective::kPeakTau)] = std::max(mt.joint[0].peak_tau, mt.joint[1].peak_tau);
    v[static_cast<int>(Objective::kEffort)] = mt.effort;
    v[static_cast<int>(Objective::kRmsWindow)] =
        std::max(mt.joint[0].rms_window, mt.joint[1].rms_window);
    const double rms = v[static_cast<int>(Objective::kRms)];
    rms_lo = completed == 0 ? rms : std::min(rms_lo, rms);
    rms_hi = completed == 0 ? rms : std::max(rms_hi, rms);
    for (std::size_t k = 0; k < kAll; ++k) {
      agg[k] = spec_.aggregate == Aggregate::kWorst
                   ? (completed == 0 ? v[k] : std::max(agg[k], v[k]))
                   : agg[k] + v[k];
    }
    ++completed;
  }
  agg[static_cast<int>(Objective::kRmsSpread)] =
      rms_lo > 0.0 ? rms_hi / rms_lo : (rms_hi > 0.0 ? kInf : 1.0);
  for (std::size_t k = 0; k < kAll; ++k) {
    double& a = agg[k];
    if (completed == 0) {
      a = spec_.penalty;
    } else if (k == static_cast<std::size_t>(Objective::kRmsSpread)) {
      // a ratio, not a sum: not divided by the count
    } else if (spec_.aggregate == Aggregate::kMean) {
      a /= completed;
    }
    if (!std::isfinite(a)) {
      a = spec_.penalty;
      e.violation = std::max(e.violation, 1.0);
    }
  }
  for (Objective o : spec_.objectives) e.objectives.push_back(agg[static_cast<int>(o)]);
  if (completed > 0) {  // constraints count only when the runs themselves succeeded
    for (const ObjectiveBound& b : spec_.constraints) {
      const double x = agg[static_cast<int>(b.objective)];
      if (x > b.bound) e.violation += (x - b.bound) / b.bound;
    }
  }
  return e;
}

tune::MultiEvaluation TuningProblem::EvaluateObjectives(const std::vector<double>& u) const {
  return CasesObjectives(u, train_);
}

tune::MultiEvaluation TuningProblem::EvaluateObjectivesOn(
    const std::vector<double>& u, const std::vector<ScenarioSpec>& scenarios) const {
  return CasesObjectives(u, BuildCases(scenarios));
}

double TuningProblem::ScenarioCost(const std::vector<double>& u, std::uint64_t seed, bool* failed,
                                   const std::string& profile, std::string* status) const {
  return CaseCost(u, BuildCase({seed, profile, {}}), failed, status);
}

tune::Evaluation TuningProblem::Evaluate(const std::vector<double>& u) const {
  tune::Evaluation e;
  for (const Case& c : train_) {
    bool failed = false;
    const double cost = CaseCost(u, c, &failed, nullptr);
    e.cost = spec_.aggregate == Aggregate::kWorst ? std::max(e.cost, cost) : e.cost + cost;
    e.failed = e.failed || failed;
  }
  if (spec_.aggregate == Aggregate::kMean) e.cost /= static_cast<double>(train_.size());
  return e;
}

Score TuningProblem::ScoreOn(const std::vector<double>& u, const std::vector<std::uint64_t>& seeds,
                             int threads) const {
  return ScoreOnScenarios(u, spec_.SeedsTimesProfiles(seeds), threads);
}

Score TuningProblem::ScoreOnScenarios(const std::vector<double>& u,
                                      const std::vector<ScenarioSpec>& scenarios,
                                      int threads) const {
  Score s;
  const std::vector<Case> cases = BuildCases(scenarios);
  const std::size_t n = cases.size();
  s.per_scenario.resize(n);
  std::vector<char> failed(n, 0);
  std::vector<std::string> status(n);
  tune::ParallelFor(static_cast<int>(n), threads, [&](int i) {
    bool f = false;
    s.per_scenario[i] = CaseCost(u, cases[i], &f, &status[i]);
    failed[i] = f;
  });
  for (std::size_t i = 0; i < n; ++i) {
    s.mean += s.per_scenario[i];
    s.worst = std::max(s.worst, s.per_scenario[i]);
    s.failures += failed[i];
    if (failed[i]) ++s.failure_status[status[i]];
  }
  if (n > 0) s.mean /= static_cast<double>(n);
  for (double v : s.per_scenario) s.stddev += (v - s.mean) * (v - s.mean);
  if (n > 1) s.stddev = std::sqrt(s.stddev / static_cast<double>(n - 1));
  return s;
}

std::string TuningProblem::Fingerprint(const tune::GaOptions& ga) const {
  nlohmann::ordered_json j;
  j["preset"] = spec_.preset;
  // Every key that can change a score; the limits before work cannot (they only refuse a run
  // before it starts), and leaving them out keeps the fingerprints written before they existed.
  std::map<std::string, std::string> config = base_.values();
  for (const char* limit : {"sim.max_rows", "sim.max_restarts"}) config.erase(limit);
  j["config"] = config;
  nlohmann::ordered_json genes = nlohmann::ordered_json::array();
  for (const auto& g : genes_) genes.push_back({g.name, g.key, g.component, g.lo, g.hi, g.log});
  j["genes"] = genes;
  j["train"] = spec_.train_seeds;
  if (!spec_.profiles.empty()) j["profiles"] = spec_.profiles;  // absent: old fingerprints hold
  if (!spec_.scenarios_file.empty()) {                          // likewise
    nlohmann::ordered_json sc = nlohmann::ordered_json::array();
    // What each scenario's files set, not where they are: the keys on which its configuration
    // differs from the base (includes followed), so that the checkpoint of a clone elsewhere,
    // or run from another folder, resumes, and an edited scenario file does not.
    for (const ScenarioSpec& t : spec_.train_scenarios) {
      std::vector<std::string> files = spec_.config_files;
      files.insert(files.end(), t.files.begin(), t.files.end());
      const core::Config c = ResolveConfig(spec_.preset, files, spec_.sets);
      nlohmann::ordered_json set = nlohmann::ordered_json::object();
      for (const auto& [key, value] : c.values()) {
        if (value != base_.GetString(key)) set[key] = value;
      }
      sc.push_back({t.seed, t.profile, set});
    }
    j["scenarios"] = sc;
  }
  if (spec_.aggregate != Aggregate::kMean) {
    j["aggregate"] = NameOf(kAggregateNames, spec_.aggregate);
  }
  if (!spec_.objectives.empty()) {
    std::vector<std::string> names;
    for (Objective o : spec_.objectives) names.push_back(NameOf(kObjectiveNames, o));
    j["objectives"] = names;
  }
  if (!spec_.constraints.empty()) {
    nlohmann::ordered_json cs = nlohmann::ordered_json::array();
    for (const ObjectiveBound& b : spec_.constraints) {
      cs.push_back({NameOf(kObjectiveNames, b.objective), b.bound});
    }
    j["constraints"] = cs;
  }
  j["weights"] = {spec_.w_chatter, spec_.w_effort, spec_.penalty};
  // Not the generation count, the refinement or the held-out seeds: they do not change the
  // generations already run, so a checkpoint can be resumed with more generations.
  j["ga"] = {ga.population,
             ga.stall,
             static_cast<int>(ga.selection),
             ga.tournament_size,
             ga.threshold_fraction,
             static_cast<int>(ga.crossover),
             ga.crossover_prob,
             ga.blend_alpha,
             ga.sbx_eta,
             static_cast<int>(ga.mutation),
             ga.mutation_prob,
             ga.mutation_scale,
             ga.poly_eta,
             ga.elitism,
             ga.seed};
  const std::string text = core::JsonText(j);
  std::uint64_t h = 0x243F6A8885A308D3ULL;
  for (unsigned char c : text) h = core::Mix64(h ^ c);
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string GainsIni(const TuningProblem& problem, const std::vector<double>& u,
                     const std::vector<std::string>& comments) {
  std::string out;
  for (const auto& c : comments) out += "# " + c + "\n";
  std::map<std::string, std::map<std::string, std::string>> sections;
  for (const auto& a : problem.Assignments(u)) {
    const auto eq = a.find('='), dot = a.find('.');
    sections[a.substr(0, dot)][a.substr(dot + 1, eq - dot - 1)] = a.substr(eq + 1);
  }
  for (const auto& [sec, kv] : sections) {
    out += "[" + sec + "]\n";
    for (const auto& [k, v] : kv) out += k + " = " + v + "\n";
  }
  return out;
}

namespace {
/// Per-generation statistics, shared by the checkpoint and the history file.
nlohmann::ordered_json GenerationsJson(const tune::GaState& s) {
  nlohmann::ordered_json h = nlohmann::ordered_json::array();
  for (const auto& g : s.history) {
    h.push_back({{"generation", g.generation},
                 {"best", g.best},
                 {"mean", g.mean},
                 {"worst", g.worst},
                 {"failures", g.failures},
                 {"evaluations", g.evaluations}});
    // No wall time: the checkpoint and the history are the same bytes for any thread count and
    // machine load (tested); the time is printed instead.
  }
  return h;
}
}  // namespace

std::string CheckpointJson(const tune::GaState& s, const std::string& fingerprint) {
  nlohmann::ordered_json j;
  j["format"] = kGaCheckpointFormat;
  j["fingerprint"] = fingerprint;
  j["generation"] = s.generation;
  j["population"] = s.population;
  j["cost"] = s.cost;
  std::vector<int> failed(s.failed.begin(), s.failed.end());
  j["failed"] = failed;
  j["best_x"] = s.best_x;
  j["best_cost"] = s.best_cost;
  j["stall_count"] = s.stall_count;
  j["evaluations"] = s.evaluations;
  j["history"] = GenerationsJson(s);
  return SealedJson(std::move(j), fingerprint);
}

tune::GaState ReadCheckpoint(const std::string& path, const std::string& fingerprint,
                             const CheckpointShape& shape) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError("checkpoint '" + path + "': cannot be opened for reading");
  std::stringstream text;
  text << in.rdbuf();
  return ParseCheckpoint(text.str(), path, fingerprint, shape);
}

tune::GaState ParseCheckpoint(const std::string& text, const std::string& path,
                              const std::string& fingerprint, const CheckpointShape& shape) {
  auto bad = [&](const std::string& field, const std::string& why) {
    throw core::InputError("checkpoint '" + path + "': field '" + field + "' " + why);
  };
  const auto Int = [&](const nlohmann::ordered_json& v, const std::string& field) {
    return static_cast<int>(CheckpointInteger(v, field, path, std::numeric_limits<int>::min(),
                                              std::numeric_limits<int>::max()));
  };
  const auto Long = [&](const nlohmann::ordered_json& v, const std::string& field) {
    return CheckpointInteger(v, field, path, std::numeric_limits<long>::min(),
                             std::numeric_limits<long>::max());
  };
  tune::GaState s;
  try {
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
    if (!j.is_object() || !j.contains("format") || !j["format"].is_string() ||
        j["format"].get<std::string>().rfind("smclab-tune-checkpoint-", 0) != 0) {
      throw core::InputError("checkpoint '" + path + "': not an smclab tuning checkpoint");
    }
    if (j.at("fingerprint") != fingerprint) {
      throw core::InputError("checkpoint '" + path +
                             "': written by a tuning with another configuration, genes, seed or "
                             "GA settings (fingerprint " +
                             j.at("fingerprint").get<std::string>() + ", this run " + fingerprint +
                             ")");
    }
    CheckSeal(j, fingerprint, path);
    s.generation = Int(j.at("generation"), "generation");
    s.population = j.at("population").get<std::vector<std::vector<double>>>();
    s.cost = j.at("cost").get<std::vector<double>>();
    for (const auto& v : j.at("failed")) {
      const int f = Int(v, "failed");
      if (f != 0 && f != 1) bad("failed", "holds " + std::to_string(f) + " (0 or 1 allowed)");
      s.failed.push_back(static_cast<char>(f));
    }
    s.best_x = j.at("best_x").get<std::vector<double>>();
    s.best_cost = j.at("best_cost").get<double>();
    s.stall_count = Int(j.at("stall_count"), "stall_count");
    s.evaluations = Long(j.at("evaluations"), "evaluations");
    for (const auto& g : j.at("history")) {
      s.history.push_back({Int(g.at("generation"), "history.generation"),
                           g.at("best").get<double>(), g.at("mean").get<double>(),
                           g.at("worst").get<double>(), Int(g.at("failures"), "history.failures"),
                           Long(g.at("evaluations"), "history.evaluations"), 0.0});
    }
  } catch (const core::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw core::InputError("checkpoint '" + path + "': unreadable (" + e.what() + ")");
  }
  // Every field against this run: the checksum says smclab wrote it, these that it fits.
  const std::size_t P = static_cast<std::size_t>(shape.population);
  if (s.generation < 0 || s.generation >= shape.generations) {
    bad("generation", "is " + std::to_string(s.generation) + " (0 to " +
                          std::to_string(shape.generations - 1) + " for --generations " +
                          std::to_string(shape.generations) + ")");
  }
  if (s.population.size() != P) {
    bad("population", "holds " + std::to_string(s.population.size()) + " members (--population " +
                          std::to_string(P) + ")");
  }
  if (s.cost.size() != P) bad("cost", "holds " + std::to_string(s.cost.size()) + " costs");
  if (s.failed.size() != P) bad("failed", "holds " + std::to_string(s.failed.size()) + " flags");
  auto in_cube = [&](const std::vector<double>& x, const std::string& field) {
    if (x.size() != shape.genes) {
      bad(field, "has a member of " + std::to_string(x.size()) + " genes (the controller has " +
                     std::to_string(shape.genes) + ")");
    }
    for (double u : x) {
      if (!(u >= 0.0 && u <= 1.0)) bad(field, "has a gene outside the unit cube [0, 1]");
    }
  };
  for (const auto& x : s.population) in_cube(x, "population");
  in_cube(s.best_x, "best_x");
  for (double c : s.cost) {
    if (!std::isfinite(c) || c < 0.0) bad("cost", "holds a cost that is negative or not finite");
  }
  if (!std::isfinite(s.best_cost) || s.best_cost < 0.0) bad("best_cost", "is not a finite cost");
  if (s.stall_count < 0 || s.stall_count > s.generation + 1) {
    bad("stall_count", "is " + std::to_string(s.stall_count));
  }
  if (s.evaluations < static_cast<long>(P)) {
    bad("evaluations", "is " + std::to_string(s.evaluations));
  }
  if (s.history.size() != static_cast<std::size_t>(s.generation) + 1) {
    bad("history", "holds " + std::to_string(s.history.size()) + " generations (generation " +
                       std::to_string(s.generation) + ")");
  }
  for (std::size_t g = 0; g < s.history.size(); ++g) {
    if (s.history[g].generation != static_cast<int>(g)) bad("history", "is out of order");
  }
  return s;
}

std::string HistoryJson(const tune::GaState& s, const std::string& extra_json) {
  nlohmann::ordered_json j;
  j["generations"] = GenerationsJson(s);
  j["result"] = nlohmann::ordered_json::parse(extra_json);
  return core::JsonText(j, 2) + "\n";
}

}  // namespace smclab::exp

#include <chrono>
#include <filesystem>

#include "smclab/core/atomic_file.hpp"
#include "smclab/tune/cluster.hpp"

namespace smclab::exp {

std::string SiblingPath(const std::string& gains, const std::string& suffix) {
  const std::filesystem::path p(gains);
  // gains.ini -> gains.history.json, but gains.v1 -> gains.v1.history.json: two gains files
  // that differ only after their last dot must not share a history or a checkpoint.
  if (p.extension() == ".ini") return std::filesystem::path(p).replace_extension(suffix).string();
  return gains + suffix;
}
std::string CheckpointPathFor(const std::string& gains) {
  return SiblingPath(gains, ".checkpoint.json");
}
std::string HistoryPathFor(const std::string& gains) { return SiblingPath(gains, ".history.json"); }

namespace {
std::string Profiles(const TuneSpec& spec) {
  if (spec.profiles.empty()) return "";
  std::string out = " x mass profiles";
  for (const auto& p : spec.profiles) out += " " + p;
  return out;
}

/// "1 seed(s) from 1 x mass profiles ...", or "N scenarios of FILE".
std::string TrainingWhat(const TuneSpec& spec) {
  if (!spec.scenarios_file.empty()) {
    return std::to_string(spec.train_scenarios.size()) + " scenarios of " + spec.scenarios_file;
  }
  return std::to_string(spec.train_seeds.size()) + " seed(s) from " +
         std::to_string(spec.train_seeds.front()) + Profiles(spec);
}
/// The gains INI (with its provenance comments) and the history JSON, both atomically.
void WriteTuneOutputs(const TuningProblem& problem, const TuneRunOptions& opt, const TuneOutcome& o,
                      const std::string& fingerprint) {
  const TuneSpec& spec = problem.spec();
  nlohmann::ordered_json res;
  res["controller"] = spec.preset;
  res["complete"] = !o.interrupted;
  res["ga_best"] = o.state.best_cost;
  res["generations_run"] = o.state.generation + 1;
  res["stalled"] = o.stalled;
  res["refine"] = {{"method", tune::ToString(opt.refine)},
                   {"evaluations", o.refine.evaluations},
                   {"status", o.refine.status},
                   {"improved", o.refine.improved},
                   {"cost", o.refine.cost}};
  res["training_seeds"] = spec.train_seeds;
  res["training_score"] = o.refine.cost;
  res["holdout"] = {{"seeds", spec.holdout_seeds},    {"mean", o.holdout.mean},
                    {"worst", o.holdout.worst},       {"stddev", o.holdout.stddev},
                    {"failures", o.holdout.failures}, {"per_seed", o.holdout.per_scenario}};
  long failures = 0;
  for (const auto& h : o.state.history) failures += h.failures;
  res["failures_during_ga"] = failures;

  char score[64];
  std::snprintf(score, sizeof score, "%.6g", o.refine.cost);
  const bool weighted = spec.w_chatter > 0 || spec.w_effort > 0;
  std::vector<std::string> comments = {
      "smclab tune " + std::string(o.interrupted ? "(INTERRUPTED: best so far) " : "") +
          "controller " + spec.preset + ", fingerprint " + fingerprint,
      "command: " + opt.command_line,
      "training score (" + std::string(NameOf(kAggregateNames, spec.aggregate)) + " RMS1+RMS2" +
          std::string(weighted ? " + weights" : "") + " over " + TrainingWhat(spec) + "): " + score,
  };
  const std::vector<ScenarioSpec> held_out = spec.HeldOut();
  if (!o.interrupted && !held_out.empty()) {
    char held[160];
    std::snprintf(held, sizeof held, "%.6g +- %.3g, worst %.6g (%d failed)", o.holdout.mean,
                  o.holdout.stddev, o.holdout.worst, o.holdout.failures);
    comments.push_back(
        "held-out score over " +
        (spec.scenarios_file.empty()
             ? std::to_string(spec.holdout_seeds.size()) + " seeds from " +
                   std::to_string(spec.holdout_seeds.front()) + Profiles(spec)
             : std::to_string(held_out.size()) + " scenarios of " + spec.scenarios_file) +
        ": " + held);
  }
  comments.push_back("use: smclab simulate --controller " + spec.preset + " --config " + opt.out);
  core::WriteFilesAtomic({{opt.out, GainsIni(problem, o.refine.x, comments)},
                          {o.history_path, HistoryJson(o.state, core::JsonText(res))}});
}

}  // namespace

TuneOutcome RunTuning(const TuningProblem& problem, const TuneRunOptions& opt) {
  TuneOutcome o;
  o.gains_path = opt.out;
  o.history_path = HistoryPathFor(opt.out);
  o.checkpoint_path = CheckpointPathFor(opt.out);
  const std::string fingerprint = problem.Fingerprint(opt.ga);
  core::OutputLock lock;  // one writer per gains file (rank 0 writes)
  if (tune::Cluster::Get().root()) lock = core::OutputLock::File(opt.out);
  std::optional<tune::GaState> resume;
  if (opt.resume) {
    resume = ReadCheckpoint(o.checkpoint_path, fingerprint,
                            {problem.genes().size(), opt.ga.population, opt.ga.generations});
  }
  const TuneSpec& spec = problem.spec();

  const auto t0 = std::chrono::steady_clock::now();
  const long evals_before = resume ? resume->evaluations : 0;
  const tune::Cluster& cluster = tune::Cluster::Get();
  tune::GaCallbacks cb;
  cb.stop = opt.stop;
  std::atomic<bool> collective_stop{false};
  if (cluster.distributed()) {
    // Every rank runs the same GA; each generation's evaluations are spread over the ranks and
    // gathered on all of them, so every rank holds the same state. A stop (SIGINT) is decided
    // together at the next gather, so the ranks never disagree about a generation.
    cb.stop = &collective_stop;
    cb.map = [&](int n, const std::function<tune::Evaluation(int)>& f,
                 std::vector<tune::Evaluation>* out) {
      std::vector<double> all;
      const bool ok = cluster.MapAll(
          n, 2, opt.ga.threads,
          [&](int i, double* rec) {
            const tune::Evaluation e = f(i);
            rec[0] = e.cost;
            rec[1] = e.failed ? 1.0 : 0.0;
          },
          &all, opt.stop);
      if (!ok) {
        collective_stop = true;
        return false;
      }
      out->resize(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) (*out)[i] = {all[2 * i], all[2 * i + 1] != 0.0};
      return true;
    };
  }
  cb.on_generation = [&](const tune::GaState& s) {
    if (!cluster.root()) return;  // rank 0 writes and prints
    core::WriteFileAtomic(o.checkpoint_path, CheckpointJson(s, fingerprint));
    if (!opt.progress) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rate = el > 0 ? (s.evaluations - evals_before) / el : 0.0;
    char detail[128];
    std::snprintf(detail, sizeof detail, "best %.6g  failures %d  %.1f eval/s", s.best_cost,
                  s.history.back().failures, rate);
    opt.progress({"generation", static_cast<double>(s.generation + 1),
                  static_cast<double>(opt.ga.generations), detail});
  };
  auto objective = [&](const std::vector<double>& u) { return problem.Evaluate(u); };
  // The configuration's own gains (the preset's hand defaults) are individual 0.
  const tune::GaResult gar = tune::RunGa(objective, static_cast<int>(problem.genes().size()),
                                         opt.ga, cb, resume, {problem.BaseGenes()});
  o.state = gar.state;
  o.stalled = gar.stalled;
  if (o.state.generation < 0) {
    o.interrupted = true;
    return o;  // nothing complete to write
  }
  o.refine.x = o.state.best_x;
  o.refine.cost = o.state.best_cost;
  o.refine.status = "skipped";
  if (!gar.interrupted) {
    if (opt.progress && opt.refine != tune::RefineMethod::kNone && cluster.root()) {
      opt.progress({"refine", 0.0, static_cast<double>(opt.refine_evals),
                    std::string(tune::ToString(opt.refine)) + " from the GA's best"});
    }
    o.refine = tune::Refine(objective, o.state.best_x, o.state.best_cost, opt.refine,
                            opt.refine_evals, opt.stop);
  }
  o.interrupted = gar.interrupted || (opt.stop && opt.stop->load());
  const std::vector<ScenarioSpec> held_out = spec.HeldOut();
  if (!o.interrupted && !held_out.empty()) {
    if (opt.progress && cluster.root()) {
      opt.progress({"held-out", 0.0, static_cast<double>(held_out.size()), ""});
    }
    o.holdout = problem.ScoreOnScenarios(o.refine.x, held_out, opt.ga.threads);
  }
  o.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (cluster.root()) WriteTuneOutputs(problem, opt, o, fingerprint);
  return o;
}

}  // namespace smclab::exp
