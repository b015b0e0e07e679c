#include "qsmf/tune/noise.hpp"

#include <array>
#include <cmath>
#include <vector>

#include "qsmf/tune/mask.hpp"

namespace qsmf::tune {
namespace {

constexpr int M = 8;  // fit offsets -M..-2 and +3..+M+1 from k
constexpr int lo_off = -M, hi_off = M + 1;
constexpr int span_len = hi_off - lo_off + 1;

// Least-squares weights of a quadratic through the points at `offs`, evaluated at x0 and x1:
// w0[i], w1[i] such that the fit's values there are sum w u. false if the fit is singular.
bool quad_weights(const std::vector<int>& offs, double x0, double x1, std::vector<double>& w0,
                  std::vector<double>& w1) {
  double S[5] = {0, 0, 0, 0, 0};
  for (int o : offs) {
    double p = 1;
    for (double& s : S) {
      s += p;
      p *= o;
    }
  }
  // Normal matrix [[S0 S1 S2] [S1 S2 S3] [S2 S3 S4]], inverted by cofactors.
  const double a = S[0], b = S[1], c = S[2], d = S[3], e = S[4];
  const double c00 = c * e - d * d, c01 = -(b * e - c * d), c02 = b * d - c * c;
  const double c11 = a * e - c * c, c12 = -(a * d - b * c), c22 = a * c - b * b;
  const double det = a * c00 + b * c01 + c * c02;
  if (!(std::fabs(det) > 1e-9 * (std::fabs(a * c * e) + 1))) return false;
  // Row x^T inv(N) for x = (1, t, t^2), then times (1, o, o^2) for each point.
  auto row = [&](double t) {
    return std::array<double, 3>{(c00 + c01 * t + c02 * t * t) / det,
                                 (c01 + c11 * t + c12 * t * t) / det,
                                 (c02 + c12 * t + c22 * t * t) / det};
  };
  const auto r0 = row(x0), r1 = row(x1);
  w0.resize(offs.size());
  w1.resize(offs.size());
  for (size_t i = 0; i < offs.size(); ++i) {
    const double o = offs[i];
    w0[i] = r0[0] + r0[1] * o + r0[2] * o * o;
    w1[i] = r1[0] + r1[1] * o + r1[2] * o * o;
  }
  return true;
}

// The scale beyond 5 of which a residual is left out: the robust scale, but at least a third of
// the residuals' RMS. Where most residuals are 0 (a quantised input that stays on one level for
// a while: its fits are exact), the robust scale is rounding-sized and would leave out every
// real step of the quantiser, which is the noise.
double trim_scale(std::vector<double> r) {
  double ms = 0;
  for (double x : r) ms += x * x;
  const double rms = r.empty() ? 0.0 : std::sqrt(ms / double(r.size()));
  return std::fmax(robust_scale(r), rms / 3);
}

struct Pair {
  double rr0, rr1;        // r_k^2 and r_k r_{k+1}
  double a0, b0, a1, b1;  // their expectations' coefficients of g0 and g1
};

// Residuals of each kept sample from a quadratic through the kept samples at offsets
// -(M+3)..-4 and 4..M+3, and the noise's autocorrelation at lags 1..3 estimated from them.
void whiteness(std::span<const double> u, std::span<const uint8_t> keep, size_t from, size_t to,
               double g0, double g1, double rho[4]) {
  constexpr int G = 3, W = M + 3;
  std::vector<int> offs, full;
  std::vector<double> h, unused, hf;
  for (int o = -W; o <= W; ++o)
    if (o < -G || o > G) full.push_back(o);
  const bool have_full = quad_weights(full, 0.0, 0.0, hf, unused);
  const size_t n = u.size();
  std::vector<double> r(n, 0.0);
  std::vector<uint8_t> ok(n, 0);
  for (size_t k = from + W; k + W < to && k + W < n; ++k) {
    if (!keep[k]) continue;
    offs.clear();
    for (int o : full)
      if (keep[size_t(std::ptrdiff_t(k) + o)]) offs.push_back(o);
    if (offs.size() < 8) continue;
    if (have_full && offs.size() == full.size())
      h = hf;
    else if (!quad_weights(offs, 0.0, 0.0, h, unused))
      continue;
    double s = 0;
    for (size_t i = 0; i < offs.size(); ++i) s += h[i] * u[size_t(std::ptrdiff_t(k) + offs[i])];
    r[k] = u[k] - s;
    ok[k] = 1;
  }
  std::vector<double> a;
  for (size_t k = 0; k < n; ++k)
    if (ok[k]) a.push_back(r[k]);
  const double sc = trim_scale(a);
  for (size_t k = 0; k < n; ++k)  // leave out steps and missed impulses, as estimate_noise does
    if (ok[k] && sc > 0 && std::fabs(r[k]) > 5 * sc) ok[k] = 0;
  double c[4] = {0, 0, 0, 0};
  size_t m[4] = {0, 0, 0, 0};
  for (size_t k = 0; k < n; ++k)
    if (ok[k])
      for (size_t lag = 0; lag <= 3 && lag <= k; ++lag)
        if (ok[k - lag]) {
          c[lag] += r[k] * r[k - lag];
          ++m[lag];
        }
  // With the noise's g0 and g1 (MA(1)): E r_k r_{k+j} = g_j + g0 O_j + g1 (Q_j - X_j), where
  // O_j sums the products of the two fits' weights on the same sample, Q_j on neighbouring
  // samples, and X_j the weights each fit puts next to the other's residued sample (which lies
  // in neither fit). O_j and Q_j are taken with the full
  // pattern's weights; what is left, over g0, is the noise's rho_j.
  if (!have_full || !(g0 > 0)) return;
  for (size_t lag = 1; lag <= 3; ++lag) {
    double O = 0, Q = 0, X = 0;
    const int L = int(lag);
    for (size_t i = 0; i < full.size(); ++i) {
      // A fitted sample next to the other residued sample: -g1 times its weight.
      if (std::abs(full[i] + L) == 1) X += hf[i];  // fit k+lag, sample next to k
      if (std::abs(full[i] - L) == 1) X += hf[i];  // fit k, sample next to k+lag
      for (size_t j = 0; j < full.size(); ++j) {
        const int d = (full[j] + L) - full[i];  // sample of fit k+lag minus sample of fit k
        if (d == 0) O += hf[i] * hf[j];
        if (d == 1 || d == -1) Q += hf[i] * hf[j];
      }
    }
    rho[lag] = m[lag] ? (c[lag] / double(m[lag]) - g0 * O - g1 * (Q - X)) / g0 : 0.0;
  }
}

}  // namespace

NoiseEstimate estimate_noise(std::span<const double> u, std::span<const uint8_t> keep, size_t from,
                             size_t to) {
  std::vector<Pair> pairs;
  std::vector<int> offs, full;
  std::vector<double> h, g, hf, gf;
  // The weights of the full pattern (every neighbour kept), the common case, computed once.
  for (int o = lo_off; o <= hi_off; ++o)
    if (o <= -2 || o >= 3) full.push_back(o);
  const bool have_full = quad_weights(full, 0.0, 1.0, hf, gf);
  std::array<double, span_len> H{}, G{};
  const size_t first = from + size_t(-lo_off), last = to > size_t(hi_off) ? to - size_t(hi_off) : 0;
  for (size_t k = first; k < last; ++k) {
    if (!(keep[k] && keep[k + 1])) continue;
    offs.clear();
    for (int o = lo_off; o <= hi_off; ++o)
      if ((o <= -2 || o >= 3) && keep[size_t(std::ptrdiff_t(k) + o)]) offs.push_back(o);
    if (offs.size() < 8) continue;
    if (have_full && offs.size() == full.size()) {
      h = hf;
      g = gf;
    } else if (!quad_weights(offs, 0.0, 1.0, h, g)) {
      continue;
    }
    double s0 = 0, s1 = 0;
    H.fill(0);
    G.fill(0);
    for (size_t i = 0; i < offs.size(); ++i) {
      const double x = u[size_t(std::ptrdiff_t(k) + offs[i])];
      s0 += h[i] * x;
      s1 += g[i] * x;
      H[size_t(offs[i] - lo_off)] = h[i];
      G[size_t(offs[i] - lo_off)] = g[i];
    }
    const double r0 = u[k] - s0, r1 = u[k + 1] - s1;
    Pair p{r0 * r0, r0 * r1, 1, 0, 0, 1};
    for (size_t i = 0; i < span_len; ++i) {
      p.a0 += H[i] * H[i];
      p.a1 += H[i] * G[i];
      if (i + 1 < span_len) {
        p.b0 += 2 * H[i] * H[i + 1];
        p.b1 += H[i] * G[i + 1] + H[i + 1] * G[i];
      }
    }
    pairs.push_back(p);
  }
  NoiseEstimate e;
  if (pairs.empty()) return e;
  // Leave out pairs with a residual beyond 5 robust deviations (steps, missed impulses).
  std::vector<double> r(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) r[i] = std::sqrt(pairs[i].rr0);
  const double sc = trim_scale(r);
  double m0 = 0, m1 = 0, A0 = 0, B0 = 0, A1 = 0, B1 = 0;
  for (const Pair& p : pairs) {
    if (sc > 0 && p.rr0 > 25 * sc * sc) continue;
    m0 += p.rr0;
    m1 += p.rr1;
    A0 += p.a0;
    B0 += p.b0;
    A1 += p.a1;
    B1 += p.b1;
    ++e.pairs;
  }
  const double det = A0 * B1 - B0 * A1;
  if (e.pairs == 0 || !(std::fabs(det) > 0)) return e;
  e.gamma0 = (m0 * B1 - B0 * m1) / det;
  e.gamma1 = (A0 * m1 - A1 * m0) / det;
  // A variance that sampling error made <= 0: none measurable. |rho1| beyond 1/2, which no
  // MA(1) process has, is sampling error around a value near 1/2: clamp it.
  if (!(e.gamma0 > 0)) {  // the MA(1) model does not fit (a quantiser's deterministic pattern)
    e.gamma0 = A0 > 0 ? std::fmax(0.0, m0 / A0) : 0.0;  // white noise: E r^2 = g0 (1 + sum h^2)
    e.gamma1 = 0;
  }
  e.gamma1 = std::fmax(-0.5 * e.gamma0, std::fmin(0.5 * e.gamma0, e.gamma1));
  whiteness(u, keep, from, to, e.gamma0, e.gamma1, e.rho);
  return e;
}

}  // namespace qsmf::tune
