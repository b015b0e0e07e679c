#include "qsmf/sim/filters.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "qsmf/comparators.hpp"
#include "qsmf/qsmf.hpp"
#include "qsmf/sim/metrics.hpp"
#include "qsmf/sim/text.hpp"
#include "qsmf/tune/tune.hpp"

namespace qsmf::sim {

namespace {

template <class Fl, class R> class FloatAdapter final : public SimFilter {
 public:
  explicit FloatAdapter(const Fl& f) : f_(f) {}
  double step(double u) override { return double(f_.step(R(u))); }
  double derivative() const override { return double(f_.derivative()); }
  uint64_t rejected() const override { return f_.rejected(); }

 private:
  Fl f_;
};

// Fixed point takes every raw value as a sample, so a non-finite input never reaches it: the
// caller (like the node's decoder) holds the output and counts the sample instead.
template <class Fl> class FixedAdapter final : public SimFilter {
 public:
  explicit FixedAdapter(const Fl& f) : f_(f) {}
  double step(double u) override {
    if (!std::isfinite(u)) {
      ++rejected_;
      return f_.value().to_double();
    }
    return f_.step(q16_16::from_double(u)).to_double();
  }
  double derivative() const override { return f_.derivative().to_double(); }
  uint64_t rejected() const override { return rejected_ + f_.rejected(); }

 private:
  Fl f_;
  uint64_t rejected_ = 0;
};

// Feeds NaN (refused: the filter holds) in place of the held values.
class HoldAdapter final : public SimFilter {
 public:
  HoldAdapter(std::unique_ptr<SimFilter> f, std::vector<double> held)
      : f_(std::move(f)), held_(std::move(held)) {}
  double step(double u) override {
    for (double h : held_)
      if (u == h) return f_->step(std::nan(""));
    return f_->step(u);
  }
  double derivative() const override { return f_->derivative(); }
  uint64_t rejected() const override { return f_->rejected(); }

