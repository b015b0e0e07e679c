// Median<R, NMax>: against numpy.median over the causal window, against a brute-force sort, and
// the property it is chosen for (isolated impulses shorter than (N+1)/2 vanish exactly).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "carry_over.hpp"
#include "golden.hpp"
#include "qsmf/comparators/median.hpp"

namespace {

using qsmf::Median;
using qsmf::MedianParams;
using qsmf::Status;
using qsmf::test::load_golden;

static_assert(std::is_trivially_copyable_v<Median<float, 21>>);
static_assert(sizeof(Median<float, 21>) < 2 * 21 * sizeof(float) + 64,
              "two windows and a few words");

// Usable in constant expressions: a board can build and even run one at compile time.
constexpr float kConstMedian = [] {
  Median<float, 5> m{{5, 0.001}};
  m.reset(1.0f);
  m.step(9.0f);
  m.step(-4.0f);
  return m.step(2.0f);  // window 1 1 9 -4 2
}();
static_assert(kConstMedian == 1.0f);

template <class R> void check_golden_window(int N) {
  const auto g = load_golden("median_" + std::to_string(N) + ".txt");
  ASSERT_EQ(int(g.params[0]), N);
  Median<R, 21> m{{uint32_t(N), g.params[1]}};
  ASSERT_EQ(m.status(), Status::ok);
  m.reset(R(g.rows[0][0]));  // the documented warm-up: the window starts full of the first sample
  std::size_t k = 0;
  for (const auto& r : g.rows) {
    // A median selects one of its samples, and rounding to float keeps the order: exact.
    ASSERT_EQ(m.step(R(r[0])), R(r[1])) << "N " << N << " sample " << k;
    ++k;
  }
}

TEST(Median, MatchesNumpyMedianOverTheCausalWindow) {
  for (const int N : {1, 3, 5, 9, 21}) {
    check_golden_window<double>(N);
    check_golden_window<float>(N);
  }
}

TEST(Median, FixedPointMatchesNumpyExactly) {
  for (const int N : {9, 21}) {
    const auto g = load_golden("median_q16_" + std::to_string(N) + ".txt");
    Median<qsmf::q16_16, 21> m{{uint32_t(N), g.params[1]}};
    m.reset(qsmf::q16_16::from_raw(int32_t(g.rows[0][0])));
    std::size_t k = 0;
    for (const auto& r : g.rows) {
      const auto y = m.step(qsmf::q16_16::from_raw(int32_t(r[0])));
      ASSERT_EQ(y.raw, int32_t(r[1]))
          << "N " << N << " sample " << k << " raw 0x" << std::hex << y.raw;
      ++k;
    }
  }
}

// Many ties (values quantized to a few levels) and the largest window, against sorting a copy.
TEST(Median, MatchesBruteForceWithTiesAndLargeWindows) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> level(-3, 3);
  for (const uint32_t N : {1u, 7u, 63u, 255u}) {
    Median<double, 255> m{{N, 1e-3}};
    std::vector<double> window(N, 0.0);  // a constructed Median has seen zeros
    for (int k = 0; k < 5000; ++k) {
      const double u = 0.5 * level(rng) + (k % 1000 < 500 ? 0.0 : 100.0);
      window.erase(window.begin());
      window.push_back(u);
      std::vector<double> sorted = window;
      std::nth_element(sorted.begin(), sorted.begin() + N / 2, sorted.end());
      ASSERT_EQ(m.step(u), sorted[N / 2]) << "N " << N << " sample " << k;
    }
  }
}

TEST(Median, RemovesIsolatedImpulsesShorterThanHalfTheWindow) {
  for (const uint32_t N : {3u, 5u, 9u, 21u}) {
    const int half = int(N - 1) / 2;  // the longest impulse removed: (N+1)/2 - 1 samples
    Median<double, 21> m{{N, 1e-3}};
    m.reset(2.5);
    for (int burst = 0; burst < 50; ++burst) {
      const double height = (burst % 2 ? 1e6 : -1e6) * (1 + burst);
      const int width = 1 + burst % half;
      for (int k = 0; k < int(N) + 3; ++k) {
        const double u = k < width ? height : 2.5;
        ASSERT_EQ(m.step(u), 2.5) << "N " << N << " width " << width;
      }
    }
    // One sample longer and the impulse gets through: the bound is tight.
    Median<double, 21> m2{{N, 1e-3}};
    m2.reset(2.5);
    double peak = 2.5;
    for (int k = 0; k < int(N) + 3; ++k) peak = std::max(peak, m2.step(k <= half ? 1e6 : 2.5));
    EXPECT_EQ(peak, 1e6) << "N " << N;
  }
}

TEST(Median, WarmUpStartsFromAFullWindow) {
  Median<double, 5> fresh{{3, 1e-3}};  // as if it had seen zeros forever
  EXPECT_EQ(fresh.step(5.0), 0.0);     // median(0, 0, 5)
  EXPECT_EQ(fresh.step(5.0), 5.0);     // median(0, 5, 5)
  Median<double, 5> started{{3, 1e-3}};
  started.reset(7.0);                 // window 7 7 7
  EXPECT_EQ(started.step(1.0), 7.0);  // median(7, 7, 1)
  EXPECT_EQ(started.step(1.0), 1.0);  // median(7, 1, 1)
}

