#include "smclab/tune/ga.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <thread>

#include "relevance.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/parallel.hpp"
#include "smclab/core/random.hpp"
#include "stream.hpp"

namespace smclab::tune {

void GaOptions::Validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  // The options a request sets are refused naming its field (core::FieldError); the others
  // are the library's own and say what they are.
  auto field = [](const std::string& name, const std::string& value, const std::string& why) {
    throw core::FieldError(name, value, why);
  };
  if (population < 4 || population > kMaxPopulation) {
    field("population", std::to_string(population),
          "must be in [4, " + std::to_string(kMaxPopulation) +
              "] (a population is held in memory whole)");
  }
  if (generations < 1) field("generations", std::to_string(generations), "must be >= 1");
  if (stall < 0) field("stall", std::to_string(stall), "must be >= 0");
  if (tournament_size < 2 || tournament_size > population) {
    bad("tournament size " + std::to_string(tournament_size) + ": must be in [2, population]");
  }
  if (!(threshold_fraction > 0.0 && threshold_fraction <= 1.0)) {
    bad("threshold fraction " + std::to_string(threshold_fraction) + ": must be in (0, 1]");
  }
  if (!(crossover_prob >= 0.0 && crossover_prob <= 1.0)) {
    bad("crossover probability " + std::to_string(crossover_prob) + ": must be in [0, 1]");
  }
  if (!(mutation_prob >= 0.0 && mutation_prob <= 1.0)) {
    field("mutation_prob", core::ShortestNumber(mutation_prob), "must be in [0, 1]");
  }
  if (!(mutation_scale > 0.0 && mutation_scale <= 1.0)) {
    field("mutation_scale", core::ShortestNumber(mutation_scale), "must be in (0, 1]");
  }
  if (!(blend_alpha >= 0.0) || !(sbx_eta > 0.0) || !(poly_eta > 0.0)) {
    bad("crossover/mutation distribution parameters must be positive");
  }
  if (elitism < 0 || elitism >= population) {
    field("elitism", std::to_string(elitism), "must be in [0, {population})");
  }
  if (threads < 1) field("threads", std::to_string(threads), "must be >= 1");
}

