#pragma once
// Scores of one filter's output against the truth. Definitions (k runs over samples):
//   evaluation window  W = { k : t[k] >= settle } (the scenario's settling window is skipped)
//   rmse, max_err      over W, of y - truth
//   lag                the delay d (s) minimising mean over W of (y[k] - truth[k - d/T])^2: the
//                      integer lag with the smallest mean square, refined by the vertex of the
//                      parabola through it and its two neighbours; searched in [-max_lag, max_lag]
//   rest windows       runs of at least `min_rest` s where the truth does not change at all
//   overshoot          over rest windows: max(0, (y - L) * sgn(L - P)) / |L - P|, where L is the
//                      window's level and P the level of the constant run (>= 2 samples) before
//                      it, or the filters' initial state 0 for the first; the largest, as a fraction
//   settling           for the rest window with the largest |L - P|: the time from the end of that
//                      previous constant run (the step, or the start of the move) to the last
//                      entry of y into L +- band*|L - P|; NaN if y is not inside the band for the
//                      window's last quarter
//   chatter            sign changes of y[k] - y[k-1] (ignoring |dy| <= 1e-9 * scale) per second,
//                      over the second half of every rest window (the filter had the first half
//                      to settle), and only from the evaluation window's start on
//   tv_rest            total variation sum |y[k] - y[k-1]| per second over the same samples:
//                      how much an output moves while its truth stands still (oscillation)
//   deriv_rmse         over W, of the filter's derivative output - d truth / dt
//   roughness          over W, RMS of the second difference y[k] - 2 y[k-1] + y[k-2]: how smooth
//                      the output is (needs no truth; used to match BWF's smoothness to qsmf's)
#include <cstddef>
#include <vector>

namespace qsmf::sim {

struct MetricWindows {
  double T = 0;
  double settle = 0;
  double max_lag = 0.25;
  double settle_band = 0.05;
  double min_rest = 0.2;
  double initial_state = 0;
};

struct Metrics {
  double rmse = 0, max_err = 0, lag = 0, overshoot = 0, settling = 0, chatter = 0, tv_rest = 0,
         deriv_rmse = 0, roughness = 0;
};

struct RestWindow {
  size_t begin, end;  // [begin, end)
  double level, prev_level;
  size_t approach_begin;  // where the previous rest window ended
};

std::vector<RestWindow> rest_windows(const std::vector<double>& truth, const MetricWindows& w);

double roughness(const std::vector<double>& y, size_t from);
double rmse(const std::vector<double>& a, const std::vector<double>& b, size_t from);
double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b, size_t from);
// Best delay (in samples, sub-sample refined) of y against x over k >= from, |lag| <= max_lag.
double best_lag(const std::vector<double>& y, const std::vector<double>& x, size_t from,
                long max_lag);

Metrics score(const std::vector<double>& y, const std::vector<double>& dy,
              const std::vector<double>& truth, const std::vector<double>& truth_d,
              const MetricWindows& w);

}  // namespace qsmf::sim
