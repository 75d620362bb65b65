#include "voxprm/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>

namespace voxprm {
namespace {

TEST(Rng, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    differs |= x != c.next();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, ForkIsDeterministicAndIndependent) {
  Rng a(7);
  Rng f1 = a.fork(1), f1b = a.fork(1), f2 = a.fork(2);
  const auto x = f1.next();
  EXPECT_EQ(x, f1b.next());
  EXPECT_NE(x, f2.next());
}

TEST(Rng, BelowStaysInRangeAndCoversIt) {
  Rng r(1);
  int counts[7] = {};
  for (int i = 0; i < 7000; ++i) {
    const auto v = r.below(7);
    ASSERT_LT(v, 7u);
    ++counts[v];
  }
  for (int c : counts) EXPECT_GT(c, 800);  // expected 1000 each
}

TEST(Rng, RotationsAreUnitAndUniformInW) {
  Rng r(3);
  // For uniform rotations, |w| of the quaternion has density (on [0,1]) (4/pi) sqrt(1-w^2)... the
  // mean of w^2 is 1/4 for any uniform distribution on S^3.
  double mean_w2 = 0;
  constexpr int kN = 20000;
  for (int i = 0; i < kN; ++i) {
    const Quat q = r.rotation();
    ASSERT_NEAR(q.norm(), 1.0, 1e-12);
    mean_w2 += q.w() * q.w() / kN;
  }
  EXPECT_NEAR(mean_w2, 0.25, 0.01);
}

TEST(Rng, NormalHasUnitVariance) {
  Rng r(5);
  double s = 0, s2 = 0;
  constexpr int kN = 50000;
  for (int i = 0; i < kN; ++i) {
    const double x = r.normal();
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / kN, 0.0, 0.02);
  EXPECT_NEAR(s2 / kN, 1.0, 0.03);
}

}  // namespace
}  // namespace voxprm
