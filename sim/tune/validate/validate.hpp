#pragma once
// The tuner against the truth: on a recording with known truth, the RMSE of qsmf at the tuned
// (F, alpha) beside the best RMSE over a fine (F, alpha) grid that sees the truth (the oracle)
// and the sim's old rule (F = 10 max |truth''|, alpha = 4). Every filter starts as qsmf-filter
// does (at the first accepted sample, at rest) and the first tenth of the recording is left out
// of every RMSE (warm-up).
#include <cmath>
#include <string>
#include <vector>

#include "qsmf/tune/tune.hpp"
#include "recordings.hpp"

namespace qsmf::tune::validate {

struct Setting {
  double F = 0, alpha = 0;
  bool hold = false;
  double rmse = 0;   // x1 against the truth
  double rmse2 = 0;  // x2 against the truth's derivative
  double ratio = 0;  // the velocity stage's Kalman ratio (0: qsmf alone)
};

struct Row {
  std::string cls;
  uint64_t seed = 0;
  bool recommended = false;
  size_t samples = 0;
  double T = 0;
  Setting tuned;             // qsmf::tune with its default (SURE) score, objective value
  Setting tuned_d;           // objective derivative
  Setting tuned_b;           // objective both
  bool both_served = false;  // the tuner said one (F, alpha) serves both
  Setting predicted;         // qsmf::tune with the one-step prediction score (the comparison)
  Setting predicted_d;       // the objective derivative with the 30-step prediction score
  Setting oracle;            // the best x1 over the grid, both ways of feeding sentinels
  Setting oracle_raw;        // the best x1 with the sentinels filtered as values
  Setting oracle2;           // the best x2 over the grid, both ways
  double oracle_both = 0;    // the grid's least max(x1 / x1-oracle, x2 / x2-oracle)
  Setting old_rule;          // rmse NaN where the truth has no acceleration (steps)
  double ratio() const { return tuned.rmse / oracle.rmse; }
  double ratio_d() const { return tuned_d.rmse2 / oracle2.rmse2; }
  double ratio_b1() const { return tuned_b.rmse / oracle.rmse; }
  double ratio_b2() const { return tuned_b.rmse2 / oracle2.rmse2; }
  // both's larger ratio against the best compromise's.
  double ratio_b() const { return std::fmax(ratio_b1(), ratio_b2()) / oracle_both; }
  // x2 at the value's choice against the x2 oracle (what issue 20 measured: 3.2 median).
  double ratio_value_x2() const { return tuned.rmse2 / oracle2.rmse2; }
  // Issue 23's velocity estimators and issue 20's comparators at their own best
  // (Which::estimators; NaN otherwise). The velocity the objective derivative chose (x2, the
  // stage or the gated stage) and the stage at the tuner's stage settings whichever was chosen:
  Setting tuned_velocity, tuned_stage;
  // The gated stage at the tuner's gated settings (Options::gated_stage): F, alpha, ratio and
  // the RMSEs; its gate (input units) and the score's expected x2 RMSE. tuned_ungated is the
  // better of x2 and the stage by the score (the choice without the gated stage).
  Setting tuned_gated, tuned_ungated;
  double gated_gate = 0, gated_expected = 0;
  bool gated_chosen = false;  // tuned_velocity is the gated stage
  bool stage_chosen = false;  // tuned_velocity is the velocity stage
  double stage_ratio = 0;     // the tuner's stage ratio
  Setting kalman_tuned;       // the Kalman filter on the input, its ratio by kalman_ratio
  double kalman_ratio = 0;    // (F, alpha unused)
  // Truth-seeing grids: the stage over (F, alpha, ratio) for x2; the Kalman filter on the input
  // over its ratio, for x2 and for x1; the value's comparators for x1 (sentinels both ways).
  Setting oracle_stage, oracle_kalman2, oracle_kalman1;
  double oracle_median = 0, oracle_butterworth = 0, oracle_one_euro = 0;  // x1 RMSEs
  // Their x2 RMSEs (each its own grid's best for x2: the output's difference over T)
  double oracle_median2 = 0, oracle_butterworth2 = 0, oracle_one_euro2 = 0;
  // The better of the qsmf-x2 and Kalman oracles, the issue-23 target's denominator.
  double best_x2_or_kalman() const { return std::fmin(oracle2.rmse2, oracle_kalman2.rmse2); }
  std::vector<std::string> warnings;
  std::string tuned_json;     // qsmf::tune::to_json of the tuned result
  double expected_rmse = 0;   // the tuner's own estimate of tuned.rmse
  double expected_rmse2 = 0;  // ... of tuned_d.rmse2
  double tune_seconds = 0;    // wall time of the tuner (reported only, never asserted)
  double tune_seconds_d = 0, tune_seconds_b = 0;
};

// RMSE against the truth over the samples from ceil(N / 10) on.
double rmse_after_warmup(const std::vector<double>& y, const std::vector<double>& truth);

// Which objectives validate() tunes with (the prediction score only with value).
struct Which {
  bool value = true, derivative = true, both = true, prediction = true;
  bool estimators = false;   // the velocity stage, the Kalman filter on the input, their oracles
  bool comparators = false;  // the value's comparators' oracles (median, Butterworth, 1-euro)
};

Row validate(const Recording& r, const Which& which = {});

}  // namespace qsmf::tune::validate
