#include "smclab/tune/nsga2.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "smclab/core/error.hpp"
#include "smclab/core/parallel.hpp"
#include "smclab/tune/ga.hpp"  // kMaxPopulation
#include "stream.hpp"

namespace smclab::tune {

using detail::Reflect;
using detail::Stream;
namespace purpose = detail::purpose;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void Nsga2Options::Validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (population < 4 || population % 2 != 0 || population > kMaxPopulation) {
    throw core::FieldError(
        "population", std::to_string(population),
        "must be even and in [4, " + std::to_string(kMaxPopulation) + "] for nsga2");
  }
  if (generations < 1) {
    throw core::FieldError("generations", std::to_string(generations), "must be >= 1");
  }
  if (!(crossover_prob >= 0.0 && crossover_prob <= 1.0)) bad("crossover probability in [0, 1]");
  if (!(sbx_eta > 0.0) || !(poly_eta > 0.0)) bad("distribution indices must be > 0");
  if (threads < 1) throw core::FieldError("threads", std::to_string(threads), "must be >= 1");
}

bool Dominates(const MultiEvaluation& a, const MultiEvaluation& b) {
  const bool fa = a.violation <= 0.0, fb = b.violation <= 0.0;
  if (fa != fb) return fa;
  if (!fa) return a.violation < b.violation;
  bool better = false;
  for (std::size_t k = 0; k < a.objectives.size(); ++k) {
    if (a.objectives[k] > b.objectives[k]) return false;
    better = better || a.objectives[k] < b.objectives[k];
  }
  return better;
}

std::vector<std::vector<int>> NonDominatedSort(const std::vector<MultiEvaluation>& e) {
  const int n = static_cast<int>(e.size());
  std::vector<std::vector<int>> dominated(n);
  std::vector<int> count(n, 0);
  std::vector<std::vector<int>> fronts(1);
  for (int p = 0; p < n; ++p) {
    for (int q = 0; q < n; ++q) {
      if (p == q) continue;
      if (Dominates(e[p], e[q])) {
        dominated[p].push_back(q);
      } else if (Dominates(e[q], e[p])) {
        ++count[p];
      }
    }
    if (count[p] == 0) fronts[0].push_back(p);
  }
  for (std::size_t f = 0; !fronts[f].empty(); ++f) {
    std::vector<int> next;
    for (int p : fronts[f]) {
      for (int q : dominated[p]) {
        if (--count[q] == 0) next.push_back(q);
      }
    }
    std::sort(next.begin(), next.end());
    fronts.push_back(std::move(next));
  }
  fronts.pop_back();  // the empty one that ended the loop
  return fronts;
}

std::vector<double> CrowdingDistance(const std::vector<MultiEvaluation>& e,
                                     const std::vector<int>& front) {
  const std::size_t n = front.size();
  std::vector<double> d(n, 0.0);
  if (n == 0) return d;
  const std::size_t m = e[front[0]].objectives.size();
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < m; ++k) {
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return e[front[a]].objectives[k] < e[front[b]].objectives[k];
    });
    const double lo = e[front[order.front()]].objectives[k];
    const double hi = e[front[order.back()]].objectives[k];
    d[order.front()] = d[order.back()] = kInf;
    if (!(hi > lo)) continue;
    for (std::size_t i = 1; i + 1 < n; ++i) {
      d[order[i]] +=
          (e[front[order[i + 1]]].objectives[k] - e[front[order[i - 1]]].objectives[k]) / (hi - lo);
    }
  }
  return d;
}

namespace {
/// Area dominated by 2-D points up to (r0, r1).
double Area2(std::vector<std::pair<double, double>> p, double r0, double r1) {
  std::sort(p.begin(), p.end());
  double area = 0.0, best1 = r1;
  for (const auto& [x, y] : p) {
    if (!(x < r0) || !(y < best1)) continue;
    area += (r0 - x) * (best1 - y);
    best1 = y;
  }
  return area;
}
}  // namespace

