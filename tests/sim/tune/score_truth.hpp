#pragma once
// What a derivative score should come out as on a simulated recording, from the truth: over the
// scored samples [from, to), x2's mean square error against the truth's derivative d, and the
// score's expectation, the mean of (x2 - d)^2 + (rt - d)^2 - 2 (rt - d)(x2 - d) with rt the
// reference made from the truth itself (the reference's own bias, which the score carries).
#include <cstddef>
#include <vector>

struct TruthTerms {
  double mse = 0, expected = 0;
};

inline TruthTerms truth_terms(const std::vector<double>& x2, const std::vector<double>& d,
                              const std::vector<double>& rt, size_t from, size_t to) {
  double mse = 0, b2 = 0, be = 0;
  for (size_t i = from; i < to; ++i) {
    const double e2 = x2[i] - d[i], b = rt[i] - d[i];
    mse += e2 * e2;
    b2 += b * b;
    be += b * e2;
  }
  const double m = double(to - from);
  return {mse / m, (mse + b2 - 2 * be) / m};
}
