#include "qsmf/tune/score.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "qsmf/comparators/kalman_cv.hpp"
#include "qsmf/detail/step_sensitivity.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/gated_stage.hpp"
#include "qsmf/registry/make_filter.hpp"
#include "qsmf/velocity_stage.hpp"

namespace qsmf::tune {
namespace {

using Coeffs = qsmf::Coeffs<double>;

// Whether the filter accepts u as a sample: the registry's start rule (the first accepted one),
// written out here because the scoring loop steps the core filter itself, lane by lane, with the
// step's derivatives (run_filter below uses the registry's own filter).
bool accepted(double u) { return std::isfinite(u) && std::fabs(u) <= qsmf::max_sample<double>; }

struct Sensitivity {
  double D;    // dx1(k)/du(k)
  double J11;  // dx1(k)/dx1(k-1)
  double J12;  // dx1(k)/dv(k-1) (clamped: also dv(k)/dv(k-1))
  bool linear;
};

// The step's derivatives (score.hpp) from the core's (qsmf/detail/step_sensitivity.hpp, which
// AutoFilter scores its candidates with), which gives D and carry = J11 + J12: a linear step
// has D = c / (c + |v'|) > 0, J11 = 1 - D = carry, J12 = 0; a clamped one D = 0, J11 = 1 and
// J12 = carry - 1 (0 or 1, exact).
[[gnu::always_inline]] inline Sensitivity sensitivity(const Coeffs& k, double v, double vn) {
  const qsmf::detail::StepSensitivity<double> s = qsmf::detail::step_sensitivity(k, v, vn);
  if (s.D > 0) return {s.D, s.carry, 0.0, true};
  return {0.0, 1.0, s.carry - 1.0, false};
}

}  // namespace

double filter_input(double u, SampleClass c, bool hold_sentinels) {
  return hold_sentinels && c == SampleClass::sentinel ? std::numeric_limits<double>::quiet_NaN()
                                                      : u;
}

namespace {

struct Lane {
  qsmf::Filter<double> f;
  bool hold = false;      // holds the sentinel samples
  bool started = false;   // has accepted its first sample (reset there)
  double Dprev = 0;       // D(k-1) = dx1(k-1)/du(k-1): 0 when sample k-1 was not differentiated
  double t1 = 0, tv = 0;  // x2's tangent (score.hpp): sum_i lambda^i d(x1, v)(k)/du(k-i)
  bool wild = false;      // the tangent grew beyond SampleView::tangent_limit
  // The velocity stage (Candidate::ratio > 0): the Kalman filter on x1 and its tangent.
  bool stage = false;
  qsmf::KalmanCV<double> k{qsmf::KalmanCVParams<double>::from_ratio(0, 1)};
  double kx = 0, kv = 0;
  // The gated stage (Candidate::gate > 0): its Kalman filter's state (x, v per sample), stepped
  // as GatedStage steps it, with the same gains (k's).
  double gate = 0, gx = 0, gv = 0;
  size_t coast = 0;  // readings refused by the gate in a row, up to this sample
};

// What the samples tell every lane alike: the flags of lane_step's template, and these.
struct SampleView {
  double u;       // the sample
  double level;   // the level (the truth's estimate) there
  double dref;    // the reference for x2 (kX2 only)
  double lambda;  // the reference's past ratio (kX2 only)
  double tangent_limit;
  double u_ahead;     // u(k+m) where kept (ScoreSetup::ahead), else NaN
  double mT;          // m T
  bool kept;          // a reading (its noise is the noise of the score's Stein terms)
  bool scored2;       // x2 is scored here (kX2 only)
  bool from = false;  // at or after the scored window's start (the gated stage's coasts count)
};

// One sample through one lane: the filter's step and the sums of its score. x is what the lane
// is fed; the flags say what the sample is (the same for every lane).
template <bool kScored, bool kKept, bool kDifferentiate, bool kX2>
[[gnu::always_inline]] inline void lane_step(Lane& l, CandidateSums& a, double x, bool steps,
                                             const SampleView& sv) {
  // A refused sample: the state holds, dx1(k)/dx1(k-1) = 1, dx1(k)/dv(k-1) = 0.
  Sensitivity se{0.0, 1.0, 0.0, false};
  double x1p, x2p = 0;
  bool reset = false, stepped = false;
  if (!l.started) {
    // qsmf-filter's start: the first sample it accepts sets x1 = u, x2 = 0 (D = 0).
    if (steps) {
      l.f.reset(x);
      l.started = true;
      reset = true;
    }
    x1p = l.f.value();
  } else {
    x1p = l.f.value();
    x2p = l.f.derivative();
    const double vp = l.f.state().v;
    l.f.step(x);
    stepped = steps;
    if ((kDifferentiate || kX2) && steps) se = sensitivity(l.f.coeffs(), vp, l.f.state().v);
  }
  if constexpr (kX2) {
    // The tangent through this step: b + lambda J t (score.hpp).
    const double lam = sv.lambda;
    const double b = sv.kept ? se.D : 0.0;
    if (reset) {
      l.t1 = sv.kept ? 1.0 : 0.0;
      l.tv = 0;
    } else if (stepped && se.linear) {
      const double t1 = l.t1;
      l.t1 = b + lam * (1 - se.D) * t1;
      l.tv = b - lam * se.D * t1;
    } else if (stepped) {
      l.t1 = lam * (l.t1 + se.J12 * l.tv);
      l.tv = lam * se.J12 * l.tv;
    } else {
      l.t1 *= lam;
      l.tv *= lam;
    }
    l.wild = l.wild || std::fabs(l.tv) > sv.tangent_limit || std::fabs(l.t1) > sv.tangent_limit;
    if (l.stage && l.gate > 0) {
      // The gated stage: the Kalman filter on the lane's input where |u - x1| <= gate, else it
      // coasts (GatedStage::step). Its tangent through an update x' = (1 - a)(x + v) + a u,
      // v' = v - b (x + v) + b u, where du(k)/du(k) = 1 for a reading (0 otherwise: its noise
      // is not the readings'); through a coast x' = x + v. The gate's decision is piecewise
      // constant in u: Stein's identity holds between its edges, which the score ignores.
      const qsmf::AlphaBeta<double> g = l.k.gains();
      const double bin = sv.kept ? 1.0 : 0.0;
      double dv = 0;  // dv(k)/du(k)
      if (reset) {
        l.gx = x;
        l.gv = 0;
        l.kx = bin;
        l.kv = 0;
      } else if (stepped) {
        const double p = l.gx + l.gv, s = l.kx + l.kv;
        if (std::fabs(x - l.f.value()) <= l.gate) {
          const double r = x - p;
          l.gx = p + g.alpha * r;
          l.gv += g.beta * r;
          l.kx = lam * (1 - g.alpha) * s + g.alpha * bin;
          l.kv = lam * (l.kv - g.beta * s) + g.beta * bin;
          dv = g.beta * bin;
          l.coast = 0;
        } else {
          l.gx = p;
          l.kx = lam * s;
          l.kv *= lam;
          if (sv.kept && sv.from)
            a.stage.longest_coast = std::max(a.stage.longest_coast, ++l.coast);
        }
      } else {
        l.kx *= lam;
        l.kv *= lam;
      }
      if (sv.scored2) {
        const double rs = l.gv * l.f.coeffs().inv_T - sv.dref;
        a.stage.fit2 += rs * rs;
        a.stage.tv += l.kv;
        a.stage.dk += dv;
      }
    } else if (l.stage) {
      // The Kalman filter steps on x1 where qsmf stepped (VelocityStage); its tangent through
      // x' = (1 - a)(x + v) + a x1, v' = v - b (x + v) + b x1 (v per sample).
      const qsmf::AlphaBeta<double> g = l.k.gains();
      if (reset) {
        l.k.reset(l.f.value());
        l.kx = l.t1;
        l.kv = 0;
      } else if (stepped) {
        l.k.update(l.f.value());
        const double s = l.kx + l.kv;
        l.kx = lam * (1 - g.alpha) * s + g.alpha * l.t1;
        l.kv = lam * (l.kv - g.beta * s) + g.beta * l.t1;
      } else {
        l.kx *= lam;
        l.kv *= lam;
      }
      if (sv.scored2) {
        const double rs = l.k.derivative() - sv.dref;
        a.stage.fit2 += rs * rs;
        a.stage.tv += l.kv;
        a.stage.dk += g.beta * b;
      }
    }
    if (sv.scored2) {
      const double r2 = l.f.derivative() - sv.dref;
      ++a.n2;
      a.fit2 += r2 * r2;
      a.tv += l.tv;
      a.dk += b;
      if (std::isfinite(sv.u_ahead)) {
        const double p = sv.u_ahead - l.f.value() - sv.mT * l.f.derivative();
        ++a.n_ahead;
        a.ahead += p * p;
      }
    }
  }
  if constexpr (!kDifferentiate) se = Sensitivity{0.0, 1.0, 0.0, false};
  const double E = l.Dprev * (se.J11 + se.J12);  // dx1(k)/du(k-1)
  if constexpr (kScored) {
    const double x1 = l.f.value();
    const double uj = sv.u;
    if constexpr (kKept) {
      const double pr = uj - (x1p + l.f.coeffs().T * x2p);
      ++a.kept;
      a.fit += (x1 - uj) * (x1 - uj);
      a.d += se.D;
      a.e += E;
      a.pred += pr * pr;
      a.dprev += l.Dprev;
    } else {
      ++a.masked;
      a.off += (x1 - sv.level) * (x1 - sv.level);
    }
  }
  // What this sample passes on to the next one's dx1/du(k-1): D of a stepped kept sample (a
  // masked sample's noise is not the kept samples' noise: it passes nothing on).
  l.Dprev = kDifferentiate && steps ? se.D : 0.0;
}

template <bool kScored, bool kKept, bool kDifferentiate, bool kX2>
void all_lanes(std::vector<Lane>& lanes, std::vector<CandidateSums>& acc, bool sentinel,
               const SampleView& sv) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool steps_raw = accepted(sv.u);
  for (size_t i = 0; i < lanes.size(); ++i) {
    Lane& l = lanes[i];
    const bool held = sentinel && l.hold;
    lane_step<kScored, kKept, kDifferentiate, kX2>(l, acc[i], held ? nan : sv.u, steps_raw && !held,
                                                   sv);
  }
}

// One sample through every lane, with the flags that sample sets.
template <bool kX2> void sample_step(std::vector<Lane>& lanes, std::vector<CandidateSums>& acc,
                                     const ScoreSetup& s, size_t j) {
  const bool kept = s.cls[j] == SampleClass::kept;
  SampleView sv{s.u[j], s.level[j], 0.0,  0.0, 0.0, std::numeric_limits<double>::quiet_NaN(),
                0.0,    kept,       false};
  if constexpr (kX2) {
    if (!s.cls2.empty()) sv.kept = s.cls2[j] == SampleClass::kept;
    sv.dref = s.dref[j];
    sv.lambda = s.stein ? s.lambda : 0.0;
    sv.tangent_limit = s.stein ? std::max(20.0, 2 / (1 - s.lambda)) : 0.0;
    sv.scored2 = j >= s.from && j < s.to2;
    sv.from = j >= s.from;
    const std::span<const SampleClass> c2 = s.cls2.empty() ? s.cls : s.cls2;
    if (s.ahead > 0 && j + s.ahead < s.u.size() && c2[j + s.ahead] == SampleClass::kept) {
      sv.u_ahead = s.u[j + s.ahead];
      sv.mT = double(s.ahead) * s.T;
    }
  }
  const bool scored = j >= s.from && j < s.to;  // x1 (x2 may run on to s.to2)
  const bool sentinel = s.cls[j] == SampleClass::sentinel;
  // A kept sample is differentiated for the score of this sample or of the next one.
  const bool differentiate = kept && j + 1 >= s.from;
  if (scored && kept)
    all_lanes<true, true, true, kX2>(lanes, acc, sentinel, sv);
  else if (scored)
    all_lanes<true, false, false, kX2>(lanes, acc, sentinel, sv);
  else if (differentiate)
    all_lanes<false, true, true, kX2>(lanes, acc, sentinel, sv);
  else
    all_lanes<false, false, false, kX2>(lanes, acc, sentinel, sv);
}

}  // namespace

