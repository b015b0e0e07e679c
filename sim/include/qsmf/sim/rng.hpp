#pragma once
// The sim's own pseudo-random numbers: splitmix64 seeds xoshiro256**. Written out here (not
// <random>'s distributions, whose algorithms differ between standard libraries) so a scenario
// with a given seed produces the same samples on every machine and compiler.
#include <cmath>
#include <cstdint>

namespace qsmf::sim {

// splitmix64 (Vigna): expands one 64-bit seed into well-mixed words.
constexpr uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// xoshiro256** 1.0 (Blackman, Vigna).
class Rng {
 public:
  explicit constexpr Rng(uint64_t seed) {
    uint64_t x = seed;
    for (auto& w : s_) w = splitmix64(x);
  }

  constexpr uint64_t next() {
    const uint64_t r = rotl(s_[1] * 5u, 7) * 9u;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return r;
  }

  // Uniform in [0, 1) with 53 random bits: exact, no rounding up to 1.
  constexpr double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  // Uniform integer in [0, n) (n >= 1), by rejection so there is no modulo bias.
  constexpr uint64_t below(uint64_t n) {
    const uint64_t lim = UINT64_MAX - UINT64_MAX % n;
    uint64_t r = next();
    while (r >= lim) r = next();
    return r % n;
  }
  constexpr bool bernoulli(double p) { return uniform() < p; }
  // Standard normal by Box-Muller, one value per call (no cached second value, so the stream a
  // noise model consumes does not depend on how many samples were asked before).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  // Number of failures before the first success, success probability p in (0, 1].
  uint64_t geometric(double p) {
    if (p >= 1.0) return 0;
    const double u = 1.0 - uniform();
    return uint64_t(std::floor(std::log(u) / std::log1p(-p)));
  }

 private:
  static constexpr uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4]{};
};

// A seed for sub-stream `index` of a scenario seed: each noise model draws from its own stream,
// so adding a model to a scenario does not change the samples of the models before it.
constexpr uint64_t substream_seed(uint64_t seed, uint64_t index) {
  uint64_t x = seed ^ (0xD1B54A32D192ED03ull * (index + 1u));
  return splitmix64(x);
}

}  // namespace qsmf::sim
