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

// The four input classes of the single-channel latency rows, each n samples at T = 1 ms:
//   quiet       the slow sine with its +-0.5 steps, nothing else (every branch predictable)
//   gaussian    the same plus Gaussian noise (sigma 0.02)
//   impulsive   noisy_impulsive: Gaussian noise and 3 % outliers
//   saturating  a +-1 square wave switching every 100 samples: with F = 200 the filter needs 200
//               samples for such a step, so it never settles and its acceleration bounds act on
//               nearly every sample
enum class InputClass { quiet, gaussian, impulsive, saturating };
inline constexpr InputClass input_classes[] = {InputClass::quiet, InputClass::gaussian,
                                               InputClass::impulsive, InputClass::saturating};
const char* name_of(InputClass c);
std::vector<double> input_signal(InputClass c, std::size_t n, uint64_t seed);

}  // namespace qsmf::bench