void score_candidates(const ScoreSetup& s, std::span<const Candidate> cands,
                      std::span<CandidateSums> out) {
  const size_t n = std::min(s.to, s.u.size());
  // Samples outer, candidates inner: every candidate sees the same sample at the same time, so
  // what depends on the sample alone (is it kept, scored, differentiated) is decided once per
  // sample (the template flags), and the candidates' step chains, which do not depend on each
  // other, overlap in the processor.
  std::vector<Lane> lanes;
  std::vector<size_t> index;  // lanes[j] scores candidate index[j]
  for (size_t i = 0; i < cands.size(); ++i) {
    out[i] = CandidateSums{};
    const qsmf::Params<double> p{cands[i].F, cands[i].alpha, s.T};
    if (qsmf::check(p) != qsmf::Status::ok) continue;
    const bool stage = cands[i].ratio > 0;
    if (stage && qsmf::VelocityStage<double>::check({p, cands[i].ratio}) != qsmf::Status::ok)
      continue;
    if (cands[i].gate > 0 &&
        qsmf::GatedStage<double>::check({p, cands[i].ratio, cands[i].gate}) != qsmf::Status::ok)
      continue;
    Lane l{qsmf::Filter<double>{p}, cands[i].hold_sentinels, false, 0.0};
    if (stage) {
      l.stage = true;
      l.k = qsmf::KalmanCV<double>{qsmf::KalmanCVParams<double>::from_ratio(cands[i].ratio, s.T)};
      l.gate = cands[i].gate;
    }
    lanes.push_back(l);
    index.push_back(i);
  }
  std::vector<CandidateSums> acc(lanes.size());
  const bool x2 = !s.dref.empty();
  const size_t n_all = x2 ? std::max(n, std::min(s.to2, s.u.size())) : n;
  for (size_t j = 0; j < n_all; ++j) {
    if (x2)
      sample_step<true>(lanes, acc, s, j);
    else
      sample_step<false>(lanes, acc, s, j);
  }
  for (size_t i = 0; i < lanes.size(); ++i) {
    acc[i].valid = true;
    acc[i].x2_unstable = x2 && s.stein && lanes[i].wild;
    out[index[i]] = acc[i];
  }
}

