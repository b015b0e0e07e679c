#pragma once
// The noise's variance g0 and lag-1 autocovariance g1 (an MA(1) model: white noise, or white
// noise differenced once, as the velocity from a quantised encoder is, with rho1 near -0.5).
//
// Stein's unbiased risk estimate needs them as the noise of *this* recording has them, so the
// estimate compares each sample with a smooth fit of its neighbours rather than differencing
// (differences mix neighbouring noise samples and scatter about twice as much). For each pair
// of neighbouring kept samples (k, k+1), a quadratic is fitted by least squares to the kept
// samples at offsets -M..-2 and +3..+M+1 from k (k-1..k+2 are left out, so the fit shares no
// correlated noise with the pair), and predicts s_k, s_{k+1}. With r = u - s and weights h, g
// (s_k = sum h_i u_i, s_{k+1} = sum g_i u_i):
//   E r_k^2         = g0 (1 + sum h_i^2)  + g1 2 sum_i h_i h_{i+1}
//   E r_k r_{k+1}   = g0 sum h_i g_i      + g1 (1 + sum_i (h_i g_{i+1} + h_{i+1} g_i))
// (sums over fitted offsets; h_{i+1} is 0 where offset i+1 was not fitted). Summed over the
// pairs, these two equations give g0 and g1. Pairs whose residual is beyond 5 robust
// deviations (a step in the truth, an impulse the mask missed) are left out.
#include <cstddef>
#include <cstdint>
#include <span>

namespace qsmf::tune {

struct NoiseEstimate {
  double gamma0 = 0;  // variance
  double gamma1 = 0;  // lag-1 autocovariance
  size_t pairs = 0;   // pairs used
  // Whiteness check: the noise's autocorrelation at lags 1..3 (rho[0] = 1), from the residual
  // of each kept sample from a quadratic fitted to the kept samples 4 to M + 3 away on either
  // side, with what the fits themselves contribute under the MA(1) model removed. Lag 1 should
  // agree with gamma1 / gamma0; lags 2 and 3 away from 0 mean the model does not hold.
  double rho[4] = {1, 0, 0, 0};
  double rho1() const { return gamma0 > 0 ? gamma1 / gamma0 : 0.0; }
};

// Uses the pairs (k, k+1) in [from, to) whose samples keep[] marks as kept.
NoiseEstimate estimate_noise(std::span<const double> u, std::span<const uint8_t> keep, size_t from,
                             size_t to);

}  // namespace qsmf::tune
