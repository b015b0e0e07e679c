#include "make_filter.hpp"

#include <pybind11/pybind11.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "filter_box.hpp"
#include "qsmf/comparators.hpp"
#include "qsmf/qsmf.hpp"

namespace qsmf::python {
namespace {

namespace py = pybind11;
using qsmf::Status;

// ---- the parameters of each kind in the filter's own number type -----------------------------

// Float filters take their parameters rounded once to R, as a float literal in firmware is.
template <class R> qsmf::Params<R> sliding(const Spec& s) {
  const std::vector<double>& p = s.params;
  const bool alpha_is_one = s.kind != Kind::qsmf;  // esds_be is (21) with alpha = 1; (1) has none
  return alpha_is_one ? qsmf::Params<R>{R(p[0]), R(1), R(p[1])}
                      : qsmf::Params<R>{R(p[0]), R(p[1]), R(p[2])};
}

template <class S> using MedianOf = qsmf::Median<S, uint32_t(median_capacity)>;

qsmf::MedianParams median_params(const Spec& s) {
  const double n = s.params[0];  // an integer from Python; a negative one is no window
  return qsmf::MedianParams{n >= 1 && n <= double(median_capacity) ? uint32_t(n) : 0u, s.params[1]};
}

template <class R> qsmf::OneEuroParams<R> one_euro_params(const Spec& s) {
  const std::vector<double>& p = s.params;  // T, min_cutoff, beta, d_cutoff
  return qsmf::OneEuroParams<R>{R(p[1]), R(p[2]), R(p[3]), R(p[0])};
}

[[noreturn]] void no_fixed(const Spec& s) {
  throw py::value_error(std::string("dtype ") + name(s.dtype) + ": " + name(s.kind) +
                        " has no fixed-point version (use float64 or float32)");
}

// ---- validation: one function per number type, the same rules as filter construction --------

template <class R> Status check_float(const Spec& s) {
  switch (s.kind) {
    case Kind::qsmf:
    case Kind::esds_be:
    case Kind::esds_euler:
    case Kind::esds_rk4: return qsmf::validate(sliding<R>(s));
    case Kind::butterworth:
      return qsmf::validate(qsmf::ButterworthParams<R>{R(s.params[0]), R(s.params[1])});
    case Kind::median: return MedianOf<R>::validate(median_params(s));
    case Kind::one_euro: return qsmf::validate(one_euro_params<R>(s));
  }
  return Status::bad_param;
}

template <class Qt> Status check_fixed(const Spec& s) {
  switch (s.kind) {
    case Kind::qsmf:
    case Kind::esds_be: return qsmf::validate_fixed<Qt>(sliding<double>(s));
    case Kind::butterworth: return qsmf::Butterworth<Qt>::validate({s.params[0], s.params[1]});
    case Kind::median: return MedianOf<Qt>::validate(median_params(s));
    case Kind::esds_euler:
    case Kind::esds_rk4:
    case Kind::one_euro: no_fixed(s);
  }
  return Status::bad_param;
}

// ---- construction -----------------------------------------------------------------------------

template <class S, class Flt> std::unique_ptr<AnyFilter> box(const Flt& f) {
  return std::make_unique<Box<S, Flt>>(f);
}

template <class R> std::unique_ptr<AnyFilter> make_float(const Spec& s) {
  switch (s.kind) {
    case Kind::qsmf:
    case Kind::esds_be: return box<R>(qsmf::Filter<R>{sliding<R>(s)});
    case Kind::esds_euler: return box<R>(qsmf::EsdsEuler<R>{sliding<R>(s)});
    case Kind::esds_rk4: return box<R>(qsmf::EsdsRk4<R>{sliding<R>(s)});
    case Kind::butterworth: return box<R>(qsmf::Butterworth<R>{{R(s.params[0]), R(s.params[1])}});
    case Kind::median: return box<R>(MedianOf<R>{median_params(s)});
    case Kind::one_euro: return box<R>(qsmf::OneEuro<R>{one_euro_params<R>(s)});
  }
  return nullptr;
}

template <class Qt> std::unique_ptr<AnyFilter> make_fixed(const Spec& s) {
  switch (s.kind) {
    case Kind::qsmf:
    case Kind::esds_be: return box<Qt>(qsmf::Filter<Qt>{sliding<double>(s)});
    case Kind::butterworth: return box<Qt>(qsmf::Butterworth<Qt>{{s.params[0], s.params[1]}});
    case Kind::median: return box<Qt>(MedianOf<Qt>{median_params(s)});
    case Kind::esds_euler:
    case Kind::esds_rk4:
    case Kind::one_euro: no_fixed(s);
  }
  return nullptr;
}

// ---- messages: the parameter(s) the status is about, then the core's reason ------------------

std::string shown(const Spec& s, size_t i) {
  const char* n = param_names(s.kind)[i];
  if (s.kind == Kind::median && i == 0)
    return std::string(n) + "=" + std::to_string(int64_t(s.params[0]));
  return std::string(n) + "=" + shortest(s.params[i]);
}

std::string all_params(const Spec& s) {
  std::string t;
  for (size_t i = 0; i < s.params.size(); ++i) t += (i ? ", " : "") + shown(s, i);
  return t;
}

// Which parameter of the spec a status is about.
std::string culprit(const Spec& s, Status st) {
  const Kind k = s.kind;
  const size_t T_index = k == Kind::one_euro ? 0 : s.params.size() - 1;
  switch (st) {
    case Status::bad_F: return shown(s, 0);
    case Status::bad_alpha: return shown(s, 1);
    case Status::bad_T: return shown(s, T_index);
    case Status::bad_range: return all_params(s);
    case Status::fixed_overflow:
    case Status::fixed_resolution:
      return std::string("dtype=") + name(s.dtype) + " with " + all_params(s);
    case Status::bad_cutoff:
      if (k == Kind::one_euro) {
        // Both cutoffs have the same rule, 0 < f < 1/(2T): name the one that breaks it.
        const double nyquist = 0.5 / s.params[0];
        const bool min_ok = s.params[1] > 0 && s.params[1] < nyquist;
        return (min_ok ? shown(s, 3) : shown(s, 1)) + " with " + shown(s, 0);
      }
      return shown(s, 0) + " with " + shown(s, 1);
    case Status::bad_window:
      return shown(s, 0) + " (at most " + std::to_string(median_capacity) + " here)";
    case Status::bad_param: return k == Kind::one_euro ? shown(s, 2) : all_params(s);
    case Status::unstable_coeffs: return shown(s, 0) + " with " + shown(s, 1);
    case Status::bad_lane:  // the bank's (Bank::set), never a filter's here
    case Status::ok: break;
  }
  return all_params(s);
}

}  // namespace

std::vector<const char*> param_names(Kind k) {
  switch (k) {
    case Kind::qsmf: return {"F", "alpha", "T"};
    case Kind::esds_be:
    case Kind::esds_euler:
    case Kind::esds_rk4: return {"F", "T"};
    case Kind::butterworth: return {"cutoff", "T"};
    case Kind::median: return {"window", "T"};
    case Kind::one_euro: return {"T", "min_cutoff", "beta", "d_cutoff"};
  }
  return {};
}

Status check(const Spec& s) {
  switch (s.dtype) {
    case Dtype::f64: return check_float<double>(s);
    case Dtype::f32: return check_float<float>(s);
    case Dtype::q16_16: return check_fixed<qsmf::q16_16>(s);
    case Dtype::q8_24: return check_fixed<qsmf::q8_24>(s);
    case Dtype::q24_8: return check_fixed<qsmf::q24_8>(s);
    case Dtype::q1_15: return check_fixed<qsmf::q1_15>(s);
  }
  return Status::bad_param;
}

std::unique_ptr<AnyFilter> make_filter(const Spec& s) {
  if (const Status st = check(s); st != Status::ok) {
    std::string what = culprit(s, st);
    if (s.dtype == Dtype::f32 && st != Status::bad_window) what += " (as float32)";
    throw py::value_error("invalid parameter: " + what + ": " + qsmf::to_string(st));
  }
  switch (s.dtype) {
    case Dtype::f64: return make_float<double>(s);
    case Dtype::f32: return make_float<float>(s);
    case Dtype::q16_16: return make_fixed<qsmf::q16_16>(s);
    case Dtype::q8_24: return make_fixed<qsmf::q8_24>(s);
    case Dtype::q24_8: return make_fixed<qsmf::q24_8>(s);
    case Dtype::q1_15: return make_fixed<qsmf::q1_15>(s);
  }
  return nullptr;
}

}  // namespace qsmf::python
