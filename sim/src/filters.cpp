#include "qsmf/sim/filters.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "qsmf/registry/make_filter.hpp"
#include "qsmf/registry/params.hpp"
#include "qsmf/sim/metrics.hpp"
#include "qsmf/sim/text.hpp"
#include "qsmf/tune/kalman_ratio.hpp"
#include "qsmf/tune/mask.hpp"
#include "qsmf/tune/tune.hpp"

namespace qsmf::sim {

namespace {

// A registry filter (qsmf/registry) started as the paper starts it, at rest at zero (not at the
// first accepted sample as qsmf-filter does). A fixed-point filter refuses a non-finite sample
// and holds, as the node's decoder does; refused samples are counted either way.
class RegistryFilter final : public SimFilter {
 public:
  RegistryFilter(std::unique_ptr<registry::AnyFilter> f, registry::NumberType t)
      : f_(std::move(f)), f32_(t == registry::NumberType::f32) {
    f_->start_as_constructed();
  }
  double step(double u) override {
    if (f32_) {  // the float filter's samples are floats: u rounded once, as R(u) is
      const float uf = float(u);
      float y = 0, dy = 0;
      f_->run(&uf, nullptr, &y, &dy, 1);
      return double(y);
    }
    double y = 0, dy = 0;
    f_->run(&u, nullptr, &y, &dy, 1);
    return y;
  }
  double derivative() const override { return f_->derivative(); }
  uint64_t rejected() const override { return f_->counts().rejected; }
  double live_F() const override {
    const std::optional<registry::Tuning> k = f_->tuning();
    return k ? k->F : 0.0;
  }

 private:
  std::unique_ptr<registry::AnyFilter> f_;
  bool f32_;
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
  double live_F() const override { return f_->live_F(); }

