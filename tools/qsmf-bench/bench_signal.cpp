#include "bench_signal.hpp"

#include <cmath>

namespace qsmf::bench {
namespace {

// splitmix64: small, fast and fully specified, unlike std::normal_distribution.
struct SplitMix64 {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double gauss() {                      // Box-Muller; one of the pair is enough here
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
};

}  // namespace

namespace {

std::vector<double> sine_with_steps(std::size_t n, uint64_t seed, double sigma, double outliers) {
  SplitMix64 rng{seed};
  std::vector<double> u(n);
  constexpr double T = 0.001;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = double(k) * T;
    const double steps = ((k / 400u) % 2u == 0u) ? 0.5 : -0.5;
    double x = std::sin(3.141592653589793 * t) + steps;
    if (sigma > 0.0) x += sigma * rng.gauss();
    if (outliers > 0.0 && rng.uniform() < outliers)
      x += (rng.uniform() < 0.5 ? -1.0 : 1.0) * (0.3 + 2.7 * rng.uniform());
    u[k] = x;
  }
  return u;
}

}  // namespace

std::vector<double> noisy_impulsive(std::size_t n, uint64_t seed) {
  return sine_with_steps(n, seed, 0.02, 0.03);
}

const char* name_of(InputClass c) {
  switch (c) {
    case InputClass::quiet: return "quiet";
    case InputClass::gaussian: return "gaussian";
    case InputClass::impulsive: return "impulsive";
    case InputClass::saturating: return "saturating";
  }
  return "?";
}

std::vector<double> input_signal(InputClass c, std::size_t n, uint64_t seed) {
  switch (c) {
    case InputClass::quiet: return sine_with_steps(n, seed, 0.0, 0.0);
    case InputClass::gaussian: return sine_with_steps(n, seed, 0.02, 0.0);
    case InputClass::impulsive: return noisy_impulsive(n, seed);
    case InputClass::saturating: break;
  }
  std::vector<double> u(n);
  for (std::size_t k = 0; k < n; ++k) u[k] = (k / 100u) % 2u == 0u ? 1.0 : -1.0;
  return u;
}

}  // namespace qsmf::bench
