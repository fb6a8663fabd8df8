#include "endure/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace endure {

TEST(Rng, SameKeySameStream) {
  Rng a(42, RngPurpose::kDeadlockNoise, 3);
  Rng b(42, RngPurpose::kDeadlockNoise, 3);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a(), b());
}

TEST(Rng, DifferentKeysGiveDifferentStreams) {
  Rng base(42, RngPurpose::kDeadlockNoise, 3);
  Rng other_seed(43, RngPurpose::kDeadlockNoise, 3);
  Rng other_purpose(42, RngPurpose::kMessageDrop, 3);
  Rng other_index(42, RngPurpose::kDeadlockNoise, 4);
  const auto first = base();
  EXPECT_NE(first, other_seed());
  EXPECT_NE(first, other_purpose());
  EXPECT_NE(first, other_index());
}

TEST(Rng, Uniform01IsInRangeWithMeanOneHalf) {
  Rng rng(7, RngPurpose::kPolicy);
  double sum = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.01);
}

TEST(Rng, NormalHasUnitVariance) {
  Rng rng(9, RngPurpose::kPolicy);
  double sum = 0.0, sum_sq = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double z = rng.normal();
    sum += z;
    sum_sq += z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.02);
  EXPECT_NEAR(sum_sq / n, 1.0, 0.03);
}

// np.random.seed(0); np.random.rand() == 0.5488135039273248 (numpy's documented first draw).
TEST(NumpyLegacyRng, MatchesNumpyFirstDraws) {
  NumpyLegacyRng rng(0);
  EXPECT_DOUBLE_EQ(rng.rand(), 0.5488135039273248);
  EXPECT_DOUBLE_EQ(rng.rand(), 0.7151893663724195);
  EXPECT_DOUBLE_EQ(rng.rand(), 0.6027633760716439);
}

// np.random.seed(0); np.random.randn() == 1.764052345967664, then 0.4001572083672233.
TEST(NumpyLegacyRng, RandnMatchesNumpyPolarMethodWithCache) {
  NumpyLegacyRng rng(0);
  EXPECT_DOUBLE_EQ(rng.randn(), 1.764052345967664);
  EXPECT_DOUBLE_EQ(rng.randn(), 0.4001572083672233);
}

}  // namespace endure
