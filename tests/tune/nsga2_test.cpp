// NSGA-II (tune/nsga2.hpp): constrained domination, the fast non-dominated sort, crowding,
// exact hypervolumes, convergence on ZDT1's known front, and the same result on 1 and 2 threads.
#include "smclab/tune/nsga2.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace smclab::tune {
namespace {

MultiEvaluation E(std::vector<double> f, double violation = 0.0) {
  return {std::move(f), violation};
}

TEST(Nsga2, ConstrainedDomination) {
  EXPECT_TRUE(Dominates(E({1, 1}), E({2, 2})));
  EXPECT_TRUE(Dominates(E({1, 2}), E({1, 3})));
  EXPECT_FALSE(Dominates(E({1, 3}), E({2, 2})));           // a trade-off
  EXPECT_FALSE(Dominates(E({1, 1}), E({1, 1})));           // equal: neither
  EXPECT_TRUE(Dominates(E({9, 9}), E({0, 0}, 0.5)));       // feasible beats infeasible
  EXPECT_TRUE(Dominates(E({9, 9}, 0.1), E({0, 0}, 0.5)));  // smaller violation
  EXPECT_FALSE(Dominates(E({0, 0}, 0.5), E({9, 9}, 0.1)));
}

TEST(Nsga2, SortsIntoFronts) {
  // 0,1,2 trade off; 3 is dominated by 1 only; 4 by 3; 5 infeasible.
  const std::vector<MultiEvaluation> e = {E({1, 4}), E({2, 2}), E({4, 1}),
                                          E({3, 3}), E({4, 4}), E({0, 0}, 1.0)};
  const auto fronts = NonDominatedSort(e);
  ASSERT_EQ(fronts.size(), 4u);
  EXPECT_EQ(fronts[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(fronts[1], (std::vector<int>{3}));
  EXPECT_EQ(fronts[2], (std::vector<int>{4}));
  EXPECT_EQ(fronts[3], (std::vector<int>{5}));
}

TEST(Nsga2, CrowdingIsInfiniteAtTheEndsAndTheNormalisedGapBetween) {
  const std::vector<MultiEvaluation> e = {E({0, 4}), E({1, 2}), E({4, 0})};
  const std::vector<double> d = CrowdingDistance(e, {0, 1, 2});
  EXPECT_TRUE(std::isinf(d[0]));
  EXPECT_TRUE(std::isinf(d[2]));
  EXPECT_DOUBLE_EQ(d[1], (4.0 - 0.0) / 4.0 + (4.0 - 0.0) / 4.0);
}

TEST(Nsga2, HypervolumeIsExact) {
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 1}}, {2, 2}), 1.0);
  // Two overlapping rectangles: 2·1 + 1·2 − 1·1.
  EXPECT_DOUBLE_EQ(Hypervolume({{0, 1}, {1, 0}}, {2, 2}), 3.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{0, 1}, {1, 0}, {1.5, 1.5}}, {2, 2}), 3.0);  // dominated: adds 0
  EXPECT_DOUBLE_EQ(Hypervolume({{3, 0}}, {2, 2}), 0.0);  // outside the reference box
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 1, 1}}, {2, 3, 4}), 1.0 * 2.0 * 3.0);
  // Inclusion–exclusion in 3-D: 1·2·2 + 2·1·2 − 1·1·2 = 6 (same z range).
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 0, 0}, {0, 1, 0}}, {2, 2, 2}), 6.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{0.5}}, {2}), 1.5);
}

// ZDT1 (Zitzler, Deb & Thiele 2000), 10 variables: the front is f2 = 1 − sqrt(f1), whose
// hypervolume up to (1.1, 1.1) is 1.21 − 1/3 = 0.8767. 64 × 120 comes within 2 % of it, its
// hypervolume never falls much, and 1 and 2 threads give the same bits.
TEST(Nsga2, ConvergesOnZdt1AndIsTheSameOnAnyThreadCount) {
  const MultiObjective zdt1 = [](const std::vector<double>& x) {
    double g = 0.0;
    for (std::size_t i = 1; i < x.size(); ++i) g += x[i];
    g = 1.0 + 9.0 * g / static_cast<double>(x.size() - 1);
    return MultiEvaluation{{x[0], g * (1.0 - std::sqrt(x[0] / g))}, 0.0};
  };
  Nsga2Options o;
  o.population = 64;
  o.generations = 120;
  o.seed = 7;
  o.reference = {1.1, 1.1};
  const Nsga2Result one = RunNsga2(zdt1, 10, o);
  o.threads = 2;
  const Nsga2Result two = RunNsga2(zdt1, 10, o);
  EXPECT_EQ(one.population, two.population);
  EXPECT_EQ(one.hypervolume, two.hypervolume);
  ASSERT_EQ(one.hypervolume.size(), 120u);
  EXPECT_GT(one.hypervolume.back(), 0.86);
  EXPECT_LT(one.hypervolume.back(), 0.8767 + 1e-9);
  EXPECT_GT(one.hypervolume.back(), one.hypervolume.front());
  EXPECT_GE(one.front.size(), 30u);
  EXPECT_EQ(one.evaluations_count, 64L * 120L);
}

// Resuming from a generation's result ends where the uninterrupted run ends, bit for bit.
TEST(Nsga2, ResumeEqualsTheUninterruptedRun) {
  const MultiObjective f = [](const std::vector<double>& x) {
    return MultiEvaluation{{x[0] + x[1], (1 - x[0]) * (1 - x[0]) + x[2]}, x[1] > 0.9 ? x[1] : 0.0};
  };
  Nsga2Options o;
  o.population = 12;
  o.generations = 9;
  o.reference = {3, 3};
  const Nsga2Result whole = RunNsga2(f, 3, o);
  o.generations = 4;
  const Nsga2Result part = RunNsga2(f, 3, o);
  o.generations = 9;
  o.threads = 2;
  const Nsga2Result resumed = RunNsga2(f, 3, o, nullptr, {}, &part);
  EXPECT_EQ(resumed.population, whole.population);
  EXPECT_EQ(resumed.hypervolume, whole.hypervolume);
  EXPECT_EQ(resumed.evaluations_count, whole.evaluations_count);
  EXPECT_EQ(resumed.generations_run, 9);
  Nsga2Result bad = part;
  bad.population.pop_back();
  EXPECT_THROW(RunNsga2(f, 3, o, nullptr, {}, &bad), std::invalid_argument);
}

}  // namespace
}  // namespace smclab::tune
