#pragma once
// The reference AutoFilter's objective derivative scores x2 against (auto_filter.hpp): the slope
// at k of the least-squares quadratic through the readings u(k + G .. k + G + M - 1), a fixed FIR
//   ref(k) = sum_j w_j u(k + G + j) / T,   j = 0..M-1,
// exact for quadratics (sum w = 0, sum w t = 1, sum w t^2 = 0 over the offsets t = G + j) and, of
// the kernels exact for quadratics on those readings, the one of least variance for white noise
// (Gauss-Markov): s2 sum w^2 / T^2. Only readings after k enter it, so its noise is independent of
// x2(k)'s (x2(k) depends on u up to k); G = 2 keeps it so for noise correlated at lag 1 too.
// Its bias is the truth's third derivative times T^2 sum w t^3 / 6, common to every candidate.
// The weights are computed in double at compile time (Cramer's rule on the 3x3 normal equations).
#include <stdint.h>

namespace qsmf::detail {

template <class R, uint32_t M> struct DerivativeReference {
  R w[M];
  R w2;  // sum w^2
};

template <class R, uint32_t G, uint32_t M>
constexpr DerivativeReference<R, M> derivative_reference() {
  static_assert(M >= 3, "a quadratic needs 3 readings");
  double S[5] = {0, 0, 0, 0, 0};  // sum t^i over the offsets
  for (uint32_t j = 0; j < M; ++j) {
    const double t = double(G + j);
    double p = 1;
    for (int i = 0; i < 5; ++i, p *= t) S[i] += p;
  }
  const double det = S[0] * (S[2] * S[4] - S[3] * S[3]) - S[1] * (S[1] * S[4] - S[3] * S[2]) +
                     S[2] * (S[1] * S[3] - S[2] * S[2]);
  // The slope c1 = row 1 of the inverse normal matrix (its cofactors / det) times X^T u.
  const double a0 = -(S[1] * S[4] - S[3] * S[2]) / det;
  const double a1 = (S[0] * S[4] - S[2] * S[2]) / det;
  const double a2 = -(S[0] * S[3] - S[2] * S[1]) / det;
  DerivativeReference<R, M> r{};
  double w2 = 0;
  for (uint32_t j = 0; j < M; ++j) {
    const double t = double(G + j);
    const double w = a0 + a1 * t + a2 * t * t;
    r.w[j] = R(w);
    w2 += w * w;
  }
  r.w2 = R(w2);
  return r;
}

}  // namespace qsmf::detail
