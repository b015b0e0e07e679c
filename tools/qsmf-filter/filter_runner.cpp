#include "filter_runner.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>

#include "qsmf/comparators.hpp"
#include "qsmf/qsmf.hpp"
#include "qsmf/sim/recording.hpp"

namespace qsmf::cli {
namespace {

using qsmf::sim::append_fixed;
using qsmf::sim::append_number;
using qsmf::sim::read_double;
using qsmf::sim::read_float;
using std::string;
using std::string_view;

// ---- number types: how a sample is read and written ------------------------------------------

template <class S> struct SampleIo;

template <> struct SampleIo<double> {
  static std::optional<double> parse(string_view t) { return read_double(t); }
  static double param(const Number& n) { return n.value; }
  static void append(string& out, double x) { append_number(out, x); }
};

template <> struct SampleIo<float> {
  static std::optional<float> parse(string_view t) { return read_float(t); }
  // Re-read the option's text as float: one rounding, as a float literal in firmware would get.
  static float param(const Number& n) { return *read_float(n.text); }
  static void append(string& out, float x) { append_number(out, x); }
};

template <class Int, int Frac> struct SampleIo<qsmf::Q<Int, Frac>> {
  using Qt = qsmf::Q<Int, Frac>;
  static Qt param(const Number& n) { return Qt::from_double(n.value); }
  static void append(string& out, Qt x) { append_fixed(out, x.raw, Frac); }
};

template <class S> constexpr bool is_fixed = qsmf::is_q<S>;

template <class S> S zero() {
  if constexpr (is_fixed<S>)
    return S::from_raw(0);
  else
    return S(0);
}

// Filters differ in which counters they have; absent ones count nothing.
template <class Flt> uint32_t rejected_of(const Flt& f) {
  if constexpr (requires { f.rejected(); })
    return static_cast<uint32_t>(f.rejected());
  else
    return 0;
}
template <class Flt> uint32_t saturated_of(const Flt& f) {
  if constexpr (requires { f.saturated(); })
    return static_cast<uint32_t>(f.saturated());
  else
    return 0;
}

// ---- the runner ------------------------------------------------------------------------------

template <class S, class Flt> class FilterRunner final : public Runner {
 public:
  FilterRunner(const Flt& f, std::optional<std::pair<S, S>> start) : initial_(f), f_(f) {
    if (start) {
      f_.reset(start->first, start->second);
      started_ = true;
    }
  }

  bool step(string_view token, char sep, string& out) override {
    if constexpr (is_fixed<S>) {
      const std::optional<double> x = read_double(token);
      if (!x) return false;
      take_fixed(*x);
    } else {
      const std::optional<S> x = SampleIo<S>::parse(token);
      if (!x) return false;
      take(*x, S(0));
    }
    return write(sep, out);
  }

  bool step_value(double u, double dt, char sep, string& out) override {
    bool took = false;
    if constexpr (is_fixed<S>)
      took = take_fixed(u);
    else
      took = take(static_cast<S>(u), static_cast<S>(dt));
    write(sep, out);
    return took;
  }

  string summary() const override {
    string s;
    if (rejected_ != 0)
      s += std::to_string(rejected_) +
           " samples rejected (NaN, Inf or out of the filter's range): the output held its last "
           "value\n";
    if (clamped_ != 0)
      s += std::to_string(clamped_) + " samples clamped to the range of the fixed-point type\n";
    if (const uint32_t n = saturated_of(f_); n != 0)
      s += std::to_string(n) + " steps saturated the fixed-point state\n";
    return s;
  }

 private:
  bool take_fixed(double x) {
    if (!std::isfinite(x)) {  // a fixed-point sample cannot hold NaN/Inf: refuse it here
      ++rejected_;
      return false;
    }
    // Samples outside the format's range saturate (Q::from_double); count them.
    const double scaled = std::ldexp(x, S::frac_bits);
    if (scaled >= double(S::raw_max) + 0.5 || scaled < double(S::raw_min) - 0.5) ++clamped_;
    return take(S::from_double(x), zero<S>());
  }

  // dt == 0: a step of the filter's period T; else a step over dt (float Filter<R> only).
  bool take(S u, S dt) {
    if (!started_) {
      // Start at the first sample the filter accepts, with zero derivative (reset(u0)): try it
      // on a fresh copy so that a refused sample leaves the filter exactly as it was.
      Flt trial = initial_;
      trial.reset(u);
      const uint32_t before = rejected_of(trial);
      trial.step(u);
      if (rejected_of(trial) != before) {
        ++rejected_;
        return false;
      }
      f_ = trial;
      started_ = true;
      return true;
    }
    const uint32_t before = rejected_of(f_);
    if constexpr (!is_fixed<S> && requires { f_.step(u, dt); }) {
      if (dt != zero<S>())
        f_.step(u, dt);
      else
        f_.step(u);
    } else {
      f_.step(u);
    }
    if (rejected_of(f_) == before) return true;
    ++rejected_;
    return false;
  }

  bool write(char sep, string& out) const {
    SampleIo<S>::append(out, f_.value());
    out.push_back(sep);
    SampleIo<S>::append(out, f_.derivative());
    return true;
  }

  Flt initial_;  // as constructed: the state a refused first sample leaves
  Flt f_;
  bool started_ = false;
  uint64_t rejected_ = 0;
  uint64_t clamped_ = 0;
};

template <class S, class Flt> std::unique_ptr<Runner> make(const Flt& f, const Options& o) {
  std::optional<std::pair<S, S>> start;
  if (o.x0.given) {
    const S x0 = SampleIo<S>::param(o.x0);
    const S v0 = o.v0.given ? SampleIo<S>::param(o.v0) : zero<S>();
    start = std::pair<S, S>{x0, v0};
  }
  return std::make_unique<FilterRunner<S, Flt>>(f, start);
}

// ---- parameters and their validation ---------------------------------------------------------

string shown(const char* option, const Number& n) { return string(option) + " " + n.text; }

[[noreturn]] void invalid(qsmf::Status s, const Options& o) {
  string what;
  switch (s) {
    case qsmf::Status::bad_F: what = shown("--F", o.F); break;
    case qsmf::Status::bad_alpha: what = shown("--alpha", o.alpha); break;
    case qsmf::Status::bad_T: what = shown("--T", o.T); break;
    case qsmf::Status::bad_range:
      what = shown("--F", o.F) + (o.alpha.given ? " " + shown("--alpha", o.alpha) : "") + " " +
             shown("--T", o.T);
      break;
    case qsmf::Status::fixed_overflow:
    case qsmf::Status::fixed_resolution:
      what = string("--type ") + name(o.type) + " with " + shown("--F", o.F) +
             (o.alpha.given ? " " + shown("--alpha", o.alpha) : "") + " " + shown("--T", o.T);
      break;
    case qsmf::Status::bad_cutoff:
      if (o.filter == FilterKind::one_euro) {
        // Name the cutoff that is out of (0, 1/(2T)); both have the same rule.
        const double nyquist = 0.5 / o.T.value;
        const bool min_ok =
            !o.min_cutoff.given || (o.min_cutoff.value > 0 && o.min_cutoff.value < nyquist);
        what = !min_ok            ? shown("--min-cutoff", o.min_cutoff)
               : o.d_cutoff.given ? shown("--d-cutoff", o.d_cutoff)
                                  : string("--min-cutoff 1 / --d-cutoff 1 (defaults)");
      } else {
        what = shown("--cutoff", o.cutoff);
      }
      what += " with " + shown("--T", o.T);
      break;
    case qsmf::Status::bad_param:
      what = o.filter == FilterKind::one_euro && o.beta.given
                 ? shown("--beta", o.beta)
                 : string("--filter ") + name(o.filter) + " parameters";
      break;
    case qsmf::Status::bad_window: what = "--window " + std::to_string(o.window.value_or(0)); break;
    case qsmf::Status::unstable_coeffs:
      what = shown("--cutoff", o.cutoff) + " with " + shown("--T", o.T);
      break;
    default:  // unstable_coeffs and any later status: the filter's parameters as a whole
      what = string("--filter ") + name(o.filter) + " parameters";
      break;
  }
  if (o.type == SampleType::f32 && s != qsmf::Status::bad_window) what += " (as float)";
  throw UsageError("invalid parameter: " + what + ": " + qsmf::to_string(s));
}

// The sliding mode filters' parameters in the filter's own float type.
template <class R> qsmf::Params<R> sliding_params(const Options& o, bool alpha_is_one) {
  const R alpha = alpha_is_one || !o.alpha.given ? R(1) : SampleIo<R>::param(o.alpha);
  return qsmf::Params<R>{SampleIo<R>::param(o.F), alpha, SampleIo<R>::param(o.T)};
}

// The largest median window the CLI offers (the window lives inside the filter object).
constexpr uint32_t median_capacity = 4095;

template <class S> std::unique_ptr<Runner> make_median(const Options& o) {
  const qsmf::MedianParams p{static_cast<uint32_t>(*o.window), o.T.value};
  using M = qsmf::Median<S, median_capacity>;
  if (*o.window > median_capacity)
    throw UsageError("invalid parameter: --window " + std::to_string(*o.window) +
                     ": the largest window qsmf-filter offers is " +
                     std::to_string(median_capacity));
  if (const qsmf::Status s = M::validate(p); s != qsmf::Status::ok) invalid(s, o);
  return make<S>(M{p}, o);
}

template <class R> std::unique_ptr<Runner> make_float(const Options& o) {
  switch (o.filter) {
    case FilterKind::qsmf:
    case FilterKind::esds_be: {
      const qsmf::Params<R> p = sliding_params<R>(o, o.filter == FilterKind::esds_be);
      if (const qsmf::Status s = qsmf::validate(p); s != qsmf::Status::ok) invalid(s, o);
      return make<R>(qsmf::Filter<R>{p}, o);
    }
    case FilterKind::esds_euler: {
      // System (1) has no alpha; EsdsEuler shares Params (and validate) with Filter.
      const qsmf::Params<R> p = sliding_params<R>(o, true);
      if (const qsmf::Status s = qsmf::validate(p); s != qsmf::Status::ok) invalid(s, o);
      return make<R>(qsmf::EsdsEuler<R>{p}, o);
    }
    case FilterKind::esds_rk4: {
      const qsmf::Params<R> p = sliding_params<R>(o, true);
      if (const qsmf::Status s = qsmf::validate(p); s != qsmf::Status::ok) invalid(s, o);
      return make<R>(qsmf::EsdsRk4<R>{p}, o);
    }
    case FilterKind::butterworth: {
      const qsmf::ButterworthParams<R> p{SampleIo<R>::param(o.cutoff), SampleIo<R>::param(o.T)};
      if (const qsmf::Status s = qsmf::validate(p); s != qsmf::Status::ok) invalid(s, o);
      return make<R>(qsmf::Butterworth<R>{p}, o);
    }
    case FilterKind::median: return make_median<R>(o);
    case FilterKind::one_euro: {
      auto or_default = [](const Number& n, R d) { return n.given ? SampleIo<R>::param(n) : d; };
      const qsmf::OneEuroParams<R> p{or_default(o.min_cutoff, R(1)), or_default(o.beta, R(0)),
                                     or_default(o.d_cutoff, R(1)), SampleIo<R>::param(o.T)};
      if (const qsmf::Status s = qsmf::validate(p); s != qsmf::Status::ok) invalid(s, o);
      return make<R>(qsmf::OneEuro<R>{p}, o);
    }
  }
  throw UsageError("unknown --filter");
}

template <class Qt> std::unique_ptr<Runner> make_fixed(const Options& o) {
  switch (o.filter) {
    case FilterKind::qsmf:
    case FilterKind::esds_be: {
      const qsmf::Params<double> p = sliding_params<double>(o, o.filter == FilterKind::esds_be);
      if (const qsmf::Status s = qsmf::validate_fixed<Qt>(p); s != qsmf::Status::ok) invalid(s, o);
      return make<Qt>(qsmf::Filter<Qt>{p}, o);
    }
    case FilterKind::butterworth: {
      const qsmf::ButterworthParams<double> p{o.cutoff.value, o.T.value};
      using B = qsmf::Butterworth<Qt>;
      if (const qsmf::Status s = B::validate(p); s != qsmf::Status::ok) invalid(s, o);
      return make<Qt>(B{p}, o);
    }
    case FilterKind::median: return make_median<Qt>(o);
    case FilterKind::esds_euler:
    case FilterKind::esds_rk4:
    case FilterKind::one_euro: break;
  }
  throw UsageError(string("--filter ") + name(o.filter) + " is not available with --type " +
                   name(o.type) + " (it has no fixed-point version; use --type double or float)");
}

}  // namespace

std::unique_ptr<Runner> make_runner(const Options& o) {
  switch (o.type) {
    case SampleType::f64: return make_float<double>(o);
    case SampleType::f32: return make_float<float>(o);
    case SampleType::q16_16: return make_fixed<qsmf::q16_16>(o);
    case SampleType::q8_24: return make_fixed<qsmf::q8_24>(o);
    case SampleType::q24_8: return make_fixed<qsmf::q24_8>(o);
    case SampleType::q1_15: return make_fixed<qsmf::q1_15>(o);
  }
  throw UsageError("unknown --type");
}

}  // namespace qsmf::cli
