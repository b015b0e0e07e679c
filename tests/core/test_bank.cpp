// qsmf::Bank<R, N> against N separate qsmf::Filter<R>: every lane must give the Filter's bits
// (value, derivative, rejected count) at every step, on stress inputs that reach every branch of
// the step and every refusal: NaN, +-Inf, |u| just above max/4 and exactly at it, signed zeros,
// subnormals, steps near max/4 that saturate the acceleration bounds, held inputs on which the
// state lands exactly on (u, 0), per-lane tunings from tiny to huge c, and reset()/set() in the
// middle of a run. N = 1, 3, 8, 64 and 1000 cover the scalar lanes only (N < the vector width),
// whole vectors, and whole vectors plus scalar tail lanes; this binary is built once per x86
// vector width the build host can run (tests/core/CMakeLists.txt), so SSE2, AVX2 and AVX-512
// code each meet the Filter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "qsmf/bank.hpp"
#include "qsmf/qsmf.hpp"

namespace {

template <class R> bool same_bits(R a, R b) { return std::memcmp(&a, &b, sizeof(R)) == 0; }

template <class R> class BankTest : public ::testing::Test {};
using FloatTypes = ::testing::Types<float, double>;
TYPED_TEST_SUITE(BankTest, FloatTypes);

// A lane's tuning: mostly ordinary (F over 8 decades, T from 10 us to 0.1 s, alpha 1..8), some at
// the edges check() allows: c = F T^2 just inside (alpha + 1) c <= max/4, and c tiny.
template <class R> qsmf::Params<R> lane_params(std::mt19937_64& rng, size_t i) {
  std::uniform_real_distribution<double> logF(-2.0, 6.0), alpha(1.0, 8.0), logT(-5.0, -1.0);
  qsmf::Params<R> p{R(std::pow(10.0, logF(rng))), R(alpha(rng)), R(std::pow(10.0, logT(rng)))};
  if (i % 17 == 5) p = {qsmf::max_sample<R> / R(8), R(1), R(1)};  // c = max/8: at the bound
  if (i % 17 == 9) p = {std::numeric_limits<R>::min() * R(64), R(2), R(0.5)};  // c tiny
  if (i % 17 == 11) p.alpha = R(1);                                            // ESDS-BE
  if (i % 17 == 13) p = {std::numeric_limits<R>::min() / R(4), R(3), R(1)};    // c subnormal
  return qsmf::check(p) == qsmf::Status::ok ? p : qsmf::Params<R>{R(200), R(4), R(0.001)};
}

// Sample k of lane i: a piecewise signal whose pieces are each chosen to reach one part of the
// step (see the file comment), with refused samples sprinkled in.
template <class R> class Stress {
 public:
  explicit Stress(uint64_t seed) : rng_(seed) {}

  R next(size_t k, size_t i) {
    using L = std::numeric_limits<R>;
    const R M = qsmf::max_sample<R>;
    const R bad[] = {L::quiet_NaN(), -L::quiet_NaN(), L::signaling_NaN(),
                     L::infinity(),  -L::infinity(),  std::nextafter(M, L::infinity()),
                     -L::max(),      L::max()};
    const double r = unit_(rng_);
    if (r < 0.03) return bad[size_t(unit_(rng_) * 8.0) % 8];
    if (r < 0.035) return (r < 0.0325) ? M : -M;  // the largest accepted samples
    switch ((k / 97 + i) % 8) {
      case 0: return R(0);                                  // held: lands on (0, 0)
      case 1: return R(((k / 53) % 2 ? 1.0 : -1.0) * 3.7);  // steps, then held
      case 2: return R(std::sin(0.01 * double(k + i)) + 0.05 * gauss_(rng_));    // noisy sine
      case 3: return R(gauss_(rng_) * std::pow(10.0, 6.0 * unit_(rng_) - 3.0));  // any scale
      case 4: return R(((k / 31) % 2 ? 0.9 : -0.9) * double(M));  // saturating, near max/4
      case 5: return (k % 2) ? -R(0) : L::denorm_min() * R(double(k % 5));  // zeros, subnormals
      case 6: return R(1e-3 * double(k % 11));  // tiny steps: the exact-landing rule
      default: return R(unit_(rng_) < 0.1 ? 20.0 * gauss_(rng_) : 0.2 * gauss_(rng_));  // impulses
    }
  }
  double unit() { return unit_(rng_); }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::normal_distribution<double> gauss_{0.0, 1.0};
};

// Runs a Bank and N Filters side by side for `steps` steps and compares every lane after each.
template <class R, size_t N> void check_bank(size_t steps, uint64_t seed, bool broadcast) {
  std::mt19937_64 rng(seed);
  const qsmf::Params<R> p0{R(200), R(4), R(0.001)};
  auto bank = std::make_unique<qsmf::Bank<R, N>>(p0);  // 40-80 bytes a lane: not on the stack
  std::vector<qsmf::Filter<R>> ref(N, qsmf::Filter<R>{p0});
  for (size_t i = 0; i < N; ++i) {
    if (i % 4 == 0) continue;  // a quarter keeps the constructor's tuning
    const qsmf::Params<R> p = lane_params<R>(rng, i);
    ASSERT_EQ(bank->set(i, p), qsmf::Status::ok);
    ref[i] = qsmf::Filter<R>{p};
  }
  Stress<R> in(seed + 1);
  std::vector<R> u(N), y(N);
  uint64_t rejected = 0;
  for (size_t k = 0; k < steps; ++k) {
    if (k % 1000 == 500) {  // reset and retune a few lanes mid-run, with odd values too
      for (size_t i = k % 7; i < N; i += 7) {
        const R x1 = in.next(k, i + 1), x2 = in.next(k + 1, i) * R(1000);
        bank->reset(i, x1, x2);
        ref[i].reset(x1, x2);
      }
      for (size_t i = k % 5; i < N; i += 11) {
        const qsmf::Params<R> p = lane_params<R>(rng, i + k);
        ASSERT_EQ(bank->set(i, p), qsmf::Status::ok);
        ref[i] = qsmf::Filter<R>{p};
      }
    }
    if (broadcast) {
      const R b = in.next(k, 0);
      bank->step_broadcast(b, y.data());
      for (size_t i = 0; i < N; ++i) u[i] = b;
    } else {
      for (size_t i = 0; i < N; ++i) u[i] = in.next(k, i);
      bank->step(u.data(), y.data());
    }
    for (size_t i = 0; i < N; ++i) {
      const R want = ref[i].step(u[i]);
      if (!same_bits(y[i], want) || !same_bits(bank->value(i), ref[i].value()) ||
          !same_bits(bank->derivative(i), ref[i].derivative()) ||
          bank->rejected(i) != ref[i].rejected()) {
        FAIL() << "N=" << N << " lane " << i << " step " << k << " u=" << double(u[i]) << ": bank "
               << std::hexfloat << double(y[i]) << " x2 " << double(bank->derivative(i))
               << " rejected " << bank->rejected(i) << ", Filter " << double(want) << " x2 "
               << double(ref[i].derivative()) << " rejected " << ref[i].rejected();
      }
    }
  }
  for (size_t i = 0; i < N; ++i) rejected += ref[i].rejected();
  EXPECT_GT(rejected, 0u) << "the stress input refused nothing";
}

TYPED_TEST(BankTest, EveryLaneIsTheFilterBitForBit) {
  using R = TypeParam;
  check_bank<R, 1>(20000, 1, false);
  check_bank<R, 3>(20000, 2, false);
  check_bank<R, 8>(20000, 3, false);
  check_bank<R, 64>(8000, 4, false);
  check_bank<R, 1000>(3000, 5, false);
}

TYPED_TEST(BankTest, BroadcastIsTheFilterBitForBit) {
  using R = TypeParam;
  check_bank<R, 1>(20000, 6, true);
  check_bank<R, 3>(20000, 7, true);
  check_bank<R, 8>(20000, 8, true);
  check_bank<R, 64>(8000, 9, true);
  check_bank<R, 1000>(3000, 10, true);
}

// The stress input above must reach what it claims to: lanes that land exactly on a held input
// with zero derivative, lanes whose acceleration bound binds, refused samples of every kind.
TYPED_TEST(BankTest, LanesLandExactlyOnAHeldInput) {
  using R = TypeParam;
  qsmf::Bank<R, 8> bank{{R(200), R(4), R(0.001)}};
  R u[8], y[8];
  for (int k = 0; k < 3000; ++k) {
    for (size_t i = 0; i < 8; ++i) u[i] = k < 100 ? R(0) : R(0.37) * R(double(i) - 3.5);
    bank.step(u, y);
  }
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(bank.value(i), u[i]) << "lane " << i;
    EXPECT_EQ(bank.derivative(i), R(0)) << "lane " << i;
  }
}