 private:
  std::unique_ptr<SimFilter> f_;
  std::vector<double> held_;
};

void check(Status s, const std::string& what) {
  if (s != Status::ok) throw std::invalid_argument(what + ": " + to_string(s));
}

std::string fq(double F, double alpha) { return "F=" + fmt(F, 4) + " alpha=" + fmt(alpha, 3); }

}  // namespace

Run run_filter(SimFilter& f, const std::vector<double>& u) {
  Run r;
  r.y.resize(u.size());
  r.dy.resize(u.size());
  for (size_t k = 0; k < u.size(); ++k) {
    r.y[k] = f.step(u[k]);
    r.dy[k] = f.derivative();
  }
  r.rejected = f.rejected();
  return r;
}

FilterSpec qsmf_double(double F, double alpha, double T) {
  const Params<double> p{F, alpha, T};
  check(validate(p), "qsmf");
  return {"qsmf", fq(F, alpha), [p] {
            return std::make_unique<FloatAdapter<Filter<double>, double>>(Filter<double>{p});
          }};
}
FilterSpec qsmf_float(double F, double alpha, double T) {
  const Params<float> p{float(F), float(alpha), float(T)};
  check(validate(p), "qsmf-f32");
  return {"qsmf-f32", fq(F, alpha),
          [p] { return std::make_unique<FloatAdapter<Filter<float>, float>>(Filter<float>{p}); }};
}
FilterSpec qsmf_q16(double F, double alpha, double T) {
  const Params<double> p{F, alpha, T};
  check(validate_fixed<q16_16>(p), "qsmf-q16");
  return {"qsmf-q16", fq(F, alpha),
          [p] { return std::make_unique<FixedAdapter<Filter<q16_16>>>(Filter<q16_16>{p}); }};
}
FilterSpec esds_be(double F, double T) {
  const Params<double> p = esds_be_params(F, T);
  check(validate(p), "ESDS-BE");
  return {"ESDS-BE", "F=" + fmt(F, 4), [p] {
            return std::make_unique<FloatAdapter<Filter<double>, double>>(Filter<double>{p});
          }};
}
FilterSpec esds_euler(double F, double T) {
  const Params<double> p{F, 1.0, T};
  check(validate(p), "ESDS-Euler");
  return {"ESDS-Euler", "F=" + fmt(F, 4), [p] {
            return std::make_unique<FloatAdapter<EsdsEuler<double>, double>>(EsdsEuler<double>{p});
          }};
}
FilterSpec butterworth(double fc, double T) {
  const ButterworthParams<double> p{fc, T};
  check(validate(p), "BWF");
  return {
      "BWF", "fc=" + fmt(fc, 4) + "Hz", [p] {
        return std::make_unique<FloatAdapter<Butterworth<double>, double>>(Butterworth<double>{p});
      }};
}
FilterSpec butterworth_float(double fc, double T) {
  const ButterworthParams<float> p{float(fc), float(T)};
  check(validate(p), "BWF-f32");
  return {"BWF-f32", "fc=" + fmt(fc, 4) + "Hz", [p] {
            return std::make_unique<FloatAdapter<Butterworth<float>, float>>(Butterworth<float>{p});
          }};
}
FilterSpec butterworth_q16(double fc, double T) {
  const ButterworthParams<double> p{fc, T};
  check(Butterworth<q16_16>::validate(p), "BWF-q16");
  return {"BWF-q16", "fc=" + fmt(fc, 4) + "Hz", [p] {
            return std::make_unique<FixedAdapter<Butterworth<q16_16>>>(Butterworth<q16_16>{p});
          }};
}
FilterSpec median(uint32_t N, double T) {
  const MedianParams p{N, T};
  check(Median<double, 63>::validate(p), "median");
  return {
      "median-" + std::to_string(N), "N=" + std::to_string(N), [p] {
        return std::make_unique<FloatAdapter<Median<double, 63>, double>>(Median<double, 63>{p});
      }};
}
FilterSpec one_euro(double mc, double beta, double dc, double T) {
  const OneEuroParams<double> p{mc, beta, dc, T};
  check(validate(p), "1euro");
  return {"1euro", "fmin=" + fmt(mc, 3) + "Hz beta=" + fmt(beta, 3), [p] {
            return std::make_unique<FloatAdapter<OneEuro<double>, double>>(OneEuro<double>{p});
          }};
}

FilterSpec qsmf_tuned(const std::vector<double>& u, double T,
                      const std::vector<double>& sentinels) {
  qsmf::tune::Options o;
  o.sentinels = sentinels;
  const qsmf::tune::Result r = qsmf::tune::tune(u, T, o);
  const Params<double> p{r.F, r.alpha, T};
  check(validate(p), "qsmf-tuned");
  const std::vector<double> held = r.hold_sentinels ? sentinels : std::vector<double>{};
  return {"qsmf-tuned", fq(r.F, r.alpha) + (r.hold_sentinels ? " held" : ""), [p, held] {
            std::unique_ptr<SimFilter> f =
                std::make_unique<FloatAdapter<Filter<double>, double>>(Filter<double>{p});
            if (held.empty()) return f;
            return std::unique_ptr<SimFilter>(std::make_unique<HoldAdapter>(std::move(f), held));
          }};
}

namespace {

double rms_to(const FilterSpec& s, const std::vector<double>& u, const std::vector<double>& ref,
              size_t from) {
  auto f = s.make();
  double acc = 0;
  size_t m = 0;
  for (size_t k = 0; k < u.size(); ++k) {
    const double y = f->step(u[k]);
    if (k >= from) {
      acc += (y - ref[k]) * (y - ref[k]);
      ++m;
    }
  }
  return m ? std::sqrt(acc / double(m)) : 0;
}

// Golden-section minimum of g on [a, b] in log space.
template <class G> double golden_log(G g, double a, double b, int iters) {
  const double r = 0.6180339887498949;
  double la = std::log(a), lb = std::log(b);
  double c = lb - r * (lb - la), d = la + r * (lb - la);
  double gc = g(std::exp(c)), gd = g(std::exp(d));
  for (int i = 0; i < iters; ++i) {
    if (gc < gd) {
      lb = d;
      d = c;
      gd = gc;
      c = lb - r * (lb - la);
      gc = g(std::exp(c));
    } else {
      la = c;
      c = d;
      gc = gd;
      d = la + r * (lb - la);
      gd = g(std::exp(d));
    }
  }
  return std::exp(0.5 * (la + lb));
}

}  // namespace

Bank make_bank(const TuneInput& in) {
  Bank b;
  const double T = in.T;
  const auto& u = *in.u;
  b.filters.push_back(qsmf_double(in.F, in.alpha, T));
  b.filters.push_back(qsmf_float(in.F, in.alpha, T));
  b.filters.push_back(qsmf_q16(in.F, in.alpha, T));
  b.filters.push_back(esds_be(in.F, T));
  b.filters.push_back(esds_euler(in.F, T));

  // The reference everything is matched to: qsmf's own output.
  std::vector<double> ref;
  {
    auto f = b.filters[0].make();
    ref = run_filter(*f, u).y;
  }
  const double fmax = 0.45 / T, fmin = 0.01;
  auto bwf_cost = [&](double fc) { return rms_to(butterworth(fc, T), u, ref, in.eval_from); };
  const int G = 60;
  std::vector<double> grid(G);
  int best = 0;
  double best_cost = 0;
  for (int i = 0; i < G; ++i) {
    grid[size_t(i)] = fmin * std::pow(fmax / fmin, double(i) / (G - 1));
    const double c = bwf_cost(grid[size_t(i)]);
    if (i == 0 || c < best_cost) {
      best = i;
      best_cost = c;
    }
  }
  const double lo = grid[size_t(best > 0 ? best - 1 : 0)],
               hi = grid[size_t(best < G - 1 ? best + 1 : G - 1)];
  b.bwf_cutoff = golden_log(bwf_cost, lo, hi, 30);
  b.filters.push_back(butterworth(b.bwf_cutoff, T));

  {
    const double target = roughness(ref, in.eval_from);
    auto rough = [&](double fc) {
      auto f = butterworth(fc, T).make();
      return roughness(run_filter(*f, u).y, in.eval_from);
    };
    double la = std::log(fmin), lb = std::log(fmax);
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (la + lb);
      if (rough(std::exp(mid)) < target)
        la = mid;
      else
        lb = mid;
    }
    b.bwf_smooth_cutoff = std::exp(0.5 * (la + lb));
    FilterSpec s = butterworth(b.bwf_smooth_cutoff, T);
    s.name = "BWF-s";
    b.filters.push_back(s);
  }

