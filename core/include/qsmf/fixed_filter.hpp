#pragma once
// qsmf::Filter<Q<Int, Frac>>: algorithm (21) in integer arithmetic (no FPU, no float helper).
//
// Scaling and overflow
// --------------------
// Samples are Q<Int, Frac> (raw / 2^Frac, Int of at most 32 bits). Inside the step every quantity
// is held with S = Frac + Guard fraction bits ("scale S") in 64-bit integers:
//   x1  int64, |x1| <= Int range << Guard          (saturates there; counted in saturated())
//   v   int32 range, |v| <= 2^31 - 1               (v = T*x2, units per sample; saturates, counted)
//   c   = round(F*T^2 * 2^S), 16 <= c, c + alpha*c < 2^30   (checked at setup)
//   d   = x1 - (u << Guard), |d| < 2^(33+Guard) <= 2^63
// The square root is taken of A = c^2 + 2c*min(|d|, dmax), an integer with 2S fraction bits whose
// root has scale S again. dmax is chosen at setup so that min() changes nothing that matters:
// only v* in [v - alpha*c, v + alpha*c] can change the result (outside it the outer gsat clamps),
// and |v| <= 2^31, so any |v*| >= W = 2^31 - 1 + alpha*c + c acts the same. dmax =
// ceil((W^2 - c^2) / 2c) makes |v*| >= W there and keeps A <= W^2 + 2c < 2^64 (W < 2^32).
// isqrt() is the exact floor; the step rounds it to nearest (r + 1 when a - r^2 > r, i.e. when
// a > (r + 1/2)^2; r + 1 <= W + 1 < 2^32), so v* is within 1/2 LSB (2^-S units) of the exact
// value and unbiased: a floor would stop a settling state 1 LSB short of u, with v* = 0 there.
// The output rounds x1 to nearest at the sample's Frac bits; the derivative x2 = v/T is
// v * round(2^K / T) >> (Guard + K), with K chosen so the factor stays below 2^31 (product < 2^62).
// Nothing in the step can overflow an int64 and every narrowing is an explicit saturation, so
// there is no undefined behaviour for any input.
#include <stdint.h>

#include "qsmf/filter.hpp"
#include "qsmf/gsat.hpp"
#include "qsmf/isqrt.hpp"
#include "qsmf/params.hpp"
#include "qsmf/q.hpp"

