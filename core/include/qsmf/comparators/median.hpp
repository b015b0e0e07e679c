#pragma once
// qsmf::Median<R, NMax>: the causal running median of the last N samples (N odd, N <= NMax), for
// R = float, double or qsmf::Q<Int, Frac>. The textbook remedy for impulsive noise: an isolated
// impulse of fewer than (N+1)/2 samples is removed exactly, at the price of (N-1)/2 samples of
// delay and a derivative that is only a backward difference.
//
// Memory is two arrays of NMax samples inside the object (the caller owns it; no heap). The window
// is kept twice: in arrival order (a ring, to know which sample leaves) and sorted. A step
// replaces the leaving sample by the new one in the sorted array and shifts it into place:
// O(N) in the worst case, O(how far the new sample lands from the old one) in general, and the
// median is the middle element.
//
// Warm-up: the window is always full. A freshly constructed Median behaves as if it had seen 0
// forever (the other filters start at rest at zero too); reset(u0) fills the window with u0, so
// after reset(u0) the k-th step returns the median of (N - k copies of u0, u(1), ..., u(k)) for
// k < N. Start at the first sample with reset(first) (the CLI does that without --x0).
#include <stdint.h>

#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/fixed_rate.hpp"
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/q.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

struct MedianParams {
  uint32_t N;  // window length, odd, 1 <= N <= the capacity NMax
  double T;    // sampling period in s (only for derivative() and reset(x1, x2))
};

// The domain without the capacity; Median<R, NMax>::check(p) also checks N <= NMax.
constexpr Status check(const MedianParams& p) {
  if (p.N % 2u != 1u) return Status::bad_window;
  if (!(p.T > 0.0 && p.T <= 1.0e30)) return Status::bad_T;
  return Status::ok;
}

namespace detail {

// What Median needs to know about a sample type: how to order it, which values it refuses, and
// how to turn an output difference into a derivative.
template <class R, bool Floating = is_floating<R>> struct median_traits;

template <class R> struct median_traits<R, true> {
  static constexpr R key(R x) { return x; }
  // NaN, +-Inf and beyond max/4 are refused, as in Filter (the derivative difference stays finite).
  static constexpr bool valid(R x) { return within(x, max_sample<R>); }
  struct rate {
    R T = R(1);
    R inv_T = R(1);
    constexpr explicit rate(double t) {
      if (!(t > 0.0 && t <= 1.0e30)) return;
      T = R(t);
      inv_T = R(1.0 / t);
    }
    constexpr R per_T(R now, R before) const { return (now - before) * inv_T; }
    constexpr R minus_times_T(R x1, R x2) const {  // x1 - x2 T, x1 if that is out of range
      const R p = within(x2, float_limits<R>::max) ? x1 - x2 * T : x1;
      return valid(p) ? p : x1;
    }
  };
};

template <class Int, int Frac> struct median_traits<Q<Int, Frac>, false> {
  using Qt = Q<Int, Frac>;
  static constexpr Int key(Qt x) { return x.raw; }
  static constexpr bool valid(Qt) { return true; }  // every raw value is a sample
  struct rate {
    FixedRate r;
    constexpr explicit rate(double t) : r(t) {}
    constexpr Qt per_T(Qt now, Qt before) const {
      const int64_t d = r.per_T(int64_t(now.raw) - int64_t(before.raw));
      return Qt::from_raw(Int(sat(d, Qt::raw_min, Qt::raw_max)));
    }
    constexpr Qt minus_times_T(Qt x1, Qt x2) const {
      return Qt::from_raw(Int(sat(int64_t(x1.raw) - r.times_T(x2.raw), Qt::raw_min, Qt::raw_max)));
    }
  };
};

}  // namespace detail

