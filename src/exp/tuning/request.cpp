// A tuning request: its fields listed once (TuneRequestFields), and what is made from them — the
// JSON record, the human-readable command line and the plan the search takes (PlanTune).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>

#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/json_text.hpp"
#include "smclab/exp/tune.hpp"

namespace smclab::exp {

namespace {

using Kind = TuneField::Kind;
using Json = nlohmann::ordered_json;

/// "a,b,,c" -> {a, b, "", c}: the items, empty ones kept for the caller to refuse.
std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    out.push_back(text.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ",") + s;
  return out;
}

[[noreturn]] void Refuse(const std::string& cli, const std::string& text, const std::string& why) {
  throw std::invalid_argument("--" + cli + " '" + text + "': " + why);
}

/// Strict integer parse (no sign for unsigned types, no fraction, no trailing text).
template <typename T>
T ParseInteger(const std::string& cli, const std::string& text) {
  T x{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    Refuse(cli, text,
           std::is_unsigned_v<T> ? "must be an unsigned integer (0 to 18446744073709551615)"
                                 : "must be an integer");
  }
  return x;
}

/// The value types a field can have, each as command-line text and JSON.
template <typename T>
struct Codec;

template <>
struct Codec<std::string> {
  static std::vector<std::string> Text(const std::string& v) {
    return v.empty() ? std::vector<std::string>{} : std::vector<std::string>{v};
  }
  static void Parse(const std::string&, const std::string& t, std::string* v) { *v = t; }
  static Json ToJson(const std::string& v) { return v; }
};
template <>
struct Codec<int> {
  static std::vector<std::string> Text(int v) { return {std::to_string(v)}; }
  static void Parse(const std::string& c, const std::string& t, int* v) {
    *v = ParseInteger<int>(c, t);
  }
  static Json ToJson(int v) { return v; }
};
template <>
struct Codec<long> {
  static std::vector<std::string> Text(long v) { return {std::to_string(v)}; }
  static void Parse(const std::string& c, const std::string& t, long* v) {
    *v = ParseInteger<long>(c, t);
  }
  static Json ToJson(long v) { return v; }
};
template <>
struct Codec<std::uint64_t> {
  static std::vector<std::string> Text(std::uint64_t v) { return {std::to_string(v)}; }
  static void Parse(const std::string& c, const std::string& t, std::uint64_t* v) {
    *v = ParseInteger<std::uint64_t>(c, t);
  }
  static Json ToJson(std::uint64_t v) { return v; }
};
template <>
struct Codec<double> {
  static std::vector<std::string> Text(double v) { return {core::ShortestNumber(v)}; }
  static void Parse(const std::string& c, const std::string& t, double* v) {
    const auto x = core::ParseDouble(t);
    if (!x) Refuse(c, t, "must be a finite number");
    *v = *x;
  }
  static Json ToJson(double v) { return v; }
};
/// An optional value: unset until given (text and JSON: none, null).
template <typename T>
struct Codec<std::optional<T>> {
  static std::vector<std::string> Text(const std::optional<T>& v) {
    return v ? Codec<T>::Text(*v) : std::vector<std::string>{};
  }
  static void Parse(const std::string& c, const std::string& t, std::optional<T>* v) {
    T x{};
    Codec<T>::Parse(c, t, &x);
    *v = x;
  }
  static Json ToJson(const std::optional<T>& v) { return v ? Codec<T>::ToJson(*v) : Json(nullptr); }
};

/// A field bound to a member, its codec chosen by the member's type.
template <typename T>
TuneField Field(std::string name, std::string cli, std::string help, T TuneRequest::*member,
                bool recorded = true) {
  TuneField f{std::move(name), std::move(cli), std::move(help), Kind::kValue, recorded, {}, {}, {}};
  const std::string option = f.cli.substr(0, f.cli.find(','));
  f.text = [member](const TuneRequest& r) { return Codec<T>::Text(r.*member); };
  f.parse = [member, option](TuneRequest* r, const std::string& t) {
    Codec<T>::Parse(option, t, &(r->*member));
  };
  f.json = [member](const TuneRequest& r) { return core::JsonText(Codec<T>::ToJson(r.*member)); };
  return f;
}

/// A field of repeated items (--set a=1 --set b=2).
TuneField ListField(std::string name, std::string cli, std::string help,
                    std::vector<std::string> TuneRequest::*member) {
  TuneField f{std::move(name), std::move(cli), std::move(help), Kind::kList, true, {}, {}, {}};
  f.text = [member](const TuneRequest& r) { return r.*member; };
  f.parse = [member](TuneRequest* r, const std::string& t) { (r->*member).push_back(t); };
  f.json = [member](const TuneRequest& r) { return core::JsonText(Json(r.*member)); };
  return f;
}

/// A field of one name out of a table.
template <typename E, std::size_t N>
TuneField EnumField(std::string name, std::string cli, std::string help, E TuneRequest::*member,
                    const core::NameTable<E, N>& table) {
  TuneField f{std::move(name), std::move(cli), std::move(help), Kind::kValue, true, {}, {}, {}};
  const std::string option = "--" + f.cli;
  f.text = [member, &table](const TuneRequest& r) {
    return std::vector<std::string>{core::NameOf(table, r.*member)};
  };
  f.parse = [member, &table, option](TuneRequest* r, const std::string& t) {
    r->*member = core::ParseName(table, option, t);
  };
  f.json = [member, &table](const TuneRequest& r) {
    return core::JsonText(Json(core::NameOf(table, r.*member)));
  };
  return f;
}

TuneField FlagField(std::string name, std::string cli, std::string help, bool TuneRequest::*member,
                    bool when_given) {
  TuneField f{std::move(name), std::move(cli), std::move(help), Kind::kFlag, false, {}, {}, {}};
  f.text = [member, when_given](const TuneRequest& r) {
    return r.*member == when_given ? std::vector<std::string>{""} : std::vector<std::string>{};
  };
  const std::string option = f.cli;
  f.parse = [member, when_given, option](TuneRequest* r, const std::string& t) {
    if (t.empty()) {
      r->*member = when_given;
    } else if (t == "true" || t == "false") {
      r->*member = t == "true";
    } else {
      Refuse(option, t, "must be true or false");
    }
  };
  f.json = [member](const TuneRequest& r) { return r.*member ? "true" : "false"; };
  return f;
}

TuneField ProfilesField() {
  TuneField f{"train_profiles",
              "train-profiles",
              "mass profiles each seed runs with, comma-separated (e.g. table,constant,sinusoid); "
              "default: the configured one",
              Kind::kValue,
              true,
              {},
              {},
              {}};
  f.text = [](const TuneRequest& r) {
    return r.train_profiles.empty() ? std::vector<std::string>{}
                                    : std::vector<std::string>{Join(r.train_profiles)};
  };
  f.parse = [](TuneRequest* r, const std::string& t) {
    r->train_profiles.clear();
    for (const std::string& p : SplitCommas(t)) {
      if (p.empty())
        throw std::invalid_argument("--train-profiles '" + t + "': an empty profile name");
      r->train_profiles.push_back(p);
    }
  };
  f.json = [](const TuneRequest& r) { return core::JsonText(Json(r.train_profiles)); };
  return f;
}

TuneField ObjectivesField() {
  TuneField f{"objectives",
              "objectives",
              "nsga2: comma list of rms, chatter, peak_tau, effort, rms_window, rms_spread (e.g. "
              "rms,chatter,peak_tau)",
              Kind::kValue,
              true,
              {},
              {},
              {}};
  const auto names = [](const TuneRequest& r) {
    std::vector<std::string> out;
    for (Objective o : r.objectives) out.push_back(core::NameOf(kObjectiveNames, o));
    return out;
  };
  f.text = [names](const TuneRequest& r) {
    return r.objectives.empty() ? std::vector<std::string>{}
                                : std::vector<std::string>{Join(names(r))};
  };
  f.parse = [](TuneRequest* r, const std::string& t) {
    r->objectives.clear();
    for (const std::string& name : SplitCommas(t)) {
      const Objective o = core::ParseName(kObjectiveNames, "--objectives", name);
      if (std::find(r->objectives.begin(), r->objectives.end(), o) != r->objectives.end()) {
        throw std::invalid_argument("--objectives '" + t + "': " + name + " given twice");
      }
      r->objectives.push_back(o);
    }
  };
  f.json = [names](const TuneRequest& r) { return core::JsonText(Json(names(r))); };
  return f;
}

std::string ConstraintText(const ObjectiveBound& b) {
  return std::string(core::NameOf(kObjectiveNames, b.objective)) +
         "<=" + core::ShortestNumber(b.bound);
}

TuneField ConstraintField() {
  TuneField f{"constraint",
              "constraint",
              "nsga2: NAME<=VALUE on any objective's name, e.g. rms<=0.1 or rms_window<=0.01: "
              "candidates above it are infeasible (constrained domination)",
              Kind::kList,
              true,
              {},
              {},
              {}};
  f.text = [](const TuneRequest& r) {
    std::vector<std::string> out;
    for (const ObjectiveBound& b : r.constraint) out.push_back(ConstraintText(b));
    return out;
  };
  f.parse = [](TuneRequest* r, const std::string& c) {
    const auto le = c.find("<=");
    const std::string name = le == std::string::npos ? c : c.substr(0, le);
    const auto bound = le == std::string::npos ? std::nullopt : core::ParseDouble(c.substr(le + 2));
    if (!bound || !(*bound > 0.0)) {
      throw std::invalid_argument("--constraint '" + c +
                                  "': must be NAME<=VALUE with VALUE > 0, e.g. rms<=0.1");
    }
    r->constraint.push_back({core::ParseName(kObjectiveNames, "--constraint", name), *bound});
  };
  f.json = [text = f.text](const TuneRequest& r) { return core::JsonText(Json(text(r))); };
  return f;
}

std::vector<TuneField> MakeFields() {
  using R = TuneRequest;
  return {
      Field("controller", "controller,c", "preset name (smclab list)", &R::controller),
      ListField("config", "config", "INI file(s), merged in order", &R::config),
      ListField("set", "set", "key=value after the config files", &R::set),
      Field("out", "out,o", "gains INI to write; history and checkpoint go next to it", &R::out,
            false),
      EnumField("algorithm", "algorithm",
                "ga (the paper's: one cost) | nsga2 (a Pareto front of --objectives)",
                &R::algorithm, kTuneAlgorithmNames),
      Field("population", "population", "population (>= 4; default 40, nsga2 64)", &R::population),
      Field("generations", "generations", "generations (>= 1; default 50, nsga2 60)",
            &R::generations),
      Field("stall", "stall", "stop after this many generations without improvement (0 = off)",
            &R::stall),
      Field("seed", "seed", "GA seed", &R::seed),
      Field("threads", "threads", "evaluation threads (0 = all cores)", &R::threads, false),
      EnumField("selection", "selection", "tournament | threshold (the paper's)", &R::selection,
                tune::kSelectionNames),
      EnumField("crossover", "crossover", "blend (BLX-0.5) | sbx", &R::crossover,
                tune::kCrossoverNames),
      EnumField("mutation", "mutation", "gaussian | polynomial", &R::mutation,
                tune::kMutationNames),
      Field("mutation_prob", "mutation-prob", "per-gene mutation probability", &R::mutation_prob),
      Field("mutation_scale", "mutation-scale", "Gaussian sigma in unit space", &R::mutation_scale),
      Field("elitism", "elitism", "best individuals kept unchanged", &R::elitism),
      EnumField("refine", "refine", "bobyqa | sbplx | neldermead | cobyla | none", &R::refine,
                tune::kRefineMethodNames),
      Field("refine_evals", "refine-evals", "NLopt evaluation budget", &R::refine_evals),
      ListField("bound", "bound", "gene bounds name=lo:hi, e.g. Kv=1:400 or phi1=0.1:0.9",
                &R::bound),
      Field("train_seeds", "train-seeds",
            "training scenarios: noise seeds train-first ... (default: the scenario set "
            "data/scenarios/tuning_default.csv; --train-seeds 1 is the paper's single-seed GA)",
            &R::train_seeds),
      Field("train_first", "train-first", "first training noise seed (1)", &R::train_first),
      ProfilesField(),
      Field("holdout_seeds", "holdout-seeds", "held-out scenarios scored after tuning (10)",
            &R::holdout_seeds),
      Field("holdout_first", "holdout-first", "first held-out noise seed (1001)",
            &R::holdout_first),
      ObjectivesField(),
      ConstraintField(),
      FlagField("plots", "no-plots", "nsga2: no <stem>.pareto.png", &R::plots, false),
      Field("scenarios", "scenarios",
            "training and held-out scenarios from a CSV file (set,first_seed,seeds,profiles,"
            "configs; e.g. data/scenarios/tuning_practical.csv), instead of the seeds and "
            "profiles options",
            &R::scenarios),
      EnumField("aggregate", "aggregate", "cost over the training scenarios: mean | worst",
                &R::aggregate, kAggregateNames),
      Field("w_chatter", "w-chatter", "cost weight on TV(tau1)+TV(tau2) per second", &R::w_chatter),
      Field("w_effort", "w-effort", "cost weight on the integral of tau'tau", &R::w_effort),
      Field("penalty", "penalty", "cost of a failed run (times 1 + unfinished share)", &R::penalty),
      Field("verdict_factor", "verdict-factor",
            "the held-out verdict fails when the held-out mean exceeds this x the training "
            "score (1.5; >= 1)",
            &R::verdict_factor),
      FlagField("resume", "resume", "continue from the checkpoint next to --out", &R::resume, true),
      FlagField("early_stop", "no-early-stop",
                "run every GA candidate to the end (the same result; for timing it)",
                &R::early_stop, false),
      Field("max_runs", "max-runs",
            "largest number of training or of held-out scenarios planned (docs/reliability.md)",
            &R::max_runs, false),
  };
}

std::vector<std::uint64_t> Seeds(std::uint64_t first, int n) {
  std::vector<std::uint64_t> s;
  for (int i = 0; i < n; ++i) s.push_back(first + static_cast<std::uint64_t>(i));
  return s;
}

/// The NSGA-II half of PlanTune.
void PlanNsga2(const TuneRequest& r, TunePlan* p) {
  auto bad = [](const std::string& msg) { throw std::invalid_argument(msg); };
  if (r.objectives.empty()) bad("--algorithm nsga2 needs --objectives, e.g. rms,chatter");
  if (r.objectives.size() > 3) bad("--objectives: at most 3 (the hypervolume is exact up to 3)");
  // The GA's own options change nothing NSGA-II does: refused, not ignored.
  for (const char* name :
       {"stall", "selection", "crossover", "mutation", "mutation_prob", "mutation_scale", "elitism",
        "refine", "refine_evals", "w_chatter", "w_effort"}) {
    const TuneField* f = FindTuneField(name);
    if (f != nullptr && !f->IsDefault(r)) {
      const std::vector<std::string> v = f->text(r);
      bad("--" + f->cli + " " + (v.empty() ? "" : v.front()) +
          ": has no effect with --algorithm nsga2 (a GA option; NSGA-II minimises the "
          "--objectives as they are, without refinement)");
    }
  }
  p->nsga2.population = r.population.value_or(64);
  p->nsga2.generations = r.generations.value_or(60);
  p->nsga2.seed = r.seed;
  p->nsga2.threads = p->ga.threads;
  p->nsga2.Validate();
}

}  // namespace