TEST(Median, DerivativeIsTheBackwardDifference) {
  Median<double, 5> m{{5, 0.01}};
  m.reset(0.0);
  double prev = 0.0;
  for (int k = 0; k < 30; ++k) {
    const double y = m.step(0.25 * k);
    EXPECT_DOUBLE_EQ(m.derivative(), (y - prev) / 0.01) << k;
    prev = y;
  }
  m.reset(3.0, -2.0);
  EXPECT_EQ(m.value(), 3.0);
  EXPECT_DOUBLE_EQ(m.derivative(), -2.0);

  Median<qsmf::q16_16, 5> q{{5, 0.001}};
  q.reset(qsmf::q16_16::from_double(1.0), qsmf::q16_16::from_double(3.0));
  EXPECT_EQ(q.value().raw, 65536);
  // x1 - x2 T is held in q16_16: the derivative has a resolution of 1 LSB / T = 0.0153.
  EXPECT_NEAR(q.derivative().to_double(), 3.0, 0.016);
}

TEST(Median, ValidateTable) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Row {
    uint32_t N;
    double T;
    Status want;
  };
  const Row rows[] = {
      {1, 1e-3, Status::ok},          {21, 1e-3, Status::ok},
      {2, 1e-3, Status::bad_window},  {0, 1e-3, Status::bad_window},
      {22, 1e-3, Status::bad_window}, {23, 1e-3, Status::bad_window},
      {5, 0.0, Status::bad_T},        {5, -1.0, Status::bad_T},
      {5, nan, Status::bad_T},        {5, std::numeric_limits<double>::infinity(), Status::bad_T},
  };
  for (const auto& r : rows) {
    EXPECT_EQ((Median<float, 21>::check({r.N, r.T})), r.want) << "N " << r.N << " T " << r.T;
  }
  // Without the capacity, only the domain: 23 is a fine window for a bigger filter.
  EXPECT_EQ(qsmf::check(MedianParams{23, 1e-3}), Status::ok);
  EXPECT_EQ(qsmf::check(MedianParams{24, 1e-3}), Status::bad_window);
}

// Refused params give an inert filter (qsmf/status.hpp; until 0.1 a median passed its input
// through with window 1): it stays at 0 and says why. tests/core/test_setup_contract.cpp checks
// the same for every filter kind.
TEST(Median, InvalidParamsGiveAnInertFilterAndSayWhy) {
  Median<double, 5> m{{7, 1e-3}};  // above the capacity: never touches memory beyond it
  EXPECT_EQ(m.status(), Status::bad_window);
  EXPECT_EQ(m.window(), 0u);
  EXPECT_EQ(m.step(4.5), 0.0);
  EXPECT_EQ(m.step(-1.0), 0.0);
  EXPECT_EQ(m.rejected(), 0u);
}

TEST(Median, RejectsNonFiniteSamplesAndHolds) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Median<double, 9> clean{{9, 1e-3}};
  Median<double, 9> dirty{{9, 1e-3}};
  uint32_t refused = 0;
  for (int k = 0; k < 600; ++k) {
    const double u = std::sin(0.02 * k) + (k % 50 == 0 ? 40.0 : 0.0);
    if (k % 23 == 4) {
      const double held = dirty.value();
      EXPECT_EQ(dirty.step(k % 2 ? nan : -inf), held);
      ++refused;
    }
    ASSERT_EQ(dirty.step(u), clean.step(u)) << "sample " << k;
  }
  EXPECT_EQ(dirty.rejected(), refused);
  Median<float, 3> f{{3, 1e-3}};
  f.reset(std::numeric_limits<float>::quiet_NaN());  // an invalid reset value becomes 0
  EXPECT_EQ(f.value(), 0.0f);
}

TEST(Median, StateCarriesOverASplitInput) {
  std::vector<double> ud;
  std::vector<qsmf::q16_16> uq;
  for (int k = 0; k < 800; ++k) {
    const double u = std::sin(0.03 * k) + (k % 17 == 0 ? 5.0 : 0.0);
    ud.push_back(u);
    uq.push_back(qsmf::q16_16::from_double(u));
  }
  qsmf::test::expect_split_equals_whole(Median<double, 21>{{21, 1e-3}}, ud, 333);
  qsmf::test::expect_split_equals_whole(Median<qsmf::q16_16, 9>{{9, 1e-3}}, uq, 333);
}

TEST(Median, FixedPointExtremesAndSaturatedDerivative) {
  using Q = qsmf::q16_16;
  Median<Q, 5> m{{5, 1e-3}};
  for (int k = 0; k < 3000; ++k) m.step(Q::from_raw(Q::raw_min));
  EXPECT_EQ(m.value().raw, Q::raw_min);
  int32_t last = 0;
  for (int k = 0; k < 3; ++k) last = m.step(Q::from_raw(Q::raw_max)).raw;
  EXPECT_EQ(last, Q::raw_max);
  EXPECT_EQ(m.derivative().raw, Q::raw_max);  // (2^32 - 1) / 1 ms does not fit: saturates
  EXPECT_EQ(m.rejected(), 0u);
}

}  // namespace