template <class R, uint32_t NMax> class Median {
  static_assert(detail::is_floating<R> || is_q<R>,
                "qsmf::Median<R, NMax>: R must be float, double or a qsmf::Q<Int, Frac>");
  static_assert(NMax >= 1 && NMax <= 65535,
                "qsmf::Median<R, NMax>: the capacity NMax must be between 1 and 65535 (the window "
                "is stored twice inside the object)");
  using traits = detail::median_traits<R>;

 public:
  static constexpr uint32_t capacity = NMax;
  using params_type = MedianParams;

  // Starts with a window of zeros. Params that check() refuses give an inert filter (status.hpp):
  // window 0, which the step tests (one compare: a window passes its samples through, so no
  // coefficient can hold the output), and the output stays 0. The window never exceeds NMax.
  constexpr explicit Median(const MedianParams& p) : status_(check(p)), rate_(p.T) {
    n_ = status_ == Status::ok ? p.N : 0u;
    reset_window(zero(), zero());
  }

  static constexpr Status check(const MedianParams& p) {
    const Status s = qsmf::check(p);
    if (s != Status::ok) return s;
    return p.N <= NMax ? Status::ok : Status::bad_window;
  }

  constexpr R step(R u) {
    if (!traits::valid(u) || n_ == 0u) {  // NaN/Inf (float): hold the output, count; or inert
      if (!traits::valid(u)) detail::sat_inc(rejected_);
      return y_;
    }
    const R old = ring_[head_];
    ring_[head_] = u;
    head_ = head_ + 1u == n_ ? 0u : head_ + 1u;
    replace_sorted(old, u);
    y_prev_ = y_;
    y_ = sorted_[n_ / 2u];
    return y_;
  }

  constexpr R value() const { return y_; }
  // Backward difference (y(k) - y(k-1)) / T of the output.
  constexpr R derivative() const { return rate_.per_T(y_, y_prev_); }
  constexpr uint32_t rejected() const { return rejected_; }
  static constexpr uint32_t saturated() { return 0; }  // a median only selects samples

  // Fills the window with x1 (value() == x1); x2 only sets what derivative() reports until the
  // next step (a median has no velocity state): the previous output is taken as x1 - x2 T.
  // An invalid x1 (NaN, Inf) becomes 0.
  constexpr void reset(R x1, R x2) {
    if (n_ != 0u) reset_window(x1, x2);  // an inert filter stays at 0
  }
  constexpr void reset(R u0) { reset(u0, zero()); }

  constexpr uint32_t window() const { return n_; }
  constexpr Status status() const { return status_; }

 private:
  constexpr void reset_window(R x1, R x2) {
    if (!traits::valid(x1)) x1 = zero();
    for (uint32_t i = 0; i < n_; ++i) {
      ring_[i] = x1;
      sorted_[i] = x1;
    }
    head_ = 0;
    y_ = x1;
    y_prev_ = rate_.minus_times_T(x1, x2);
  }

  static constexpr R zero() {
    if constexpr (is_q<R>) {
      return R::from_raw(0);
    } else {
      return R(0);
    }
  }

  // sorted_ holds the window in ascending order and contains `old`; replace it by u in place.
  constexpr void replace_sorted(R old, R u) {
    const auto k_old = traits::key(old);
    const auto k_new = traits::key(u);
    // First element not less than old: equal to old, since old is in the array.
    uint32_t lo = 0;
    uint32_t hi = n_;
    while (lo < hi) {
      const uint32_t mid = lo + (hi - lo) / 2u;
      if (traits::key(sorted_[mid]) < k_old)
        lo = mid + 1u;
      else
        hi = mid;
    }
    uint32_t i = lo;
    if (k_old < k_new) {
      while (i + 1u < n_ && traits::key(sorted_[i + 1u]) < k_new) {
        sorted_[i] = sorted_[i + 1u];
        ++i;
      }
    } else {
      while (i > 0u && k_new < traits::key(sorted_[i - 1u])) {
        sorted_[i] = sorted_[i - 1u];
        --i;
      }
    }
    sorted_[i] = u;
  }

  Status status_;
  typename traits::rate rate_;
  uint32_t n_ = 1;     // 0 when inert
  uint32_t head_ = 0;  // ring_[head_] is the oldest sample, the next to leave
  R y_{};
  R y_prev_{};
  uint32_t rejected_ = 0;
  R ring_[NMax]{};
  R sorted_[NMax]{};
};

}  // namespace qsmf
