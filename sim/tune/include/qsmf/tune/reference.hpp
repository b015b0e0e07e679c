#pragma once
// The references some scores compare the filter's output with: linear estimates of the truth
// from the readings y around each sample (y = the sample where kept, the level where masked), and
// the choice of their width from the recording itself. See score.hpp for how x2 is scored against
// its reference and tune.hpp for where each is used; docs/tuning.md has the measurements.
//
// x2's reference (the objective `derivative`):
//   r(k) = (a sum_{i>=0} lambda^i y(k-i) + sum_{j=1..h} q_j y(k+j)) / T,
// exact for quadratics (sum w = 0, sum w t = 1, sum w t^2 = 0 over the offsets t), with the least
// variance for white noise given the past's shape. The past is an exponential so that its Stein
// term follows the filter through one tangent (score.hpp); a finite past would cost one tangent
// per tap. At the same variance its bias (the truth's third derivative times
// b3 = sum w t^3 / 6) is about a tenth of a future-only quadratic fit's.
//
// x1's reference for inputs on a lattice (the objective `value` where Stein's identity fails):
//   r0(k) = sum_{j=2..h+1} w_j y(k+j),
// the value at k of a straight line fitted to the readings 2 to h+1 ahead: it shares no noise
// with x1(k), even noise correlated at lag 1, so (x1(k) - r0(k))^2 estimates x1's squared error
// plus the reference's own (a constant) without any assumption on the noise's distribution. Its
// bias is the truth's second derivative times b2 = sum w t^2 / 2.
//
// The width: of h on a grid growing by sqrt 2, the one whose reference has the least mean square
// error against the truth as the data tell it. The noise part is known (the kernel's weights and
// the noise's g0, g1); the bias is read off the difference of the references of widths h / 2 and
// h: r_h - r_h/2 = (b(h) - b(h/2)) s''' T^2 (or s'' T^2) + their noise, so that
//   bias(h)^2 ~ (mean (r_h - r_h/2)^2 - Var(nu_h - nu_h/2)) b(h)^2 / (b(h) - b(h/2))^2.
// Comparing with the wider 2h instead underestimates the bias once both flatten the signal's
// features (tried first: ultrasonic recordings got 3.6 s where 0.45 s was right); past the first
// clear minimum (an estimate 4 times the best so far) the grid is not followed further.
#include <cstddef>
#include <span>
#include <vector>

namespace qsmf::tune {

// x2's kernel: the past weight a lambda^i (i >= 0), the future weights q_j (j = 1..h), in
// periods (r multiplies by 1 / T). Var nu = (g0 var0 + g1 var1) / T^2.
struct DerivativeKernel {
  double a = 0, lambda = 0;
  std::vector<double> q;
  double var0 = 0, var1 = 0;
};
// The least-variance kernel exact for quadratics whose past decays with time constant
// -1 / ln(lambda) = h / 2 periods and whose future spans h periods.
DerivativeKernel derivative_kernel(size_t h);
// r(k) for every sample of y (the past starts from y(0) held before it). Where the future runs
// past the end (the last h samples) r is NaN: those are not to be scored.
std::vector<double> derivative_reference(std::span<const double> y, double T,
                                         const DerivativeKernel& kernel);

// x1's lattice reference: the weights w_j of y(k + gap + j), j = 0..h-1. Var = g0 var0 + g1 var1.
struct ValueKernel {
  size_t gap = 2;
  std::vector<double> w;
  double var0 = 0, var1 = 0;
};
ValueKernel value_kernel(size_t h);
// r0(k) for every sample of y; NaN where the future runs past the end.
std::vector<double> value_reference(std::span<const double> y, const ValueKernel& kernel);

enum class ReferenceKind : unsigned char { value, derivative };

struct Width {
  size_t h = 0;
  double rmse = 0;  // the reference's estimated RMSE against the truth (or its derivative)
};

// The width of the reference of `kind` for y, judged over [from, to) (the references must not
// reach past `to`: the caller leaves out the end where the mask cannot judge); g1 = 0 for noise
// taken as white.
Width choose_width(ReferenceKind kind, std::span<const double> y, double T, double g0, double g1,
                   size_t from, size_t to);

}  // namespace qsmf::tune
