#include "relevance.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "stream.hpp"

namespace smclab::tune::detail {

Relevance::Relevance(const GaOptions& o, int generation) : o_(o) {
  const int n = o.population;
  const int picks = 2 * ((n - o.elitism + 1) / 2);  // Breed: two picks per pair of children
  Stream sel(o.seed, generation, purpose::kGaSelect);
  picks_of_.resize(static_cast<std::size_t>(n));
  const int pool = std::max(2, static_cast<int>(std::ceil(o.threshold_fraction * n)));
  for (int p = 0; p < picks; ++p) {
    std::vector<int> draws;
    if (o.selection == GaOptions::Selection::kThreshold) {
      draws.push_back(sel.Index(pool));
    } else {
      for (int k = 0; k < o.tournament_size; ++k) {
        draws.push_back(sel.Index(n));
        picks_of_[draws.back()].push_back(p);
      }
    }
    picks_.push_back(std::move(draws));
  }
}

int Relevance::CountBelow(const std::vector<double>& known, int i, double x) {
  int c = 0;
  for (std::size_t j = 0; j < known.size(); ++j) {
    if (static_cast<int>(j) != i && known[j] < x) ++c;  // NaN compares false
  }
  return c;
}

bool Relevance::CannotMatter(int i, double lower_bound, const std::vector<double>& known) const {
  const int n = o_.population;
  // Not an elite and not the best: that many members are known to be strictly better.
  if (CountBelow(known, i, lower_bound) < std::max(1, o_.elitism)) return false;
  if (o_.selection == GaOptions::Selection::kThreshold) {
    const int pool = std::max(2, static_cast<int>(std::ceil(o_.threshold_fraction * n)));
    return CountBelow(known, i, lower_bound) >= pool;  // outside the mating pool
  }
  // Loses every tournament it is drawn in: each holds a finished member strictly better.
  for (int p : picks_of_[static_cast<std::size_t>(i)]) {
    bool beaten = false;
    for (int j : picks_[static_cast<std::size_t>(p)]) {
      beaten = beaten || (j != i && known[static_cast<std::size_t>(j)] < lower_bound);
    }
    if (!beaten) return false;
  }
  return true;
}

std::vector<char> Relevance::Relevant(const std::vector<double>& cost) const {
  const int n = o_.population;
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cost[a] < cost[b]; });
  std::vector<char> keep(static_cast<std::size_t>(n), 0);
  keep[order[0]] = 1;  // the best
  for (int e = 0; e < o_.elitism; ++e) keep[order[e]] = 1;
  if (o_.selection == GaOptions::Selection::kThreshold) {
    const int pool = std::max(2, static_cast<int>(std::ceil(o_.threshold_fraction * n)));
    for (int k = 0; k < pool && k < n; ++k) keep[order[k]] = 1;
    return keep;
  }
  for (const std::vector<int>& draws : picks_) {
    int best = draws[0];
    for (std::size_t k = 1; k < draws.size(); ++k) {
      if (cost[draws[k]] < cost[best]) best = draws[k];
    }
    keep[best] = 1;
  }
  return keep;
}

}  // namespace smclab::tune::detail