TYPED_TEST(BankTest, RefusedSamplesHoldTheLaneAndCount) {
  using R = TypeParam;
  using L = std::numeric_limits<R>;
  qsmf::Bank<R, 16> bank{{R(200), R(4), R(0.001)}};
  R u[16], y[16];
  for (size_t i = 0; i < 16; ++i) u[i] = R(1);
  for (int k = 0; k < 50; ++k) bank.step(u, y);
  const R held = bank.value(0);
  const R bad[] = {L::quiet_NaN(), L::infinity(), -L::infinity(),
                   std::nextafter(qsmf::max_sample<R>, L::infinity())};
  for (size_t i = 0; i < 16; ++i) u[i] = bad[i % 4];
  bank.step(u, y);
  for (size_t i = 0; i < 16; ++i) {
    EXPECT_TRUE(same_bits(y[i], held)) << "lane " << i;
    EXPECT_EQ(bank.rejected(i), 1u) << "lane " << i;
  }
}

// set() refuses what check() refuses and leaves the lane as it was; out-of-range lanes are
// ignored by every call and read as 0.
TYPED_TEST(BankTest, SetRefusesBadParamsAndLaneIndices) {
  using R = TypeParam;
  qsmf::Bank<R, 4> bank{{R(200), R(4), R(0.001)}};
  R u[4] = {R(1), R(1), R(1), R(1)}, y[4];
  bank.step(u, y);
  const R before = bank.value(2);
  EXPECT_EQ(bank.set(2, {R(-1), R(4), R(0.001)}), qsmf::Status::bad_F);
  EXPECT_EQ(bank.set(2, {R(200), R(0.5), R(0.001)}), qsmf::Status::bad_alpha);
  EXPECT_EQ(bank.set(2, {R(200), R(4), R(0)}), qsmf::Status::bad_T);
  EXPECT_TRUE(same_bits(bank.value(2), before));
  EXPECT_EQ(bank.set(4, {R(200), R(4), R(0.001)}), qsmf::Status::bad_lane);
  bank.reset(4, R(5), R(0));
  EXPECT_EQ(bank.value(4), R(0));
  EXPECT_EQ(bank.derivative(4), R(0));
  EXPECT_EQ(bank.rejected(4), 0u);
  static_assert(qsmf::Bank<R, 4>::size() == 4);
}

