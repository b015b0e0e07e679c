#pragma once
// The parameters of each kind, in the order a Spec holds them, with their units and defaults;
// and Spec itself, what a filter is built from.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "qsmf/registry/kinds.hpp"

namespace qsmf::registry {

struct ParamInfo {
  const char* name;  // Python's keyword; qsmf-filter's option is "--" + name, '_' as '-'
  const char* what;  // for messages: "the acceleration bound, input units per s^2"
  bool has_default;  // optional, with this default (the 1€ filter's three)
  double default_value;
  bool integer;  // the median window
};

// Spec order:  qsmf: F, alpha, T                 esds-be, esds-euler, esds-rk4: F, T
//              butterworth: cutoff, T            median: window, T
//              one-euro: T, min_cutoff, beta, d_cutoff
std::span<const ParamInfo> params(Kind k);
// Index of T in params(k) (every kind has one).
size_t T_index(Kind k);

// A filter as asked for. Values are doubles; for a float filter they are rounded once to float
// when the filter is made (a front end that reads text rounds the text itself and passes the
// float's exact double, as qsmf-filter does).
struct Spec {
  Kind kind = Kind::qsmf;
  NumberType type = NumberType::f64;
  std::vector<double> values;  // one per params(kind)
};

// The option spelling of a parameter: "--min-cutoff" for min_cutoff.
std::string option_name(std::string_view param_name);
inline std::string option_name(const ParamInfo& p) { return option_name(p.name); }

}  // namespace qsmf::registry