double sure_score(const CandidateSums& s, const NoiseEstimate& noise, bool correlated) {
  const size_t n = s.kept + s.masked;
  if (!s.valid || n == 0) return std::numeric_limits<double>::infinity();
  const double g0 = noise.gamma0, g1 = correlated ? noise.gamma1 : 0.0;
  const double kept = s.fit - double(s.kept) * g0 + 2 * g0 * s.d + 2 * g1 * s.e;
  return (kept + s.off) / double(n);
}

double sure_score_d(const CandidateSums& s, const NoiseEstimate& noise, bool correlated, double T,
                    const DerivativeKernel& k) {
  if (!s.valid || s.n2 == 0 || s.x2_unstable) return std::numeric_limits<double>::infinity();
  const double g0 = noise.gamma0, g1 = correlated ? noise.gamma1 : 0.0, T2 = T * T;
  const double lam = k.lambda > 0 ? k.lambda : 1.0;
  const double q1 = k.q.empty() ? 0.0 : k.q[0];
  // 2 E[x2 nu]: the past's a (g0 S + g1 ((S - J) / lambda + lambda S)) and the future's q1 g1 J.
  const double stein = k.a * (g0 * s.tv + g1 * ((s.tv - s.dk) / lam + lam * s.tv)) + q1 * g1 * s.dk;
  const double var = (g0 * k.var0 + g1 * k.var1) / T2;
  return (s.fit2 + 2 * stein / T2) / double(s.n2) - var;
}

