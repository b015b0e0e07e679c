#pragma once
// Scoring candidate (F, alpha) pairs on one recording: every candidate runs through
// qsmf::Filter<double> exactly as qsmf-filter runs it, and sums what the scores need. This is
// the tuner's one hot loop: everything else it does is linear in the samples.
//
// The step's derivatives (for Stein's unbiased risk estimate, tune.hpp step 3), from (21)
// multiplied by T (core/include/qsmf/filter.hpp): with v = T x2(k-1), d = x1(k-1) - u(k),
// v* = sgn(d) (c - sqrt(c^2 + 2c|d|)), z = v - v* and the bounds lo, hi of (21b),
//   linear (lo <= z <= hi):  x1(k) = x1(k-1) + v*, so
//       D(k) = dx1(k)/du(k) = c / sqrt(c^2 + 2c|d|)            (1 where |d| <= 8 eps c)
//       dx1(k)/dx1(k-1) = 1 - D(k),  dx1(k)/dv = 0
//   clamped at a bound b (z < lo or z > hi):  x1(k) = x1(k-1) + v - b, so D(k) = 0,
//       dx1(k)/dx1(k-1) = 1,  dx1(k)/dv = 1 - db/dv, where db/dv = 1 when b is the inner gsat
//       passing v through (forward: c < v < alpha c; backward: -alpha c < v < -c), else 0.
// Since x1(k-1) and v(k-1) depend on u(k-1) only through D(k-1) (both by D(k-1): linear steps
// set x1 += v*, v = v*), dx1(k)/du(k-1) = D(k-1) (dx1(k)/dx1(k-1) + dx1(k)/dv). The branch the
// step took is read off the filter's own result (score.cpp), so the trajectory and the branch
// are the filter's; tests/sim/tune checks the derivatives against finite differences.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "qsmf/tune/mask.hpp"
#include "qsmf/tune/noise.hpp"

namespace qsmf::tune {

struct Candidate {
  double F = 0, alpha = 0;
  bool hold_sentinels = false;  // sentinel samples are refused (held) instead of filtered
};

struct ScoreSetup {
  std::span<const double> u;
  double T = 0;
  std::span<const SampleClass> cls;
  std::span<const double> level;
  size_t from = 0, to = 0;  // the scored window [from, to)
};

struct CandidateSums {
  bool valid = false;  // the parameters pass qsmf::validate
  size_t kept = 0;     // kept samples scored
  size_t masked = 0;   // other samples scored (against the level)
  double fit = 0;      // sum over kept of (x1(k) - u(k))^2
  double d = 0;        // sum over kept of dx1(k)/du(k)
  double e = 0;        // sum over kept of dx1(k)/du(k-1)
  double pred = 0;     // sum over kept of (u(k) - x1(k-1) - T x2(k-1))^2
  double dprev = 0;    // sum over kept of dx1(k-1)/du(k-1)
  double off = 0;      // sum over masked of (x1(k) - level(k))^2
};

// Scores each candidate. Candidates whose parameters the core refuses get valid = false.
void score_candidates(const ScoreSetup& s, std::span<const Candidate> c,
                      std::span<CandidateSums> out);

// Stein's unbiased risk estimate of the mean square error against the truth over the scored
// window; with `correlated`, the lag-1 term uses noise.gamma1. +inf for an invalid candidate.
double sure_score(const CandidateSums& s, const NoiseEstimate& noise, bool correlated);
// The one-step prediction error (the noise variance subtracted so that it is on the same
// scale), with the lag-1 correction 4 gamma1 D(k-1) when `correlated`.
double prediction_score(const CandidateSums& s, const NoiseEstimate& noise, bool correlated);

// What the filter feeds sample k: NaN for a held sentinel (refused, as qsmf-filter refuses
// NaN), else the sample itself (a non-finite one is refused by the filter).
double filter_input(double u, SampleClass c, bool hold_sentinels);

// x1 for every sample, as qsmf-filter prints it with these parameters (starting at the first
// sample it accepts, at rest; before that the output is 0). The input is filter_input of each
// sample. Throws Error if the core refuses the parameters.
std::vector<double> run_filter(std::span<const double> u, std::span<const SampleClass> cls,
                               double T, const Candidate& c);

}  // namespace qsmf::tune
