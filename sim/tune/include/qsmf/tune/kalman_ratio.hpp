#pragma once
// The constant-velocity Kalman filter's ratio (sigma_a / sigma_n, qsmf/comparators/kalman_cv.hpp)
// from a recording alone, by the prediction error method: for a steady-state Kalman filter the
// innovations' Gaussian likelihood, with the measurement variance concentrated out, is largest
// where the mean squared one-step prediction error is smallest. The error is taken over the
// samples the tuner's mask keeps as readings (mask.hpp); over the others (impulses, sentinels,
// NaN) the filter only predicts (x1 += T x2), as a Kalman filter does through a missing
// measurement. The ratio is searched on a quarter-decade grid of Kalata's index ratio T^2 from
// 1e-8 to 1000 (the domain kalman_cv.hpp takes) and refined by golden-section search in its log.
// Why not whiteness: a portmanteau test of the innovations says whether a ratio is wrong, not
// by how much, and on a model that does not hold exactly (a real signal is not a random walk
// in velocity) no ratio makes them white; the likelihood still ranks the ratios.
#include <span>

#include "qsmf/tune/mask.hpp"

namespace qsmf::tune {

struct KalmanRatio {
  double ratio = 0;  // 1/s^2
  double mse = 0;    // its mean squared one-step prediction error over the kept samples
};

// Throws Error if fewer than 3 samples are kept.
KalmanRatio kalman_ratio(std::span<const double> u, double T, const Mask& mask);

}  // namespace qsmf::tune