double Hypervolume(const std::vector<std::vector<double>>& points, const std::vector<double>& ref) {
  const std::size_t m = ref.size();
  std::vector<std::vector<double>> pts;
  for (const auto& p : points) {
    bool inside = p.size() == m;
    for (std::size_t k = 0; inside && k < m; ++k) inside = std::isfinite(p[k]) && p[k] < ref[k];
    if (inside) pts.push_back(p);
  }
  if (pts.empty()) return 0.0;
  if (m == 1) {
    double best = ref[0];
    for (const auto& p : pts) best = std::min(best, p[0]);
    return ref[0] - best;
  }
  if (m == 2) {
    std::vector<std::pair<double, double>> p2;
    for (const auto& p : pts) p2.emplace_back(p[0], p[1]);
    return Area2(p2, ref[0], ref[1]);
  }
  if (m != 3) throw std::invalid_argument("hypervolume: 1, 2 or 3 objectives");
  // Slices along the third objective: between consecutive z values, the area of the points
  // whose z is at or below the slice.
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a[2] < b[2]; });
  double volume = 0.0;
  std::vector<std::pair<double, double>> active;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    active.emplace_back(pts[i][0], pts[i][1]);
    const double z_next = i + 1 < pts.size() ? pts[i + 1][2] : ref[2];
    volume += Area2(active, ref[0], ref[1]) * (z_next - pts[i][2]);
  }
  return volume;
}

namespace {

/// Ranks and crowding of a population, for tournaments and survival.
struct Ranking {
  std::vector<int> rank;
  std::vector<double> crowding;
};

Ranking Rank(const std::vector<MultiEvaluation>& e) {
  Ranking r{std::vector<int>(e.size()), std::vector<double>(e.size())};
  const auto fronts = NonDominatedSort(e);
  for (std::size_t f = 0; f < fronts.size(); ++f) {
    const std::vector<double> d = CrowdingDistance(e, fronts[f]);
    for (std::size_t i = 0; i < fronts[f].size(); ++i) {
      r.rank[fronts[f][i]] = static_cast<int>(f);
      r.crowding[fronts[f][i]] = d[i];
    }
  }
  return r;
}

/// (μ + λ) survival: whole fronts while they fit, then the most crowded-apart of the next.
std::vector<int> Survivors(const std::vector<MultiEvaluation>& e, int n) {
  std::vector<int> keep;
  for (const std::vector<int>& front : NonDominatedSort(e)) {
    if (static_cast<int>(keep.size() + front.size()) <= n) {
      keep.insert(keep.end(), front.begin(), front.end());
      continue;
    }
    const std::vector<double> d = CrowdingDistance(e, front);
    std::vector<std::size_t> order(front.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return d[a] > d[b]; });
    for (std::size_t i = 0; static_cast<int>(keep.size()) < n; ++i) keep.push_back(front[order[i]]);
    break;
  }
  return keep;
}

std::vector<std::vector<double>> Offspring(const Nsga2Options& o,
                                           const std::vector<std::vector<double>>& pop,
                                           const Ranking& r, int generation) {
  const int n = static_cast<int>(pop.size());
  const std::size_t d = pop[0].size();
  const double pm = o.mutation_prob < 0.0 ? 1.0 / static_cast<double>(d) : o.mutation_prob;
  Stream sel(o.seed, generation, purpose::kNsgaSelect),
      cross(o.seed, generation, purpose::kNsgaCross), mut(o.seed, generation, purpose::kNsgaMutate);
  auto tournament = [&] {
    const int a = sel.Index(n), b = sel.Index(n);
    if (r.rank[a] != r.rank[b]) return r.rank[a] < r.rank[b] ? a : b;
    return r.crowding[a] >= r.crowding[b] ? a : b;
  };
  std::vector<std::vector<double>> kids;
  while (static_cast<int>(kids.size()) < n) {
    std::vector<double> c1 = pop[tournament()], c2 = pop[tournament()];
    if (cross.Uniform() < o.crossover_prob) {
      for (std::size_t j = 0; j < d; ++j) {  // SBX (Deb & Agrawal 1995)
        const double u = cross.Uniform();
        const double beta = u <= 0.5 ? std::pow(2 * u, 1 / (o.sbx_eta + 1))
                                     : std::pow(1 / (2 * (1 - u)), 1 / (o.sbx_eta + 1));
        const double a = c1[j], b = c2[j];
        c1[j] = Reflect(0.5 * ((1 + beta) * a + (1 - beta) * b));
        c2[j] = Reflect(0.5 * ((1 - beta) * a + (1 + beta) * b));
      }
    }
    for (std::vector<double>* c : {&c1, &c2}) {
      for (double& x : *c) {  // polynomial mutation
        if (mut.Uniform() >= pm) continue;
        const double q = mut.Uniform();
        const double delta = q < 0.5 ? std::pow(2 * q, 1 / (o.poly_eta + 1)) - 1
                                     : 1 - std::pow(2 * (1 - q), 1 / (o.poly_eta + 1));
        x = std::clamp(x + delta, 0.0, 1.0);
      }
    }
    kids.push_back(std::move(c1));
    kids.push_back(std::move(c2));
  }
  return kids;
}

