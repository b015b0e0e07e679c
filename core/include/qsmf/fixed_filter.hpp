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
// isqrt_nearest() is the exact root rounded to nearest (r <= W + 1 < 2^32), so v* is within 1/2
// LSB (2^-S units) of the exact value and unbiased: a floor would stop a settling state 1 LSB
// short of u, with v* = 0 there.
// The output rounds x1 to nearest at the sample's Frac bits; the derivative x2 = v/T is
// v * round(2^K / T) >> (Guard + K), with K chosen so the factor stays below 2^31 (product < 2^62).
// Nothing in the step can overflow an int64 and every narrowing is an explicit saturation, so
// there is no undefined behaviour for any input.
#include <stdint.h>

#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/fixed_rate.hpp"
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

  Status status_code = Status::ok;  // read it as status(), as Coeffs<R>::status()
  int32_t c = 0;                    // F*T^2 at scale S
  int32_t ac = 0;                   // alpha*F*T^2 at scale S
  uint64_t c2 = 0;                  // c^2 (scale 2S)
  uint64_t two_c = 0;               // 2c
  uint64_t dmax = 0;                // |d| clamp, see "Scaling and overflow"
  uint32_t inv_T = 0;               // round(2^inv_T_shift / T)
  uint32_t T_raw = 0;               // round(T * 2^T_shift), for reset(x1, x2)
  int8_t inv_T_shift = 0;
  int8_t T_shift = 0;

  constexpr Status status() const { return status_code; }

  // Setup from the physical parameters. constexpr: build the coefficients at compile time in
  // firmware (constexpr FixedCoeffs<q16_16> k{{200.0, 4.0, 0.001}};) and no double arithmetic
  // reaches the binary. Check status() (static_assert it in firmware). Refused params leave every
  // coefficient 0: the step's root is then 0 = c, v* = 0 and its clamp [v - c, v + ac] is [0, 0]
  // from rest, so a filter on them stays at 0 (inert, status.hpp).
  constexpr explicit FixedCoeffs(const Params<double>& p) {
    status_code = check(p);
    if (status_code != Status::ok) return;
    const double one_s = double(int64_t(1) << scale);
    const double cr = p.F * p.T * p.T * one_s;
    const double acr = p.alpha * cr;
    if (!(cr + acr < double(1 << 30))) {
      status_code = Status::fixed_overflow;
      return;
    }
    if (!(cr >= 15.5)) {
      status_code = Status::fixed_resolution;
      return;
    }
    // 1/T and T with as many bits as fit below 2^31 - 1 (they multiply the int32 v, so each
    // product stays below 2^62); derivative() shifts by Guard + inv_T_shift, reset() by
    // T_shift - Guard, so both must be in 0..62. Checked before any coefficient is set, so that
    // a refusal leaves them all 0.
    const detail::FixedRateOf<0x7FFFFFFFu, -62> rate{p.T};
    if (!rate.ok || Guard + rate.inv_T_shift < 0 || Guard + rate.inv_T_shift > 62 ||
        rate.T_shift < Guard) {
      status_code = Status::fixed_overflow;
      return;
    }
    c = int32_t(cr + 0.5);
    ac = int32_t(acr + 0.5);
    c2 = uint64_t(c) * uint64_t(c);
    two_c = 2u * uint64_t(c);
    const uint64_t w = uint64_t(0x7FFFFFFF) + uint64_t(ac) + uint64_t(c);
    dmax = (w * w - c2 + two_c - 1u) / two_c;
    inv_T = rate.inv_T;
    inv_T_shift = rate.inv_T_shift;
    T_raw = rate.T_raw;
    T_shift = rate.T_shift;
  }
};

// Per-channel state: 12 bytes of data (16 with alignment).
struct FixedState {
  int64_t x1 = 0;          // scale S
  int32_t v = 0;           // T*x2, scale S
  uint32_t saturated = 0;  // steps in which x1 or v hit their bound; saturates at 2^32 - 1
};