bool TuneField::IsDefault(const TuneRequest& r) const {
  static const TuneRequest defaults;
  return text(r) == text(defaults);
}

const std::vector<TuneField>& TuneRequestFields() {
  static const std::vector<TuneField> fields = MakeFields();
  return fields;
}

const TuneField* FindTuneField(std::string_view name) {
  for (const TuneField& f : TuneRequestFields()) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::string TuneRequestJson(const TuneRequest& r) {
  Json j = Json::object();
  for (const TuneField& f : TuneRequestFields()) {
    if (f.recorded) j[f.name] = Json::parse(f.json(r));
  }
  return core::JsonText(j);
}

TuneRequest TuneRequestFromJson(std::string_view text, const std::string& source) {
  TuneRequest r;
  Json j;
  try {
    j = Json::parse(text);
  } catch (const std::exception& e) {
    throw core::InputError("request '" + source + "': not JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw core::InputError("request '" + source + "': not a JSON object");
  for (const auto& entry : j.items()) {
    // Not a structured binding: clang 14 cannot capture one in the lambda below.
    const std::string name = entry.key();
    const Json& value = entry.value();
    const TuneField* f = FindTuneField(name);
    if (f == nullptr)
      throw core::InputError("request '" + source + "': unknown field '" + name + "'");
    const auto item = [&](const Json& v) {
      if (v.is_string()) return v.get<std::string>();
      if (v.is_boolean()) return std::string(v.get<bool>() ? "true" : "false");
      if (v.is_number()) return v.dump();
      throw core::InputError("request '" + source + "': field '" + name + "' holds " + v.dump() +
                             " (a string, number or boolean allowed)");
    };
    try {
      if (value.is_null()) continue;
      if (value.is_array()) {
        if (f->kind == Kind::kList) {
          for (const Json& v : value) f->parse(&r, item(v));
        } else {
          std::vector<std::string> items;
          for (const Json& v : value) items.push_back(item(v));
          if (!items.empty()) f->parse(&r, Join(items));
        }
      } else {
        f->parse(&r, item(value));
      }
    } catch (const core::InputError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      throw core::InputError("request '" + source + "': field '" + name + "': " + e.what());
    }
  }
  return r;
}

namespace {
/// A word as a POSIX shell reads it back: plain when it can be, else single-quoted.
std::string ShellWord(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string("-_.,:=/+@%").find(c) != std::string::npos;
  });
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

std::string TuneCommandLine(const TuneRequest& r) {
  std::string line = "smclab tune";
  for (const TuneField& f : TuneRequestFields()) {
    if (!f.recorded || f.IsDefault(r)) continue;
    const std::string option = " --" + f.cli.substr(0, f.cli.find(','));
    for (const std::string& v : f.text(r)) line += option + (v.empty() ? "" : " " + ShellWord(v));
  }
  if (!r.out.empty()) line += " --out " + ShellWord(r.out);
  return line;
}

std::string SimulateCommandLine(const TuneRequest& r, const std::vector<std::string>& gene_keys,
                                const std::string& gains) {
  std::string line = "smclab simulate --controller " + ShellWord(r.controller);
  for (const std::string& c : r.config) line += " --config " + ShellWord(c);
  line += " --config " + ShellWord(gains);
  for (const std::string& kv : r.set) {
    // A --set of a gene's key was overwritten by the tuned value: the gains file has it.
    std::string key = kv.substr(0, kv.find('='));
    key.erase(key.find_last_not_of(" \t") + 1);
    key.erase(0, key.find_first_not_of(" \t"));
    if (std::find(gene_keys.begin(), gene_keys.end(), key) == gene_keys.end()) {
      line += " --set " + ShellWord(kv);
    }
  }
  return line;
}

TunePlan PlanTune(const TuneRequest& r) {
  auto bad = [](const std::string& msg) { throw std::invalid_argument(msg); };
  if (r.controller.empty()) bad("--controller is required (smclab list)");
  if (r.threads < 0) bad("--threads " + std::to_string(r.threads) + ": must be >= 0");
  if (r.refine_evals < 0) bad("--refine-evals: must be >= 0");
  const int train_seeds = r.train_seeds.value_or(1), holdout_seeds = r.holdout_seeds.value_or(10);
  if (train_seeds < 1) bad("--train-seeds " + std::to_string(train_seeds) + ": must be >= 1");
  if (holdout_seeds < 0) bad("--holdout-seeds: must be >= 0");
  if (!(r.verdict_factor >= 1.0) || !std::isfinite(r.verdict_factor)) {
    bad("--verdict-factor " + core::ShortestNumber(r.verdict_factor) +
        ": must be a finite number >= 1");
  }
  if (r.max_runs < 1) bad("--max-runs " + std::to_string(r.max_runs) + ": must be >= 1");
  {  // Limits before work: the scenario lists are built (and compared pairwise) before a run.
    const double profiles =
        r.train_profiles.empty() ? 1.0 : static_cast<double>(r.train_profiles.size());
    core::CheckPlannedRuns(train_seeds * profiles, r.max_runs, "--train-seeds",
                           std::to_string(train_seeds), "training scenarios: seeds × profiles");
    core::CheckPlannedRuns(holdout_seeds * profiles, r.max_runs, "--holdout-seeds",
                           std::to_string(holdout_seeds), "held-out scenarios: seeds × profiles");
  }
  TunePlan p;
  tune::GaOptions& ga = p.ga;
  ga.population = r.population.value_or(ga.population);
  ga.generations = r.generations.value_or(ga.generations);
  ga.stall = r.stall;
  ga.seed = r.seed;
  ga.selection = r.selection;
  ga.crossover = r.crossover;
  ga.mutation = r.mutation;
  ga.mutation_prob = r.mutation_prob;
  ga.mutation_scale = r.mutation_scale;
  ga.elitism = r.elitism;
  ga.threads = r.threads == 0 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))
                              : r.threads;
  ga.Validate();
  p.refine = r.refine;
  p.refine_evals = r.refine_evals;
  p.verdict_factor = r.verdict_factor;
  TuneSpec& spec = p.spec;
  spec.preset = r.controller;
  spec.config_files = r.config;
  spec.sets = r.set;
  spec.bounds = r.bound;
  spec.aggregate = r.aggregate;
  spec.w_chatter = r.w_chatter;
  spec.w_effort = r.w_effort;
  spec.penalty = r.penalty;
  if (r.algorithm == TuneAlgorithm::kNsga2) {
    PlanNsga2(r, &p);
    spec.objectives = r.objectives;
    spec.constraints = r.constraint;
  } else if (!r.objectives.empty() || !r.constraint.empty()) {
    bad("--objectives and --constraint need --algorithm nsga2 (the GA minimises one cost)");
  }
  const bool seeds_given = r.train_seeds || r.train_first || !r.train_profiles.empty() ||
                           r.holdout_seeds || r.holdout_first;
  if (!r.scenarios.empty() && seeds_given) {
    bad("--scenarios replaces --train-seeds, --train-first, --train-profiles, --holdout-seeds "
        "and --holdout-first; give one or the other");
  }
  // Neither: the default scenario set (several seeds and mass profiles; the paper trains on one
  // seed, which gives gains that fail on other noise — docs/tune.md).
  const std::string scenarios = !r.scenarios.empty() ? r.scenarios
                                : seeds_given        ? std::string()
                                                     : std::string(kDefaultScenarios);
  if (!scenarios.empty()) {
    const ScenarioSets sets = LoadScenarioSets(plant::ResolveDataPath(scenarios), r.max_runs);
    spec.scenarios_file = scenarios;
    spec.train_scenarios = sets.train;
    spec.holdout_scenarios = sets.holdout;
  }
  spec.train_seeds = Seeds(r.train_first.value_or(1), train_seeds);
  spec.holdout_seeds = Seeds(r.holdout_first.value_or(1001), holdout_seeds);
  for (auto s : spec.holdout_seeds) {
    for (auto t : spec.train_seeds) {
      if (s == t) bad("held-out seed " + std::to_string(s) + " is also a training seed");
    }
  }
  spec.profiles = r.train_profiles;
  return p;
}

}  // namespace smclab::exp
