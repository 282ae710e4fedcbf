// The fingerprint of a tuning (docs/formats.md, "Fingerprint"): a frozen format. A checkpoint
// is resumed only by a tuning with the same fingerprint, so changing what goes into it orphans
// every checkpoint written before; the committed gains' headers carry theirs.
#include <cstdio>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>

#include "smclab/control/law.hpp"
#include "smclab/core/json_text.hpp"
#include "smclab/core/random.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/exp/tuning.hpp"

namespace smclab::exp {

namespace {

/// Keys added after the fingerprint's format was fixed: they count only when they differ from
/// their default, so that a tuning which does not use them keeps the fingerprint earlier builds
/// gave it. A new key that can change a score is appended here.
constexpr const char* kAddedKeys[] = {
    "controller.beta",
    "controller.gamma",
    "plant.model",
    "ref.centre",
    "ref.amp",
    "ref.omega",
    "ref.phase",
    "ref.duration",
    "payload.profile",
    "payload.mass",
    "payload.sin_amp",
    "payload.sin_freq",
    "payload.step_times",
    "payload.step_masses",
    "payload.table",
    "payload.com",
    "ref.table",
    "controller.model_error",
    "plant.gravity",
    "plant.base",
    "plant.tool",
    "plant.tip",
    "plant.lock",
    "plant.armature",
    "plant.joint_limits",
    "metrics.lost_tol",
    "controller.gain_scale",
    "ref.path",
    "ref.to",
    "ref.circle_centre",
    "ref.circle_normal",
    "ref.circle_rate",
    "ref.waypoints",
    "ref.orientation",
    "ref.ik_dt",
    "solver.linear",
};

}  // namespace

std::string TuningProblem::Fingerprint(const tune::GaOptions& ga) const {
  nlohmann::ordered_json j;
  j["preset"] = spec_.preset;
  // Every key that can change a score; the limits before work cannot (they only refuse a run
  // before it starts), and leaving them out keeps the fingerprints written before they existed.
  std::map<std::string, std::string> config = base_.values();
  for (const char* limit : {"sim.max_rows", "sim.max_restarts"}) config.erase(limit);
  // Keys added after the format was fixed count only when they differ from their default.
  for (const char* added : kAddedKeys) {
    const core::ParamSpec* p = base_.registry().Find(added);
    if (p != nullptr && config.count(added) && config[added] == p->default_value) {
      config.erase(added);
    }
  }
  // Another registered law's keys (in a test binary, from Python) change nothing of this
  // tuning; the tuned law's own section counts, as the controller.* keys do.
  const std::string& kind = base_.GetString("controller.kind");
  for (auto it = config.begin(); it != config.end();) {
    it = control::IsAnotherLawsKey(it->first, kind) ? config.erase(it) : std::next(it);
  }
  j["config"] = config;
  nlohmann::ordered_json genes = nlohmann::ordered_json::array();
  for (const auto& g : genes_) genes.push_back({g.name, g.key, g.component, g.lo, g.hi, g.log});
  j["genes"] = genes;
  j["train"] = spec_.train_seeds;
  if (!spec_.profiles.empty()) j["profiles"] = spec_.profiles;  // absent: old fingerprints hold
  if (arm_limits_)
    j["arm_limits"] = {kMaxSatShare, kMaxTvPerLimit, kTrainingMargin};  // absent: the paper's arm
  if (!spec_.scenarios_file.empty()) {                                  // likewise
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

std::string TuningProblem::Fingerprint(const tune::Nsga2Options& n) const {
  // The format's layout is the GA's (docs/formats.md): NSGA-II's population, seed, crossover
  // and mutation parameters in their slots, the GA's defaults in the others (they decide
  // nothing NSGA-II does, and changing them would orphan every NSGA-II checkpoint).
  tune::GaOptions layout;
  layout.population = n.population;
  layout.seed = n.seed;
  layout.crossover_prob = n.crossover_prob;
  layout.sbx_eta = n.sbx_eta;
  layout.poly_eta = n.poly_eta;
  layout.mutation_prob = n.mutation_prob;
  return "nsga2-" + Fingerprint(layout);
}

}  // namespace smclab::exp
