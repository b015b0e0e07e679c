#pragma once
// qsmf::Bank<R, N>: N independent qsmf filters ("lanes"), R = float or double, stepped together
// in structure-of-arrays form so that one step of every lane runs as packed vector instructions:
// one packed square root and a few dozen packed adds, compares and selects per vector of lanes,
// with no data-dependent branch (detail/simd.hpp says how and why).
//
//   qsmf::Bank<float, 64> bank{params};        // every lane Filter<float>{params}, at rest at zero
//   bank.set(i, params_i);                     // lane i: its own F, alpha, T (the tuner's grid)
//   bank.reset(i, x1, x2);                     // as Filter::reset
//   bank.step(u, y);                           // y[i] = lane i stepped with u[i] (y may be u)
//   bank.step_broadcast(u0, y);                // every lane stepped with the one sample u0
//   bank.value(i), bank.derivative(i), bank.rejected(i)
//
// Every lane is bit for bit the Filter<R> with the same parameters fed the same samples,
// refused samples (NaN, +-Inf, |u| > max/4: the lane holds and counts them) and the exact
// landing on (u, 0) included: the lanes evaluate filter.hpp's own neg_vstar_magnitude and next_v
// on vectors, a select replaces each branch, and the packed square root is correctly rounded like
// the scalar one. Lanes go in the widest vectors the target has (64 bytes with AVX-512, 32 with
// AVX, 16 with SSE2 or NEON), the rest in narrower ones, the last few (and all of them on a target
// without a packed square root, e.g. Cortex-M) through the scalar step itself. As for Filter,
// build with -ffp-contract=off (qsmf::core adds it) so that the compiler fuses no multiply-add
// in one form and not in the other.
//
// Freestanding like the rest of the core: no heap (the caller owns the N lanes, 40 to 80 bytes
// each), no exceptions; only setup returns a Status.
#include <stddef.h>
#include <stdint.h>

#include "qsmf/detail/float_ops.hpp"
#include "qsmf/detail/simd.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/params.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

