#pragma once
// Box<S, Flt>: one concrete core filter Flt over samples of type S (double, float or a qsmf::Q)
// behind AnyFilter. Its conventions are qsmf-filter's (tools/qsmf-filter/filter_runner.cpp), so
// that the module and the command line give the same bits:
//   - without a start state the filter starts at the first sample it accepts, with zero
//     derivative (reset(u0) and that sample's step, tried on a copy of the filter as
//     constructed, so that a refused first sample leaves nothing behind);
//   - a sample the filter refuses (NaN, Inf, beyond its range, a bad dt) holds the output and is
//     counted; for fixed point a non-finite value is refused before conversion, and a value
//     outside the format's range is saturated to it (Q::from_double) and counted as clamped.
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>

#include "any_filter.hpp"
#include "qsmf/comparators.hpp"
#include "qsmf/qsmf.hpp"

namespace qsmf::python {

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

  void reset(double x1, double x2) override {
    f_.reset(from_double(x1), from_double(x2));
    started_ = true;
  }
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

  pybind11::dict state() const override;
  pybind11::dict coeffs() const override;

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
    const uint32_t before = trial.rejected();
    if constexpr (has_dt) {
      if (dt != nullptr)
        trial.step(s, *dt);
      else
        trial.step(s);
    } else {
      trial.step(s);
    }
    if (trial.rejected() == before) {
      f_ = trial;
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

template <class S, class Flt> pybind11::dict Box<S, Flt>::state() const {
  namespace py = pybind11;
  py::dict d;
  if constexpr (is_float_qsmf<S, Flt>()) {
    const qsmf::State<S>& s = f_.state();
    d["x1"] = double(s.x1);
    d["v"] = double(s.v);    // T*x2, what the core keeps
    d["x2"] = derivative();  // v / T, as the core's derivative() gives it
    d["rejected"] = s.rejected;
  } else if constexpr (is_fixed_qsmf<S, Flt>()) {
    const qsmf::FixedState& s = f_.state();
    d["x1_raw"] = s.x1;  // scale S = Frac + Guard fraction bits
    d["v_raw"] = s.v;    // T*x2 at scale S
    d["saturated"] = s.saturated;
    d["scale"] = qsmf::FixedFilter<S>::coeffs_type::scale;
    d["x1"] = value();
    d["x2"] = derivative();
  } else {
    // The comparators keep their internals private: what they show.
    d["x1"] = value();
    d["x2"] = derivative();
    d["rejected"] = f_.rejected();
    d["saturated"] = f_.saturated();
    if constexpr (requires { f_.speed(); }) d["speed"] = double(f_.speed());
    if constexpr (requires { f_.window(); }) d["window"] = f_.window();
  }
  d["started"] = started_;
  return d;
}

template <class S, class Flt> pybind11::dict Box<S, Flt>::coeffs() const {
  namespace py = pybind11;
  py::dict d;
  if constexpr (is_float_qsmf<S, Flt>()) {
    const qsmf::Coeffs<S>& k = f_.coeffs();
    d["F"] = double(k.F);
    d["alpha"] = double(k.alpha);
    d["T"] = double(k.T);
    d["c"] = double(k.c);
    d["half_c"] = double(k.half_c);
    d["sqrt_2c"] = double(k.sqrt_2c);
    d["tiny"] = double(k.tiny);
    d["ac"] = double(k.ac);
    d["inv_T"] = double(k.inv_T);
  } else if constexpr (is_fixed_qsmf<S, Flt>()) {
    const auto& k = f_.coeffs();
    d["c"] = k.c;
    d["ac"] = k.ac;
    d["c2"] = k.c2;
    d["two_c"] = k.two_c;
    d["dmax"] = k.dmax;
    d["inv_T"] = k.inv_T;
    d["inv_T_shift"] = int(k.inv_T_shift);
    d["T_raw"] = k.T_raw;
    d["T_shift"] = int(k.T_shift);
    d["guard"] = k.guard;
    d["scale"] = k.scale;
  } else if constexpr (requires { f_.coeffs().b0; }) {
    const auto k = f_.coeffs();  // Butterworth: double, or Q3.29 integers for fixed point
    d["b0"] = k.b0;
    d["b1"] = k.b1;
    d["b2"] = k.b2;
    d["a1"] = k.a1;
    d["a2"] = k.a2;
  } else if constexpr (requires { f_.window(); }) {
    d["window"] = f_.window();
  } else if constexpr (requires { f_.F(); }) {
    d["F"] = double(f_.F());
    d["T"] = double(f_.T());
  }
  return d;
}

}  // namespace qsmf::python