namespace qsmf {

// Default guard bits: 12, capped so that the internal scale S = Frac + Guard is at most 28.
// The error against the double filter is dominated by the quantization of c = F*T^2 to 2^-S:
// a relative change delta <= 1/(2c) of F (c in raw units), which moves x1 by up to about
// delta * A during a transient of height A (the bang-bang arcs run delta/2 faster or slower).
// At S = 28, F = 200, T = 1 ms: c = 53687 LSB, delta = 1.7e-6 (9.3e-6 at most), against
// c = 3355, delta up to 1.5e-4 at S = 24. The guard bits also hide the step's own roundings
// (1/2 LSB of S in v* each time the state leaves the sliding surface, carried along the arc)
// below the output's LSB. The price is range: v = T*x2 is an int32 at scale S, so it spans
// +-2^(31-S) units per sample (q16_16, q8_24: 8 units/sample = 8000 units/s at 1 kHz; q24_8,
// S = 20: 2048 counts/sample), and (alpha + 1) * c must stay below 2^(30-S) units/sample^2.
// Choose Guard explicitly (FixedFilter<Qt, Guard>) when a signal needs another trade.
constexpr int default_guard(int frac) {
  return frac + 12 <= 28 ? 12 : (frac >= 28 ? 0 : 28 - frac);
}

template <class Qt, int Guard = default_guard(Qt::frac_bits)> struct FixedCoeffs {
  static_assert(is_q<Qt>, "qsmf::FixedCoeffs<Qt>: Qt must be a qsmf::Q<Int, Frac>");
  static_assert(Guard >= 0 && Qt::frac_bits + Guard <= 28,
                "qsmf::FixedCoeffs: Frac + Guard must be at most 28, so that x1 << Guard and the "
                "products of the step fit in 64 bits; lower Guard");
  static constexpr int guard = Guard;
  static constexpr int scale = Qt::frac_bits + Guard;

  Status status = Status::ok;
  int32_t c = 0;       // F*T^2 at scale S
  int32_t ac = 0;      // alpha*F*T^2 at scale S
  uint64_t c2 = 0;     // c^2 (scale 2S)
  uint64_t two_c = 0;  // 2c
  uint64_t dmax = 0;   // |d| clamp, see "Scaling and overflow"
  uint32_t inv_T = 0;  // round(2^inv_T_shift / T)
  uint32_t T_raw = 0;  // round(T * 2^T_shift), for reset(x1, x2)
  int8_t inv_T_shift = 0;
  int8_t T_shift = 0;

  // Setup from the physical parameters. constexpr: build the coefficients at compile time in
  // firmware (constexpr FixedCoeffs<q16_16> k{{200.0, 4.0, 0.001}};) and no double arithmetic
  // reaches the binary. Check .status (static_assert it in firmware).
  constexpr explicit FixedCoeffs(const Params<double>& p) {
    status = validate(p);
    if (status != Status::ok) return;
    const double one_s = double(int64_t(1) << scale);
    const double cr = p.F * p.T * p.T * one_s;
    const double acr = p.alpha * cr;
    if (!(cr + acr < double(1 << 30))) {
      status = Status::fixed_overflow;
      return;
    }
    if (!(cr >= 15.5)) {
      status = Status::fixed_resolution;
      return;
    }
    c = int32_t(cr + 0.5);
    ac = int32_t(acr + 0.5);
    c2 = uint64_t(c) * uint64_t(c);
    two_c = 2u * uint64_t(c);
    const uint64_t w = uint64_t(0x7FFFFFFF) + uint64_t(ac) + uint64_t(c);
    dmax = (w * w - c2 + two_c - 1u) / two_c;
    // 1/T with as many bits as fit below 2^31.
    int k = 0;
    double inv = 1.0 / p.T;
    while (k < 62 && inv * 2.0 < 2147483647.0) {
      inv *= 2.0;
      ++k;
    }
    while (k > -62 && inv >= 2147483647.0) {
      inv *= 0.5;
      --k;
    }
    if (Guard + k < 0 || Guard + k > 62) {
      status = Status::fixed_overflow;
      return;
    }
    inv_T = uint32_t(inv + 0.5);
    inv_T_shift = int8_t(k);
    int kt = 0;
    double t = p.T;
    while (kt < 62 && t * 2.0 < 2147483647.0) {
      t *= 2.0;
      ++kt;
    }
    // T >= 2^31 s leaves t unscaled; refusing it here also keeps the cast below defined.
    if (kt < Guard || !(t < 2147483647.0)) {
      status = Status::fixed_overflow;
      return;
    }
    T_raw = uint32_t(t + 0.5);
    T_shift = int8_t(kt);
  }
};

template <class Qt, int Guard = default_guard(Qt::frac_bits)>
constexpr Status validate_fixed(const Params<double>& p) {
  return FixedCoeffs<Qt, Guard>{p}.status;
}

// Per-channel state: 12 bytes of data (16 with alignment).
struct FixedState {
  int64_t x1 = 0;          // scale S
  int32_t v = 0;           // T*x2, scale S
  uint32_t saturated = 0;  // steps in which x1 or v hit their bound; saturates at 2^32 - 1
};

namespace detail {
constexpr int64_t sat(int64_t x, int64_t lo, int64_t hi) { return x < lo ? lo : (x > hi ? hi : x); }
constexpr int64_t shift_left(int64_t x, int n) {
  return x * (int64_t(1) << n);
}  // defined for x < 0
constexpr int64_t round_shift(int64_t x, int n) {  // x / 2^n rounded to nearest (ties up)
  return n == 0 ? x : (x + (int64_t(1) << (n - 1))) >> n;
}
}  // namespace detail

template <class Qt, int Guard>
constexpr Qt step(const FixedCoeffs<Qt, Guard>& k, FixedState& s, Qt u) {
  constexpr int64_t x1_max = detail::shift_left(Qt::raw_max, Guard);
  constexpr int64_t x1_min = detail::shift_left(Qt::raw_min, Guard);
  constexpr int64_t v_max = 0x7FFFFFFF;

  const int64_t d = s.x1 - detail::shift_left(u.raw, Guard);
  const uint64_t ad = d < 0 ? uint64_t(-d) : uint64_t(d);
  const uint64_t a = k.c2 + k.two_c * (ad < k.dmax ? ad : k.dmax);
  const uint64_t r = isqrt(a);
  const int64_t m = int64_t(k.c) - int64_t(r + (a - r * r > r ? 1u : 0u));  // -|v*|, rounded
  const int64_t vstar = d < 0 ? -m : (d > 0 ? m : 0);
  const int64_t v = s.v;
  const int64_t lo = gsat<int64_t>(-k.ac, v, -k.c);
  const int64_t hi = gsat<int64_t>(k.c, v, k.ac);
  const int64_t vn_raw = v - gsat(lo, v - vstar, hi);
  const int64_t vn = detail::sat(vn_raw, -v_max, v_max);
  const int64_t x1_raw = s.x1 + vn;
  const int64_t x1 = detail::sat(x1_raw, x1_min, x1_max);
  if ((vn != vn_raw || x1 != x1_raw) && s.saturated != 0xFFFFFFFFu) ++s.saturated;
  s.v = int32_t(vn);
  s.x1 = x1;
  return Qt::from_raw(typename Qt::raw_type(detail::round_shift(x1, Guard)));
}

template <class Qt, int Guard = default_guard(Qt::frac_bits)> class FixedFilter {
 public:
  using coeffs_type = FixedCoeffs<Qt, Guard>;

  constexpr explicit FixedFilter(const coeffs_type& k) : k_(k) {}
  constexpr explicit FixedFilter(const Params<double>& p) : k_(p) {}

  constexpr Qt step(Qt u) { return qsmf::step(k_, s_, u); }

  constexpr Qt value() const {
    return Qt::from_raw(typename Qt::raw_type(detail::round_shift(s_.x1, Guard)));
  }
  // x2 = v / T, rounded to nearest, saturated to the sample format.
  constexpr Qt derivative() const {
    const int64_t x2 =
        detail::round_shift(int64_t(s_.v) * int64_t(k_.inv_T), Guard + k_.inv_T_shift);
    return Qt::from_raw(typename Qt::raw_type(detail::sat(x2, Qt::raw_min, Qt::raw_max)));
  }
  static constexpr uint32_t rejected() { return 0; }  // every raw value is a valid sample
  constexpr uint32_t saturated() const { return s_.saturated; }

  constexpr void reset(Qt x1, Qt x2) {
    s_.x1 = detail::shift_left(x1.raw, Guard);
    const int64_t v = detail::round_shift(int64_t(x2.raw) * int64_t(k_.T_raw), k_.T_shift - Guard);
    s_.v = int32_t(detail::sat(v, -0x7FFFFFFF, 0x7FFFFFFF));
  }
  constexpr void reset(Qt u0) { reset(u0, Qt::from_raw(0)); }

  constexpr const coeffs_type& coeffs() const { return k_; }
  constexpr const FixedState& state() const { return s_; }

 private:
  coeffs_type k_;
  FixedState s_{};
};

// Filter<Q<Int, Frac>> is the fixed-point filter with the default guard bits.
template <class Int, int Frac> class Filter<Q<Int, Frac>> : public FixedFilter<Q<Int, Frac>> {
 public:
  using FixedFilter<Q<Int, Frac>>::FixedFilter;
};

}  // namespace qsmf
