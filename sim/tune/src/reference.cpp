#include "qsmf/tune/reference.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace qsmf::tune {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// A kernel as weights over consecutive offsets t = lo, lo + 1, ... (in periods, already divided
// by T where the reference is a derivative), with its bias coefficient b.
struct Taps {
  std::ptrdiff_t lo = 0;
  std::vector<double> w;
  double b = 0;
};

// g0 sum d^2 + 2 g1 sum d_t d_t+1 for d = a - b (b may be null): the variance of a's noise, or
// of the difference of two references' noise, under MA(1) noise.
double variance(const Taps& a, const Taps* b, double g0, double g1) {
  const std::ptrdiff_t lo = std::min(a.lo, b ? b->lo : a.lo);
  const std::ptrdiff_t hi =
      std::max(a.lo + std::ptrdiff_t(a.w.size()), b ? b->lo + std::ptrdiff_t(b->w.size()) : 0);
  auto at = [](const Taps& k, std::ptrdiff_t t) {
    const std::ptrdiff_t i = t - k.lo;
    return i >= 0 && i < std::ptrdiff_t(k.w.size()) ? k.w[size_t(i)] : 0.0;
  };
  double sq = 0, nb = 0, prev = 0;
  for (std::ptrdiff_t t = lo; t < hi; ++t) {
    const double d = at(a, t) - (b ? at(*b, t) : 0.0);
    sq += d * d;
    nb += prev * d;
    prev = d;
  }
  return g0 * sq + 2 * g1 * nb;
}

Taps taps_of(const DerivativeKernel& k, double T) {
  // The past until its weights fall below 1e-12 of the first.
  const size_t P = size_t(std::ceil(std::log(1e-12) / std::log(k.lambda)));
  Taps t;
  t.lo = -std::ptrdiff_t(P);
  t.w.assign(P + 1 + k.q.size(), 0.0);
  double w = k.a;
  for (size_t i = 0; i <= P; ++i, w *= k.lambda) t.w[P - i] = w / T;
  for (size_t j = 0; j < k.q.size(); ++j) t.w[P + 1 + j] = k.q[j] / T;
  for (size_t i = 0; i < t.w.size(); ++i) {
    const double tt = double(std::ptrdiff_t(i) + t.lo);
    t.b += t.w[i] * tt * tt * tt / 6;
  }
  return t;
}

Taps taps_of(const ValueKernel& k) {
  Taps t;
  t.lo = std::ptrdiff_t(k.gap);
  t.w = k.w;
  for (size_t i = 0; i < k.w.size(); ++i) {
    const double tt = double(k.gap + i);
    t.b += k.w[i] * tt * tt / 2;
  }
  return t;
}

// Var of a kernel over its taps: (sum w^2, 2 sum w_t w_t+1).
void unit_variances(const Taps& t, double& var0, double& var1) {
  var0 = variance(t, nullptr, 1, 0);
  var1 = variance(t, nullptr, 0, 1);
}

}  // namespace

DerivativeKernel derivative_kernel(size_t h) {
  // Unknowns x = (a, q_1..q_h); variance x^T G x with G = diag(1 / (1 - lambda^2), 1, ..., 1);
  // moments M x = (0, 1, 0) over the offsets t (-i for the past, j for the future). The least
  // variance solution: x = G^-1 M^T y with (M G^-1 M^T) y = e1 (3 x 3).
  DerivativeKernel k;
  h = std::max<size_t>(h, 2);
  const double L = std::exp(-1.0 / std::max(1.0, 0.5 * double(h)));
  k.lambda = L;
  const size_t m = h + 1;
  std::vector<double> Ginv(m, 1.0);
  Ginv[0] = 1 - L * L;
  std::vector<std::array<double, 3>> col(m);
  // sum_i L^i (-i)^r, r = 0, 1, 2.
  col[0] = {1 / (1 - L), -L / ((1 - L) * (1 - L)), L * (1 + L) / ((1 - L) * (1 - L) * (1 - L))};
  for (size_t j = 1; j <= h; ++j) col[j] = {1.0, double(j), double(j) * double(j)};
  double A[3][3] = {};
  for (size_t c = 0; c < m; ++c)
    for (size_t r = 0; r < 3; ++r)
      for (size_t q = 0; q < 3; ++q) A[r][q] += col[c][r] * Ginv[c] * col[c][q];
  auto det3 = [](const double X[3][3]) {
    return X[0][0] * (X[1][1] * X[2][2] - X[1][2] * X[2][1]) -
           X[0][1] * (X[1][0] * X[2][2] - X[1][2] * X[2][0]) +
           X[0][2] * (X[1][0] * X[2][1] - X[1][1] * X[2][0]);
  };
  const double d = det3(A);
  double y[3];
  for (size_t r = 0; r < 3; ++r) {  // Cramer's rule
    double B[3][3];
    for (size_t i = 0; i < 3; ++i)
      for (size_t j = 0; j < 3; ++j) B[i][j] = j == r ? (i == 1 ? 1.0 : 0.0) : A[i][j];
    y[r] = det3(B) / d;
  }
  std::vector<double> x(m);
  for (size_t c = 0; c < m; ++c)
    x[c] = Ginv[c] * (col[c][0] * y[0] + col[c][1] * y[1] + col[c][2] * y[2]);
  k.a = x[0];
  k.q.assign(x.begin() + 1, x.end());
  unit_variances(taps_of(k, 1.0), k.var0, k.var1);
  return k;
}

