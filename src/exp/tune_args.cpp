#include "smclab/exp/tune_args.hpp"

#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include "smclab/core/limits.hpp"
#include "smclab/core/program_options.hpp"

namespace smclab::exp {

namespace po = boost::program_options;

namespace {

/// A default shown in --help as written ("0.1", not "0.10000000000000001").
std::string Short(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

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

std::vector<std::uint64_t> Seeds(std::uint64_t first, int n) {
  std::vector<std::uint64_t> s;
  for (int i = 0; i < n; ++i) s.push_back(first + static_cast<std::uint64_t>(i));
  return s;
}

/// The options and the variables they are bound to; one instance per parse.
struct Binding {
  TuneArgs args;
  std::string refine, selection, crossover, mutation, profiles, aggregate, algorithm{"ga"},
      objectives;
  std::vector<std::string> constraints;
  int threads = 0, train = 1, holdout = 10;
  long max_runs = core::kDefaultMaxRuns;
  core::U64 seed, train_first{1}, holdout_first{1001};
  po::options_description opts{"smclab tune options"};

  Binding() {
    const tune::GaOptions ga_defaults;
    const TuneSpec spec_defaults;
    const TuneRunOptions run_defaults;
    tune::GaOptions& ga = args.run.ga;
    TuneSpec& spec = args.spec;
    TuneRunOptions& run = args.run;
    refine = tune::ToString(run_defaults.refine);
    selection = core::NameOf(tune::kSelectionNames, ga_defaults.selection);
    crossover = core::NameOf(tune::kCrossoverNames, ga_defaults.crossover);
    mutation = core::NameOf(tune::kMutationNames, ga_defaults.mutation);
    seed = core::U64{ga_defaults.seed};
    aggregate = core::NameOf(kAggregateNames, spec_defaults.aggregate);
    opts.add_options()("help,h", "show this help")("controller,c", po::value(&spec.preset),
                                                   "preset name (smclab list)")(
        "config", po::value(&spec.config_files)->composing(), "INI file(s), merged in order")(
        "set", po::value(&spec.sets)->composing(), "key=value after the config files")(
        "out,o", po::value(&run.out), "gains INI to write; history and checkpoint go next to it")(
        "population", po::value(&ga.population)->default_value(ga_defaults.population),
        "GA population (>= 4)")(
        "generations", po::value(&ga.generations)->default_value(ga_defaults.generations),
        "GA generations (>= 1)")("stall", po::value(&ga.stall)->default_value(ga_defaults.stall),
                                 "stop after this many generations without improvement (0 = off)")(
        "seed", po::value(&seed)->default_value(seed), "GA seed")(
        "threads", po::value(&threads)->default_value(0), "evaluation threads (0 = all cores)")(
        "selection", po::value(&selection)->default_value(selection),
        "tournament | threshold (the paper's)")(
        "crossover", po::value(&crossover)->default_value(crossover), "blend (BLX-0.5) | sbx")(
        "mutation", po::value(&mutation)->default_value(mutation), "gaussian | polynomial")(
        "mutation-prob",
        po::value(&ga.mutation_prob)
            ->default_value(ga_defaults.mutation_prob, Short(ga_defaults.mutation_prob)),
        "per-gene mutation probability")(
        "mutation-scale",
        po::value(&ga.mutation_scale)
            ->default_value(ga_defaults.mutation_scale, Short(ga_defaults.mutation_scale)),
        "Gaussian sigma in unit space")(
        "elitism", po::value(&ga.elitism)->default_value(ga_defaults.elitism),
        "best individuals kept unchanged")("refine", po::value(&refine)->default_value(refine),
                                           "bobyqa | sbplx | neldermead | cobyla | none")(
        "refine-evals", po::value(&run.refine_evals)->default_value(run_defaults.refine_evals),
        "NLopt evaluation budget")("bound", po::value(&spec.bounds)->composing(),
                                   "gene bounds name=lo:hi, e.g. Kv=1:400 or phi1=0.1:0.9")(
        "train-seeds", po::value(&train)->default_value(train),
        "training scenarios: noise seeds train-first ...")(
        "train-first", po::value(&train_first)->default_value(train_first),
        "first training noise seed")(
        "train-profiles", po::value(&profiles),
        "mass profiles each seed runs with, comma-separated (e.g. table,constant,sinusoid); "
        "default: the configured one")("holdout-seeds", po::value(&holdout)->default_value(holdout),
                                       "held-out scenarios scored after tuning")(
        "holdout-first", po::value(&holdout_first)->default_value(holdout_first),
        "first held-out noise seed")(
        "algorithm", po::value(&algorithm)->default_value(algorithm),
        "ga (the paper's: one cost) | nsga2 (a Pareto front of --objectives; default population "
        "64 x 60 generations)")(
        "objectives", po::value(&objectives),
        "nsga2: comma list of rms, chatter, peak_tau, effort, rms_window, rms_spread (e.g. "
        "rms,chatter,peak_tau)")(
        "constraint", po::value(&constraints)->composing(),
        "nsga2: NAME<=VALUE on any objective's name, e.g. rms<=0.1 or rms_window<=0.01: "
        "candidates above it are infeasible (constrained domination)")(
        "no-plots", "nsga2: no <stem>.pareto.png")(
        "scenarios", po::value(&spec.scenarios_file),
        "training and held-out scenarios from a CSV file (set,first_seed,seeds,profiles,configs; "
        "e.g. data/scenarios/tuning_practical.csv), instead of the seeds and profiles options")(
        "aggregate", po::value(&aggregate)->default_value(aggregate),
        "cost over the training scenarios: mean | worst")(
        "w-chatter", po::value(&spec.w_chatter)->default_value(spec_defaults.w_chatter),
        "cost weight on TV(tau1)+TV(tau2) per second")(
        "w-effort", po::value(&spec.w_effort)->default_value(spec_defaults.w_effort),
        "cost weight on the integral of tau'tau")(
        "penalty", po::value(&spec.penalty)->default_value(spec_defaults.penalty),
        "cost of a failed run (times 1 + unfinished share)")(
        "resume", "continue from the checkpoint next to --out")(
        "max-runs", po::value(&max_runs)->default_value(max_runs),
        "largest number of training or of held-out scenarios planned (README Reliability)")(
        "list-genes", "print the controller's genes and default bounds, then exit")(
        "quiet,q", "no progress lines");
  }
};

}  // namespace

TuneArgs ParseTuneArgs(const std::vector<std::string>& argv) {
  Binding b;
  po::variables_map vm;
  try {
    // A stray word is bad input, named in the message (collected under a hidden name).
    po::options_description all;
    all.add(b.opts).add_options()("smclab-stray-argument", po::value<std::vector<std::string>>());
    po::positional_options_description stray;
    stray.add("smclab-stray-argument", -1);
    po::store(po::command_line_parser(argv).options(all).positional(stray).run(), vm);
    if (vm.count("smclab-stray-argument")) {
      throw std::invalid_argument(
          "unexpected argument '" +
          vm["smclab-stray-argument"].as<std::vector<std::string>>().front() +
          "' (options start with --; smclab tune --help)");
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw std::invalid_argument(std::string(e.what()) + " (smclab tune --help)");
  }
  TuneArgs& a = b.args;
  a.help = vm.count("help") != 0;
  if (a.help) return a;
  a.list_genes = vm.count("list-genes") != 0;
  a.quiet = vm.count("quiet") != 0;
  a.run.resume = vm.count("resume") != 0;
  auto bad = [](const std::string& msg) { throw std::invalid_argument(msg); };
  if (a.spec.preset.empty()) bad("--controller is required (smclab list)");
  if (b.threads < 0) bad("--threads " + std::to_string(b.threads) + ": must be >= 0");
  if (a.run.refine_evals < 0) bad("--refine-evals: must be >= 0");
  if (b.train < 1) bad("--train-seeds " + std::to_string(b.train) + ": must be >= 1");
  if (b.holdout < 0) bad("--holdout-seeds: must be >= 0");
  if (b.max_runs < 1) bad("--max-runs " + std::to_string(b.max_runs) + ": must be >= 1");
  {  // Limits before work: the scenario lists are built (and compared pairwise) before a run.
    const double profiles =
        b.profiles.empty() ? 1.0 : static_cast<double>(SplitCommas(b.profiles).size());
    core::CheckPlannedRuns(b.train * profiles, b.max_runs, "--train-seeds", std::to_string(b.train),
                           "training scenarios: seeds × profiles");
    core::CheckPlannedRuns(b.holdout * profiles, b.max_runs, "--holdout-seeds",
                           std::to_string(b.holdout), "held-out scenarios: seeds × profiles");
  }
  tune::GaOptions& ga = a.run.ga;
  ga.seed = b.seed.value;
  ga.threads = b.threads == 0 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))
                              : b.threads;
  ga.selection = core::ParseName(tune::kSelectionNames, "--selection", b.selection);
  ga.crossover = core::ParseName(tune::kCrossoverNames, "--crossover", b.crossover);
  ga.mutation = core::ParseName(tune::kMutationNames, "--mutation", b.mutation);
  ga.Validate();
  a.run.refine = tune::ParseRefineMethod(b.refine);
  a.spec.aggregate = core::ParseName(kAggregateNames, "--aggregate", b.aggregate);
  a.algorithm = core::ParseName(kTuneAlgorithmNames, "--algorithm", b.algorithm);
  a.plots = vm.count("no-plots") == 0;
  if (a.algorithm == TuneAlgorithm::kNsga2) {
    if (b.objectives.empty()) bad("--algorithm nsga2 needs --objectives, e.g. rms,chatter");
    for (const std::string& name : SplitCommas(b.objectives)) {
      const Objective o = core::ParseName(kObjectiveNames, "--objectives", name);
      if (std::find(a.spec.objectives.begin(), a.spec.objectives.end(), o) !=
          a.spec.objectives.end()) {
        bad("--objectives '" + b.objectives + "': " + name + " given twice");
      }
      a.spec.objectives.push_back(o);
    }
    if (a.spec.objectives.size() > 3) {
      bad("--objectives: at most 3 (the hypervolume is exact up to 3)");
    }
    for (const std::string& c : b.constraints) {
      const auto le = c.find("<=");
      const std::string name = le == std::string::npos ? c : c.substr(0, le);
      const auto bound =
          le == std::string::npos ? std::nullopt : core::ParseDouble(c.substr(le + 2));
      if (!bound || !(*bound > 0.0)) {
        bad("--constraint '" + c + "': must be NAME<=VALUE with VALUE > 0, e.g. rms<=0.1");
      }
      a.spec.constraints.push_back(
          {core::ParseName(kObjectiveNames, "--constraint", name), *bound});
    }
    a.nsga2.population = vm["population"].defaulted() ? 64 : a.run.ga.population;
    a.nsga2.generations = vm["generations"].defaulted() ? 60 : a.run.ga.generations;
    a.nsga2.seed = a.run.ga.seed;
    a.nsga2.threads = a.run.ga.threads;
    a.nsga2.Validate();
  } else if (!b.objectives.empty() || !b.constraints.empty()) {
    bad("--objectives and --constraint need --algorithm nsga2 (the GA minimises one cost)");
  }
  if (!a.spec.scenarios_file.empty()) {
    if (vm.count("train-profiles") || !vm["train-seeds"].defaulted() ||
        !vm["holdout-seeds"].defaulted()) {
      bad("--scenarios replaces --train-seeds, --train-profiles and --holdout-seeds; give one "
          "or the other");
    }
    const ScenarioSets sets = LoadScenarioSets(plant::ResolveDataPath(a.spec.scenarios_file));
    a.spec.train_scenarios = sets.train;
    a.spec.holdout_scenarios = sets.holdout;
  }
  a.spec.train_seeds = Seeds(b.train_first.value, b.train);
  a.spec.holdout_seeds = Seeds(b.holdout_first.value, b.holdout);
  for (auto s : a.spec.holdout_seeds) {
    for (auto t : a.spec.train_seeds) {
      if (s == t) bad("held-out seed " + std::to_string(s) + " is also a training seed");
    }
  }
  for (const std::string& p :
       b.profiles.empty() ? std::vector<std::string>{} : SplitCommas(b.profiles)) {
    if (p.empty()) bad("--train-profiles '" + b.profiles + "': an empty profile name");
    a.spec.profiles.push_back(p);
  }
  return a;
}

void CheckTuneOutput(const TuneArgs& args) {
  namespace fs = std::filesystem;
  const std::string& out = args.run.out;
  const TuneSpec& spec = args.spec;
  auto bad = [](const std::string& msg) { throw std::invalid_argument(msg); };
  if (out.empty()) bad("--out is required (the gains INI to write)");
  if (fs::is_directory(out)) {
    bad("--out '" + out + "': is a folder; give the gains file to write, e.g. " + out +
        "/gains.ini");
  }
  // An output must not overwrite one of the run's own inputs.
  std::vector<std::string> inputs = spec.config_files;
  if (!spec.scenarios_file.empty()) inputs.push_back(spec.scenarios_file);
  for (const auto& sc : spec.train_scenarios)
    inputs.insert(inputs.end(), sc.files.begin(), sc.files.end());
  for (const auto& sc : spec.holdout_scenarios)
    inputs.insert(inputs.end(), sc.files.begin(), sc.files.end());
  std::vector<std::string> outputs = {out, HistoryPathFor(out), CheckpointPathFor(out)};
  if (args.algorithm == TuneAlgorithm::kNsga2) outputs.push_back(SiblingPath(out, ".pareto.csv"));
  std::error_code ec;
  for (const std::string& o : outputs) {
    for (const std::string& in : inputs) {
      if (fs::weakly_canonical(o, ec) == fs::weakly_canonical(in, ec)) {
        bad("--out '" + out + "': would overwrite '" + in +
            "', an input of this tuning; write the gains elsewhere");
      }
    }
  }
}

ParetoRunOptions ParetoOptionsFor(const TuneArgs& args, const std::string& command_line) {
  ParetoRunOptions opt;
  opt.nsga2 = args.nsga2;
  opt.out = args.run.out;
  opt.plots = args.plots;
  opt.resume = args.run.resume;
  opt.command_line = command_line;
  return opt;
}

std::string TuneCommandLine(const std::vector<std::string>& args) {
  std::string line = "smclab tune";
  for (const std::string& a : args) line += " " + a;
  return line;
}

std::string TuneArgsHelp() {
  std::ostringstream os;
  os << Binding().opts;
  return os.str();
}

}  // namespace smclab::exp
