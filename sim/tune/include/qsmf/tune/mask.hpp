#pragma once
// Which samples the tuner may score as readings, and its estimate of the truth where it may not.
// See tune.hpp, step 1 of the method.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "qsmf/tune/tune.hpp"

namespace qsmf::tune {

enum class SampleClass : uint8_t {
  kept,          // a reading: scored against itself
  impulse,       // flagged by the Hampel identifier
  sentinel,      // equal to one of Options::sentinels
  out_of_range,  // outside Options::range
  nonfinite,     // NaN or +-Inf
};

struct Mask {
  std::vector<SampleClass> cls;  // per sample
  std::vector<double> level;     // per sample: the robust level (the truth's estimate)
  double scale = 0;              // robust standard deviation of the kept samples about the level
  size_t half_window = 0;        // the wide median's half window it settled on
  size_t count(SampleClass c) const;
};

// Options used: sentinels, range, hampel_*. Throws Error if no sample is left to keep.
Mask make_mask(std::span<const double> u, const Options& o);

// The centred running median of x: window [k - h, k + h], h = min(K, k, n - 1 - k) (shrunk
// symmetrically at the ends so that a slope does not bias it). x must hold no NaN.
std::vector<double> running_median(std::span<const double> x, size_t K);

// max(median |r| / 0.6745, 75th percentile |r| / 1.1503): the standard deviation for Gaussian
// r, and not 0 for quantised data where more than half of the residuals are 0. r is reordered.
double robust_scale(std::span<double> r);

// Longest run of true in flags where runs separated by at most `gap` false are one cluster.
size_t longest_cluster(std::span<const uint8_t> flags, size_t gap);

}  // namespace qsmf::tune
