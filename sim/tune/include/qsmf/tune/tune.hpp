#pragma once
// qsmf::tune: picks qsmf's F and alpha from a noisy recording alone (no truth, no guess).
//
//   qsmf::tune::Options o;  o.sentinels = {0.0};           // the sensor's "no reading" value
//   qsmf::tune::Result r = qsmf::tune::tune(samples, 0.01, o);
//   qsmf::Params<double> p{r.F, r.alpha, r.T};               // and r.hold_sentinels
//
// Method (docs/tuning.md has the measurements behind every choice):
//  1. Mask. Non-finite samples, the sentinel values and samples outside Options::range are never
//     scored as readings. Then a Hampel identifier flags impulses: a sample is an impulse when it
//     is more than `hampel_threshold` robust standard deviations from a running median of its
//     neighbours. The median window (over the samples not already excluded) starts at
//     2 * hampel_half_window + 1 and grows until the longest cluster of flagged samples fills at
//     most a quarter of it, so that dense bursts cannot outvote the signal; two passes then
//     re-judge every sample against a short median (hampel_level_half_window) of the samples
//     kept so far, so that samples flagged only because the wide median lagged a bend come back.
//     The same short median, interpolated across the flagged samples, is the "level": the
//     tuner's estimate of the truth where the reading is an impulse or missing.
//  2. Noise. The variance gamma0 and lag-1 autocovariance gamma1 of the noise (an MA(1) model:
//     white noise, or noise differenced once, as the velocity from an encoder is, rho1 near
//     -0.5), from the residuals of the kept samples about local fits of their neighbours
//     (noise.hpp).
//  3. Score every candidate (F, alpha) for the objective, run through qsmf::Filter<double>
//     exactly as qsmf-filter runs it (starting at the first accepted sample, at rest). The first
//     `warmup_fraction` of the recording is not scored.
//     value: Stein's unbiased risk estimate of x1's mean square error against the truth. For a
//     kept sample k,
//         (x1(k) - u(k))^2 - gamma0 + 2 gamma0 dx1(k)/du(k) + 2 gamma1 dx1(k)/du(k-1)
//     is an unbiased estimate of (x1(k) - truth(k))^2 for Gaussian noise; the derivatives of the
//     step (21) are closed-form (score.hpp). The last term is the correction for correlated
//     noise and is used only when |gamma1 / gamma0| >= correlation_threshold. A masked sample
//     scores (x1(k) - level(k))^2. On a lattice (the kept values' quantisation step at least half
//     the noise's sigma), where Stein's identity fails, x1 is scored against a straight line
//     through the readings 2..h+1 ahead instead (reference.hpp).
//     derivative: x2 against a reference of the readings around k (an exponential past and h
//     samples ahead, exact for quadratics, its width chosen from the data), with Stein's
//     identity for the noise its past shares with x2, through one tangent per candidate
//     (score.hpp, reference.hpp).
//     both: each candidate scored for x1 and x2, ranked by the larger of its two scores over
//     their own best (Result::both).
//     Options::score = prediction scores the one-step prediction error instead for x1, the
//     30-step one for x2 (kept for the comparisons in docs/tuning.md).
//  4. Search c = F T^2 on log grids from c = R / N^2 to R (R the range of the kept samples, N
//     their number): 3 points per decade for alpha in {1, 2, 4, 8} (of the alpha list), then 12
//     per decade over +-1/4 decade for every alpha (each from the best c of its nearest coarse
//     alpha), then 48 per decade over +-1/16 decade around the two best.
//  5. With sentinels, both ways of feeding them are scored side by side: as values (raw) and
//     held (refused like NaN, the node's no_echo = no-sample); the better one is recommended
//     (hold_sentinels).
//
// Assumptions: the noise is roughly Gaussian, with a smooth density, after the impulses are
// masked, and correlated at lag 1 at most; the truth is smooth compared with the sample rate
// (the level is a median of 11 kept samples); the recording shows the motion the filter must
// follow. What is minimised is the RMSE of the objective's output: not smoothness.
// Failure modes (each reported in Result::warnings): too short a recording; noise correlated
// beyond lag 1 (e.g. already low-pass filtered); impulses so dense that more than half of a
// window is impulsive; a signal that never moves (any small F is as good as another); a
// quantised input whose steps are as large as the noise (the masking then flags many samples,
// and Stein's identity, which assumes a smooth noise density, no longer holds exactly); the best
// F on the edge of the searched range.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace qsmf::tune {