  const uint32_t L = in.longest_burst == 0 ? 1 : in.longest_burst;
  b.median_N = 2 * L + 1 > 63 ? 63 : 2 * L + 1;
  b.filters.push_back(median(b.median_N, T));

  double best_e = -1;
  for (int i = 0; i < 24; ++i) {
    const double mc = fmin * std::pow(fmax / fmin, double(i) / 23);
    for (int j = 0; j < 13; ++j) {
      const double beta = j == 0 ? 0.0 : 1e-4 * std::pow(10.0, double(j - 1) / 2.0);  // 1e-4 .. 1e2
      const double e = rms_to(one_euro(mc, beta, 1.0, T), u, ref, in.eval_from);
      if (best_e < 0 || e < best_e) {
        best_e = e;
        b.euro_min_cutoff = mc;
        b.euro_beta = beta;
      }
    }
  }
  b.filters.push_back(one_euro(b.euro_min_cutoff, b.euro_beta, 1.0, T));
  try {
    b.filters.push_back(qsmf_tuned(u, T, in.sentinels));
  } catch (const qsmf::tune::Error&
               e) {  // too short, all masked: the table says so by the row's absence
    std::fprintf(stderr, "qsmf-sim: no qsmf-tuned row: %s\n", e.what());
  }
  return b;
}

}  // namespace qsmf::sim
