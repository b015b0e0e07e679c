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
  bool integer;  // the median window; a choice
  // A choice (kind auto's objective, adapt_alpha, search): the names of the values 0, 1 (and 2),
  // which qsmf-filter and Python take instead of the number; nullptr for a number.
  const char* choice[3] = {nullptr, nullptr, nullptr};
};

// A choice's names: how many (0 for a number); value v's (nullptr unless v is one of the values);
// the value named (-1 for none); all of them for a message: "ladder, hill or auto", each name
// between `quote`s.
size_t choice_count(const ParamInfo& p);
const char* choice_name(const ParamInfo& p, double v);
double choice_value(const ParamInfo& p, std::string_view name);
std::string choice_list(const ParamInfo& p, std::string_view quote = "");

// Spec order:  qsmf: F, alpha, T                 esds-be, esds-euler, esds-rk4: F, T
//              butterworth: cutoff, T            median: window, T
//              one-euro: T, min_cutoff, beta, d_cutoff   kalman: ratio, T
//              velocity-stage: F, alpha, ratio, T
//              gated-stage: F, alpha, ratio, gate, T
//              auto: F_start, alpha, T, F_min, F_max, ladder, memory_s, margin, objective,
//                    adapt_alpha, search (qsmf::AutoParams; F_start 0 is qsmf::auto_start_F of
//                    [F_min, F_max]; objective 0 value, 1 derivative; adapt_alpha 0 or 1;
//                    search 0 ladder, 1 hill, 2 auto: hill for the value at a fixed alpha,
//                    else the ladder)
std::span<const ParamInfo> params(Kind k);
// Index of T in params(k) (every kind has one).
size_t T_index(Kind k);
// Kind auto's parameters by their index in the Spec.
namespace auto_param {
enum : size_t {
  F_start,
  alpha,
  T,
  F_min,
  F_max,
  ladder,
  memory_s,
  margin,
  objective,
  adapt_alpha,
  search
};
}

// A filter as asked for: one value per params(kind). A float filter takes each parameter the
// core keeps in float rounded once to float: from its text where the front end read one (as a
// float literal in firmware is, strtof), else from the double.
struct Spec {
  Kind kind = Kind::qsmf;
  NumberType type = NumberType::f64;
  std::vector<double> values;
  // Optional, one per value: the text the user typed ("" for a value not given, a default).
  // Messages show it; float filters read it.
  std::vector<std::string> texts;
};

// The option spelling of a parameter: "--min-cutoff" for min_cutoff.
std::string option_name(std::string_view param_name);
inline std::string option_name(const ParamInfo& p) { return option_name(p.name); }

}  // namespace qsmf::registry