// One step: the integers of (21b) * T as written, v' = v - gsat(lo, v - v*, hi), computed as the
// clamp of v* itself case by case on the sign of d, as the float step does (filter.hpp, next_v;
// exact here, integers do not round). With r = round(sqrt(A)) >= c, v* = c - r < 0 when d > 0
// and v* = r - c >= 0 otherwise (0 at d = 0, where A = c^2). In each case only one of v's
// bounds +-(2^31 - 1) can be crossed, so v* and that case's bound are saturated to 32 bits
// before the clamp: max(clamp(z, L, H), -M) = clamp(max(z, -M), max(L, -M), H) for H > -M, and
// the mirror. That keeps a Cortex-M3 in 32-bit registers; v saturated iff both were.
template <class Qt, int Guard>
constexpr Qt step(const FixedCoeffs<Qt, Guard>& k, FixedState& s, Qt u) {
  constexpr int64_t x1_max = detail::shift_left(Qt::raw_max, Guard);
  constexpr int64_t x1_min = detail::shift_left(Qt::raw_min, Guard);
  constexpr int32_t v_max = 0x7FFFFFFF;

  const int64_t d = s.x1 - detail::shift_left(u.raw, Guard);
  const uint64_t ad = d < 0 ? 0u - uint64_t(d) : uint64_t(d);
  const uint64_t a = k.c2 + detail::mul_32x64(uint32_t(k.two_c), ad < k.dmax ? ad : k.dmax);
  // r = round(sqrt(A)) = |v*| + c, in [c, W + 1]: r - c and c - r fit 32 bits once r is compared
  // with c + v_max (W + 1 < 2^32, see above).
  const uint32_t r = uint32_t(isqrt_nearest(a));
  const uint32_t c = uint32_t(k.c);
  const int32_t v = s.v;
  const bool big = r - c > uint32_t(v_max);  // |v*| beyond v's range
  int32_t vn;
  bool sat_v = false;
  if (d > 0) {  // v* = c - r < 0
    if (v > k.c) {
      vn = v - (v < k.ac ? v : k.ac);  // in [0, v)
    } else {                           // clamp(v*, v - c, v + ac): only -v_max can be crossed
      const bool lo_sat = v < k.c - v_max;
      const int32_t lo = lo_sat ? -v_max : v - k.c;
      const int32_t vs = big ? -v_max : int32_t(c - r);
      const int32_t hi = v + k.ac;  // v <= c: below 2^30
      vn = vs < lo ? lo : (vs > hi ? hi : vs);
      sat_v = lo_sat && big;
    }
  } else {  // v* = r - c >= 0
    if (v < -k.c) {
      vn = v - (v > -k.ac ? v : -k.ac);  // in (v, 0]
    } else {                             // clamp(v*, v - ac, v + c): only +v_max can be crossed
      const bool hi_sat = v > v_max - k.c;
      const int32_t hi = hi_sat ? v_max : v + k.c;
      const int32_t vs = big ? v_max : int32_t(r - c);
      const int32_t lo = v - k.ac;  // v >= -c: above -2^30
      vn = vs > hi ? hi : (vs < lo ? lo : vs);
      sat_v = hi_sat && big;
    }
  }
  const int64_t x1_raw = s.x1 + vn;
  const int64_t x1 = detail::sat(x1_raw, x1_min, x1_max);
  if (sat_v || x1 != x1_raw) detail::sat_inc(s.saturated);
  s.v = vn;
  s.x1 = x1;
  return Qt::from_raw(typename Qt::raw_type(detail::round_shr(x1, Guard)));
}

template <class Qt, int Guard = default_guard(Qt::frac_bits)> class FixedFilter {
 public:
  using coeffs_type = FixedCoeffs<Qt, Guard>;
  using params_type = Params<double>;

  // Params that check() refuses give an inert filter (status.hpp): it stays at 0.
  constexpr explicit FixedFilter(const coeffs_type& k) : k_(k) {}
  constexpr explicit FixedFilter(const Params<double>& p) : k_(p) {}

  // The float check, then what this format can hold: c at least 16 LSB, (alpha + 1) c and 1/T
  // within the internal format.
  static constexpr Status check(const Params<double>& p) { return coeffs_type{p}.status(); }
  constexpr Status status() const { return k_.status(); }

  constexpr Qt step(Qt u) { return qsmf::step(k_, s_, u); }

  constexpr Qt value() const {
    return Qt::from_raw(typename Qt::raw_type(detail::round_shr(s_.x1, Guard)));
  }
  // x2 = v / T, rounded to nearest, saturated to the sample format.
  constexpr Qt derivative() const {
    const int64_t x2 = detail::round_shr(int64_t(s_.v) * int64_t(k_.inv_T), Guard + k_.inv_T_shift);
    return Qt::from_raw(typename Qt::raw_type(detail::sat(x2, Qt::raw_min, Qt::raw_max)));
  }
  static constexpr uint32_t rejected() { return 0; }  // every raw value is a valid sample
  constexpr uint32_t saturated() const { return s_.saturated; }

  constexpr void reset(Qt x1, Qt x2) {
    if (k_.status() != Status::ok) return;  // inert
    s_.x1 = detail::shift_left(x1.raw, Guard);
    const int64_t v = detail::round_shr(int64_t(x2.raw) * int64_t(k_.T_raw), k_.T_shift - Guard);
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
