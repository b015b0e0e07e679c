#include "qsmf/tune/score.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "qsmf/filter.hpp"
#include "qsmf/gsat.hpp"

namespace qsmf::tune {
namespace {

using Coeffs = qsmf::Coeffs<double>;

// Whether the filter accepts u as a sample (qsmf-filter's start rule: the first accepted one).
bool accepted(double u) { return std::isfinite(u) && std::fabs(u) <= qsmf::max_sample<double>; }

struct Sensitivity {
  double D;      // dx1(k)/du(k)
  double carry;  // dx1(k)/dx1(k-1) + dx1(k)/dv(k-1)
};

// The step's derivatives at the pre-step state (x1p, x2p) and input u; see score.hpp.
Sensitivity sensitivity(const Coeffs& k, double x1p, double x2p, double u) {
  const double v = x2p * k.T;
  const double d = x1p - u;
  const double ad = std::fabs(d);
  const double root = k.sqrt_2c * std::sqrt(k.half_c + ad);
  const double m = ad <= k.tiny ? -ad : k.c - root;
  const double vstar = d > 0 ? m : -m;
  const bool forward = v >= 0;
  const double lo = forward ? -k.c : qsmf::gsat(-k.ac, v, -k.c);
  const double hi = forward ? qsmf::gsat(k.c, v, k.ac) : k.c;
  const double z = v - vstar;
  if (z < lo) {
    const bool passes_v = !forward && v > -k.ac && v < -k.c;
    return {0.0, passes_v ? 1.0 : 2.0};
  }
  if (z > hi) {
    const bool passes_v = forward && v > k.c && v < k.ac;
    return {0.0, passes_v ? 1.0 : 2.0};
  }
  const double D = ad <= k.tiny ? 1.0 : k.c / root;
  return {D, 1.0 - D};
}

}  // namespace

double filter_input(double u, SampleClass c, bool hold_sentinels) {
  return hold_sentinels && c == SampleClass::sentinel ? std::numeric_limits<double>::quiet_NaN()
                                                      : u;
}

void score_candidates(const ScoreSetup& s, std::span<const Candidate> cands,
                      std::span<CandidateSums> out) {
  const size_t n = std::min(s.to, s.u.size());
  // Samples outer, candidates inner: every candidate sees the same sample at the same time, so
  // the per-sample decisions (is it kept, scored, fed) are made once, and the candidates' step
  // chains, which do not depend on each other, overlap in the processor.
  struct Lane {
    qsmf::Filter<double> f;
    double Dprev = 0;  // dx1(k-1)/du(k-1): 0 when sample k-1 did not step the filter
  };
  std::vector<Lane> lanes;
  std::vector<size_t> index;  // lanes[j] scores candidate index[j]
  for (size_t i = 0; i < cands.size(); ++i) {
    out[i] = CandidateSums{};
    const qsmf::Params<double> p{cands[i].F, cands[i].alpha, s.T};
    if (qsmf::validate(p) != qsmf::Status::ok) continue;
    out[i].valid = true;
    lanes.push_back({qsmf::Filter<double>{p}, 0.0});
    index.push_back(i);
  }
  std::vector<CandidateSums> acc(lanes.size());
  bool started = false;
  for (size_t j = 0; j < n; ++j) {
    const double x = filter_input(s.u[j], s.cls[j], s.hold_sentinels);
    const bool scored = j >= s.from;
    const bool kept = s.cls[j] == SampleClass::kept;
    const double uj = s.u[j], lv = s.level[j];
    if (!started) {
      // The start rule is the same for every candidate: the first sample the filter accepts.
      if (accepted(x)) {
        for (Lane& l : lanes) l.f.reset(x);
        started = true;
      }
      if (scored)  // the output is x1 (0 before the start, u0 at it), D = 0
        for (size_t i = 0; i < lanes.size(); ++i) {
          const double x1 = lanes[i].f.value();
          if (kept) {
            ++acc[i].kept;
            acc[i].fit += (x1 - uj) * (x1 - uj);
            acc[i].pred += (x1 - uj) * (x1 - uj);
          } else {
            ++acc[i].masked;
            acc[i].off += (x1 - lv) * (x1 - lv);
          }
        }
      continue;
    }
    const bool steps = accepted(x);
    if (!steps) {  // refused: every state holds (the filter counts it)
      for (size_t i = 0; i < lanes.size(); ++i) {
        Lane& l = lanes[i];
        l.f.step(x);
        if (scored) {
          const double x1 = l.f.value();
          if (kept) {  // not reached: a kept sample is always accepted; kept for completeness
            ++acc[i].kept;
            acc[i].fit += (x1 - uj) * (x1 - uj);
            acc[i].e += l.Dprev;
            acc[i].pred += (x1 - uj) * (x1 - uj);
            acc[i].dprev += l.Dprev;
          } else {
            ++acc[i].masked;
            acc[i].off += (x1 - lv) * (x1 - lv);
          }
        }
        l.Dprev = 0;
      }
      continue;
    }
    if (kept && j + 1 >= s.from) {  // differentiated: this sample or the next one is scored
      for (size_t i = 0; i < lanes.size(); ++i) {
        Lane& l = lanes[i];
        const double x1p = l.f.value(), x2p = l.f.derivative();
        const Sensitivity sv = sensitivity(l.f.coeffs(), x1p, x2p, x);
        l.f.step(x);
        if (scored) {
          const double x1 = l.f.value();
          const double pr = uj - (x1p + l.f.coeffs().T * x2p);
          CandidateSums& a = acc[i];
          ++a.kept;
          a.fit += (x1 - uj) * (x1 - uj);
          a.d += sv.D;
          a.e += l.Dprev * sv.carry;
          a.pred += pr * pr;
          a.dprev += l.Dprev;
        }
        l.Dprev = sv.D;
      }
    } else {  // a masked sample that steps is not differentiated: it passes nothing on
      for (size_t i = 0; i < lanes.size(); ++i) {
        Lane& l = lanes[i];
        l.f.step(x);
        if (scored) {
          const double x1 = l.f.value();
          if (kept) {
            ++acc[i].kept;
            acc[i].fit += (x1 - uj) * (x1 - uj);
            acc[i].pred += (x1 - uj) * (x1 - uj);
          } else {
            ++acc[i].masked;
            acc[i].off += (x1 - lv) * (x1 - lv);
          }
        }
        l.Dprev = 0;
      }
    }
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
                               double T, const Candidate& c, bool hold_sentinels) {
  const qsmf::Params<double> p{c.F, c.alpha, T};
  if (const qsmf::Status st = qsmf::validate(p); st != qsmf::Status::ok)
    throw Error(std::string("the filter refuses F = ") + std::to_string(c.F) +
                ", alpha = " + std::to_string(c.alpha) + ": " + qsmf::to_string(st));
  qsmf::Filter<double> f{p};
  std::vector<double> y(u.size());
  bool started = false;
  for (size_t j = 0; j < u.size(); ++j) {
    const double x = filter_input(u[j], cls[j], hold_sentinels);
    if (!started) {
      if (accepted(x)) {
        f.reset(x);
        started = true;
      }
    } else {
      f.step(x);
    }
    y[j] = f.value();
  }
  return y;
}

}  // namespace qsmf::tune