double sure_score_stage(const CandidateSums& s, const NoiseEstimate& noise, bool correlated,
                        double T, const DerivativeKernel& k) {
  CandidateSums v = s;
  v.fit2 = s.stage.fit2;
  v.tv = s.stage.tv;
  v.dk = s.stage.dk;
  return sure_score_d(v, noise, correlated, T, k);
}

double ahead_score(const CandidateSums& s) {
  if (!s.valid || s.n_ahead == 0) return std::numeric_limits<double>::infinity();
  return s.ahead / double(s.n_ahead);
}

double prediction_score(const CandidateSums& s, const NoiseEstimate& noise, bool correlated) {
  const size_t n = s.kept + s.masked;
  if (!s.valid || n == 0) return std::numeric_limits<double>::infinity();
  const double g1 = correlated ? noise.gamma1 : 0.0;
  const double kept = s.pred - double(s.kept) * noise.gamma0 + 4 * g1 * s.dprev;
  return (kept + s.off) / double(n);
}

std::vector<double> run_filter(std::span<const double> u, std::span<const SampleClass> cls,
                               double T, const Candidate& c, std::vector<double>* x2) {
  // The registry's filter (qsmf-filter's start and refusals), fed what the candidate feeds it.
  const registry::Spec spec{registry::Kind::qsmf, registry::NumberType::f64, {c.F, c.alpha, T}, {}};
  qsmf::Status st = qsmf::Status::ok;
  const std::unique_ptr<registry::AnyFilter> f = registry::make_filter(spec, &st);
  if (!f)
    throw Error(std::string("the filter refuses F = ") + std::to_string(c.F) +
                ", alpha = " + std::to_string(c.alpha) + ": " + qsmf::to_string(st));
  std::vector<double> x(u.size()), y(u.size()), dy(u.size());
  for (size_t j = 0; j < u.size(); ++j) x[j] = filter_input(u[j], cls[j], c.hold_sentinels);
  f->run(x.data(), nullptr, y.data(), dy.data(), x.size());
  if (x2) *x2 = std::move(dy);
  return y;
}

std::vector<double> run_stage(std::span<const double> u, std::span<const SampleClass> cls, double T,
                              const Candidate& c, std::vector<double>* x2) {
  const registry::Spec spec{
      registry::Kind::velocity_stage, registry::NumberType::f64, {c.F, c.alpha, c.ratio, T}, {}};
  qsmf::Status st = qsmf::Status::ok;
  const std::unique_ptr<registry::AnyFilter> f = registry::make_filter(spec, &st);
  if (!f)
    throw Error(std::string("the velocity stage refuses F = ") + std::to_string(c.F) +
                ", alpha = " + std::to_string(c.alpha) + ", ratio = " + std::to_string(c.ratio) +
                ": " + qsmf::to_string(st));
  std::vector<double> x(u.size()), y(u.size()), dy(u.size());
  for (size_t j = 0; j < u.size(); ++j) x[j] = filter_input(u[j], cls[j], c.hold_sentinels);
  f->run(x.data(), nullptr, y.data(), dy.data(), x.size());
  *x2 = std::move(dy);
  return y;
}

}  // namespace qsmf::tune