// The vector lanes use next_v_mirrored (filter.hpp), which equals next_v only if m <= 0, i.e.
// sqrt(2c) * sqrt(c/2 + |d|) >= c wherever |d| exceeds the exact-landing threshold 8 eps c.
// Every positive c up to max/20 (uniform over the bit patterns, so subnormal c too) with |d| just
// above the threshold, a few times it, anywhere, and subnormal: 23 million pairs in all.
template <class R, class U> void check_root_never_below_c() {
  std::mt19937_64 rng(77);
  const U max_bits = sizeof(R) == 4 ? U(0x7E7FFFFFu) : U(0x7FCFFFFFFFFFFFFFull);
  uint64_t cases = 0;
  for (int it = 0; it < 20000000; ++it) {
    const U cb = U(rng()) % max_bits + 1;
    R c;
    std::memcpy(&c, &cb, sizeof c);
    if (!(c * R(5) <= qsmf::max_sample<R>)) continue;
    const qsmf::detail::PeriodTerms<R> k = qsmf::detail::period_terms(c, R(1), R(1));
    R ad;
    switch (it % 4) {
      case 0: ad = std::nextafter(k.tiny, R(1)); break;
      case 1: ad = k.tiny * R(1.0 + double(rng() % 1000) / 100.0); break;
      case 2: {
        const U ab = U(rng()) % max_bits;
        std::memcpy(&ad, &ab, sizeof ad);
        break;
      }
      default: ad = std::numeric_limits<R>::denorm_min() * R(double(rng() % 64)); break;
    }
    if (!(ad > k.tiny && ad <= qsmf::max_sample<R>)) continue;
    ++cases;
    const R m = qsmf::detail::neg_vstar_magnitude(ad, qsmf::detail::sqrt(k.half_c + ad), k);
    ASSERT_LE(m, R(0)) << std::hexfloat << "c=" << double(c) << " |d|=" << double(ad);
  }
  EXPECT_GT(cases, 10000000u);
}

