// Checkpoints (docs/formats.md, "Checkpoints"): the seal, the GA's and NSGA-II's. A frozen
// format: a change here makes the checkpoints of earlier builds unreadable.
#include "smclab/exp/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/json_text.hpp"
#include "smclab/core/random.hpp"

namespace smclab::exp {

namespace {

std::string Checksum(const nlohmann::ordered_json& body, const std::string& fingerprint) {
  const std::string text = fingerprint + "\n" + core::JsonText(body);
  std::uint64_t h = 0x9E3779B97F4A7C15ULL;
  for (unsigned char c : text) h = core::Mix64(h ^ c);
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

std::string SealedJson(nlohmann::ordered_json body, const std::string& fingerprint) {
  const std::string sum = Checksum(body, fingerprint);
  body["checksum"] = sum;
  return core::JsonText(body, 1) + "\n";
}

void CheckSeal(const nlohmann::ordered_json& parsed, const std::string& fingerprint,
               const std::string& path) {
  if (!parsed.is_object() || !parsed.contains("checksum") || !parsed["checksum"].is_string()) {
    throw core::InputError("checkpoint '" + path +
                           "': no checksum (written by an older smclab, or not by smclab); "
                           "delete it to start afresh");
  }
  nlohmann::ordered_json body = parsed;
  const std::string stored = body["checksum"].get<std::string>();
  body.erase("checksum");
  if (stored != Checksum(body, fingerprint)) {
    throw core::InputError("checkpoint '" + path +
                           "': checksum does not match its content (edited by hand or damaged); "
                           "delete it to start afresh");
  }
}

long CheckpointInteger(const nlohmann::ordered_json& value, const std::string& field,
                       const std::string& path, long lo, long hi) {
  const auto refuse = [&] {
    throw core::InputError("checkpoint '" + path + "': field '" + field + "' is " + value.dump() +
                           " (an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                           "] allowed)");
  };
  if (value.is_number_unsigned()) {
    const auto u = value.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(hi)) refuse();
    return static_cast<long>(u);
  }
  if (!value.is_number_integer()) refuse();
  const auto x = value.get<std::int64_t>();
  if (x < lo || x > hi) refuse();
  return static_cast<long>(x);
}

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

/// The largest checkpoint read: a front of 10^4 members of 50 genes is a few MiB.
constexpr std::size_t kMaxCheckpointBytes = std::size_t{64} << 20;

tune::GaState ReadCheckpoint(const std::string& path, const std::string& fingerprint,
                             const CheckpointShape& shape) {
  // A regular text file of at most 64 MiB (a FIFO, a device or a folder is refused at once).
  return ParseCheckpoint(
      core::ReadTextFile(path, "checkpoint", kMaxCheckpointBytes, /*replaced_by_this_run=*/true),
      path, fingerprint, shape);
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
    // null: an unranked member, whose cost shapes nothing and is not kept (+inf; format 3).
    for (const auto& c : j.at("cost")) {
      s.cost.push_back(c.is_null() ? std::numeric_limits<double>::infinity() : c.get<double>());
    }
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
                          std::to_string(shape.generations - 1) +
                          " for generations = " + std::to_string(shape.generations) + ")");
  }
  if (s.population.size() != P) {
    bad("population", "holds " + std::to_string(s.population.size()) +
                          " members (population = " + std::to_string(P) + ")");
  }
  if (s.cost.size() != P)
    bad("cost", "holds " + std::to_string(s.cost.size()) +
                    " costs (one per member: " + std::to_string(P) + ")");
  if (s.failed.size() != P)
    bad("failed", "holds " + std::to_string(s.failed.size()) +
                      " flags (one per member: " + std::to_string(P) + ")");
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
    if (std::isnan(c) || c < 0.0 || (std::isinf(c) && c < 0.0)) {
      bad("cost", "holds a cost that is negative or not a number (a cost >= 0, or null)");
    }
  }
  if (std::none_of(s.cost.begin(), s.cost.end(), [](double c) { return std::isfinite(c); })) {
    bad("cost", "holds no ranked member (every cost null)");
  }
  if (!std::isfinite(s.best_cost) || s.best_cost < 0.0)
    bad("best_cost", "is not a finite cost (a number >= 0)");
  if (s.stall_count < 0 || s.stall_count > s.generation + 1) {
    bad("stall_count", "is " + std::to_string(s.stall_count) +
                           " (0 to generation + 1 = " + std::to_string(s.generation + 1) + ")");
  }
  if (s.evaluations < static_cast<long>(P)) {
    bad("evaluations", "is " + std::to_string(s.evaluations) + " (at least the population, " +
                           std::to_string(P) + ")");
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

std::string Nsga2CheckpointJson(const Nsga2Checkpoint& c, const std::string& fingerprint) {
  const tune::Nsga2Result& r = c.result;
  nlohmann::ordered_json j;
  j["format"] = kNsga2CheckpointFormat;
  j["fingerprint"] = fingerprint;
  j["generations_run"] = r.generations_run;
  j["evaluations"] = r.evaluations_count;
  j["population"] = r.population;
  nlohmann::ordered_json ev = nlohmann::ordered_json::array();
  for (const auto& e : r.evaluations) {
    ev.push_back({{"objectives", e.objectives}, {"violation", e.violation}});
  }
  j["evaluated"] = ev;
  j["reference"] = c.reference;
  j["hypervolume"] = c.hypervolume;
  return SealedJson(std::move(j), fingerprint);
}

namespace {

/// Every field of a parsed NSGA-II checkpoint against this run.
void CheckNsga2Fields(const Nsga2Checkpoint& c, const Nsga2Shape& shape,
                      const std::function<void(const std::string&)>& bad) {
  const tune::Nsga2Result& r = c.result;
  const std::size_t m = shape.objectives, d = shape.genes;
  if (r.generations_run < 1 || r.generations_run > shape.generations) {
    bad("field 'generations_run' is " + std::to_string(r.generations_run) + " (1 to " +
        std::to_string(shape.generations) +
        " for generations = " + std::to_string(shape.generations) + ")");
  }
  if (static_cast<int>(r.population.size()) != shape.population) {
    bad("field 'population' holds " + std::to_string(r.population.size()) +
        " members (population = " + std::to_string(shape.population) + ")");
  }
  if (r.evaluations.size() != r.population.size()) {
    bad("field 'evaluated' holds " + std::to_string(r.evaluations.size()) + " evaluations for " +
        std::to_string(r.population.size()) + " members");
  }
  if (r.evaluations_count < static_cast<long>(r.population.size())) {
    bad("field 'evaluations' is " + std::to_string(r.evaluations_count) +
        " (at least the population, " + std::to_string(r.population.size()) + ")");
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
          std::to_string(m) + " in the objectives)");
    }
    if (!(e.violation >= 0.0) || !std::isfinite(e.violation)) {
      bad("field 'evaluated' has a violation that is negative or not finite (a number >= 0)");
    }
    for (double v : e.objectives) {
      if (!std::isfinite(v)) bad("field 'evaluated' has a non-finite objective");
    }
  }
  if (!c.reference.empty() && c.reference.size() != m) {
    bad("field 'reference' has " + std::to_string(c.reference.size()) + " values (" +
        std::to_string(m) + " objectives)");
  }
  for (double v : c.reference) {
    if (!std::isfinite(v) || v < 0.0) bad("field 'reference' holds a negative or non-finite value");
  }
  if (static_cast<int>(c.hypervolume.size()) != r.generations_run) {
    bad("field 'hypervolume' holds " + std::to_string(c.hypervolume.size()) +
        " generations (generations_run " + std::to_string(r.generations_run) + ")");
  }
}

}  // namespace

Nsga2Checkpoint ReadNsga2Checkpoint(const std::string& path, const std::string& fingerprint,
                                    const Nsga2Shape& shape) {
  const std::string in =
      core::ReadTextFile(path, "checkpoint", kMaxCheckpointBytes, /*replaced_by_this_run=*/true);
  Nsga2Checkpoint c;
  tune::Nsga2Result& r = c.result;
  const auto bad = [&](const std::string& why) {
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
    c.reference = j.at("reference").get<std::vector<double>>();
    c.hypervolume = j.at("hypervolume").get<std::vector<double>>();
  } catch (const core::InputError&) {
    throw;
  } catch (const std::exception& e) {
    bad(std::string("unreadable (") + e.what() + ")");
  }
  CheckNsga2Fields(c, shape, bad);
  return c;
}

}  // namespace smclab::exp
