#pragma once
// The tuner against the truth: on a recording with known truth, the RMSE of qsmf at the tuned
// (F, alpha) beside the best RMSE over a fine (F, alpha) grid that sees the truth (the oracle)
// and the sim's old rule (F = 10 max |truth''|, alpha = 4). Every filter starts as qsmf-filter
// does (at the first accepted sample, at rest) and the first tenth of the recording is left out
// of every RMSE (warm-up).
#include <string>
#include <vector>

#include "qsmf/tune/tune.hpp"
#include "recordings.hpp"

namespace qsmf::tune::validate {

struct Setting {
  double F = 0, alpha = 0;
  bool hold = false;
  double rmse = 0;
};

struct Row {
  std::string cls;
  uint64_t seed = 0;
  bool recommended = false;
  size_t samples = 0;
  double T = 0;
  Setting tuned;       // qsmf::tune with its default (SURE) score
  Setting predicted;   // qsmf::tune with the one-step prediction score (the comparison)
  Setting oracle;      // the best over the grid, both ways of feeding sentinels
  Setting oracle_raw;  // the best with the sentinels filtered as values
  Setting old_rule;    // rmse NaN where the truth has no acceleration (steps)
  double ratio() const { return tuned.rmse / oracle.rmse; }
  std::vector<std::string> warnings;
  std::string tuned_json;    // qsmf::tune::to_json of the tuned result
  double expected_rmse = 0;  // the tuner's own estimate of tuned.rmse
  double tune_seconds = 0;   // wall time of the tuner (reported only, never asserted)
};

// RMSE against the truth over the samples from ceil(N / 10) on.
double rmse_after_warmup(const std::vector<double>& y, const std::vector<double>& truth);

Row validate(const Recording& r);

}  // namespace qsmf::tune::validate