// Every input the tuner cannot work with: T <= 0 or not finite, too few samples, every sample
// masked, bad options. The message says why.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Score : uint8_t { sure, prediction };

// What the choice minimises: the error of x1 (value), of x2 (derivative), or keeps both close to
// their own best (both).
enum class Objective : uint8_t { value, derivative, both };
const char* to_string(Objective o);

struct Range {
  double lo, hi;  // plausible readings: [lo, hi]
};

struct Options {
  std::vector<double> sentinels;  // values that mean "no reading"
  std::optional<Range> range;
  std::vector<double> alphas{1, 1.5, 2, 3, 4, 6, 8};
  double warmup_fraction = 0.1;  // not scored: the filter's start-up transient
  double hampel_threshold = 4;   // robust standard deviations
  size_t hampel_half_window = 15;
  size_t hampel_max_half_window = 100;
  size_t hampel_level_half_window = 5;
  double correlation_threshold = 0.2;  // |rho1| from which the lag-1 correction is applied
  // Short recordings: below min_samples finite samples or min_kept readings left after masking
  // the tuner refuses (Error), saying how many seconds more to record at the recording's T;
  // below short_readings scored readings it chooses, with a warning that says the same
  // (docs/tuning.md measures what short recordings give).
  size_t min_samples = 50;
  size_t min_kept = 30;
  size_t short_readings = 1000;
  Score score = Score::sure;
  Objective objective = Objective::value;
  // Objective derivative: also search the velocity stage (VelocityChoice); false: qsmf's x2 only
  // (a node channel in fixed point, which has no stage).
  bool velocity_stage = true;
  // Objective derivative: also search the gated stage (qsmf/gated_stage.hpp; VelocityChoice::
  // gated) by the same score, and choose it where that score expects it better than both x2 and
  // the stage (VelocityChoice::gated_chosen); false: x2 and the stage only (qsmf-tune on a node's
  // channel in fixed point or with T = from-timestamps, where the node runs no gated stage).
  bool gated_stage = true;
  // Take the input's steps (steps.hpp: one-sample jumps, flat either side) out of x2's reference
  // and of the noise's description; false: read them as motion (a recording of real moves made
  // within a sample or two, which steps.hpp would take for steps).
  bool find_steps = true;
  // `both`: the largest ratio of a compromise's expected RMSE to each output's own best that still
  // counts as serving both (above it, Result::both.served is false and both choices are given).
  double both_tolerance = 1.10;
};

struct Diagnostics {
  size_t samples = 0;            // given, including non-finite ones
  size_t nonfinite = 0;          // NaN / Inf: skipped (refused by the filter) and counted
  size_t sentinel = 0;           // equal to a sentinel
  size_t out_of_range = 0;       // outside Options::range
  size_t impulses = 0;           // flagged by the Hampel identifier
  size_t scored = 0;             // samples in the scored window
  double impulse_fraction = 0;   // impulses / samples
  double sentinel_fraction = 0;  // sentinel / samples
  size_t longest_burst = 0;      // longest run of masked samples (impulses, sentinels, ...)
  double longest_burst_s = 0;
  size_t hampel_half_window = 0;  // the window it settled on
  double noise_sigma = 0;         // sqrt(gamma0), input units
  double noise_rho1 = 0;          // gamma1 / gamma0
  bool noise_correlated = false;  // |rho1| >= correlation_threshold: corrected for
  // Autocorrelation of the residual of the kept samples from a local fit of their neighbours
  // (noise.hpp): a view of the noise's correlation at lags 1 to 3. It looks white when lags 2
  // and 3 are below correlation_threshold and lag 1 is too or is corrected for.
  double residual_rho1 = 0, residual_rho2 = 0, residual_rho3 = 0;
  bool residual_white = false;
  double expected_rmse = 0;      // x1's RMSE against the truth as the tuner estimates it
  double expected_rmse_x2 = 0;   // x2's (input units/s) against the truth's derivative
  double expected_rmse_raw = 0;  // with sentinels: the best of each way to feed them
  double expected_rmse_held = 0;
  double expected_lag_s = 0;  // delay of x1 behind the level estimate at the choice
  double signal_range = 0;    // R: 1st to 99th percentile of the kept samples
  // The input's quantisation step: the kept values lie on a lattice of this spacing (an
  // encoder's counts differenced, a sensor's LSB); 0 where none is found.
  double quantisation_step = 0;
  // x2's reference (score.hpp): its width in periods and its estimated RMSE against the truth's
  // derivative.
  size_t derivative_window = 0;
  double reference_rmse = 0;
  // Steps (steps.hpp): jumps of the level within one sample, flat on both sides, taken out of
  // the readings x2's reference reads (a jump is not a velocity).
  size_t steps = 0;
  // The input is on a lattice (quantisation_step >= noise_sigma / 2): x1 was scored against the
  // reference of the readings ahead (reference.hpp), of this width, instead of by Stein's identity.
  bool lattice_score = false;
  size_t value_window = 0;
  double F_min = 0, F_max = 0;  // the searched range
  size_t candidates = 0;        // (F, alpha) pairs scored
};

