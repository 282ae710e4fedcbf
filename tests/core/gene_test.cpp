#include "smclab/core/gene.hpp"

#include <gtest/gtest.h>

namespace smclab::core {
namespace {

// A gene at its bound stays inside it: on the log scale exp(log(lo) + 1·(log(hi) − log(lo)))
// is 10.00000000000001 for [0.001, 10], a value past a bound that may be where the key's own
// range ends (then the candidate's configuration is refused and the GA scores it as failed).
TEST(Gene, DecodedValuesStayInsideTheBoundsOnBothScales) {
  for (bool log : {false, true}) {
    for (double lo : {1e-3, 0.01, 0.05, 0.1, 0.3, 1.0, 7.0}) {
      for (double hi : {0.9, 1.0, 10.0, 50.0, 100.0, 1000.0, 5000.0}) {
        if (!(hi > lo)) continue;
        const GeneSpec g{"g", "controller.x", -1, lo, hi, log, Range::Positive()};
        EXPECT_EQ(g.Decode(0.0), lo) << lo << " " << hi << " log " << log;
        EXPECT_EQ(g.Decode(1.0), hi) << lo << " " << hi << " log " << log;
        EXPECT_EQ(g.Decode(-0.5), lo);
        EXPECT_EQ(g.Decode(2.0), hi);
        for (int k = 0; k <= 1000; ++k) {
          const double x = g.Decode(k / 1000.0);
          EXPECT_GE(x, lo);
          EXPECT_LE(x, hi);
        }
        EXPECT_EQ(g.Encode(lo), 0.0);
        EXPECT_EQ(g.Encode(hi), 1.0);
      }
    }
  }
}

}  // namespace
}  // namespace smclab::core
