#include "qsmf/registry/kinds.hpp"

#include "qsmf/auto_filter.hpp"
#include "qsmf/registry/params.hpp"

namespace qsmf::registry {

const char* name(Kind k) {
  switch (k) {
    case Kind::qsmf: return "qsmf";
    case Kind::esds_be: return "esds-be";
    case Kind::esds_euler: return "esds-euler";
    case Kind::esds_rk4: return "esds-rk4";
    case Kind::butterworth: return "butterworth";
    case Kind::median: return "median";
    case Kind::one_euro: return "one-euro";
    case Kind::kalman: return "kalman";
    case Kind::velocity_stage: return "velocity-stage";
    case Kind::gated_stage: return "gated-stage";
    case Kind::auto_: return "auto";
  }
  return "?";
}

std::string identifier(Kind k) {
  std::string s = name(k);
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}

const char* name(NumberType t) {
  switch (t) {
    case NumberType::f64: return "double";
    case NumberType::f32: return "float";
    case NumberType::q16_16: return "q16_16";
    case NumberType::q8_24: return "q8_24";
    case NumberType::q24_8: return "q24_8";
    case NumberType::q1_15: return "q1_15";
  }
  return "?";
}

const char* dtype(NumberType t) {
  switch (t) {
    case NumberType::f64: return "float64";
    case NumberType::f32: return "float32";
    default: return name(t);
  }
}

std::optional<NumberType> type_named(std::string_view n) {
  for (NumberType t : all_types)
    if (n == name(t) || n == dtype(t)) return t;
  return std::nullopt;
}

int frac_bits(NumberType t) {
  switch (t) {
    case NumberType::q16_16: return 16;
    case NumberType::q8_24: return 24;
    case NumberType::q24_8: return 8;
    case NumberType::q1_15: return 15;
    default: return 0;
  }
}

bool has_version(Kind k, NumberType t) {
  if (!is_fixed(t)) return true;
  // qsmf::AutoFilter<R, K> is float and double for now (auto_filter.hpp).
  return k == Kind::qsmf || k == Kind::esds_be || k == Kind::butterworth || k == Kind::median;
}

// ---- parameters ----------------------------------------------------------------------------

namespace {

constexpr ParamInfo F_{"F", "the acceleration bound, input units per s^2", false, 0.0, false};
constexpr ParamInfo T_{"T", "the sampling period in s", false, 0.0, false};
constexpr ParamInfo qsmf_params[] = {F_, {"alpha", ">= 1", false, 0.0, false}, T_};
constexpr ParamInfo esds_params[] = {F_, T_};
constexpr ParamInfo butterworth_params[] = {{"cutoff", "Hz", false, 0.0, false}, T_};
constexpr ParamInfo median_params[] = {{"window", "an odd number of samples", false, 0.0, true},
                                       T_};
constexpr ParamInfo one_euro_params[] = {T_,
                                         {"min_cutoff", "Hz", true, 1.0, false},
                                         {"beta", "s per input unit", true, 0.0, false},
                                         {"d_cutoff", "Hz", true, 1.0, false}};
constexpr ParamInfo ratio_{"ratio", "sigma_a / sigma_n in 1/s^2, the tracking index over T^2",
                           false, 0.0, false};
constexpr ParamInfo kalman_params[] = {ratio_, T_};
// qsmf, then the Kalman filter on its x1 (qsmf/velocity_stage.hpp).
constexpr ParamInfo velocity_stage_params[] = {F_, qsmf_params[1], ratio_, T_};
// qsmf, then the Kalman filter on the samples within the gate of its x1 (qsmf/gated_stage.hpp).
constexpr ParamInfo gated_stage_params[] = {
    F_,
    qsmf_params[1],
    ratio_,
    {"gate", "> 0, input units: the Kalman filter takes u where |u - x1| <= gate", false, 0.0,
     false},
    T_};
// qsmf::AutoParams, in auto_param's order, with the core's defaults. alpha has a default so that
// `--F auto --T S` is a whole command: 4, the paper's; F_min and F_max have none here because
// the front ends that read a whole recording take them from it (qsmf::tune::searched_F_range).
constexpr qsmf::AutoParams<double> auto_core{};
constexpr ParamInfo auto_params[] = {
    {"F_start", "the first live F; 0: 7/8 of the way up [F_min, F_max] on a log scale", true, 0.0,
     false},
    {"alpha", ">= 1", true, 4.0, false},
    T_,
    {"F_min", "the least F the filter may choose", false, 0.0, false},
    {"F_max", "the largest F the filter may choose", false, 0.0, false},
    {"ladder", "the candidates' step in F, > 1", true, auto_core.ratio, false},
    {"memory_s", "the scores' time constant in s, >= 8 T", true, auto_core.memory_s, false},
    {"margin", "how much better a candidate must be to take over, 0 to < 1", true, auto_core.margin,
     false},
    {"objective",
     "what the scores estimate the error of",
     true,
     0.0,
     true,
     {"value", "derivative"}},
    {"adapt_alpha", "also choose alpha", true, 0.0, true, {"no", "yes"}},
    {"search",
     "how the candidates are chosen: a ladder of 8 F taken in turns, two lanes that climb "
     "towards the better F (the objective value, alpha fixed), or auto: hill where it can",
     true,
     2.0,
     true,
     {"ladder", "hill", "auto"}}};

}  // namespace

std::span<const ParamInfo> params(Kind k) {
  switch (k) {
    case Kind::qsmf: return qsmf_params;
    case Kind::esds_be:
    case Kind::esds_euler:
    case Kind::esds_rk4: return esds_params;
    case Kind::butterworth: return butterworth_params;
    case Kind::median: return median_params;
    case Kind::one_euro: return one_euro_params;
    case Kind::kalman: return kalman_params;
    case Kind::velocity_stage: return velocity_stage_params;
    case Kind::gated_stage: return gated_stage_params;
    case Kind::auto_: return auto_params;
  }
  return {};
}

size_t T_index(Kind k) {
  if (k == Kind::one_euro) return 0;
  if (k == Kind::auto_) return auto_param::T;
  return params(k).size() - 1;
}

size_t choice_count(const ParamInfo& p) {
  size_t n = 0;
  while (n < std::size(p.choice) && p.choice[n] != nullptr) ++n;
  return n;
}

const char* choice_name(const ParamInfo& p, double v) {
  for (size_t i = 0; i < choice_count(p); ++i)
    if (v == double(i)) return p.choice[i];
  return nullptr;
}

double choice_value(const ParamInfo& p, std::string_view name) {
  for (size_t i = 0; i < choice_count(p); ++i)
    if (name == p.choice[i]) return double(i);
  return -1.0;
}

std::string choice_list(const ParamInfo& p, std::string_view quote) {
  const size_t n = choice_count(p);
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    s += i == 0 ? "" : (i + 1 == n ? " or " : ", ");
    s += std::string(quote) + p.choice[i] + std::string(quote);
  }
  return s;
}

std::string option_name(std::string_view param_name) {
  std::string s = "--" + std::string(param_name);
  for (char& c : s)
    if (c == '_') c = '-';
  return s;
}

}  // namespace qsmf::registry
