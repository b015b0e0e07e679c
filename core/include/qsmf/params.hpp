#pragma once
// Params<R>: the filter's three physical parameters, as the paper names them.
//   F     > 0   the acceleration bound of the sliding mode, in input units per s^2
//   alpha >= 1  the gain on the attracting side of the surface (alpha = 1 is ESDS-BE, (22))
//   T     > 0   the sampling period in s
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

template <class R> struct Params {
  static_assert(detail::is_floating<R>, "qsmf::Params<R>: R must be float or double; fixed-point "
                                        "filters take Params<double> and convert at setup");
  R F;
  R alpha;
  R T;
};

// Refuses what the step cannot handle. The checks are written so that NaN fails every one.
template <class R> constexpr Status validate(const Params<R>& p) {
  using detail::float_limits;
  if (!(p.F > R(0) && p.F <= float_limits<R>::max)) return Status::bad_F;
  if (!(p.alpha >= R(1) && p.alpha <= float_limits<R>::max)) return Status::bad_alpha;
  if (!(p.T > R(0) && p.T <= float_limits<R>::max)) return Status::bad_T;
  const R c = p.F * p.T * p.T;
  const R lim = float_limits<R>::max;
  if (!(c > R(0) && c <= lim && p.alpha * c <= lim && R(1) / p.T <= lim)) return Status::bad_range;
  return Status::ok;
}

}  // namespace qsmf
