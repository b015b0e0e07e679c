#include "qsmf/tune/score.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "qsmf/filter.hpp"
#include "qsmf/gsat.hpp"
#include "qsmf/registry/make_filter.hpp"

namespace qsmf::tune {
namespace {

using Coeffs = qsmf::Coeffs<double>;

// Whether the filter accepts u as a sample: the registry's start rule (the first accepted one),
// written out here because the scoring loop steps the core filter itself, lane by lane, with the
// step's derivatives (run_filter below uses the registry's own filter).
bool accepted(double u) { return std::isfinite(u) && std::fabs(u) <= qsmf::max_sample<double>; }

struct Sensitivity {
  double D;      // dx1(k)/du(k)
  double carry;  // dx1(k)/dx1(k-1) + dx1(k)/dv(k-1)
};

// The step's derivatives (score.hpp), from the filter's state v = T*x2 before the step (v) and
// after it (vn), as the filter computed them. Which branch of (21b) the step took is read off
// its result without repeating its square root: a clamped step sets v' = v - b for the bound b,
// so vn == v - b with the bits the filter produced (the same expressions on the same
// coefficients give the same bits; the state's v, not x2 * T, which can differ in the last bit);
// any other step is linear, with v' = v* and so sqrt(c^2 + 2c|d|) = c + |v*|, D = c / (c + |v'|).
[[gnu::always_inline]] inline Sensitivity sensitivity(const Coeffs& k, double v, double vn) {
  const bool forward = v >= 0;
  const double lo = forward ? -k.c : qsmf::gsat(-k.ac, v, -k.c);
  const double hi = forward ? qsmf::gsat(k.c, v, k.ac) : k.c;
  if (vn == v - lo) {
    const bool passes_v = !forward && v > -k.ac && v < -k.c;
    return {0.0, passes_v ? 1.0 : 2.0};
  }
  if (vn == v - hi) {
    const bool passes_v = forward && v > k.c && v < k.ac;
    return {0.0, passes_v ? 1.0 : 2.0};
  }
  const double D = k.c / (k.c + std::fabs(vn));
  return {D, 1.0 - D};
}

}  // namespace

double filter_input(double u, SampleClass c, bool hold_sentinels) {
  return hold_sentinels && c == SampleClass::sentinel ? std::numeric_limits<double>::quiet_NaN()
                                                      : u;
}

namespace {

struct Lane {
  qsmf::Filter<double> f;
  bool hold = false;     // holds the sentinel samples
  bool started = false;  // has accepted its first sample (reset there)
  double Dprev = 0;      // dx1(k-1)/du(k-1): 0 when sample k-1 was not differentiated
};

// One sample through one lane: the filter's step and the sums of its score. x is what the lane
// is fed; the flags say what the sample is (the same for every lane).
template <bool kScored, bool kKept, bool kDifferentiate>
[[gnu::always_inline]] inline void lane_step(Lane& l, CandidateSums& a, double x, bool steps,
                                             double uj, double lv) {
  double D = 0, carry = 1;  // a refused sample: the state holds, dx1(k)/dx1(k-1) = 1
  double x1p, x2p = 0;
  if (!l.started) {
    // qsmf-filter's start: the first sample it accepts sets x1 = u, x2 = 0 (D = 0).
    if (steps) {
      l.f.reset(x);
      l.started = true;
    }
    x1p = l.f.value();
  } else {
    x1p = l.f.value();
    x2p = l.f.derivative();
    const double vp = l.f.state().v;
    l.f.step(x);
    if (kDifferentiate && steps) {
      const Sensitivity sv = sensitivity(l.f.coeffs(), vp, l.f.state().v);
      D = sv.D;
      carry = sv.carry;
    }
  }
  if constexpr (kScored) {
    const double x1 = l.f.value();
    if constexpr (kKept) {
      const double pr = uj - (x1p + l.f.coeffs().T * x2p);
      ++a.kept;
      a.fit += (x1 - uj) * (x1 - uj);
      a.d += D;
      a.e += l.Dprev * carry;
      a.pred += pr * pr;
      a.dprev += l.Dprev;
    } else {
      ++a.masked;
      a.off += (x1 - lv) * (x1 - lv);
    }
  }
  // What this sample passes on to the next one's dx1/du(k-1): D of a stepped kept sample (a
  // masked sample's noise is not the kept samples' noise: it passes nothing on).
  l.Dprev = kDifferentiate && steps ? D : 0.0;
}

template <bool kScored, bool kKept, bool kDifferentiate>
void all_lanes(std::vector<Lane>& lanes, std::vector<CandidateSums>& acc, bool sentinel, double uj,
               double lv) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool steps_raw = accepted(uj);
  for (size_t i = 0; i < lanes.size(); ++i) {
    Lane& l = lanes[i];
    const bool held = sentinel && l.hold;
    lane_step<kScored, kKept, kDifferentiate>(l, acc[i], held ? nan : uj, steps_raw && !held, uj,
                                              lv);
  }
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
    lanes.push_back({qsmf::Filter<double>{p}, cands[i].hold_sentinels, false, 0.0});
    index.push_back(i);
  }
  std::vector<CandidateSums> acc(lanes.size());
  for (size_t j = 0; j < n; ++j) {
    const double uj = s.u[j], lv = s.level[j];
    const bool scored = j >= s.from;
    const bool kept = s.cls[j] == SampleClass::kept;
    const bool sentinel = s.cls[j] == SampleClass::sentinel;
    // A kept sample is differentiated (for the score of this sample or of the next one).
    const bool differentiate = kept && j + 1 >= s.from;
    if (scored && kept)
      all_lanes<true, true, true>(lanes, acc, sentinel, uj, lv);
    else if (scored)
      all_lanes<true, false, false>(lanes, acc, sentinel, uj, lv);
    else if (differentiate)
      all_lanes<false, true, true>(lanes, acc, sentinel, uj, lv);
    else
      all_lanes<false, false, false>(lanes, acc, sentinel, uj, lv);
  }
  for (size_t i = 0; i < lanes.size(); ++i) {
    acc[i].valid = true;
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

double prediction_score(const CandidateSums& s, const NoiseEstimate& noise, bool correlated) {
  const size_t n = s.kept + s.masked;
  if (!s.valid || n == 0) return std::numeric_limits<double>::infinity();
  const double g1 = correlated ? noise.gamma1 : 0.0;
  const double kept = s.pred - double(s.kept) * noise.gamma0 + 4 * g1 * s.dprev;
  return (kept + s.off) / double(n);
}

std::vector<double> run_filter(std::span<const double> u, std::span<const SampleClass> cls,
                               double T, const Candidate& c) {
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
  return y;
}

}  // namespace qsmf::tune