bool EvaluateAll(const MultiObjective& f, const Nsga2Options& o,
                 const std::vector<std::vector<double>>& xs, const std::atomic<bool>* stop,
                 std::vector<MultiEvaluation>* out) {
  if (o.evaluate_batch) return o.evaluate_batch(xs, out);
  const int threads = o.threads;
  out->assign(xs.size(), {});
  return core::ParallelFor(
      static_cast<int>(xs.size()), threads, [&](int i) { (*out)[i] = f(xs[i]); }, stop);
}

void Summarise(const Nsga2Options& o, Nsga2Result* r) {
  r->front.clear();
  const auto fronts = NonDominatedSort(r->evaluations);
  for (int i : fronts.empty() ? std::vector<int>{} : fronts[0]) {
    if (r->evaluations[i].violation <= 0.0) r->front.push_back(i);
  }
  if (!o.reference.empty()) {
    std::vector<std::vector<double>> pts;
    for (int i : r->front) pts.push_back(r->evaluations[i].objectives);
    r->hypervolume.push_back(Hypervolume(pts, o.reference));
  }
}

}  // namespace

namespace {
Nsga2Result Continue(const MultiObjective& objective, const Nsga2Options& o,
                     const std::atomic<bool>* stop,
                     const std::function<void(int, const Nsga2Result&)>& on_generation,
                     Nsga2Result r);
}  // namespace

Nsga2Result RunNsga2(const MultiObjective& objective, int dims, const Nsga2Options& o,
                     const std::atomic<bool>* stop,
                     const std::function<void(int, const Nsga2Result&)>& on_generation,
                     const Nsga2Result* resume) {
  o.Validate();
  if (resume != nullptr && resume->generations_run > 0) {
    if (static_cast<int>(resume->population.size()) != o.population ||
        resume->evaluations.size() != resume->population.size()) {
      throw std::invalid_argument(
          "nsga2 resume: the population does not match the requested population size");
    }
    for (const auto& x : resume->population) {
      if (static_cast<int>(x.size()) != dims) {
        throw std::invalid_argument("nsga2 resume: a member has the wrong number of genes");
      }
    }
    Nsga2Result r = *resume;
    r.interrupted = false;
    return Continue(objective, o, stop, on_generation, r);
  }
  Nsga2Result r;
  Stream init(o.seed, 0, purpose::kNsgaInit);
  std::vector<std::vector<double>> pop(o.population, std::vector<double>(dims));
  for (auto& x : pop) {
    for (double& u : x) u = init.Uniform();
  }
  std::vector<MultiEvaluation> ev;
  if (!EvaluateAll(objective, o, pop, stop, &ev)) {
    r.interrupted = true;
    return r;
  }
  r.evaluations_count = o.population;
  r.population = pop;
  r.evaluations = ev;
  Summarise(o, &r);
  r.generations_run = 1;
  if (on_generation) on_generation(0, r);
  return Continue(objective, o, stop, on_generation, r);
}

namespace {
Nsga2Result Continue(const MultiObjective& objective, const Nsga2Options& o,
                     const std::atomic<bool>* stop,
                     const std::function<void(int, const Nsga2Result&)>& on_generation,
                     Nsga2Result r) {
  for (int g = r.generations_run; g < o.generations; ++g) {
    const std::vector<std::vector<double>> kids =
        Offspring(o, r.population, Rank(r.evaluations), g);
    std::vector<MultiEvaluation> kid_ev;
    if (!EvaluateAll(objective, o, kids, stop, &kid_ev)) {
      r.interrupted = true;
      break;
    }
    r.evaluations_count += static_cast<long>(kids.size());
    std::vector<std::vector<double>> all = r.population;
    all.insert(all.end(), kids.begin(), kids.end());
    std::vector<MultiEvaluation> all_ev = r.evaluations;
    all_ev.insert(all_ev.end(), kid_ev.begin(), kid_ev.end());
    const std::vector<int> keep = Survivors(all_ev, o.population);
    r.population.clear();
    r.evaluations.clear();
    for (int i : keep) {
      r.population.push_back(all[i]);
      r.evaluations.push_back(all_ev[i]);
    }
    Summarise(o, &r);
    r.generations_run = g + 1;
    if (on_generation) on_generation(g, r);
  }
  return r;
}
}  // namespace

}  // namespace smclab::tune
