// Fuzz target: the filter step itself, with arbitrary bit patterns as parameters and samples.
//
// Input layout (ByteReader: a short input reads as zeros):
//   byte 0 : bits 0-2 the number type (double, float, q16_16, q8_24, q24_8, q1_15, and the free
//            step() on shared Coeffs<double>/<float> with per-sample dt); bit 3: start with
//            reset(x1, x2) from the next bytes instead of at rest; bit 4: a fixed type (bits
//            0-1) with explicit guard bits taken from the next byte (0 .. 28 - Frac)
//   then   : Params F, alpha, T (raw bits of the type's float; double for the fixed types)
//   then   : [reset x1, x2], then samples (raw bits of the sample type) [and dt] to the end.
//
// Invariants checked after every step:
//   float/double: check(p) == ok  =>  x1 and x2 stay finite (never NaN or Inf); step()
//     returns value(); a refused sample (NaN, Inf, |u| > max/4, or a bad dt) leaves the state
//     bit-identical and counts one rejection; an accepted one does not count.
//   fixed: FixedFilter::check(p) == ok  =>  check(p) == ok; the internal state stays within the
//     bounds the "Scaling and overflow" comment states (|x1| <= sample range << Guard,
//     |v| <= 2^31 - 1); value() and derivative() agree with a 128-bit recomputation; UBSan and
//     ASan see nothing (every narrowing is an explicit saturation).
#include <cmath>
#include <cstdint>
#include <cstring>

#include "byte_reader.hpp"
#include "fuzz_check.hpp"
#include "qsmf/qsmf.hpp"

