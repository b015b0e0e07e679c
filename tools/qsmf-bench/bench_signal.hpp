#pragma once
// The benchmark's input: a deterministic noisy, impulsive signal, generated once before timing,
// so that the filters' branches (sign of d, which gsat clamps, where a median sample lands) are
// taken as they would be on a real sensor and not predicted perfectly.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace qsmf::bench {

// n samples of: a slow sine (0.5 Hz, amplitude 1), steps of +-0.5 every 0.4 s, Gaussian noise
// (sigma 0.02) and 3 % outliers (+-0.3 to +-3 off the signal), at T = 1 ms.
// The same seed gives the same samples on every machine (own PRNG, no <random> distributions).
std::vector<double> noisy_impulsive(std::size_t n, uint64_t seed);

}  // namespace qsmf::bench