namespace {

using detail::kUnranked;
using detail::Relevance;
using detail::Stream;
namespace purpose = detail::purpose;

using detail::Reflect;

void Crossover(const GaOptions& o, Stream* rng, const std::vector<double>& a,
               const std::vector<double>& b, std::vector<double>* c1, std::vector<double>* c2) {
  const std::size_t d = a.size();
  *c1 = a;
  *c2 = b;
  if (rng->Uniform() >= o.crossover_prob) return;
  for (std::size_t j = 0; j < d; ++j) {
    if (o.crossover == GaOptions::Crossover::kBlend) {
      const double lo = std::min(a[j], b[j]), hi = std::max(a[j], b[j]), span = hi - lo;
      (*c1)[j] =
          Reflect(lo - o.blend_alpha * span + rng->Uniform() * (1 + 2 * o.blend_alpha) * span);
      (*c2)[j] =
          Reflect(lo - o.blend_alpha * span + rng->Uniform() * (1 + 2 * o.blend_alpha) * span);
    } else {
      const double u = rng->Uniform();
      const double beta = u <= 0.5 ? std::pow(2 * u, 1 / (o.sbx_eta + 1))
                                   : std::pow(1 / (2 * (1 - u)), 1 / (o.sbx_eta + 1));
      (*c1)[j] = Reflect(0.5 * ((1 + beta) * a[j] + (1 - beta) * b[j]));
      (*c2)[j] = Reflect(0.5 * ((1 - beta) * a[j] + (1 + beta) * b[j]));
    }
  }
}

void Mutate(const GaOptions& o, Stream* rng, std::vector<double>* x) {
  for (double& u : *x) {
    if (rng->Uniform() >= o.mutation_prob) continue;
    if (o.mutation == GaOptions::Mutation::kGaussian) {
      u = Reflect(u + o.mutation_scale * rng->Normal());
    } else {
      const double r = rng->Uniform();
      const double delta = r < 0.5 ? std::pow(2 * r, 1 / (o.poly_eta + 1)) - 1
                                   : 1 - std::pow(2 * (1 - r), 1 / (o.poly_eta + 1));
      u = std::clamp(u + delta, 0.0, 1.0);
    }
  }
}

/// Over the ranked members (finite costs; there is always one, the best).
GenerationStats Stats(const GaState& s, int generation, double wall) {
  GenerationStats g;
  g.generation = generation;
  std::vector<double> ranked;
  for (double c : s.cost) {
    if (std::isfinite(c)) ranked.push_back(c);
  }
  g.best = *std::min_element(ranked.begin(), ranked.end());
  g.worst = *std::max_element(ranked.begin(), ranked.end());
  g.mean = std::accumulate(ranked.begin(), ranked.end(), 0.0) / static_cast<double>(ranked.size());
  g.failures = static_cast<int>(std::count(s.failed.begin(), s.failed.end(), 1));
  g.evaluations = s.evaluations;
  g.wall_seconds = wall;
  return g;
}

/// The next generation from the last complete one: its elites, then the children of the parents
/// its selection picks (the draws of `sel`, made before any cost was known). *priority: each
/// member's parents' summed cost (the elites' own), the order to evaluate it in — children of
/// good parents tend to be good, and finished good candidates let the others stop early.
std::vector<std::vector<double>> Breed(const GaOptions& o, const GaState& s, int generation,
                                       const Relevance& sel, std::vector<double>* priority) {
  const int n = o.population;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return s.cost[a] < s.cost[b]; });
  std::vector<std::vector<double>> next;
  priority->clear();
  for (int e = 0; e < o.elitism; ++e) {
    next.push_back(s.population[order[e]]);
    priority->push_back(s.cost[order[e]]);
  }
  Stream cross(o.seed, generation, purpose::kGaCross), mut(o.seed, generation, purpose::kGaMutate);
  std::size_t p = 0;
  auto pick = [&]() -> int {
    const std::vector<int>& draws = sel.picks()[p++];
    if (o.selection == GaOptions::Selection::kThreshold) {
      // The paper's Selection(): individuals better than the threshold mate, chosen at random.
      return order[draws[0]];
    }
    int best = draws[0];
    for (std::size_t k = 1; k < draws.size(); ++k) {
      if (s.cost[draws[k]] < s.cost[best]) best = draws[k];
    }
    return best;
  };
  while (static_cast<int>(next.size()) < n) {
    const int a = pick(), b = pick();
    std::vector<double> c1, c2;
    Crossover(o, &cross, s.population[a], s.population[b], &c1, &c2);
    Mutate(o, &mut, &c1);
    Mutate(o, &mut, &c2);
    const double parents = s.cost[a] + s.cost[b];
    next.push_back(std::move(c1));
    priority->push_back(parents);
    if (static_cast<int>(next.size()) < n) {
      next.push_back(std::move(c2));
      priority->push_back(parents);
    }
  }
  return next;
}

/// Evaluates generation g's members into *ev (elites, known, looked up in `s`): on the map, or
/// on the threads; with a stoppable objective, a member that provably shapes nothing given the
/// members already finished (`sel`) stops early. False when stopped before all were done.
bool EvaluateGeneration(const Objective& objective, const GaOptions& o, const GaCallbacks& cb,
                        const GaState& s, int g, const std::vector<std::vector<double>>& pop,
                        const std::vector<double>& priority, const Relevance& sel,
                        std::vector<Evaluation>* ev, long* evaluated) {
  ev->assign(pop.size(), {});
  std::mutex mu;
  std::vector<double> known(pop.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<char> have(pop.size(), 0);
  if (g > 0) {  // elites are copies of evaluated individuals: their cost is looked up
    for (std::size_t i = 0; i < pop.size() && static_cast<int>(i) < o.elitism; ++i) {
      for (std::size_t k = 0; k < s.population.size(); ++k) {
        if (s.population[k] == pop[i]) {
          (*ev)[i] = {s.cost[k], s.failed[k] != 0};
          known[i] = s.cost[k];
          have[i] = 1;
          break;
        }
      }
    }
  }
  std::vector<int> todo;
  for (std::size_t i = 0; i < pop.size(); ++i) {
    if (!have[i]) todo.push_back(static_cast<int>(i));
  }
  // The order changes which candidates can stop early, never what they give.
  if (cb.stoppable && !priority.empty()) {
    std::stable_sort(todo.begin(), todo.end(),
                     [&](int a, int b) { return priority[a] < priority[b]; });
  }
  *evaluated = static_cast<long>(todo.size());
  auto run = [&](int k) {
    const int i = todo[static_cast<std::size_t>(k)];
    if (!cb.stoppable) return objective(pop[i]);
    const Evaluation e = cb.stoppable(pop[i], [&](double lower_bound) {
      std::lock_guard<std::mutex> lock(mu);
      return sel.CannotMatter(i, lower_bound, known);
    });
    std::lock_guard<std::mutex> lock(mu);
    if (!e.stopped) known[i] = e.cost;
    return e;
  };
  if (cb.map) {
    std::vector<Evaluation> got;
    if (!cb.map(static_cast<int>(todo.size()), run, &got)) return false;
    for (std::size_t k = 0; k < todo.size(); ++k) (*ev)[todo[k]] = got[k];
    return true;
  }
  return core::ParallelFor(
      static_cast<int>(todo.size()), o.threads, [&](int k) { (*ev)[todo[k]] = run(k); }, cb.stop);
}

/// Generation g's state from its evaluations: the costs of the members that shape nothing are
/// not kept (+inf, failure flag cleared), whether they stopped early or not.
GaState Rank(const GaState& s, int g, std::vector<std::vector<double>> pop,
             const std::vector<Evaluation>& ev, long evaluated, const Relevance& sel, double wall) {
  GaState next = s;
  next.generation = g;
  next.population = std::move(pop);
  const std::size_t n = next.population.size();
  next.cost.resize(n);
  next.failed.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    next.cost[i] = ev[i].stopped ? kUnranked : ev[i].cost;
    next.failed[i] = ev[i].failed ? 1 : 0;
  }
  const std::vector<char> keep = sel.Relevant(next.cost);
  int unranked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i]) continue;
    next.cost[i] = kUnranked;
    next.failed[i] = 0;
    ++unranked;
  }
  next.evaluations += evaluated;
  const auto best = std::min_element(next.cost.begin(), next.cost.end()) - next.cost.begin();
  if (g == 0 || next.cost[best] < s.best_cost) {
    next.stall_count = 0;
    next.best_cost = next.cost[best];
    next.best_x = next.population[best];
  } else {
    next.stall_count = s.stall_count + 1;
  }
  next.history.push_back(Stats(next, g, wall));
  next.history.back().unranked = unranked;
  return next;
}

}  // namespace

