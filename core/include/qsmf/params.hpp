#pragma once
// Params<R>: the filter's three physical parameters, as the paper names them.
//   F     > 0   the acceleration bound of the sliding mode, in input units per s^2
//   alpha >= 1  the gain on the attracting side of the surface (alpha = 1 is ESDS-BE, (22))
//   T     > 0   the sampling period in s
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

template <class R> struct Params {
  static_assert(detail::is_floating<R>,
                "qsmf::Params<R>: R must be float or double; fixed-point "
                "filters take Params<double> and convert at setup");
  R F;
  R alpha;
  R T;
};

namespace detail {

template <class R> constexpr R max_sample_of() { return float_limits<R>::max / R(4); }

// A period T is usable with F and alpha when c = F T^2 is a normal-range positive number with
// (alpha + 1) c <= max/4 (the step's increments then cannot carry the state to infinity; see
// filter.hpp) and 1/T is finite. Also the rule for step(u, dt). NaN fails every comparison.
template <class R> constexpr bool period_in_range(R F, R alpha, R T) {
  if (!(T > R(0) && T <= float_limits<R>::max)) return false;
  const R c = F * T * T;
  return c > R(0) && alpha * c + c <= max_sample_of<R>() && R(1) / T <= float_limits<R>::max;
}

}  // namespace detail

// Refuses what the step cannot handle. The checks are written so that NaN fails every one.
// Filter<R>::check, EsdsEuler<R>::check, EsdsRk4<R>::check and Bank<R, N>::check are this.
template <class R> constexpr Status check(const Params<R>& p) {
  using detail::float_limits;
  if (!(p.F > R(0) && p.F <= float_limits<R>::max)) return Status::bad_F;
  if (!(p.alpha >= R(1) && p.alpha <= float_limits<R>::max)) return Status::bad_alpha;
  if (!(p.T > R(0) && p.T <= float_limits<R>::max)) return Status::bad_T;
  if (!detail::period_in_range(p.F, p.alpha, p.T)) return Status::bad_range;
  return Status::ok;
}

}  // namespace qsmf
