#pragma once
// Box<S, Flt>: one concrete core filter Flt over samples of type S (double, float or a qsmf::Q)
// behind AnyFilter, with the conventions any_filter.hpp states. Only make_filter.cpp makes them.
#include <cmath>
#include <cstring>
#include <iterator>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "qsmf/auto_filter.hpp"
#include "qsmf/comparators.hpp"
#include "qsmf/gated_stage.hpp"
#include "qsmf/qsmf.hpp"
#include "qsmf/registry/any_filter.hpp"
#include "qsmf/registry/kinds.hpp"

namespace qsmf::registry {

// The array element type of a sample type: float32 stays float, everything else is float64.
template <class S> using io_t = std::conditional_t<std::is_same_v<S, float>, float, double>;

// Flt is the sliding mode filter (21) in float (Filter<R>) or in fixed point (FixedFilter).
template <class S, class Flt> constexpr bool is_float_qsmf() {
  if constexpr (qsmf::is_q<S>)
    return false;
  else
    return std::is_same_v<Flt, qsmf::Filter<S>>;
}
template <class S, class Flt> constexpr bool is_fixed_qsmf() {
  if constexpr (qsmf::is_q<S>)
    return std::is_base_of_v<qsmf::FixedFilter<S>, Flt>;
  else
    return false;
}

// Flt is kind auto's qsmf::AutoFilter.
template <class Flt> constexpr bool is_auto() {
  return requires(const Flt& f) { f.switches(); };
}

template <class S, class Flt> class Box final : public AnyFilter {
  static_assert(std::is_trivially_copyable_v<Flt>,
                "Box<S, Flt>: save() and load() copy the core filter's bytes");
  using Io = io_t<S>;
  static constexpr bool fixed = qsmf::is_q<S>;
  static constexpr bool has_dt = requires(Flt f, S u) { f.step(u, u); };

 public:
  explicit Box(const Flt& f) : initial_(f), f_(f) {}

  void run(const void* u_in, const void* dt_in, void* x1_out, void* x2_out, size_t n) override {
    const Io* u = static_cast<const Io*>(u_in);
    const Io* dt = static_cast<const Io*>(dt_in);
    Io* x1 = static_cast<Io*>(x1_out);
    Io* x2 = static_cast<Io*>(x2_out);
    size_t i = 0;
    for (; i < n && !started_; ++i) {
      first(u[i], dt != nullptr ? &dt[i] : nullptr);
      write(f_, x1 + i, x2 + i);
    }
    // The rest runs on a local copy of a small filter: for the compiler a store to x1 or x2
    // (double*) could change the filter's own doubles in *this, so it would reload and store the
    // state on every sample (callgrind: 55.5 instead of 46.1 instructions per sample).
    const Io* dt_rest = dt != nullptr ? dt + i : nullptr;
    if constexpr (sizeof(Flt) <= 256) {
      Flt f = f_;
      Counts c = counts_;
      steady(f, c, u + i, dt_rest, x1 + i, x2 + i, n - i);
      f_ = f;
      counts_ = c;
    } else {  // the medians (two windows of 4095 samples): not worth copying per call
      steady(f_, counts_, u + i, dt_rest, x1 + i, x2 + i, n - i);
    }
  }
  bool takes_dt() const override { return has_dt; }

  double value() const override { return to_double(f_.value()); }
  double derivative() const override { return to_double(f_.derivative()); }
  bool started() const override { return started_; }
  Counts counts() const override {
    Counts c = counts_;
    c.saturated = f_.saturated();
    return c;
  }

  std::optional<Tuning> tuning() const override {
    if constexpr (is_auto<Flt>()) {
      const auto p = f_.params();
      return Tuning{double(p.F), double(p.alpha), f_.switches()};
    } else {
      return std::nullopt;
    }
  }

  void reset(double x1, double x2) override {
    f_.reset(from_double(x1), from_double(x2));
    started_ = true;
  }
  void start_as_constructed() override { started_ = true; }
  void restart() override {
    f_ = initial_;
    started_ = false;
    counts_ = Counts{};
  }

  std::unique_ptr<AnyFilter> clone() const override { return std::make_unique<Box>(*this); }

  // f_, started_ and the counters; initial_ is what the constructor makes of the parameters.
  std::string save() const override {
    std::string b(saved_size, '\0');
    std::memcpy(b.data(), &f_, sizeof f_);
    b[sizeof f_] = started_ ? 1 : 0;
    std::memcpy(b.data() + sizeof f_ + 1, &counts_, sizeof counts_);
    return b;
  }
  bool load(std::string_view b) override {
    if (b.size() != saved_size || (b[sizeof f_] != 0 && b[sizeof f_] != 1)) return false;
    std::memcpy(&f_, b.data(), sizeof f_);
    started_ = b[sizeof f_] == 1;
    std::memcpy(&counts_, b.data() + sizeof f_ + 1, sizeof counts_);
    return true;
  }

  std::vector<Field> state() const override;
  std::vector<Field> coeffs() const override;

 private:
  static constexpr size_t saved_size = sizeof(Flt) + 1 + sizeof(Counts);

  static double to_double(S x) {
    if constexpr (fixed)
      return x.to_double();
    else
      return double(x);
  }
  static S from_double(double x) {
    if constexpr (fixed)
      return S::from_double(x);
    else
      return S(x);
  }

  // The filter started: every sample steps it (or is refused by it, counted).
  static void steady(Flt& f, Counts& c, const Io* u, const Io* dt, Io* x1, Io* x2, size_t n) {
    if constexpr (has_dt) {
      if (dt != nullptr) {
        for (size_t i = 0; i < n; ++i) {
          const uint32_t before = f.rejected();
          f.step(u[i], dt[i]);
          if (f.rejected() != before) ++c.rejected;
          write(f, x1 + i, x2 + i);
        }
        return;
      }
    }
    for (size_t i = 0; i < n; ++i) {
      S s;
      if (sample(u[i], s, c)) {
        const uint32_t before = f.rejected();
        f.step(s);
        if (f.rejected() != before) ++c.rejected;
      }
      write(f, x1 + i, x2 + i);
    }
  }

  // The sample the filter sees; false (and counted) for a value fixed point cannot hold.
  static bool sample(Io u, S& s, Counts& c) {
    if constexpr (fixed) {
      if (!std::isfinite(u)) {
        ++c.rejected;
        return false;
      }
      // u * 2^Frac is exact (a power of two), as qsmf-filter's ldexp and Q::from_double scale.
      const double scaled = u * double(int64_t(1) << S::frac_bits);
      if (scaled >= double(S::raw_max) + 0.5 || scaled < double(S::raw_min) - 0.5) ++c.clamped;
      s = S::from_double(u);
    } else {
      s = u;
    }
    return true;
  }

  void first(Io u, const Io* dt) {
    S s;
    if (!sample(u, s, counts_)) return;
    Flt trial = initial_;
    trial.reset(s);
    Flt stepped = trial;
    const uint32_t before = stepped.rejected();
    if constexpr (has_dt) {
      if (dt != nullptr)
        stepped.step(s, *dt);
      else
        stepped.step(s);
    } else {
      stepped.step(s);
    }
    if (stepped.rejected() == before) {
      // AutoFilter keeps the reset alone, as the node's channel starts (hal::FilterStage::take):
      // its step would count the first sample twice in its running estimates. For the others
      // that step from (u0, 0) at u0 is the convention (for qsmf it changes nothing).
      if constexpr (is_auto<Flt>())
        f_ = trial;
      else
        f_ = stepped;
      started_ = true;
    } else {
      ++counts_.rejected;
    }
  }

  static void write(const Flt& f, Io* x1, Io* x2) {
    if constexpr (fixed) {
      *x1 = f.value().to_double();
      *x2 = f.derivative().to_double();
    } else {
      *x1 = f.value();
      *x2 = f.derivative();
    }
  }

  Flt initial_;
  Flt f_;
  bool started_ = false;
  Counts counts_{};
};

// ---- state() and coeffs(): the core's own fields, by their C++ names ------------------------

// A field in its own type: integers (raw fixed-point values, counters) stay integers.
template <class X> Field field(const char* n, X x) {
  if constexpr (std::is_same_v<X, bool>)
    return Field{n, Field::boolean, x ? 1 : 0, 0.0};
  else if constexpr (std::is_integral_v<X>)
    return Field{n, Field::integer, int64_t(x), 0.0};
  else
    return Field{n, Field::real, 0, double(x)};
}

template <class S, class Flt> std::vector<Field> Box<S, Flt>::state() const {
  std::vector<Field> d;
  if constexpr (is_float_qsmf<S, Flt>()) {
    const qsmf::State<S>& s = f_.state();
    d.push_back(field("x1", double(s.x1)));
    d.push_back(field("v", double(s.v)));    // T*x2, what the core keeps
    d.push_back(field("x2", derivative()));  // v / T, as the core's derivative() gives it
    d.push_back(field("rejected", s.rejected));
  } else if constexpr (is_fixed_qsmf<S, Flt>()) {
    const qsmf::FixedState& s = f_.state();
    d.push_back(field("x1_raw", s.x1));  // scale S = Frac + Guard fraction bits
    d.push_back(field("v_raw", s.v));    // T*x2 at scale S
    d.push_back(field("saturated", s.saturated));
    d.push_back(field("scale", qsmf::FixedFilter<S>::coeffs_type::scale));
    d.push_back(field("x1", value()));
    d.push_back(field("x2", derivative()));
  } else if constexpr (is_auto<Flt>()) {  // AutoFilter: the live filter and its estimates
    d.push_back(field("x1", value()));
    d.push_back(field("x2", derivative()));
    d.push_back(field("switches", f_.switches()));
    d.push_back(field("noise_variance", double(f_.noise_variance())));
    d.push_back(field("live_error", double(f_.live_error())));
    d.push_back(field("rejected", f_.rejected()));
  } else if constexpr (requires { f_.kalman(); }) {  // VelocityStage: both filters' states
    d.push_back(field("x1", value()));
    d.push_back(field("x2", derivative()));  // the Kalman filter's velocity
    d.push_back(field("qsmf_x2", double(f_.qsmf_derivative())));
    d.push_back(field("kalman_x1", double(f_.kalman().value())));
    d.push_back(field("rejected", f_.rejected()));
  } else if constexpr (requires { f_.coasted(); }) {  // GatedStage: both filters' states
    d.push_back(field("x1", value()));
    d.push_back(field("x2", derivative()));  // the Kalman filter's velocity
    d.push_back(field("qsmf_x2", double(f_.qsmf_derivative())));
    d.push_back(field("kalman_x1", double(f_.kalman_value())));
    d.push_back(field("coasted", f_.coasted()));  // samples outside the gate
    d.push_back(field("rejected", f_.rejected()));
    d.push_back(field("saturated", f_.saturated()));
  } else {
    // The comparators keep their internals private: what they show.
    d.push_back(field("x1", value()));
    d.push_back(field("x2", derivative()));
    d.push_back(field("rejected", f_.rejected()));
    d.push_back(field("saturated", f_.saturated()));
    if constexpr (requires { f_.speed(); }) d.push_back(field("speed", double(f_.speed())));
    if constexpr (requires { f_.window(); }) d.push_back(field("window", f_.window()));
  }
  d.push_back(field("started", started_));
  return d;
}

template <class S, class Flt> std::vector<Field> Box<S, Flt>::coeffs() const {
  std::vector<Field> d;
  if constexpr (is_auto<Flt>()) {  // the live tuning and the candidates' F now
    static constexpr const char* names[] = {"candidate_F0", "candidate_F1", "candidate_F2",
                                            "candidate_F3", "candidate_F4", "candidate_F5",
                                            "candidate_F6", "candidate_F7"};
    static_assert(std::size(names) == auto_candidates);
    const auto p = f_.params();
    d.push_back(field("F", double(p.F)));
    d.push_back(field("alpha", double(p.alpha)));
    d.push_back(field("T", double(p.T)));
    for (size_t j = 0; j < auto_candidates; ++j) d.push_back(field(names[j], f_.candidate_F(j)));
  } else if constexpr (is_float_qsmf<S, Flt>()) {
    const qsmf::Coeffs<S>& k = f_.coeffs();
    d.push_back(field("F", double(k.F)));
    d.push_back(field("alpha", double(k.alpha)));
    d.push_back(field("T", double(k.T)));
    d.push_back(field("c", double(k.c)));
    d.push_back(field("half_c", double(k.half_c)));
    d.push_back(field("sqrt_2c", double(k.sqrt_2c)));
    d.push_back(field("tiny", double(k.tiny)));
    d.push_back(field("ac", double(k.ac)));
    d.push_back(field("inv_T", double(k.inv_T)));
  } else if constexpr (is_fixed_qsmf<S, Flt>()) {
    const auto& k = f_.coeffs();
    d.push_back(field("c", k.c));
    d.push_back(field("ac", k.ac));
    d.push_back(field("c2", k.c2));
    d.push_back(field("two_c", k.two_c));
    d.push_back(field("dmax", k.dmax));
    d.push_back(field("inv_T", k.inv_T));
    d.push_back(field("inv_T_shift", int(k.inv_T_shift)));
    d.push_back(field("T_raw", k.T_raw));
    d.push_back(field("T_shift", int(k.T_shift)));
    d.push_back(field("guard", k.guard));
    d.push_back(field("scale", k.scale));
  } else if constexpr (requires { f_.coeffs().b0; }) {
    const auto k = f_.coeffs();  // Butterworth: double, or Q3.29 integers for fixed point
    d.push_back(field("b0", k.b0));
    d.push_back(field("b1", k.b1));
    d.push_back(field("b2", k.b2));
    d.push_back(field("a1", k.a1));
    d.push_back(field("a2", k.a2));
  } else if constexpr (requires { f_.window(); }) {
    d.push_back(field("window", f_.window()));
  } else if constexpr (requires { f_.kalman(); }) {  // VelocityStage
    const qsmf::Coeffs<S>& k = f_.coeffs();
    d.push_back(field("F", double(k.F)));
    d.push_back(field("alpha", double(k.alpha)));
    d.push_back(field("T", double(k.T)));
    d.push_back(field("ratio", double(f_.kalman().ratio())));
    d.push_back(field("kalman_alpha", double(f_.kalman().gains().alpha)));
    d.push_back(field("kalman_beta", double(f_.kalman().gains().beta)));
  } else if constexpr (requires { f_.coasted(); }) {  // GatedStage
    const qsmf::Coeffs<S>& k = f_.coeffs();
    d.push_back(field("F", double(k.F)));
    d.push_back(field("alpha", double(k.alpha)));
    d.push_back(field("T", double(k.T)));
    d.push_back(field("gate", double(f_.gate())));
    d.push_back(field("kalman_alpha", double(f_.gains().alpha)));
    d.push_back(field("kalman_beta", double(f_.gains().beta)));
  } else if constexpr (requires { f_.gains(); }) {  // KalmanCV
    d.push_back(field("ratio", double(f_.ratio())));
    d.push_back(field("alpha", double(f_.gains().alpha)));
    d.push_back(field("beta", double(f_.gains().beta)));
    d.push_back(field("T", double(f_.period())));
  } else if constexpr (requires { f_.F(); }) {
    d.push_back(field("F", double(f_.F())));
    d.push_back(field("T", double(f_.T())));
  }
  return d;
}

}  // namespace qsmf::registry
