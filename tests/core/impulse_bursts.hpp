#pragma once
// Dense impulse bursts for the AutoFilter tests (test_auto_filter.cpp, test_fixed_auto_filter.cpp):
// 3 % of the samples start a burst of 1-8 samples, each sample of it the reading plus one
// amplitude of 2.5-10 (sign and size drawn per burst), or with `echo` the value -3 (a false echo:
// one plausible wrong value). Drawn from their own generator, seeded with seed + 100, so that the
// Gaussian noise under them is that of the same seed without bursts.
#include <cstdint>
#include <random>
#include <vector>

namespace qsmf::test {

inline void add_bursts(std::vector<double>& u, uint32_t seed, bool echo = false) {
  std::mt19937_64 rng(seed + 100);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (size_t k = 0; k < u.size();) {
    if (u01(rng) >= 0.03) {
      ++k;
      continue;
    }
    const size_t len = 1 + size_t(u01(rng) * 8.0);
    const double amp = (u01(rng) < 0.5 ? -1.0 : 1.0) * (2.5 + 7.5 * u01(rng));
    for (size_t j = 0; j < len && k < u.size(); ++j, ++k) u[k] = echo ? -3.0 : u[k] + amp;
  }
}

}  // namespace qsmf::test
