#pragma once
// The derivatives of one step (21) that Stein's unbiased risk estimate needs: D = dx1(k)/du(k)
// and carry = dx1(k)/dx1(k-1) + dx1(k)/dv(k-1), from the state v = T*x2 before the step (v) and
// after it (vn), as the filter computed them. Used by the offline tuner (sim/tune). AutoFilter
// scores the same D while it steps, from v* which it has at hand (auto_filter.hpp, step_scored).
//
// Which branch of (21b) the step took is read off its result without repeating its square root:
// a clamped step sets v' = v - b for the bound b, so vn == v - b with the bits the filter produced
// (the same expressions on the same coefficients give the same bits); any other step is linear,
// with v' = v* and so sqrt(c^2 + 2c|d|) = c + |v*|, D = c / (c + |v'|). In a clamped branch D = 0.
#include "qsmf/filter.hpp"
#include "qsmf/gsat.hpp"

namespace qsmf::detail {

template <class R> struct StepSensitivity {
  R D;      // dx1(k)/du(k)
  R carry;  // dx1(k)/dx1(k-1) + dx1(k)/dv(k-1)
};

template <class R>
[[gnu::always_inline]] constexpr StepSensitivity<R> step_sensitivity(const Coeffs<R>& k, R v,
                                                                     R vn) {
  const bool forward = v >= R(0);
  const R lo = forward ? -k.c : gsat(-k.ac, v, -k.c);
  const R hi = forward ? gsat(k.c, v, k.ac) : k.c;
  if (vn == v - lo) {
    const bool passes_v = !forward && v > -k.ac && v < -k.c;
    return {R(0), passes_v ? R(1) : R(2)};
  }
  if (vn == v - hi) {
    const bool passes_v = forward && v > k.c && v < k.ac;
    return {R(0), passes_v ? R(1) : R(2)};
  }
  const R D = k.c / (k.c + abs(vn));
  return {D, R(1) - D};
}

}  // namespace qsmf::detail
