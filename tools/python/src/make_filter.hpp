#pragma once
// Spec: what a Python filter object was built from (kind, number type, parameters), and the
// one place that turns it into a core filter, checked by the core's validate() functions.
#include <memory>
#include <string>
#include <vector>

#include "any_filter.hpp"
#include "kinds.hpp"
#include "qsmf/status.hpp"

namespace qsmf::python {

// Parameters in this order, as the Python constructors take them:
//   qsmf: F, alpha, T          esds_be, esds_euler, esds_rk4: F, T
//   butterworth: cutoff, T     median: window, T          one_euro: T, min_cutoff, beta, d_cutoff
struct Spec {
  Kind kind = Kind::qsmf;
  Dtype dtype = Dtype::f64;
  std::vector<double> params;
};

// The parameter names of a kind, in Spec order (for messages and Python's params dict).
std::vector<const char*> param_names(Kind k);

// The largest median window offered (the window lives inside the filter object), as in
// qsmf-filter.
constexpr long long median_capacity = 4095;

// What the core's validate() says of the spec. Throws ValueError when the kind has no version
// in the number type (qsmf-filter refuses the same combinations).
qsmf::Status check(const Spec& s);

// The filter the spec describes. Throws ValueError naming the parameter and the core's reason
// (qsmf::to_string(Status)) when check() is not ok.
std::unique_ptr<AnyFilter> make_filter(const Spec& s);

}  // namespace qsmf::python