TEST(BankMath, MagnitudeTermIsNeverPositive) {
  check_root_never_below_c<float, uint32_t>();
  check_root_never_below_c<double, uint64_t>();
}

// next_v_mirrored (the vector form) against next_v (the Filter's), bit for bit, on scalars: v
// on and next to every case boundary (+-c, +-ac, +-0) and at random scales, d of both signs and
// zero, for tunings from tiny to max/8 c and alpha from 1 to 8.
template <class R> void check_mirrored_next_v() {
  using L = std::numeric_limits<R>;
  std::mt19937_64 rng(91);
  std::uniform_real_distribution<double> logc(-30.0, 30.0), alpha(1.0, 8.0), unit(0.0, 1.0);
  uint64_t compared = 0;
  for (int t = 0; t < 3000; ++t) {
    const R c = t % 10 == 0 ? L::denorm_min() * R(double(t % 7 + 1)) : R(std::pow(10.0, logc(rng)));
    const R a = t % 5 == 0 ? R(1) : R(alpha(rng));
    if (!(c > R(0)) || !(a * c + c <= qsmf::max_sample<R>)) continue;
    const qsmf::detail::PeriodTerms<R> k = qsmf::detail::period_terms(c, a, R(1));
    const R edges[] = {k.c, k.ac, R(0.5) * k.c, R(2) * k.ac, k.tiny, R(0)};
    std::vector<R> vs;
    for (const R e : edges) {
      for (const R x : {e, std::nextafter(e, L::infinity()), std::nextafter(e, -L::infinity())}) {
        vs.push_back(x);
        vs.push_back(-x);
      }
    }
    for (int j = 0; j < 20; ++j) vs.push_back(R((unit(rng) - 0.5) * 8.0 * double(k.ac)));
    for (int j = 0; j < 40; ++j) {
      R d = R((unit(rng) - 0.5) * std::pow(10.0, 12.0 * unit(rng) - 6.0) * double(k.c));
      if (j < 4) d = j < 2 ? R(0) * R(j == 0 ? 1 : -1) : (j == 2 ? k.tiny : -k.tiny);
      const R ad = qsmf::detail::abs(d);
      const R m = qsmf::detail::neg_vstar_magnitude(ad, qsmf::detail::sqrt(k.half_c + ad), k);
      for (const R v : vs) {
        const R want = qsmf::detail::next_v(d, m, v, k);
        const R got =
            qsmf::detail::next_v_mirrored(d, m, v, k, [](R dd, R x) { return dd > R(0) ? x : -x; });
        ++compared;
        ASSERT_TRUE(same_bits(got, want))
            << std::hexfloat << "c=" << double(k.c) << " ac=" << double(k.ac) << " d=" << double(d)
            << " v=" << double(v) << ": mirrored " << double(got) << ", next_v " << double(want);
      }
    }
  }
  EXPECT_GT(compared, 1000000u);
}

TEST(BankMath, MirroredNextVIsNextVBitForBit) {
  check_mirrored_next_v<float>();
  check_mirrored_next_v<double>();
}

}  // namespace
