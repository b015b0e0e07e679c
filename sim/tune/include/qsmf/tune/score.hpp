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
//
// The derivative x2 (the objective `derivative`, tune.hpp) is scored against a reference r(k), a
// linear estimate of the truth's derivative from the readings y (the samples where kept, the
// level where masked) before and after k:
//   r(k) = (a sum_{i>=0} lambda^i y(k-i) + sum_{j=1..h} q_j y(k+j)) / T,
// with weights that make r exact for quadratics (sum w = 0, sum w t = 1, sum w t^2 = 0 over the
// offsets t) at the least variance (DerivativeKernel). The future part shares no noise with x2(k)
// (but for the lag-1 covariance g1 with y(k+1)); the past part does, and Stein's identity gives
// what it adds: E[x2(k) n(k-i)] = g0 dx2(k)/du(k-i) + g1 (dx2(k)/du(k-i-1) + dx2(k)/du(k-i+1)),
// summed with the weights a lambda^i through one tangent per candidate,
//   t(k) = sum_{i>=0} lambda^i d(x1, v)(k)/du(k-i)   (over kept samples only),
// which follows the step's Jacobian: t(k) = b(k) + lambda J(k) t(k-1), with b = (D, D) for a kept
// sample stepped in the linear branch and 0 otherwise; J = [[1 - D, 0], [-D, 0]] (linear),
// [[1, J12], [0, J12]] (clamped), the identity (refused). So that
//   E[(x2(k) - s'(k))^2] = E[(x2(k) - r(k))^2] + 2 E[x2(k) nu(k)] - Var nu + (the reference's
//   bias, which is not the candidate's and is small where r is good),
// with nu = r - E r the reference's noise. The reference's bias enters the difference between
// two candidates only through its covariance with their errors, which is second order: a causal
// filter's x2 error near its best is mostly lag (s'' times a delay), and the reference's bias is
// the truth's third derivative times a constant, whose product averages out over a move.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "qsmf/tune/mask.hpp"
#include "qsmf/tune/noise.hpp"
#include "qsmf/tune/reference.hpp"

namespace qsmf::tune {

struct Candidate {
  double F = 0, alpha = 0;
  bool hold_sentinels = false;  // sentinel samples are refused (held) instead of filtered
  // > 0: the velocity stage too (qsmf/velocity_stage.hpp), a Kalman filter of this ratio (1/s^2)
  // on the candidate's x1, its velocity scored as x2 is (CandidateSums::stage).
  double ratio = 0;
  // > 0 with ratio: instead, the gated stage (qsmf/gated_stage.hpp), the Kalman filter on the
  // input where |u - x1| <= gate (input units), coasting elsewhere, scored in CandidateSums::stage.
  double gate = 0;
};

struct ScoreSetup {
  std::span<const double> u;
  double T = 0;
  std::span<const SampleClass> cls;
  std::span<const double> level;
  size_t from = 0, to = 0;  // the scored window [from, to)
  // For the derivative x2 (empty: x2 is not scored): the reference per sample, scored over
  // [from, to2); stein: with the Stein terms of the kernel's past (false for the validation's
  // oracle, whose reference is the truth's derivative).
  std::span<const double> dref{};
  // Which samples are readings for x2's Stein terms (empty: cls); x1's lattice score marks every
  // sample as scored against its reference, but their noise is still the readings' noise.
  std::span<const SampleClass> cls2{};
  size_t to2 = 0;
  bool stein = false;
  double lambda = 0;  // the kernel's past ratio (DerivativeKernel::lambda)
  // With ahead > 0: the m-step prediction error (u(k+m) - x1(k) - m T x2(k))^2 over the samples
  // whose u(k+m) is kept, m = ahead (issue 20's starting point, kept for docs/tuning.md).
  size_t ahead = 0;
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
  // x2 (only with ScoreSetup::dref), over the samples scored for it:
  size_t n2 = 0;
  double fit2 = 0;  // sum of (x2(k) - dref(k))^2
  double tv = 0;    // sum of the tangent's v part, sum_i lambda^i dv(k)/du(k-i)
  double dk = 0;    // sum over kept k of dv(k)/du(k) (= D(k))
  size_t n_ahead = 0;
  double ahead = 0;  // sum of (u(k+m) - x1(k) - m T x2(k))^2 (ScoreSetup::ahead)
  // The velocity stage's velocity (Candidate::ratio > 0, with x2), over the samples x2 is scored
  // on, summed as fit2, tv and dk are for x2: its tangent follows the Kalman filter's update on
  // x1's tangent, t_K(k) = lambda A t_K(k-1) + g t1(k), with the update's matrix A and gains g.
  struct Stage {
    double fit2 = 0, tv = 0, dk = 0;
    // The gated stage: the longest run of readings (kept samples) its gate refused in a row,
    // from the scored window's start to its end (x1's, `to`: past x2's) whatever x2's own
    // window: the Kalman filter coasts there while qsmf's x1 lags.
    size_t longest_coast = 0;
  } stage;
  // The tangent grew beyond max(20, 2 / (1 - lambda)) somewhere: the candidate's linearised
  // dynamics expand (alpha = 1 chattering between its bounds at a high F), so the Stein terms
  // are no estimate; sure_score_d gives +inf.
  bool x2_unstable = false;
};

// Scores each candidate. Candidates whose parameters the core refuses get valid = false.
void score_candidates(const ScoreSetup& s, std::span<const Candidate> c,
                      std::span<CandidateSums> out);

// Stein's unbiased risk estimate of the mean square error against the truth over the scored
// window; with `correlated`, the lag-1 term uses noise.gamma1. +inf for an invalid candidate.
double sure_score(const CandidateSums& s, const NoiseEstimate& noise, bool correlated);
// Stein's unbiased estimate of x2's mean square error against the truth's derivative, up to the
// reference's bias (above); with `correlated`, the lag-1 terms use noise.gamma1. +inf for an
// invalid candidate or one scored without x2.
double sure_score_d(const CandidateSums& s, const NoiseEstimate& noise, bool correlated, double T,
                    const DerivativeKernel& kernel);
// The same for the velocity stage's velocity (CandidateSums::stage); +inf without it.
double sure_score_stage(const CandidateSums& s, const NoiseEstimate& noise, bool correlated,
                        double T, const DerivativeKernel& kernel);
// The m-step prediction error per sample (ScoreSetup::ahead); +inf without it.
double ahead_score(const CandidateSums& s);
// The one-step prediction error (the noise variance subtracted so that it is on the same
// scale), with the lag-1 correction 4 gamma1 D(k-1) when `correlated`.
double prediction_score(const CandidateSums& s, const NoiseEstimate& noise, bool correlated);

// What the filter feeds sample k: NaN for a held sentinel (refused, as qsmf-filter refuses
// NaN), else the sample itself (a non-finite one is refused by the filter).
double filter_input(double u, SampleClass c, bool hold_sentinels);

// x1 for every sample, as qsmf-filter prints it with these parameters (starting at the first
// sample it accepts, at rest; before that the output is 0). The input is filter_input of each
// sample. Throws Error if the core refuses the parameters.
// With x2: x2 for every sample too.
std::vector<double> run_filter(std::span<const double> u, std::span<const SampleClass> cls,
                               double T, const Candidate& c, std::vector<double>* x2 = nullptr);
// The same through the registry's velocity stage with c.ratio (qsmf-filter --velocity-stage):
// x1 is qsmf's, *x2 the stage's velocity.
std::vector<double> run_stage(std::span<const double> u, std::span<const SampleClass> cls, double T,
                              const Candidate& c, std::vector<double>* x2);

}  // namespace qsmf::tune
