#pragma once
// Spec: what a Python filter object was built from (kind, number type, parameters), turned into
// a core filter by the registry (qsmf/registry/make_filter.hpp), with its messages in Python's
// spelling.
#include <memory>
#include <string>
#include <vector>

#include "kinds.hpp"
#include "qsmf/registry/any_filter.hpp"
#include "qsmf/status.hpp"

namespace qsmf::python {

using registry::AnyFilter;

// Parameters in the registry's order (qsmf/registry/params.hpp), as the Python constructors
// take them: qsmf: F, alpha, T; esds_*: F, T; butterworth: cutoff, T; median: window, T;
// one_euro: T, min_cutoff, beta, d_cutoff.
struct Spec {
  Kind kind = Kind::qsmf;
  Dtype dtype = Dtype::f64;
  std::vector<double> params;
};

// The parameter names of a kind, in Spec order (for messages and Python's params dict).
std::vector<const char*> param_names(Kind k);

// What the core's validate() says of the spec. Throws ValueError when the kind has no version
// in the number type (qsmf-filter refuses the same combinations).
qsmf::Status check(const Spec& s);

// The filter the spec describes. Throws ValueError naming the parameter and the core's reason
// (qsmf::to_string(Status)) when check() is not ok.
std::unique_ptr<AnyFilter> make_filter(const Spec& s);

}  // namespace qsmf::python