std::vector<double> derivative_reference(std::span<const double> y, double T,
                                         const DerivativeKernel& k) {
  const size_t n = y.size(), h = k.q.size();
  std::vector<double> r(n, nan);
  if (n == 0) return r;
  double past = y[0] / (1 - k.lambda);  // y(0) held before the recording
  for (size_t i = 0; i < n; ++i) {
    if (i > 0) past = y[i] + k.lambda * past;
    if (i + h >= n) continue;
    double fut = 0;
    for (size_t j = 0; j < h; ++j) fut += k.q[j] * y[i + 1 + j];
    r[i] = (k.a * past + fut) / T;
  }
  return r;
}

ValueKernel value_kernel(size_t h) {
  // The least-squares line through (t, y(k + t)), t = gap .. gap + h - 1, at t = 0:
  // w_t = 1/h - tm (t - tm) / S, S = sum (t - tm)^2.
  ValueKernel k;
  h = std::max<size_t>(h, 2);
  const double tm = double(k.gap) + 0.5 * double(h - 1);
  double S = 0;
  for (size_t i = 0; i < h; ++i) S += (double(k.gap + i) - tm) * (double(k.gap + i) - tm);
  k.w.resize(h);
  for (size_t i = 0; i < h; ++i) k.w[i] = 1 / double(h) - tm * (double(k.gap + i) - tm) / S;
  unit_variances(taps_of(k), k.var0, k.var1);
  return k;
}

std::vector<double> value_reference(std::span<const double> y, const ValueKernel& k) {
  const size_t n = y.size(), h = k.w.size();
  std::vector<double> r(n, nan);
  for (size_t i = 0; i + k.gap + h <= n; ++i) {
    double x = 0;
    for (size_t j = 0; j < h; ++j) x += k.w[j] * y[i + k.gap + j];
    r[i] = x;
  }
  return r;
}

Width choose_width(ReferenceKind kind, std::span<const double> y, double T, double g0, double g1,
                   size_t from, size_t to) {
  const size_t n = y.size();
  to = std::min(to, n);
  std::vector<size_t> grid;
  // x2's reference spans at most an eighth of a recording: a flat signal wants the widest, which
  // at a quarter left the last quarter unscored (a steps recording's last step); a short one
  // keeps the quarter, or it would have too few widths to choose from.
  const size_t reach = kind == ReferenceKind::derivative && n >= 256 ? 8 : 4;
  for (double g = 4; g <= 1024 && size_t(g) * reach < n; g *= std::sqrt(2.0))
    if (grid.empty() || size_t(std::lround(g)) != grid.back())
      grid.push_back(size_t(std::lround(g)));
  if (grid.size() < 3 || from >= to) return {grid.empty() ? 4 : grid.front(), 0};
  // The references on a stride of samples (the criterion is a mean: 20000 points are plenty),
  // NaN where a reference would reach past `to`.
  const size_t stride = std::max<size_t>(1, (to - from) / 20000);
  std::vector<Taps> taps;
  std::vector<std::vector<double>> r(grid.size());
  for (size_t g = 0; g < grid.size(); ++g) {
    if (kind == ReferenceKind::derivative) {
      const DerivativeKernel k = derivative_kernel(grid[g]);
      taps.push_back(taps_of(k, T));
      double past = y[0] / (1 - k.lambda);
      for (size_t i = 0; i < to; ++i) {
        if (i > 0) past = y[i] + k.lambda * past;
        if (i < from || (i - from) % stride != 0) continue;
        if (i + k.q.size() >= to) {
          r[g].push_back(nan);
          continue;
        }
        double fut = 0;
        for (size_t j = 0; j < k.q.size(); ++j) fut += k.q[j] * y[i + 1 + j];
        r[g].push_back((k.a * past + fut) / T);
      }
    } else {
      const ValueKernel k = value_kernel(grid[g]);
      taps.push_back(taps_of(k));
      for (size_t i = from; i < to; i += stride) {
        if (i + k.gap + k.w.size() > to) {
          r[g].push_back(nan);
          continue;
        }
        double x = 0;
        for (size_t j = 0; j < k.w.size(); ++j) x += k.w[j] * y[i + k.gap + j];
        r[g].push_back(x);
      }
    }
  }
  Width best{grid.front(), std::numeric_limits<double>::infinity()};
  // The pair (h / 2, h) is two steps of the grid apart.
  for (size_t g = 2; g < grid.size(); ++g) {
    const std::vector<double>& a = r[g];
    const std::vector<double>& b = r[g - 2];
    double sd = 0;
    size_t used = 0;
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
      if (std::isfinite(a[i]) && std::isfinite(b[i])) {
        sd += (a[i] - b[i]) * (a[i] - b[i]);
        ++used;
      }
    if (used == 0) break;
    sd /= double(used);
    const double vd = variance(taps[g], &taps[g - 2], g0, g1);
    const double db = taps[g].b - taps[g - 2].b;
    const double bias2 = std::max(0.0, sd - vd) * taps[g].b * taps[g].b / (db * db);
    const double mse = bias2 + variance(taps[g], nullptr, g0, g1);
    if (mse < best.rmse) best = {grid[g], mse};
    if (mse > 4 * best.rmse) break;
  }
  best.rmse = std::isfinite(best.rmse) ? std::sqrt(best.rmse) : 0.0;
  return best;
}

}  // namespace qsmf::tune
