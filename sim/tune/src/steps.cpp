#include "qsmf/tune/steps.hpp"

#include <cmath>

namespace qsmf::tune {

namespace {

// Where in [lo, hi] the readings split best into `before` and `after` (least absolute error over
// the readings alone: the level where they are masked is an interpolation across the jump). The
// level's median moves one or two samples off the readings' own jump.
size_t split_at(std::span<const double> y, std::span<const uint8_t> kept, size_t lo, size_t hi,
                double before, double after) {
  size_t first = lo, last = lo;  // the splits of least cost: they differ by masked samples only
  double best_cost = HUGE_VAL;
  for (size_t j = lo; j <= hi; ++j) {
    double cost = 0;
    for (size_t i = lo; i < hi; ++i)
      if (kept[i]) cost += std::fabs(y[i] - (i < j ? before : after));
    if (cost < best_cost)
      best_cost = cost, first = last = j;
    else if (cost == best_cost)
      last = j;
  }
  return first + (last - first) / 2;
}

}  // namespace

std::vector<Step> find_steps(std::span<const double> u, std::span<const uint8_t> kept,
                             std::span<const double> level, double scale, double lattice,
                             size_t half) {
  std::vector<Step> steps;
  const size_t w = half + 1;  // level[k - w] and level[k + w - 1] see only one side of k
  const size_t m = 2 * w;     // how far either side must be flat
  const size_t n = level.size();
  const double least = std::fmax(8 * scale, 4 * lattice);
  // Without noise or lattice nothing tells a jump from a reading's own change.
  if (n < 2 * (w + m) + 1 || !(least > 0)) return steps;
  for (size_t k = w + m; k + w - 1 + m < n; ++k) {
    const double before = level[k - w], after = level[k + w - 1];
    const double jump = after - before;
    if (!(std::fabs(jump) > least)) continue;
    // Made for at least half within 3 samples: the median splits a jump in two where a sample
    // at it is masked (and interpolated); a ramp as steep moves a quarter of it there.
    if (!(std::fabs(level[k + 1] - level[k - 2]) >= 0.5 * std::fabs(jump))) continue;
    const double flat = 0.2 * std::fabs(jump);
    bool flat_sides = true;
    for (size_t i = 1; i <= m && flat_sides; ++i)
      flat_sides = std::fabs(level[k - w - i] - before) <= flat &&
                   std::fabs(level[k + w - 1 + i] - after) <= flat;
    if (!flat_sides) continue;
    const size_t lo = k - w + 1, hi = k + w - 1;
    // A move as fast leaves readings on its way (a minimum-jerk move of 10 samples passes every
    // test above); a jump leaves none but noise: two readings between the sides, clear of both,
    // are a move.
    const double margin = std::fmax(3 * scale, 0.5 * lattice);
    const double low = std::fmin(before, after) + margin, high = std::fmax(before, after) - margin;
    size_t between = 0;
    // (Every finite sample, kept or flagged: the mask flags a fast move's readings as often.)
    for (size_t i = lo; i < hi; ++i) between += u[i] > low && u[i] < high;
    if (between >= 2) continue;
    steps.push_back({split_at(u, kept, lo, hi, before, after), jump, before, after, lo, hi});
    k += 2 * w;  // one step per jump (the level's sides overlap the next k otherwise)
  }
  return steps;
}

std::vector<double> without_steps(std::span<const double> y, std::span<const Step> steps,
                                  std::span<const uint8_t> kept) {
  std::vector<double> out(y.begin(), y.end());
  if (!kept.empty())
    for (const Step& s : steps)
      for (size_t i = s.lo; i < s.hi && i < out.size(); ++i)
        if (!kept[i]) out[i] = i < s.at ? s.before : s.after;
  double taken = 0;
  size_t s = 0;
  for (size_t k = 0; k < out.size(); ++k) {
    while (s < steps.size() && steps[s].at <= k) taken += steps[s++].jump;
    out[k] -= taken;
  }
  return out;
}

}  // namespace qsmf::tune
