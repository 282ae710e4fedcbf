#include "smclab/exp/pareto.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/json_text.hpp"
#include "smclab/exp/checkpoint_seal.hpp"
#include "smclab/exp/plot_script.hpp"
#include "smclab/tune/cluster.hpp"

namespace smclab::exp {

namespace fs = std::filesystem;

int KneePoint(const std::vector<tune::MultiEvaluation>& e, const std::vector<int>& front) {
  if (front.empty()) return -1;
  const std::size_t m = e[front[0]].objectives.size();
  // Objectives spanning decades (RMS from 0.03 to 3 rad, TV from 10 to 10⁵) are compared on a
  // log scale when they are all positive.
  std::vector<bool> logscale(m, true);
  for (int i : front) {
    for (std::size_t k = 0; k < m; ++k) logscale[k] = logscale[k] && e[i].objectives[k] > 0.0;
  }
  auto value = [&](int i, std::size_t k) {
    return logscale[k] ? std::log(e[i].objectives[k]) : e[i].objectives[k];
  };
  std::vector<double> lo(m, std::numeric_limits<double>::infinity()), hi(m, -lo[0]);
  for (int i : front) {
    for (std::size_t k = 0; k < m; ++k) {
      lo[k] = std::min(lo[k], value(i, k));
      hi[k] = std::max(hi[k], value(i, k));
    }
  }
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < front.size(); ++p) {
    double d = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      const double span = hi[k] - lo[k];
      const double x = span > 0.0 ? (value(front[p], k) - lo[k]) / span : 0.0;
      d += x * x;
    }
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(p);
    }
  }
  return best;
}

namespace {

std::vector<std::string> ObjectiveNames(const TuneSpec& spec) {
  std::vector<std::string> names;
  for (Objective o : spec.objectives) names.push_back(core::NameOf(kObjectiveNames, o));
  return names;
}

std::string ParetoCsv(const TuningProblem& problem, const ParetoOutcome& o) {
  const auto names = ObjectiveNames(problem.spec());
  std::string csv = "member";
  for (const auto& g : problem.genes()) csv += "," + g.name;
  for (const auto& n : names) csv += "," + n;
  for (const auto& n : names) csv += ",holdout_" + n;
  csv += ",holdout_violation,knee\n";
  const tune::Nsga2Result& r = o.result;
  for (std::size_t p = 0; p < r.front.size(); ++p) {
    const int i = r.front[p];
    csv += std::to_string(p);
    for (std::size_t g = 0; g < problem.genes().size(); ++g) {
      csv += "," + core::FormatNumber("%.17g", problem.genes()[g].Decode(r.population[i][g]));
    }
    for (double v : r.evaluations[i].objectives) csv += "," + core::FormatNumber("%.10g", v);
    const tune::MultiEvaluation& h = o.holdout[p];
    for (double v : h.objectives) csv += "," + core::FormatNumber("%.10g", v);
    csv += "," + core::FormatNumber("%.10g", h.violation);
    csv += std::string(",") + (static_cast<int>(p) == o.knee ? "1" : "0") + "\n";
  }
  return csv;
}

}  // namespace