GaResult RunGa(const Objective& objective, int dims, const GaOptions& o, const GaCallbacks& cb,
               const std::optional<GaState>& resume,
               const std::vector<std::vector<double>>& initial) {
  o.Validate();
  if (dims < 1) throw std::invalid_argument("the GA needs at least one gene");
  const auto t0 = std::chrono::steady_clock::now();
  const double wall_before =
      resume && !resume->history.empty() ? resume->history.back().wall_seconds : 0.0;
  auto wall = [&] {
    return wall_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  GaResult result;
  GaState s;
  std::vector<std::vector<double>> pop;
  if (resume && resume->generation >= 0) {
    s = *resume;
    if (static_cast<int>(s.population.size()) != o.population ||
        static_cast<int>(s.best_x.size()) != dims) {
      throw std::invalid_argument("checkpoint does not match the population size or genes");
    }
  }
  int g = s.generation + 1;
  std::vector<double> priority;  // the order in which to evaluate (Breed)
  if (g == 0) {
    Stream init(o.seed, 0, purpose::kGaInit);
    pop.assign(o.population, std::vector<double>(dims));
    for (auto& x : pop) {
      for (double& u : x) u = init.Uniform();
    }
    for (std::size_t i = 0; i < initial.size() && i < pop.size(); ++i) {
      if (static_cast<int>(initial[i].size()) != dims) {
        throw std::invalid_argument("initial individual has the wrong number of genes");
      }
      for (int j = 0; j < dims; ++j) pop[i][j] = std::clamp(initial[i][j], 0.0, 1.0);
    }
  }
  for (; g < o.generations; ++g) {
    if (g > 0) {
      if (o.stall > 0 && s.stall_count >= o.stall) {
        result.stalled = true;
        break;
      }
      pop = Breed(o, s, g, Relevance(o, g), &priority);
    }
    // The selection that will breed generation g + 1, drawn now: what decides which of this
    // generation's members matter (those bred from, the elites, the best).
    const Relevance next_selection(o, g + 1);
    std::vector<Evaluation> ev;
    long evaluated = 0;
    if (!EvaluateGeneration(objective, o, cb, s, g, pop, priority, next_selection, &ev,
                            &evaluated)) {
      result.interrupted = true;
      break;
    }
    s = Rank(s, g, pop, ev, evaluated, next_selection, wall());
    if (cb.on_generation) cb.on_generation(s);
    if (cb.stop && cb.stop->load()) {
      result.interrupted = g + 1 < o.generations;
      ++g;
      break;
    }
  }
  result.state = std::move(s);
  return result;
}

}  // namespace smclab::tune
