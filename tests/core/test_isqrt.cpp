// qsmf::isqrt(a) == floor(sqrt(a)) for every 64-bit a: exhaustive on [0, 2^20], around every
// perfect square k^2 +- 1 for k up to 2^16 and near 2^64 - 1, and on 2^21 random values of every
// magnitude, each checked exactly by r^2 <= a < (r + 1)^2 in unsigned __int128 (no float).
// The same for isqrt_nearest (round to nearest: (2r - 1)^2 < 4a < (2r + 1)^2), for both forms of
// the top-word root (with divisions, the host's; by table and search, Thumb-1's) and for the
// 16-bit-halves multiply Thumb-1 uses: the host runs the code the Cortex-M0 runs.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "qsmf/detail/fixed_math.hpp"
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

::testing::AssertionResult is_nearest_sqrt(uint64_t a, uint64_t r) {
  const u128 lo = r == 0 ? 0 : (2 * u128(r) - 1) * (2 * u128(r) - 1);  // (2r - 1)^2 < 4a
  const u128 hi = (2 * u128(r) + 1) * (2 * u128(r) + 1);               // 4a < (2r + 1)^2
  const u128 a4 = 4 * u128(a);
  if ((r == 0 ? a == 0 : lo < a4) && a4 < hi) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "isqrt_nearest(0x" << std::hex << a << ") = 0x" << r;
}

TEST(IsqrtNearest, ExhaustiveUpTo2Pow20AndAtEveryRoundingBoundary) {
  for (uint64_t a = 0; a <= (uint64_t(1) << 20); ++a)
    ASSERT_TRUE(is_nearest_sqrt(a, qsmf::isqrt_nearest(a)));
  // The boundary between k and k + 1 lies between k^2 + k and k^2 + k + 1, for every k up to
  // 2^16 and for the largest k (whose k + 1 = 2^32 needs the 33rd bit).
  for (uint64_t k = 1; k <= (uint64_t(1) << 16); ++k) {
    ASSERT_EQ(qsmf::isqrt_nearest(k * k + k), k);
    ASSERT_EQ(qsmf::isqrt_nearest(k * k + k + 1), k + 1);
  }
  for (uint64_t j = 1; j <= 70000; ++j) {
    const uint64_t k = (uint64_t(1) << 32) - j;
    ASSERT_EQ(qsmf::isqrt_nearest(k * k + k), k);
    ASSERT_EQ(qsmf::isqrt_nearest(k * k + k + 1), k + 1);
  }
  EXPECT_EQ(qsmf::isqrt_nearest(~uint64_t(0)), uint64_t(1) << 32);
}

TEST(IsqrtNearest, RandomValuesOfEveryMagnitude) {
  std::mt19937_64 rng(0xbeef);
  for (int i = 0; i < (1 << 21); ++i) {
    const uint64_t a = rng() >> (i % 64);
    ASSERT_TRUE(is_nearest_sqrt(a, qsmf::isqrt_nearest(a)));
  }
}

// Both top-word roots are floor(sqrt(h)) on [2^30, 2^32): at every perfect square and its
// neighbours (where the floor changes), next to the table's knots, and on a stride of the rest.
TEST(IsqrtTop, TableAndDivisionFormsAreTheFloor) {
  auto check = [](uint64_t h) {
    if (h < (uint64_t(1) << 30) || h > 0xFFFFFFFFu) return ::testing::AssertionSuccess();
    const uint32_t d = qsmf::detail::isqrt_top_divide(uint32_t(h));
    const uint32_t t = qsmf::detail::isqrt_top_table(uint32_t(h));
    if (!is_floor_sqrt(h, d)) return is_floor_sqrt(h, d) << " (division form)";
    if (!is_floor_sqrt(h, t)) return is_floor_sqrt(h, t) << " (table form)";
    return ::testing::AssertionSuccess();
  };
  for (uint64_t k = uint64_t(1) << 15; k < (uint64_t(1) << 16); ++k) {
    for (const uint64_t h : {k * k - 1, k * k, k * k + 1, k * k + 2 * k}) ASSERT_TRUE(check(h));
  }
  for (uint64_t j = 16; j < 64; ++j) {
    for (int64_t e = -1000; e <= 1000; ++e) ASSERT_TRUE(check(uint64_t(int64_t(j << 26) + e)));
  }
  for (uint64_t h = uint64_t(1) << 30; h <= 0xFFFFFFFFu; h += 4093) ASSERT_TRUE(check(h));
}

TEST(MulWide, HalvesFormIsTheProduct) {
  std::mt19937_64 rng(0x4a1f);
  const uint32_t edges[] = {0u,          1u,          0xFFFFu,     0x10000u,   0x10001u,
                            0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFEu, 0xFFFFFFFFu};
  for (const uint32_t a : edges)
    for (const uint32_t b : edges)
      ASSERT_EQ(qsmf::detail::mul_wide_by_halves(a, b), uint64_t(a) * b);
  for (int i = 0; i < (1 << 20); ++i) {
    const uint32_t a = uint32_t(rng()), b = uint32_t(rng() >> (i % 32));
    ASSERT_EQ(qsmf::detail::mul_wide_by_halves(a, b), uint64_t(a) * b) << a << " * " << b;
    const uint64_t c = rng() >> (i % 64);
    ASSERT_EQ(qsmf::detail::mul_32x64_by_halves(a, c), a * c) << a << " * " << c;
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