 private:
  std::unique_ptr<SimFilter> f_;
  std::vector<double> held_;
};

// The registry's filter, checked by the core: std::invalid_argument "<row>: <reason>" if not.
std::function<std::unique_ptr<SimFilter>()> maker(registry::Kind k, registry::NumberType t,
                                                  std::vector<double> values,
                                                  const std::string& row) {
  const registry::Spec spec{k, t, std::move(values), {}};
  if (const Status s = registry::check(spec); s != Status::ok)
    throw std::invalid_argument(row + ": " + to_string(s));
  return [spec]() -> std::unique_ptr<SimFilter> {
    return std::make_unique<RegistryFilter>(registry::make_filter(spec), spec.type);
  };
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
    if (const double F = f.live_F(); F > 0) {
      if (r.F.empty()) r.F.resize(u.size());
      r.F[k] = F;
    }
  }
  r.rejected = f.rejected();
  return r;
}

using registry::Kind;
using registry::NumberType;

FilterSpec qsmf_double(double F, double alpha, double T) {
  return {"qsmf", fq(F, alpha), maker(Kind::qsmf, NumberType::f64, {F, alpha, T}, "qsmf")};
}
FilterSpec qsmf_float(double F, double alpha, double T) {
  return {"qsmf-f32", fq(F, alpha), maker(Kind::qsmf, NumberType::f32, {F, alpha, T}, "qsmf-f32")};
}
FilterSpec qsmf_q16(double F, double alpha, double T) {
  return {"qsmf-q16", fq(F, alpha),
          maker(Kind::qsmf, NumberType::q16_16, {F, alpha, T}, "qsmf-q16")};
}
FilterSpec esds_be(double F, double T) {
  return {"ESDS-BE", "F=" + fmt(F, 4), maker(Kind::esds_be, NumberType::f64, {F, T}, "ESDS-BE")};
}
FilterSpec esds_euler(double F, double T) {
  return {"ESDS-Euler", "F=" + fmt(F, 4),
          maker(Kind::esds_euler, NumberType::f64, {F, T}, "ESDS-Euler")};
}
FilterSpec butterworth(double fc, double T) {
  return {"BWF", "fc=" + fmt(fc, 4) + "Hz",
          maker(Kind::butterworth, NumberType::f64, {fc, T}, "BWF")};
}
FilterSpec butterworth_float(double fc, double T) {
  return {"BWF-f32", "fc=" + fmt(fc, 4) + "Hz",
          maker(Kind::butterworth, NumberType::f32, {fc, T}, "BWF-f32")};
}
FilterSpec butterworth_q16(double fc, double T) {
  return {"BWF-q16", "fc=" + fmt(fc, 4) + "Hz",
          maker(Kind::butterworth, NumberType::q16_16, {fc, T}, "BWF-q16")};
}
FilterSpec median(uint32_t N, double T) {
  return {"median-" + std::to_string(N), "N=" + std::to_string(N),
          maker(Kind::median, NumberType::f64, {double(N), T}, "median")};
}
FilterSpec one_euro(double mc, double beta, double dc, double T) {
  return {"1euro", "fmin=" + fmt(mc, 3) + "Hz beta=" + fmt(beta, 3),
          maker(Kind::one_euro, NumberType::f64, {T, mc, beta, dc}, "1euro")};
}

FilterSpec kalman(double ratio, double T) {
  return {"kalman", "ratio=" + fmt(ratio, 3),
          maker(Kind::kalman, NumberType::f64, {ratio, T}, "kalman")};
}
FilterSpec velocity_stage(double F, double alpha, double T, double ratio) {
  return {"qsmf+kalman", fq(F, alpha) + " ratio=" + fmt(ratio, 3),
          maker(Kind::velocity_stage, NumberType::f64, {F, alpha, ratio, T}, "qsmf+kalman")};
}

FilterSpec auto_row(const std::vector<double>& u, double T) {
  const qsmf::tune::FRange range = qsmf::tune::searched_F_range(u, T);
  namespace ap = registry::auto_param;
  std::vector<double> v;  // the registry's defaults but for T and the range
  for (const registry::ParamInfo& p : registry::params(Kind::auto_)) v.push_back(p.default_value);
  v[ap::T] = T;
  v[ap::F_min] = range.F_min;
  v[ap::F_max] = range.F_max;
  return {"qsmf-auto",
          "F in [" + fmt(range.F_min, 3) + ", " + fmt(range.F_max, 3) +
              "] alpha=" + fmt(v[ap::alpha], 3),
          maker(Kind::auto_, NumberType::f64, v, "qsmf-auto")};
}

namespace {

// The spec with the "no reading" values fed as NaN (refused: the filter holds).
FilterSpec holding(FilterSpec s, const std::vector<double>& held) {
  if (held.empty()) return s;
  auto make = s.make;
  s.tuning += " held";
  s.make = [make, held] {
    return std::unique_ptr<SimFilter>(std::make_unique<HoldAdapter>(make(), held));
  };
  return s;
}

}  // namespace

std::vector<FilterSpec> kalman_tuned(const std::vector<double>& u, double T,
                                     const std::vector<double>& sentinels) {
  qsmf::tune::Options o;  // the stage runs on x1: qsmf tuned for the value
  o.sentinels = sentinels;
  const qsmf::tune::Result r = qsmf::tune::tune(u, T, o);
  const double ratio = qsmf::tune::kalman_ratio(u, T, qsmf::tune::make_mask(u, o)).ratio;
  return {holding(kalman(ratio, T), sentinels),
          holding(velocity_stage(r.F, r.alpha, T, ratio),
                  r.hold_sentinels ? sentinels : std::vector<double>{})};
}

QsmfChoice tuned_choice(const std::vector<double>& u, double T,
                        const std::vector<double>& sentinels, bool for_derivative) {
  qsmf::tune::Options o;
  o.sentinels = sentinels;
  o.objective = for_derivative ? qsmf::tune::Objective::derivative : qsmf::tune::Objective::value;
  const qsmf::tune::Result r = qsmf::tune::tune(u, T, o);
  return {r.F, r.alpha, r.hold_sentinels ? sentinels : std::vector<double>{}};
}

namespace {

// A qsmf row in number type t: the registry's filter, its held values fed as NaN.
FilterSpec qsmf_in(const std::string& name, NumberType t, const QsmfChoice& q, double T) {
  const auto make = maker(Kind::qsmf, t, {q.F, q.alpha, T}, name);
  const std::vector<double> held = q.held;
  return {name, fq(q.F, q.alpha) + (held.empty() ? "" : " held"), [make, held] {
            std::unique_ptr<SimFilter> f = make();
            if (held.empty()) return f;
            return std::unique_ptr<SimFilter>(std::make_unique<HoldAdapter>(std::move(f), held));
          }};
}

}  // namespace

FilterSpec qsmf_row(const std::string& name, const QsmfChoice& q, double T) {
  return qsmf_in(name, NumberType::f64, q, T);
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
  b.filters.push_back(qsmf_in("qsmf", NumberType::f64, in.qsmf, T));
  b.filters.push_back(qsmf_in("qsmf-f32", NumberType::f32, in.qsmf, T));
  b.filters.push_back(qsmf_in("qsmf-q16", NumberType::q16_16, in.qsmf, T));
  // The comparators' qsmf: the headline, or its own row.
  const bool own_reference = !in.reference_name.empty();
  const QsmfChoice& q = own_reference ? in.reference : in.qsmf;
  if (own_reference) b.filters.push_back(qsmf_in(in.reference_name, NumberType::f64, q, T));
  const size_t reference_row = own_reference ? b.filters.size() - 1 : 0;
  b.filters.push_back(esds_be(q.F, T));
  b.filters.push_back(esds_euler(q.F, T));

  // The reference everything is matched to: that qsmf's output.
  std::vector<double> ref;
  {
    auto f = b.filters[reference_row].make();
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
  if (in.tuned_row) {
    try {
      b.filters.push_back(qsmf_row("qsmf-tuned", tuned_choice(u, T, in.sentinels), T));
    } catch (const qsmf::tune::Error&
                 e) {  // too short, all masked: the table says so by the row's absence
      std::fprintf(stderr, "qsmf-sim: no qsmf-tuned row: %s\n", e.what());
    }
  }
  try {
    b.filters.push_back(qsmf_row("qsmf-tuned-d", tuned_choice(u, T, in.sentinels, true), T));
  } catch (const qsmf::tune::Error& e) {
    std::fprintf(stderr, "qsmf-sim: no qsmf-tuned-d row: %s\n", e.what());
  }
  try {
    b.filters.push_back(auto_row(u, T));
  } catch (const qsmf::tune::Error& e) {
    std::fprintf(stderr, "qsmf-sim: no qsmf-auto row: %s\n", e.what());
  }
  try {
    for (FilterSpec& s : kalman_tuned(u, T, in.sentinels)) b.filters.push_back(std::move(s));
  } catch (const qsmf::tune::Error& e) {
    std::fprintf(stderr, "qsmf-sim: no kalman and qsmf+kalman rows: %s\n", e.what());
  }
  return b;
}

}  // namespace qsmf::sim