namespace {

std::string Nsga2Fingerprint(const TuningProblem& problem, const tune::Nsga2Options& n) {
  tune::GaOptions g;  // the problem's digest, with what decides NSGA-II's generations
  g.population = n.population;
  g.seed = n.seed;
  g.crossover_prob = n.crossover_prob;
  g.sbx_eta = n.sbx_eta;
  g.poly_eta = n.poly_eta;
  g.mutation_prob = n.mutation_prob;
  return "nsga2-" + problem.Fingerprint(g);
}

std::string CheckpointJson(const ParetoOutcome& o, const tune::Nsga2Result& r,
                           const std::string& fingerprint) {
  nlohmann::ordered_json j;
  j["format"] = "smclab-nsga2-checkpoint-2";
  j["fingerprint"] = fingerprint;
  j["generations_run"] = r.generations_run;
  j["evaluations"] = r.evaluations_count;
  j["population"] = r.population;
  nlohmann::ordered_json ev = nlohmann::ordered_json::array();
  for (const auto& e : r.evaluations)
    ev.push_back({{"objectives", e.objectives}, {"violation", e.violation}});
  j["evaluated"] = ev;
  j["reference"] = o.reference;
  j["hypervolume"] = o.hypervolume;
  return SealedJson(std::move(j), fingerprint);
}

/// The checkpoint, checked against this run before anything of it is used.
tune::Nsga2Result ReadCheckpoint(const std::string& path, const std::string& fingerprint,
                                 const TuningProblem& problem, const tune::Nsga2Options& n,
                                 ParetoOutcome* o) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError("checkpoint '" + path + "': cannot be opened for reading");
  tune::Nsga2Result r;
  auto bad = [&](const std::string& why) {
    throw core::InputError("checkpoint '" + path + "': " + why);
  };
  try {
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(in);
    if (!j.is_object() || !j.contains("format") || !j["format"].is_string() ||
        j["format"].get<std::string>().rfind("smclab-nsga2-checkpoint-", 0) != 0) {
      bad("not an smclab nsga2 checkpoint");
    }
    if (j.at("fingerprint") != fingerprint) {
      bad("written by a tuning with another configuration, objectives or settings");
    }
    CheckSeal(j, fingerprint, path);
    r.generations_run = static_cast<int>(
        CheckpointInteger(j.at("generations_run"), "generations_run", path,
                          std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
    r.evaluations_count =
        CheckpointInteger(j.at("evaluations"), "evaluations", path,
                          std::numeric_limits<long>::min(), std::numeric_limits<long>::max());
    r.population = j.at("population").get<std::vector<std::vector<double>>>();
    for (const auto& e : j.at("evaluated")) {
      r.evaluations.push_back(
          {e.at("objectives").get<std::vector<double>>(), e.at("violation").get<double>()});
    }
    o->reference = j.at("reference").get<std::vector<double>>();
    o->hypervolume = j.at("hypervolume").get<std::vector<double>>();
  } catch (const core::InputError&) {
    throw;
  } catch (const std::exception& e) {
    bad(std::string("unreadable (") + e.what() + ")");
  }
  const std::size_t m = problem.spec().objectives.size();
  const std::size_t d = problem.genes().size();
  if (r.generations_run < 1 || r.generations_run > n.generations) {
    bad("field 'generations_run' is " + std::to_string(r.generations_run) + " (1 to " +
        std::to_string(n.generations) + " for --generations " + std::to_string(n.generations) +
        ")");
  }
  if (static_cast<int>(r.population.size()) != n.population) {
    bad("field 'population' holds " + std::to_string(r.population.size()) +
        " members (--population " + std::to_string(n.population) + ")");
  }
  if (r.evaluations.size() != r.population.size()) {
    bad("field 'evaluated' holds " + std::to_string(r.evaluations.size()) + " evaluations for " +
        std::to_string(r.population.size()) + " members");
  }
  if (r.evaluations_count < static_cast<long>(r.population.size())) {
    bad("field 'evaluations' is " + std::to_string(r.evaluations_count));
  }
  for (const auto& x : r.population) {
    if (x.size() != d) {
      bad("field 'population' has a member of " + std::to_string(x.size()) +
          " genes (the controller has " + std::to_string(d) + ")");
    }
    for (double u : x) {
      if (!(u >= 0.0 && u <= 1.0)) bad("field 'population' has a gene outside the unit cube");
    }
  }
  for (const auto& e : r.evaluations) {
    if (e.objectives.size() != m) {
      bad("field 'evaluated' has " + std::to_string(e.objectives.size()) + " objectives (" +
          std::to_string(m) + " in --objectives)");
    }
    if (!(e.violation >= 0.0) || !std::isfinite(e.violation)) {
      bad("field 'evaluated' has a violation that is negative or not finite");
    }
    for (double v : e.objectives) {
      if (!std::isfinite(v)) bad("field 'evaluated' has a non-finite objective");
    }
  }
  if (!o->reference.empty() && o->reference.size() != m) {
    bad("field 'reference' has " + std::to_string(o->reference.size()) + " values (" +
        std::to_string(m) + " objectives)");
  }
  for (double v : o->reference) {
    if (!std::isfinite(v) || v < 0.0) bad("field 'reference' holds a negative or non-finite value");
  }
  if (static_cast<int>(o->hypervolume.size()) != r.generations_run) {
    bad("field 'hypervolume' holds " + std::to_string(o->hypervolume.size()) +
        " generations (generations_run " + std::to_string(r.generations_run) + ")");
  }
  return r;
}

}  // namespace

ParetoOutcome RunParetoTuning(const TuningProblem& problem, const ParetoRunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const TuneSpec& spec = problem.spec();
  if (spec.objectives.empty()) throw std::invalid_argument("--objectives: name at least one");
  ParetoOutcome o;
  const fs::path out(opt.out);
  o.csv_path = SiblingPath(opt.out, ".pareto.csv");
  o.members_dir = SiblingPath(opt.out, ".pareto");
  o.history_path = HistoryPathFor(opt.out);
  o.checkpoint_path = CheckpointPathFor(opt.out);
  const std::string fingerprint = Nsga2Fingerprint(problem, opt.nsga2);
  core::OutputLock lock;  // one writer per gains file (rank 0 writes)
  if (tune::Cluster::Get().root()) lock = core::OutputLock::File(opt.out);
  std::optional<tune::Nsga2Result> resume;
  if (opt.resume) resume = ReadCheckpoint(o.checkpoint_path, fingerprint, problem, opt.nsga2, &o);
  const int d = static_cast<int>(problem.genes().size());
  // Across MPI ranks every rank runs the same NSGA-II; each batch of evaluations is dealt over
  // the ranks and gathered on all of them by index (objectives, then the violation), so every
  // rank holds the same population. A stop (SIGINT) is decided together at the next gather.
  const tune::Cluster& cluster = tune::Cluster::Get();
  tune::Nsga2Options nsga2 = opt.nsga2;
  const std::atomic<bool>* stop = opt.stop;
  std::atomic<bool> collective_stop{false};
  const std::size_t m = spec.objectives.size();
  auto map_batch = [&](int n, const std::function<tune::MultiEvaluation(int)>& f,
                       std::vector<tune::MultiEvaluation>* out, const std::atomic<bool>* halt) {
    std::vector<double> all;
    const bool ok = cluster.MapAll(
        n, static_cast<int>(m) + 1, nsga2.threads,
        [&](int i, double* rec) {
          const tune::MultiEvaluation e = f(i);
          std::copy_n(e.objectives.begin(), m, rec);
          rec[m] = e.violation;
        },
        &all, halt);
    if (!ok) {
      collective_stop = true;
      return false;
    }
    out->assign(static_cast<std::size_t>(n), {});
    for (int i = 0; i < n; ++i) {
      const double* rec = all.data() + static_cast<std::size_t>(i) * (m + 1);
      (*out)[i].objectives.assign(rec, rec + m);
      (*out)[i].violation = rec[m];
    }
    return true;
  };
  if (cluster.distributed()) {
    stop = &collective_stop;
    nsga2.evaluate_batch = [&](const std::vector<std::vector<double>>& xs,
                               std::vector<tune::MultiEvaluation>* out) {
      return map_batch(
          static_cast<int>(xs.size()),
          [&](int i) { return problem.EvaluateObjectives(xs[static_cast<std::size_t>(i)]); }, out,
          opt.stop);
    };
  }
  auto on_generation = [&](int g, const tune::Nsga2Result& r) {
    if (o.reference.empty() && !r.front.empty()) {
      // The reference point, fixed for the rest of the run at the first generation with a
      // feasible member (under tight constraints that need not be the first).
      o.reference.assign(spec.objectives.size(), 0.0);
      for (const auto& e : r.evaluations) {
        if (e.violation > 0.0) continue;
        for (std::size_t k = 0; k < e.objectives.size(); ++k) {
          o.reference[k] = std::max(o.reference[k], 1.1 * e.objectives[k]);
        }
      }
    }
    std::vector<std::vector<double>> pts;
    for (int i : r.front) pts.push_back(r.evaluations[i].objectives);
    o.hypervolume.push_back(o.reference.empty() ? 0.0 : tune::Hypervolume(pts, o.reference));
    if (!cluster.root()) return;  // rank 0 writes and reports
    core::WriteFileAtomic(o.checkpoint_path, CheckpointJson(o, r, fingerprint));
    if (opt.progress) {
      opt.progress({"generation", static_cast<double>(g + 1),
                    static_cast<double>(opt.nsga2.generations),
                    "front " + std::to_string(r.front.size()) + "  hypervolume " +
                        core::FormatNumber("%.4g", o.hypervolume.back())});
    }
  };
  o.result =
      tune::RunNsga2([&](const std::vector<double>& u) { return problem.EvaluateObjectives(u); }, d,
                     nsga2, stop, on_generation, resume ? &*resume : nullptr);
  o.interrupted = o.result.interrupted;
  if (o.result.generations_run == 0) return o;  // nothing complete to write
  if (o.result.front.empty()) {
    // No candidate met its runs and constraints: no gains to write (the checkpoint stays, so
    // --resume with more generations continues).
    o.least_violation = std::numeric_limits<double>::infinity();
    for (const tune::MultiEvaluation& e : o.result.evaluations) {
      o.least_violation = std::min(o.least_violation, e.violation);
    }
    return o;
  }
  const std::vector<ScenarioSpec> held_out = spec.HeldOut();
  o.holdout.resize(o.result.front.size());
  if (opt.progress) {
    opt.progress({"held-out", 0.0, static_cast<double>(o.result.front.size()), ""});
  }
  auto score_held_out = [&](int p) {
    const std::vector<double>& u = o.result.population[o.result.front[p]];
    return held_out.empty() ? tune::MultiEvaluation{} : problem.EvaluateObjectivesOn(u, held_out);
  };
  const int front_n = static_cast<int>(o.result.front.size());
  if (cluster.distributed() && !held_out.empty()) {
    map_batch(front_n, score_held_out, &o.holdout, nullptr);  // runs to the end, as below
  } else {
    tune::ParallelFor(front_n, opt.nsga2.threads, [&](int p) { o.holdout[p] = score_held_out(p); });
  }
  o.knee = KneePoint(o.result.evaluations, o.result.front);

  // Files: the knee's gains, the front, its members' gains, the history.
  const auto names = ObjectiveNames(spec);
  auto describe = [&](const tune::MultiEvaluation& e) {
    std::string s;
    for (std::size_t k = 0; k < names.size(); ++k) {
      s += (k ? ", " : "") + names[k] + " " + core::FormatNumber("%.6g", e.objectives[k]);
    }
    return s;
  };
  std::vector<std::pair<std::string, std::string>> files;
  if (!cluster.root()) return o;  // rank 0 writes
  core::PrepareOutputDir(o.members_dir);
  for (std::size_t p = 0; p < o.result.front.size(); ++p) {
    const int i = o.result.front[p];
    const std::vector<std::string> comments = {
        "smclab tune --algorithm nsga2 " +
            std::string(o.interrupted ? "(INTERRUPTED: front so far) " : "") + "controller " +
            spec.preset + ", fingerprint " + fingerprint + ", Pareto member " + std::to_string(p) +
            " of " + std::to_string(o.result.front.size()) +
            (static_cast<int>(p) == o.knee ? " (the knee: closest to the ideal point with each "
                                             "objective's log normalised over the front)"
                                           : ""),
        "command: " + opt.command_line,
        "training objectives (" + std::string(core::NameOf(kAggregateNames, spec.aggregate)) +
            " over " + std::to_string(spec.Training().size()) +
            " scenarios): " + describe(o.result.evaluations[i]),
        held_out.empty() ? std::string("no held-out scenarios")
                         : "held-out objectives over " + std::to_string(held_out.size()) +
                               " scenarios: " + describe(o.holdout[p]) +
                               (o.holdout[p].violation > 0.0
                                    ? " (infeasible there: violation " +
                                          core::FormatNumber("%.3g", o.holdout[p].violation) +
                                          "; a constraint's relative excess, >= 1 for a failed "
                                          "run)"
                                    : ""),
        "use: smclab simulate --controller " + spec.preset + " --config " + opt.out};
    const std::string ini = GainsIni(problem, o.result.population[i], comments);
    files.emplace_back(o.members_dir + "/member_" + std::to_string(p) + ".ini", ini);
    if (static_cast<int>(p) == o.knee) files.emplace_back(opt.out, ini);
  }
  files.emplace_back(o.csv_path, ParetoCsv(problem, o));
  nlohmann::ordered_json h;
  nlohmann::ordered_json gens = nlohmann::ordered_json::array();
  for (std::size_t g = 0; g < o.hypervolume.size(); ++g) {
    gens.push_back({{"generation", g}, {"hypervolume", o.hypervolume[g]}});
  }
  h["algorithm"] = "nsga2";
  h["objectives"] = names;
  h["reference"] = o.reference;
  h["generations"] = gens;
  h["front_size"] = o.result.front.size();
  h["evaluations"] = o.result.evaluations_count;
  h["knee"] = o.knee;
  h["complete"] = !o.interrupted;
  files.emplace_back(o.history_path, core::JsonText(h, 2) + "\n");
  core::WriteFilesAtomic(files);
  RemoveStaleFigure(SiblingPath(opt.out, ".pareto.png"));  // not drawn from the front just written
  if (opt.plots) RunPlotScript("plot_pareto.py", o.csv_path);
  o.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

}  // namespace smclab::exp