template <class R, size_t N> class Bank {
  static_assert(detail::is_floating<R>,
                "qsmf::Bank<R, N>: R must be float or double (for fixed point, keep one "
                "FixedState per channel and share FixedCoeffs: qsmf::step(coeffs, state, u))");
  static_assert(N >= 1, "qsmf::Bank<R, N>: N must be at least 1");

  using U = typename detail::same_size_uint<R>::type;  // per-lane counter, as wide as R
  static constexpr U counter_max = 0xFFFFFFFFu;        // rejected() saturates as Filter's does

 public:
  using params_type = Params<R>;

  // Every lane is Filter<R>{p}: params that check() refuses give N inert lanes (status.hpp).
  constexpr explicit Bank(const Params<R>& p) {
    const Coeffs<R> k{p};
    status_ = k.status();
    for (size_t i = 0; i < N; ++i) put(i, k);
  }

  static constexpr Status check(const Params<R>& p) { return qsmf::check(p); }
  // What check() said of the constructor's params; set() reports each lane's own.
  constexpr Status status() const { return status_; }

  static constexpr size_t size() { return N; }

  // Lane i becomes Filter<R>{p}: its own F, alpha and T, at rest at zero, nothing rejected.
  // Parameters that check() refuses, or i >= N, leave every lane as it was.
  constexpr Status set(size_t i, const Params<R>& p) {
    const Status s = check(p);
    if (s != Status::ok) return s;
    if (i >= N) return Status::bad_lane;
    put(i, Coeffs<R>{p});
    return Status::ok;
  }

  // As Filter::reset(x1, x2) and reset(u0) on lane i (i >= N or an inert lane: nothing happens).
  constexpr void reset(size_t i, R x1, R x2) {
    if (i >= N || !(c_[i] > R(0))) return;
    State<R> s{};
    detail::reset_state(terms(i), s, x1, x2);
    x1_[i] = s.x1;
    v_[i] = s.v;
  }
  constexpr void reset(size_t i, R u0) { reset(i, u0, R(0)); }

  // One step of every lane: lane i takes u[i] and writes its new value to y[i]. y may be u.
  // The lanes go in the widest vectors the target has, then narrower ones, then one by one.
  void step(const R* u, R* y) {
    step_from<detail::simd_max_bytes, 0>(
        [u](auto tag, size_t i) { return detail::vload<decltype(tag)::bytes>(u + i); },
        [u](size_t i) { return u[i]; }, y);
  }

  // One step of every lane with the same sample u (the tuner: many tunings, one recording).
  void step_broadcast(R u, R* y) {
    step_from<detail::simd_max_bytes, 0>(
        [u](auto tag, size_t) { return detail::vsplat<R, decltype(tag)::bytes>(u); },
        [u](size_t) { return u; }, y);
  }

  // Lane i's x1, x2 (units per second) and refused samples, as Filter's value(), derivative()
  // and rejected(); 0 for i >= N.
  constexpr R value(size_t i) const { return i < N ? x1_[i] : R(0); }
  constexpr R derivative(size_t i) const { return i < N ? v_[i] * inv_T_[i] : R(0); }
  constexpr uint32_t rejected(size_t i) const { return i < N ? uint32_t(rejected_[i]) : 0u; }

 private:
  constexpr void put(size_t i, const Coeffs<R>& k) {
    c_[i] = k.c;
    half_c_[i] = k.half_c;
    sqrt_2c_[i] = k.sqrt_2c;
    tiny_[i] = k.tiny;
    ac_[i] = k.ac;
    T_[i] = k.T;
    inv_T_[i] = k.inv_T;
    x1_[i] = R(0);
    v_[i] = R(0);
    rejected_[i] = 0;
  }

  constexpr detail::PeriodTerms<R> terms(size_t i) const {
    return detail::PeriodTerms<R>{T_[i],    c_[i],  half_c_[i], sqrt_2c_[i],
                                  tiny_[i], ac_[i], inv_T_[i]};
  }

  // Lane i alone: the Filter's own step on its state.
  R step_lane(size_t i, R u) {
    State<R> s{x1_[i], v_[i], uint32_t(rejected_[i])};
    const R y = detail::step_with(s, u, terms(i));
    x1_[i] = s.x1;
    v_[i] = s.v;
    rejected_[i] = s.rejected;
    return y;
  }

  template <int Bytes> struct Width { static constexpr int bytes = Bytes; };

  // Steps lanes [Start, N): whole vectors of Bytes while they fit, then the next narrower width;
  // below 16 bytes, lane by lane. vector_in(Width<B>{}, i) and lane_in(i) give the input. Every
  // bound is a constant, so no lane loop tests anything but its counter.
  // always_inline (as step_vector): clang -O3 would otherwise keep each width's loop a function
  // of its own.
  template <int Bytes, size_t Start, class VectorIn, class LaneIn>
  [[gnu::always_inline]] inline void step_from(VectorIn vector_in, LaneIn lane_in, R* y) {
    if constexpr (Bytes >= 16) {
      constexpr size_t n = size_t(Bytes) / sizeof(R);
      constexpr size_t blocks = (N - Start) / n;
      for (size_t b = 0; b < blocks; ++b) {
        const size_t i = Start + b * n;
        step_vector<Bytes>(i, vector_in(Width<Bytes>{}, i), y);
      }
      step_from<Bytes / 2, Start + blocks * n>(vector_in, lane_in, y);
    } else {
      for (size_t i = Start; i < N; ++i) y[i] = step_lane(i, lane_in(i));
    }
  }

  template <int Bytes> struct VectorTerms {  // what neg_vstar_magnitude and next_v read
    detail::vec<R, Bytes> c, half_c, sqrt_2c, tiny, ac;
  };

  // Lanes [i, i + Bytes / sizeof(R)): step_with with a select for each branch. A refused lane
  // (NaN, +-Inf, |u| > max/4) computes on that sample like the others, then keeps its old state
  // and counts; nothing it computed can trap or reach another lane.
  // always_inline: GCC 12 at -O2 keeps it a function (it is large and called twice), and a call
  // per vector costs more than the step.
  template <int Bytes>
  [[gnu::always_inline]] inline void step_vector(size_t i, detail::vec<R, Bytes> u, R* y) {
    using V = detail::vec<R, Bytes>;
    using UV = detail::uvec<R, Bytes>;
    using detail::vload;
    // Every load first: the stores are memcpy, which may alias anything, so a load after one
    // would be repeated.
    const VectorTerms<Bytes> k{vload<Bytes>(c_ + i), vload<Bytes>(half_c_ + i),
                               vload<Bytes>(sqrt_2c_ + i), vload<Bytes>(tiny_ + i),
                               vload<Bytes>(ac_ + i)};
    const V x1 = vload<Bytes>(x1_ + i);
    const V v = vload<Bytes>(v_ + i);
    const UV r = detail::uload<Bytes, R>(rejected_ + i);
    const V d = x1 - u;
    const V ad = detail::vabs<R, Bytes>(d);
    const V m = detail::neg_vstar_magnitude(ad, detail::vsqrt(k.half_c + ad), k);
    const UV flip = ~UV(d > V{}) & UV(-V{});  // the sign bit where d is not > 0
    const V vn = detail::next_v_mirrored(d, m, v, k, [flip](V, V x) { return V(UV(x) ^ flip); });
    const auto ok = detail::vabs<R, Bytes>(u) <= max_sample<R>;  // false for NaN
    const auto count = ~ok & (r != counter_max);  // all ones where the lane counts one more
    // x1 + vn where ok, x1 where not, without a select: x1 - (-vn) is x1 + vn exactly, and
    // x1 - (+0) is x1 exactly (-0 included); the mask turns -vn into +0.
    const V x1n = x1 - V(UV(-vn) & UV(ok));
    detail::vstore(x1_ + i, x1n);
    detail::vstore(v_ + i, ok ? vn : v);
    detail::vstore(rejected_ + i, r - UV(count));
    detail::vstore(y + i, x1n);
  }

  // Hot: read and written by every step.
  alignas(64) R x1_[N]{};
  alignas(64) R v_[N]{};
  alignas(64) U rejected_[N]{};
  alignas(64) R c_[N]{};
  alignas(64) R half_c_[N]{};
  alignas(64) R sqrt_2c_[N]{};
  alignas(64) R tiny_[N]{};
  alignas(64) R ac_[N]{};
  // Cold: derivative(), reset() and the scalar lanes.
  R T_[N]{};
  R inv_T_[N]{};
  Status status_ = Status::ok;
};

}  // namespace qsmf
