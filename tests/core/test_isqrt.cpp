// qsmf::isqrt(a) == floor(sqrt(a)) for every 64-bit a: exhaustive on [0, 2^20], around every
// perfect square k^2 +- 1 for k up to 2^16 and near 2^64 - 1, and on 2^21 random values of every
// magnitude, each checked exactly by r^2 <= a < (r + 1)^2 in unsigned __int128 (no float).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "qsmf/isqrt.hpp"

namespace {

__extension__ typedef unsigned __int128 u128;

::testing::AssertionResult is_floor_sqrt(uint64_t a, uint32_t r) {
  const u128 rr = u128(r) * r;
  const u128 r1 = (u128(r) + 1) * (u128(r) + 1);
  if (rr <= a && u128(a) < r1) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "isqrt(0x" << std::hex << a << ") = 0x" << r;
}

TEST(Isqrt, ExhaustiveUpTo2Pow20) {
  for (uint64_t a = 0; a <= (uint64_t(1) << 20); ++a) ASSERT_TRUE(is_floor_sqrt(a, qsmf::isqrt(a)));
}

TEST(Isqrt, AroundEveryPerfectSquareUpTo2Pow16) {
  for (uint64_t k = 1; k <= (uint64_t(1) << 16); ++k) {
    const uint64_t sq = k * k;
    ASSERT_EQ(qsmf::isqrt(sq), k);
    ASSERT_EQ(qsmf::isqrt(sq - 1), k - 1);
    ASSERT_EQ(qsmf::isqrt(sq + 1), k);
  }
}

TEST(Isqrt, NearTheTopOfTheRange) {
  const uint64_t top = ~uint64_t(0);
  EXPECT_EQ(qsmf::isqrt(top), 0xFFFFFFFFu);
  for (uint64_t i = 0; i < 100000; ++i) ASSERT_TRUE(is_floor_sqrt(top - i, qsmf::isqrt(top - i)));
  // The largest squares: (2^32 - j)^2 and their neighbours.
  for (uint64_t j = 1; j <= 70000; ++j) {
    const uint64_t k = (uint64_t(1) << 32) - j;
    const uint64_t sq = k * k;
    ASSERT_EQ(qsmf::isqrt(sq), k);
    ASSERT_EQ(qsmf::isqrt(sq - 1), k - 1);
    ASSERT_EQ(qsmf::isqrt(sq + 1), k);
  }
  // Powers of two and their neighbours (each leading-bit position of the loop's start).
  for (int b = 0; b < 64; ++b) {
    const uint64_t p = uint64_t(1) << b;
    ASSERT_TRUE(is_floor_sqrt(p, qsmf::isqrt(p)));
    ASSERT_TRUE(is_floor_sqrt(p - 1, qsmf::isqrt(p - 1)));
    ASSERT_TRUE(is_floor_sqrt(p + 1, qsmf::isqrt(p + 1)));
  }
}

TEST(Isqrt, RandomValuesOfEveryMagnitude) {
  std::mt19937_64 rng(0x5eed);
  for (int i = 0; i < (1 << 21); ++i) {
    const uint64_t a = rng() >> (i % 64);  // uniform bits, then every leading-bit position
    ASSERT_TRUE(is_floor_sqrt(a, qsmf::isqrt(a)));
  }
}

}  // namespace
