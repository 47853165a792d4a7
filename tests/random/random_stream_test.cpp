// The one source of random draws (random/random_stream.hpp): its first draws pinned to the bit, so
// that a change of algorithm or standard library shows; the draws' definitions checked against
// the engine's raw words; the normal's moments; and, where the standard library is libstdc++, the
// normal against std::normal_distribution, whose algorithm it follows.
#include "rct/random/random_stream.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace rct {
namespace {

TEST(RandomStream, TheEngineIsTheStandardsMt19937_64) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 (seed 5489).
  RandomStream s(5489);
  std::uint64_t x = 0;
  for (int i = 0; i < 10000; ++i) x = s.raw();
  EXPECT_EQ(x, 9981545732273789042ULL);
}

TEST(RandomStream, UniformAndSymmetricAreTheWordsTop53Bits) {
  RandomStream s(42), words(42);
  for (int i = 0; i < 1000; ++i) {
    const double expected = double(words.raw() >> 11) / 9007199254740992.0;  // 2^53
    const double u = s.uniform();
    ASSERT_EQ(u, expected);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double w = double(words.raw() >> 11) / 9007199254740992.0;
    ASSERT_EQ(s.symmetric(0.25), 0.25 * (2.0 * w - 1.0));
  }
}

TEST(RandomStream, FirstDrawsArePinnedToTheBit) {
  // Written once from this implementation; any change to an algorithm moves them.
  RandomStream u(1);
  EXPECT_EQ(u.uniform(), 0x1.122deafddb434p-3);
  EXPECT_EQ(u.uniform(), 0x1.175c928118c7cp-3);
  EXPECT_EQ(u.symmetric(3.0), -0x1.2bbc524c7a6ap-2);
  RandomStream n(1);
  EXPECT_EQ(n.normal(), -0x1.8c1da014dda1p-2);
  EXPECT_EQ(n.normal(), -0x1.42c3b2b72217p-5);
  EXPECT_EQ(n.normal(), 0x1.5fa75918ca314p-1);
  EXPECT_EQ(n.normal(), -0x1.fdd85e535a476p-3);
}

TEST(RandomStream, NormalHasUnitMomentsAndGaussianTails) {
  RandomStream s(7);
  const int n = 400000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = s.normal();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    beyond2 += std::abs(x) > 2.0;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(double(n)));  // 5 standard errors
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  // P(|x| > 2) = 0.0455003 for a standard normal.
  EXPECT_NEAR(double(beyond2) / n, 0.0455003, 5.0 * std::sqrt(0.0455 * 0.9545 / n));
}

#ifdef __GLIBCXX__
TEST(RandomStream, NormalIsLibstdcxxsNormalDistributionBitForBit) {
  // The algorithm was chosen so that runs with noise made before it keep their bits.
  RandomStream s(3);
  std::mt19937_64 engine(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < 100001; ++i) ASSERT_EQ(s.normal(), normal(engine)) << "draw " << i;
}
#endif

}  // namespace
}  // namespace rct
