#include "smclab/plant/reference.hpp"

#include <gtest/gtest.h>

namespace smclab::plant {
namespace {

TEST(PaperReference, InitialValuesAndDerivativesMatchFiniteDifferences) {
  const PaperReference ref;
  const RefSample r0 = ref.Eval(0.0);
  EXPECT_NEAR(r0.q[0], M_PI / 4, 1e-15);  // so e1(0) = π/4 from q(0) = 0
  EXPECT_NEAR(r0.q[1], 0.0, 1e-15);
  EXPECT_NEAR(r0.qd[1], M_PI / 6, 1e-15);  // ė2(0) = π/6
  const double h = 1e-5;
  for (double t : {0.3, 2.0, 7.7, 15.1}) {
    const RefSample a = ref.Eval(t - h), b = ref.Eval(t + h), r = ref.Eval(t);
    EXPECT_NEAR(((b.q - a.q) / (2 * h) - r.qd).norm(), 0.0, 1e-9);
    EXPECT_NEAR(((b.qd - a.qd) / (2 * h) - r.qdd).norm(), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace smclab::plant