namespace {

using qsmf::fuzz::ByteReader;

__extension__ typedef __int128 i128;  // a wider type than the step's int64 for recomputation

template <class R> bool same_bits(R a, R b) { return std::memcmp(&a, &b, sizeof(R)) == 0; }

template <class R> void check_state(const qsmf::State<R>& s, const char* what) {
  FUZZ_CHECK(std::isfinite(s.x1), "%s: x1 = %a is not finite", what, double(s.x1));
  FUZZ_CHECK(std::isfinite(s.v), "%s: v = %a is not finite", what, double(s.v));
}

template <class R> bool acceptable_sample(R u) { return std::fabs(u) <= qsmf::max_sample<R>; }

// Refused params give an inert filter (qsmf/status.hpp): whatever it is fed or reset to, its
// output and derivative stay 0 and it reports the refusal.
template <class X> void fuzz_inert(X f, ByteReader& in, bool with_reset, qsmf::Status st) {
  using V = decltype(f.value());
  FUZZ_CHECK(f.status() == st, "status() %d, check() said %d", int(f.status()), int(st));
  if (with_reset) {
    const V x1 = in.take<V>();
    const V x2 = in.take<V>();
    f.reset(x1, x2);
  }
  while (!in.empty()) {
    f.step(in.take<V>());
    FUZZ_CHECK(f.value() == V{} && f.derivative() == V{}, "an inert filter left 0 (%s)",
               qsmf::to_string(st));
  }
}

template <class R> void fuzz_float(ByteReader& in, bool with_reset) {
  const qsmf::Params<R> p{in.take<R>(), in.take<R>(), in.take<R>()};
  const qsmf::Status st = qsmf::check(p);
  FUZZ_CHECK(qsmf::to_string(st) != nullptr, "to_string returned null");
  if (st != qsmf::Status::ok) return fuzz_inert(qsmf::Filter<R>{p}, in, with_reset, st);
  qsmf::Filter<R> f{p};
  if (with_reset) {
    const R x1 = in.take<R>();  // two statements: argument evaluation order is unspecified
    const R x2 = in.take<R>();
    f.reset(x1, x2);
  }
  check_state(f.state(), "after reset");
  while (!in.empty()) {
    const R u = in.take<R>();
    const qsmf::State<R> before = f.state();
    const R y = f.step(u);
    const qsmf::State<R>& s = f.state();
    if (acceptable_sample(u)) {
      FUZZ_CHECK(s.rejected == before.rejected, "finite sample %a was counted as rejected",
                 double(u));
    } else {
      FUZZ_CHECK(same_bits(s.x1, before.x1) && same_bits(s.v, before.v),
                 "refused sample %a changed the state", double(u));
      FUZZ_CHECK(s.rejected == before.rejected + 1 || before.rejected == 0xFFFFFFFFu,
                 "refused sample %a not counted", double(u));
    }
    FUZZ_CHECK(same_bits(y, f.value()), "step returned %a, value() is %a", double(y),
               double(f.value()));
    check_state(s, "after step(u)");
  }
}

// The free step on shared coefficients with a per-sample dt (variable period from timestamps).
template <class R> void fuzz_float_dt(ByteReader& in) {
  const qsmf::Params<R> p{in.take<R>(), in.take<R>(), in.take<R>()};
  if (qsmf::check(p) != qsmf::Status::ok) return;
  const qsmf::Coeffs<R> k{p};
  qsmf::State<R> s{};
  qsmf::State<R> twin{};  // stepped with step(k, s, u) wherever dt == T, to check bit equality
  bool twin_valid = true;
  while (!in.empty()) {
    const R u = in.take<R>();
    const R dt = in.take<R>();
    const qsmf::State<R> before = s;
    qsmf::step(k, s, u, dt);
    // A dt is usable exactly when the parameters with T = dt would pass check(): the same
    // rule for a fixed and a measured period.
    const bool dt_ok = qsmf::check(qsmf::Params<R>{k.F, k.alpha, dt}) == qsmf::Status::ok;
    if (!dt_ok || !acceptable_sample(u)) {
      FUZZ_CHECK(same_bits(s.x1, before.x1) && same_bits(s.v, before.v),
                 "refused (u %a, dt %a) changed the state", double(u), double(dt));
      FUZZ_CHECK(s.rejected == before.rejected + 1 || before.rejected == 0xFFFFFFFFu,
                 "refused (u %a, dt %a) not counted", double(u), double(dt));
    } else {
      FUZZ_CHECK(s.rejected == before.rejected, "accepted (u %a, dt %a) counted as rejected",
                 double(u), double(dt));
    }
    check_state(s, "after step(u, dt)");
    if (twin_valid) {
      if (same_bits(dt, k.T)) {
        qsmf::step(k, twin, u);
        FUZZ_CHECK(same_bits(twin.x1, s.x1) && same_bits(twin.v, s.v),
                   "step(u, T) differs from step(u): x1 %a vs %a", double(s.x1), double(twin.x1));
      } else {
        twin_valid = false;
      }
    }
  }
}

// value() and derivative() recomputed in 128 bits, straight from the comment's formulas.
template <class Qt, int G> void check_fixed_outputs(const qsmf::FixedFilter<Qt, G>& f) {
  const auto& k = f.coeffs();
  const auto& s = f.state();
  constexpr int64_t x1_max = int64_t(Qt::raw_max) * (int64_t(1) << G);
  constexpr int64_t x1_min = int64_t(Qt::raw_min) * (int64_t(1) << G);
  FUZZ_CHECK(s.x1 >= x1_min && s.x1 <= x1_max, "x1 raw %lld outside [%lld, %lld]",
             static_cast<long long>(s.x1), static_cast<long long>(x1_min),
             static_cast<long long>(x1_max));
  FUZZ_CHECK(s.v >= -0x7FFFFFFF, "v raw %d below -(2^31 - 1)", int(s.v));
  auto round_shift = [](i128 x, int n) -> i128 {
    return n == 0 ? x : (x + (i128(1) << (n - 1))) >> n;
  };
  auto sat = [](i128 x) -> i128 {
    return x < Qt::raw_min ? Qt::raw_min : (x > Qt::raw_max ? Qt::raw_max : x);
  };
  const i128 val = round_shift(s.x1, G);
  FUZZ_CHECK(val >= Qt::raw_min && val <= Qt::raw_max, "value %lld out of range",
             static_cast<long long>(val));
  FUZZ_CHECK(f.value().raw == val, "value() raw %lld, expected %lld",
             static_cast<long long>(f.value().raw), static_cast<long long>(val));
  const i128 der = sat(round_shift(i128(s.v) * k.inv_T, G + k.inv_T_shift));
  FUZZ_CHECK(f.derivative().raw == der, "derivative() raw %lld, expected %lld",
             static_cast<long long>(f.derivative().raw), static_cast<long long>(der));
}

template <class Qt, int G = qsmf::default_guard(Qt::frac_bits)>
void fuzz_fixed(ByteReader& in, bool with_reset) {
  const qsmf::Params<double> p{in.take<double>(), in.take<double>(), in.take<double>()};
  const qsmf::Status st = qsmf::FixedFilter<Qt, G>::check(p);
  if (st != qsmf::Status::ok) return fuzz_inert(qsmf::FixedFilter<Qt, G>{p}, in, with_reset, st);
  FUZZ_CHECK(qsmf::check(p) == qsmf::Status::ok, "FixedFilter::check accepted what check refuses");
  qsmf::FixedFilter<Qt, G> f{p};
  using raw = typename Qt::raw_type;
  if (with_reset) {
    const raw x1 = in.take<raw>();
    const raw x2 = in.take<raw>();
    f.reset(Qt::from_raw(x1), Qt::from_raw(x2));
  }
  check_fixed_outputs(f);
  while (!in.empty()) {
    const Qt u = Qt::from_raw(in.take<raw>());
    const uint32_t sat_before = f.saturated();
    const Qt y = f.step(u);
    FUZZ_CHECK(y == f.value(), "step returned raw %lld, value() raw %lld",
               static_cast<long long>(y.raw), static_cast<long long>(f.value().raw));
    FUZZ_CHECK(f.saturated() >= sat_before, "saturated() went down");
    check_fixed_outputs(f);
  }
}

// Whether Q<Int, Frac> is a format the core accepts, decided without instantiating Q (whose
// static_assert would stop the build): q1_15 = Q<int16_t, 15> is declared by the core but
// refused by Q's own "one integer bit besides the sign" rule (reported to the core's owner).
template <class> constexpr bool q_usable = false;
template <class Int, int Frac>
constexpr bool q_usable<qsmf::Q<Int, Frac>> = Frac >= 0 && Frac < int(sizeof(Int) * 8) - 1;

template <class Qt> void fuzz_fixed_if_usable(ByteReader& in, bool with_reset) {
  if constexpr (q_usable<Qt>) fuzz_fixed<Qt>(in, with_reset);
}

// The same with the guard bits chosen by the byte after the mode (0 .. 28 - Frac): users may pick
// their own (FixedFilter<Qt, Guard>), and Guard = 0 has the least headroom.
template <class Qt, int G = 0>
void fuzz_fixed_any_guard(ByteReader& in, bool with_reset, int guard) {
  if constexpr (G + Qt::frac_bits <= 28) {
    if (guard == G)
      fuzz_fixed<Qt, G>(in, with_reset);
    else
      fuzz_fixed_any_guard<Qt, G + 1>(in, with_reset, guard);
  }
}

template <class Qt> void fuzz_any_guard_if_usable(ByteReader& in, bool with_reset, int guard) {
  if constexpr (q_usable<Qt>) fuzz_fixed_any_guard<Qt>(in, with_reset, guard);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ByteReader in(data, size);
  const uint8_t mode = in.byte();
  const bool with_reset = (mode & 8) != 0;
  if (mode & 0x10) {  // explicit guard bits
    const int guard = in.byte() % 29;
    switch (mode & 3) {
      case 0: fuzz_fixed_any_guard<qsmf::q16_16>(in, with_reset, guard % 13); break;
      case 1: fuzz_fixed_any_guard<qsmf::q8_24>(in, with_reset, guard % 5); break;
      case 2: fuzz_fixed_any_guard<qsmf::q24_8>(in, with_reset, guard % 21); break;
      case 3: fuzz_any_guard_if_usable<qsmf::q1_15>(in, with_reset, guard % 14); break;
    }
    return 0;
  }
  switch (mode & 7) {
    case 0: fuzz_float<double>(in, with_reset); break;
    case 1: fuzz_float<float>(in, with_reset); break;
    case 2: fuzz_fixed<qsmf::q16_16>(in, with_reset); break;
    case 3: fuzz_fixed<qsmf::q8_24>(in, with_reset); break;
    case 4: fuzz_fixed<qsmf::q24_8>(in, with_reset); break;
    case 5: fuzz_fixed_if_usable<qsmf::q1_15>(in, with_reset); break;
    case 6: fuzz_float_dt<double>(in); break;
    case 7: fuzz_float_dt<float>(in); break;
  }
  return 0;
}