// The velocity estimator, chosen without the truth (objective derivative, SURE score): qsmf's
// own x2 at the objective's (F, alpha), or the velocity stage (qsmf/velocity_stage.hpp) at its
// own (F, alpha) and Kalman ratio, whichever x2's score (tune.hpp step 3: the same reference and
// Stein terms, through the stage's own tangent) expects to be closer to the truth's derivative;
// and with Options::gated_stage the gated stage (qsmf/gated_stage.hpp, Gated below) where the
// same score expects it closer than both (gated_chosen).
// The stage is searched from x2's choice (tune.cpp, search_stage); its qsmf F is typically
// higher than x2's, since qsmf before a Kalman filter need only keep the impulses out.
// docs/velocity.md has the measurements behind the rule.
struct VelocityChoice {
  bool chosen = false;          // the objective was derivative
  bool stage = false;           // the velocity stage (else qsmf's x2 at Result::F, alpha)
  double F = 0, alpha = 0;      // the stage's qsmf (also when x2 is chosen: the stage's best)
  double ratio = 0;             // the stage's Kalman ratio, 1/s^2 (0: no stage could be scored)
  double tracking_index = 0;    // ratio T^2
  double expected_rmse = 0;     // the stage's velocity's RMSE as the score estimates it
  double expected_rmse_x1 = 0;  // its x1's (qsmf's x1 at the stage's F, alpha)
  // Options::gated_stage: the gated stage chosen over both x2 and the stage (qsmf-filter
  // --gated-stage); stage above still says which of those two is the better.
  bool gated_chosen = false;
  // Options::gated_stage: the gated stage's best by the same score (ratio 0: not searched).
  struct Gated {
    double F = 0, alpha = 0, ratio = 0, gate = 0;  // gate in input units
    double expected_rmse = 0;
  } gated;
};

// One (F, alpha) and what the tuner expects of it.
struct Pick {
  double F = 0, alpha = 0;
  bool hold_sentinels = false;
  double expected_rmse_x1 = 0, expected_rmse_x2 = 0;
};

// The objective `both`: the compromise against each output's own best.
struct Both {
  Pick value, derivative;  // the choices of the objectives value and derivative
  double x1_ratio = 0;     // the choice's expected x1 RMSE / value's (>= 1)
  double x2_ratio = 0;     // the choice's expected x2 RMSE / derivative's (>= 1)
  bool served = false;     // both ratios <= Options::both_tolerance
};

// A recording's time stamps as the tuner took them (timestamps.hpp).
struct Timing {
  double T = 0;              // the period tuned at, s
  bool T_is_median = false;  // T was not given: it is the median interval
  size_t intervals = 0;
  double median = 0, p05 = 0, p95 = 0, max = 0;  // of the intervals, s
  double jitter = 0;  // (p95 - p05) / (2 T): the intervals' spread about T
  size_t gaps = 0;    // intervals of 1.5 T or more
  size_t held = 0;    // grid points held (NaN) in those gaps
};

struct Result {
  double F = 0, alpha = 0, T = 0;
  Objective objective = Objective::value;
  Both both;  // objective both only
  bool sentinels_given = false;
  bool hold_sentinels = false;  // meaningful when sentinels_given
  Diagnostics diag;
  VelocityChoice velocity;
  std::optional<Timing> timing;  // tuned from time stamps (timestamps.hpp)
  std::vector<std::string> warnings;
};

// Throws Error (T, too few samples, all masked, bad options).
Result tune(std::span<const double> samples, double T, const Options& options = {});

// The range of F that tune() would search on this recording (step 4: c = R / N^2 to R), from
// its mask and noise estimate alone, without the search: what qsmf::AutoFilter is given as
// [F_min, F_max] by the front ends that read a whole recording (qsmf-filter --F auto, Python).
// Throws Error as tune() does.
struct FRange {
  double F_min = 0, F_max = 0;
};
FRange searched_F_range(std::span<const double> samples, double T, const Options& options = {});

}  // namespace qsmf::tune
