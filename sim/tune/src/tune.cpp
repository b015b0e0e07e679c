#include "qsmf/tune/tune.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "qsmf/tune/kalman_ratio.hpp"
#include "qsmf/tune/mask.hpp"
#include "qsmf/tune/noise.hpp"
#include "qsmf/tune/score.hpp"
#include "qsmf/tune/steps.hpp"

namespace qsmf::tune {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

std::string num(double x, int digits = 3) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

void check_options(double T, const Options& o) {
  if (!(std::isfinite(T) && T > 0)) throw Error("T must be finite and > 0, got " + num(T, 17));
  if (o.alphas.empty()) throw Error("no alpha to try");
  for (double a : o.alphas)
    if (!(std::isfinite(a) && a >= 1))
      throw Error("every alpha must be finite and >= 1, got " + num(a, 17));
  if (!(o.warmup_fraction >= 0 && o.warmup_fraction <= 0.5))
    throw Error("warmup_fraction must be in [0, 0.5]");
  if (!(o.hampel_threshold > 0)) throw Error("hampel_threshold must be > 0");
  if (o.hampel_half_window < 1 || o.hampel_level_half_window < 1)
    throw Error("Hampel windows must be >= 1");
  if (o.range &&
      !(std::isfinite(o.range->lo) && std::isfinite(o.range->hi) && o.range->lo < o.range->hi))
    throw Error("range needs finite LO < HI");
  for (double s : o.sentinels)
    if (!std::isfinite(s)) throw Error("a sentinel must be a finite number");
}

double quantile(std::vector<double> v, double q) {
  const size_t i = std::min(v.size() - 1, size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(i), v.end());
  return v[i];
}

// Delay (s) of y behind x over [from, to): the integer d in [0, dmax] minimising the mean of
// (y(k) - x(k - d))^2, refined by the vertex of the parabola through it and its neighbours.
// The cost is tried at 0 and at lags growing by 25 %, then the bracket around the best of those
// is narrowed by ternary search (the cost is unimodal near its minimum): a few dozen passes
// instead of dmax.
double lag_behind(const std::vector<double>& y, const std::vector<double>& x, size_t from,
                  size_t to, size_t dmax, double T) {
  auto cost = [&](size_t d) {
    double s = 0;
    size_t n = 0;
    for (size_t k = std::max(from, d); k < to; ++k, ++n) s += (y[k] - x[k - d]) * (y[k] - x[k - d]);
    return n ? s / double(n) : inf;
  };
  std::vector<size_t> grid{0};
  for (double g = 1; g <= double(dmax); g *= 1.25)
    if (size_t(g) != grid.back()) grid.push_back(size_t(g));
  size_t bi = 0;
  std::vector<double> gc(grid.size());
  for (size_t i = 0; i < grid.size(); ++i) {
    gc[i] = cost(grid[i]);
    if (gc[i] < gc[bi]) bi = i;
  }
  size_t lo = bi > 0 ? grid[bi - 1] : 0, hi = bi + 1 < grid.size() ? grid[bi + 1] : grid[bi];
  while (hi - lo > 2) {
    const size_t m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (cost(m1) <= cost(m2))
      hi = m2;
    else
      lo = m1;
  }
  size_t best = lo;
  for (size_t d = lo + 1; d <= hi; ++d)
    if (cost(d) < cost(best)) best = d;
  double frac = 0;
  if (best > 0 && best < dmax) {
    const double cm = cost(best - 1), c0 = cost(best), cp = cost(best + 1);
    const double den = cm - 2 * c0 + cp;
    if (den > 0) frac = 0.5 * (cm - cp) / den;
  }
  return (double(best) + frac) * T;
}

// The spacing of the lattice the sorted distinct values v lie on: the smallest gap between
// neighbours, if 95 % of the gaps are whole multiples of it (to 1 %); else 0. Gaps below
// 1e-9 of the range R are rounding, not a lattice.
double quantisation_step(const std::vector<double>& v, double R) {
  if (v.size() < 3 || !(R > 0)) return 0;
  double d = inf;
  for (size_t i = 1; i < v.size(); ++i)
    if (const double g = v[i] - v[i - 1]; g > 1e-9 * R) d = std::min(d, g);
  if (!std::isfinite(d)) return 0;
  size_t on = 0;
  for (size_t i = 1; i < v.size(); ++i) {
    const double m = (v[i] - v[i - 1]) / d;
    if (std::fabs(m - std::round(m)) < 0.01) ++on;
  }
  return double(on) >= 0.95 * double(v.size() - 1) ? d : 0.0;
}

// "0.4 s" for n samples at T.
std::string seconds(size_t n, double T) { return num(double(n) * T, 3) + " s"; }

// Step 1's guard: the mask and the noise estimate need enough finite samples to work with.
void require_enough_finite(std::span<const double> u, double T, const Options& o, Diagnostics& dg) {
  for (double x : u)
    if (!std::isfinite(x)) ++dg.nonfinite;
  const size_t finite = u.size() - dg.nonfinite;
  if (finite < o.min_samples)
    throw Error("too few samples: " + std::to_string(finite) + " finite (" + seconds(finite, T) +
                " at T = " + num(T, 4) + " s), the tuner needs at least " +
                std::to_string(o.min_samples) + ": record at least " +
                seconds(o.min_samples - finite, T) + " more, and " + seconds(o.short_readings, T) +
                " (" + std::to_string(o.short_readings) +
                " samples) of the motion the filter must follow for a choice to rely on");
}

// The mask (tune.hpp step 1) and the two views of it the later steps read.
struct Classified {
  Mask mask;
  std::vector<uint8_t> keep;        // per sample: 1 for a reading
  std::vector<double> kept_values;  // the readings, in order
};

// Masks the samples and counts each class into dg; refuses a recording with too few readings
// left to score.
Classified classify_samples(std::span<const double> u, double T, const Options& o,
                            Diagnostics& dg) {
  const size_t n = u.size();
  Classified c{make_mask(u, o), std::vector<uint8_t>(n), {}};
  const Mask& m = c.mask;
  dg.sentinel = m.count(SampleClass::sentinel);
  dg.out_of_range = m.count(SampleClass::out_of_range);
  dg.impulses = m.count(SampleClass::impulse);
  dg.impulse_fraction = double(dg.impulses) / double(n);
  dg.sentinel_fraction = double(dg.sentinel) / double(n);
  dg.hampel_half_window = m.half_window;
  size_t run = 0;
  for (size_t k = 0; k < n; ++k) {
    c.keep[k] = m.cls[k] == SampleClass::kept;
    if (c.keep[k]) c.kept_values.push_back(u[k]);
    run = c.keep[k] ? 0 : run + 1;
    dg.longest_burst = std::max(dg.longest_burst, run);
  }
  dg.longest_burst_s = double(dg.longest_burst) * T;
  if (c.kept_values.size() < o.min_kept)
    throw Error("every sample is masked but " + std::to_string(c.kept_values.size()) + " (" +
                std::to_string(dg.nonfinite) + " not finite, " + std::to_string(dg.sentinel) +
                " sentinels, " + std::to_string(dg.out_of_range) + " out of range, " +
                std::to_string(dg.impulses) + " impulses): the tuner needs at least " +
                std::to_string(o.min_kept) + " readings (at this rate, " + seconds(o.min_kept, T) +
                " of them)");
  return c;
}

// How many samples at either end the Hampel windows have shrunk to a few samples over and cannot
// tell an impulse: the noise is estimated between the two edges, the score stops short of the
// last. The wide median's half window is the one the mask settled on, which grows beyond
// Options::hampel_half_window under dense bursts (until issue 20 the edge was the option's, and
// the score took the unmasked impulses of the last window for readings: bursts-dense seed 101 of
// the validation came out at 2.1 times the oracle).
size_t hampel_edge(const Options& o, const Mask& m, size_t n) {
  return std::min(std::max(o.hampel_half_window, m.half_window), n / 4);
}

// The scored window: after the warm-up, and short of the last edge.
ScoreSetup scored_window(std::span<const double> u, double T, const Mask& m, const Options& o,
                         size_t edge) {
  const size_t n = u.size();
  ScoreSetup setup;
  setup.u = u;
  setup.T = T;
  setup.cls = m.cls;
  setup.level = m.level;
  setup.from = std::max<size_t>(1, size_t(std::ceil(o.warmup_fraction * double(n))));
  setup.to = n - edge;
  return setup;
}

// Step 2, with what dg reports of it: the noise's level, its lag-1 correlation (and whether the
// score corrects for it) and whether it looks white.
NoiseEstimate describe_noise(std::span<const double> u, const std::vector<uint8_t>& keep,
                             size_t edge, double correlation_threshold, Diagnostics& dg) {
  const NoiseEstimate noise = estimate_noise(u, keep, edge, u.size() - edge);
  dg.noise_sigma = std::sqrt(noise.gamma0);
  dg.noise_rho1 = noise.rho1();
  dg.noise_correlated = std::fabs(dg.noise_rho1) >= correlation_threshold;
  // The noise looks white where its lags 2 and 3 are small and lag 1 is small or corrected.
  const double t = correlation_threshold;
  dg.residual_rho1 = noise.rho[1];
  dg.residual_rho2 = noise.rho[2];
  dg.residual_rho3 = noise.rho[3];
  dg.residual_white = (std::fabs(noise.rho[1]) < t || dg.noise_correlated) &&
                      std::fabs(noise.rho[2]) < t && std::fabs(noise.rho[3]) < t;
  return noise;
}

double sqr(double x) { return x * x; }

// What the references read (reference.hpp): the sample where kept, the level where masked.
std::vector<double> readings_or_level(std::span<const double> u, const Classified& c) {
  std::vector<double> y(u.size());
  for (size_t k = 0; k < u.size(); ++k) y[k] = c.keep[k] ? u[k] : c.mask.level[k];
  return y;
}

// The searched range of c = F T^2, in exponents e of c = c_hi 10^-e, 0 <= e <= decades.
struct SearchRange {
  double c_hi = 0, decades = 0;
  double c_at(double e) const { return c_hi * std::pow(10.0, -e); }
  double exponent(double c) const { return std::log10(c_hi / c); }
  bool contains(double e) const { return e >= -1e-9 && e <= decades + 1e-9; }
};

// R: the kept values' 1st to 99th percentile.
double kept_range(const std::vector<double>& kept_values) {
  return quantile(kept_values, 0.99) - quantile(kept_values, 0.01);
}

// From moving the signal's range R once over the whole recording (c = R / N^2) to jumping it in
// one sample (c = R). A recording without range or noise still gets one: the size of its
// median, at least 1.
SearchRange search_range(const std::vector<double>& kept_values, size_t n, double T,
                         Diagnostics& dg) {
  const double R = kept_range(kept_values);
  dg.signal_range = R;
  double Reff = std::max(R, 6 * dg.noise_sigma);
  if (!(Reff > 0)) Reff = std::max(1.0, std::fabs(quantile(kept_values, 0.5)));
  SearchRange range;
  range.decades = 2 * std::log10(double(n));
  range.c_hi = Reff;
  const double c_lo = Reff * std::pow(10.0, -range.decades);
  dg.F_min = c_lo / (T * T);
  dg.F_max = range.c_hi / (T * T);
  return range;
}

// The coarse pass's alphas: the sorted list's first and last and two between, evenly in log
// alpha ({1, 2, 4, 8} of the default list).
std::vector<double> coarse_alphas_of(const std::vector<double>& alphas) {
  std::vector<double> coarse;
  const double l0 = std::log(alphas.front()), l1 = std::log(alphas.back());
  for (double f : {0.0, 1.0 / 3, 2.0 / 3, 1.0}) {
    const double want = l0 + f * (l1 - l0);
    double pick = alphas.front();
    for (double a : alphas)
      if (std::fabs(std::log(a) - want) < std::fabs(std::log(pick) - want)) pick = a;
    if (coarse.empty() || coarse.back() != pick) coarse.push_back(pick);
  }
  return coarse;
}

// Each alpha's best c differs (alpha = 1 wants about ten times less c than alpha = 4 on Gaussian
// noise), so every alpha's fine pass starts from the coarse best of the coarse alpha nearest to
// it in log alpha.
double nearest_coarse_alpha(const std::vector<double>& coarse, double a) {
  size_t best = 0;
  for (size_t i = 1; i < coarse.size(); ++i)
    if (std::fabs(std::log(coarse[i] / a)) < std::fabs(std::log(coarse[best] / a))) best = i;
  return coarse[best];
}

// One candidate of the search: exponent e (c = c_hi 10^-e), alpha, hold the sentinels.
struct Point {
  double e, alpha;
  bool hold;
  double ratio = 0;  // > 0: the velocity stage with this Kalman ratio, scored for its velocity
};

struct Choice {
  double c = 0, alpha = 0;
  bool hold = false;
  double score = inf;  // what the search ranks by (the objective's)
  double s1 = inf;     // the estimate of x1's mean square error
  double s2 = inf;     // of x2's (inf where x2 was not scored); the stage's velocity's with ratio
  double ratio = 0;    // the velocity stage's Kalman ratio (0: qsmf's own x2)
};

// What every pass of the search scores its points against.
struct Search {
  const ScoreSetup& setup;
  const NoiseEstimate& noise;
  bool correlated;  // score with the lag-1 correction
  Score score;
  Objective objective;  // value or derivative: what `score` ranks (both runs one search of each)
  const DerivativeKernel* kernel;  // x2's reference (with setup.dref)
  double s1_offset;                // subtracted from x1's score (the lattice reference's noise)
  SearchRange range;
  std::vector<bool> ways;      // the ways of feeding the sentinels tried: raw, and held if any
  std::vector<double> alphas;  // sorted
  std::vector<double> coarse_alphas;
};

// Scores the points in one pass over the data; `scored` counts the candidates.
std::vector<Choice> score_points(const Search& s, const std::vector<Point>& pts, size_t& scored) {
  const double T = s.setup.T;
  std::vector<Candidate> cands;
  for (const Point& p : pts)
    cands.push_back({s.range.c_at(p.e) / (T * T), p.alpha, p.hold, p.ratio});
  std::vector<CandidateSums> sums(cands.size());
  score_candidates(s.setup, cands, sums);
  scored += cands.size();
  std::vector<Choice> got(cands.size());
  for (size_t i = 0; i < cands.size(); ++i) {
    const double s1 = (s.score == Score::sure ? sure_score(sums[i], s.noise, s.correlated)
                                              : prediction_score(sums[i], s.noise, s.correlated)) -
                      s.s1_offset;
    const double s2 = s.setup.dref.empty()           ? inf
                      : s.score == Score::prediction ? ahead_score(sums[i])
                      : cands[i].ratio > 0
                          ? sure_score_stage(sums[i], s.noise, s.correlated, T, *s.kernel)
                          : sure_score_d(sums[i], s.noise, s.correlated, T, *s.kernel);
    got[i] = {cands[i].F * T * T,
              cands[i].alpha,
              cands[i].hold_sentinels,
              s.objective == Objective::derivative ? s2 : s1,
              s1,
              s2,
              cands[i].ratio};
  }
  return got;
}

// The best of v held (or not) with alpha a (0: any alpha); score +inf where there is none.
Choice best_of(bool hold, double a, const std::vector<Choice>& v) {
  Choice b;
  for (const Choice& c : v)
    if (c.hold == hold && (a == 0 || c.alpha == a) && c.score < b.score) b = c;
  return b;
}

// The coarse pass: 3 points per decade over the whole range for the coarse alphas.
std::vector<Point> coarse_points(const Search& s) {
  std::vector<Point> pts;
  for (bool h : s.ways)
    for (double e = 0; e <= s.range.decades + 1e-9; e += 1.0 / 3)
      for (double a : s.coarse_alphas) pts.push_back({e, a, h});
  return pts;
}

// The middle pass: 12 per decade over +-1/4 decade for every alpha, around the coarse best of
// its nearest coarse alpha; only for a way of feeding the sentinels whose coarse best is within
// 20 % of the other's score (a way that is clearly worse is not refined).
std::vector<Point> middle_points(const Search& s, const std::vector<Choice>& coarse) {
  const double coarse_best =
      std::min(best_of(false, 0, coarse).score, best_of(true, 0, coarse).score);
  if (!std::isfinite(coarse_best))
    throw Error("no candidate (F, alpha) is valid for this T and signal range");
  std::vector<Point> pts;
  for (bool h : s.ways) {
    if (best_of(h, 0, coarse).score > 1.2 * coarse_best + 1e-300) continue;
    for (double a : s.alphas) {
      const Choice from = best_of(h, nearest_coarse_alpha(s.coarse_alphas, a), coarse);
      if (!std::isfinite(from.score)) continue;
      for (int i = -3; i <= 3; ++i)
        if (const double e = s.range.exponent(from.c) + i / 12.0; s.range.contains(e))
          pts.push_back({e, a, h});
    }
  }
  return pts;
}

// The fine pass: 48 per decade over +-1/16 decade around the two best (alpha, way) pairs so far.
std::vector<Point> fine_points(const Search& s, const std::vector<Choice>& middle) {
  std::vector<Choice> pairs;  // the best of each (alpha, way)
  for (bool h : s.ways)
    for (double a : s.alphas)
      if (const Choice b = best_of(h, a, middle); std::isfinite(b.score)) pairs.push_back(b);
  std::sort(pairs.begin(), pairs.end(),
            [](const Choice& x, const Choice& y) { return x.score < y.score; });
  std::vector<Point> pts;
  for (size_t i = 0; i < pairs.size() && i < 2; ++i)
    for (int j = -3; j <= 3; ++j)
      if (const double e = s.range.exponent(pairs[i].c) + j / 48.0; j != 0 && s.range.contains(e))
        pts.push_back({e, pairs[i].alpha, pairs[i].hold});
  return pts;
}

// Steps 3 to 5: coarse to fine in log10(c), both ways of feeding the sentinels side by side.
// Returns every choice scored.
std::vector<Choice> search_choices(const Search& s, size_t& scored) {
  const std::vector<Choice> coarse = score_points(s, coarse_points(s), scored);
  const std::vector<Choice> middle = score_points(s, middle_points(s, coarse), scored);
  const std::vector<Choice> fine = score_points(s, fine_points(s, middle), scored);
  std::vector<Choice> all = coarse;
  all.insert(all.end(), middle.begin(), middle.end());
  all.insert(all.end(), fine.begin(), fine.end());
  return all;
}

// The velocity stage's search (objective derivative): the stage's velocity scored as x2 is
// (score.hpp: the same reference, the Stein terms through the Kalman filter's tangent), over the
// Kalman ratio, as Kalata's index Lambda = ratio T^2, and over qsmf's c and alpha, the sentinels
// fed as x2's choice feeds them (so that one qsmf-filter command serves either). Coordinate-wise
// from x2's choice: Lambda from 1e-8 to 1000 at 2 per decade at x2's c and at 10 to 10^4 times
// it (each decade); at the best Lambda, c at 3 per decade from 10 times below x2's to 10^4 times
// above for the coarse alphas (qsmf before a Kalman filter need only keep the impulses out, so
// its best c lies above x2's: on the spiky encoder velocity from 400 to 5600 times above, beyond
// 1000 times on 4 of the 12 recordings of the validation); then Lambda +-1/2 decade at 8 per
// decade and c +-1/4 decade at 12 per decade for every alpha; then Lambda +-1/8 decade at 32 and
// c +-1/16 decade at 48 per decade.
Choice search_stage(const Search& s, const Choice& x2, size_t& scored) {
  const double T2 = s.setup.T * s.setup.T;
  constexpr double l_lo = -8, l_hi = 3 - 1e-9;  // log10 Lambda (kalman_cv.hpp's domain)
  auto ratio_of = [&](double l) { return std::pow(10.0, l) / T2; };
  auto improve = [&](const std::vector<Point>& pts, Choice b) {
    for (const Choice& c : score_points(s, pts, scored))
      if (c.score < b.score) b = c;
    return b;
  };
  const double e0 = s.range.exponent(x2.c);
  std::vector<Point> pts;
  constexpr double above = 4;  // decades of c above x2's
  for (double de = 0; de >= -above - 1e-9; de -= 1)
    if (s.range.contains(e0 + de))
      for (double l = l_lo; l <= l_hi; l += 0.5)
        pts.push_back({e0 + de, x2.alpha, x2.hold, ratio_of(l)});
  Choice b = improve(pts, Choice{});
  if (!std::isfinite(b.score)) return b;
  pts.clear();
  for (double e = e0 - above; e <= e0 + 1 + 1e-9; e += 1.0 / 3)
    if (s.range.contains(e))
      for (double a : s.coarse_alphas) pts.push_back({e, a, x2.hold, b.ratio});
  b = improve(pts, b);
  for (const auto& [dl, de] : {std::pair{1.0 / 8, 1.0 / 12}, std::pair{1.0 / 32, 1.0 / 48}}) {
    const double eb = s.range.exponent(b.c), lb = std::log10(b.ratio * T2);
    pts.clear();
    for (int i = -4; i <= 4; ++i)
      if (const double l = lb + i * dl; i != 0 && l >= l_lo && l <= l_hi)
        pts.push_back({eb, b.alpha, x2.hold, ratio_of(l)});
    const bool every_alpha = dl > 0.1;
    for (double a : every_alpha ? s.alphas : std::vector<double>{b.alpha})
      for (int i = -3; i <= 3; ++i)
        if (const double e = eb + i * de; (i != 0 || a != b.alpha) && s.range.contains(e))
          pts.push_back({e, a, x2.hold, b.ratio});
    b = improve(pts, b);
  }
  return b;
}

// The gated stage's search (Options::gated_stage): its velocity scored as the stage's is, the
// gate as G sigma (sigma the noise's, on a lattice at least the step's rounding error, G from 2
// to 30), coordinate-wise. qsmf here only says
// which samples are readings, so its best c can lie far from x2's (measured 0.001 to 10^4
// times it); the Kalman filter sees the readings, so its Lambda starts where the prediction
// error method (kalman_ratio, over the mask) puts it. First c at 3 per decade from 10 times
// below x2's to 10^4 times above for the coarse alphas and G in {3, 12}; then at the best c and
// alpha Lambda from 1e-5 to 10 at 2 per decade for every G in {2, 3, 4, 6, 8, 12, 20, 30}; then
// c +-1/4 decade at 12 per decade for every alpha and Lambda +-1/2 decade at 16 per decade.
// (G in {3, 6, 12, 30} first and Lambda at 4 per decade, 465 candidates against 273 on the
// bench, gave the same medians to 0.005 on the recommended classes in 1.2 times the time.)
VelocityChoice::Gated search_gated(const Search& s, const Choice& x2, double lambda0, double sigma,
                                   size_t& scored, double& score) {
  const double T = s.setup.T, T2 = T * T;
  struct P {
    double e, alpha, l, G;
  };
  P best{0, 0, 0, 0};
  double best_score = inf;
  // A candidate whose gate refuses more readings in a row than twice the reference's span is
  // not taken: its velocity is a coast there, not the readings', and the score, whose reference
  // cannot see past its span, judges a coast at the velocity before a step as good (steps-spikes:
  // runs of 2200-3200 readings, the whole recording after the first step, at 3-6 spans; every
  // recommended class's choice: at most 49, 1.07 spans; at least 64 readings, for narrow
  // references).
  const size_t max_coast = std::max<size_t>(2 * s.kernel->q.size(), 64);
  auto improve = [&](const std::vector<P>& ps) {
    std::vector<Candidate> cands;
    for (const P& p : ps)
      cands.push_back(
          {s.range.c_at(p.e) / T2, p.alpha, x2.hold, std::pow(10.0, p.l) / T2, p.G * sigma});
    std::vector<CandidateSums> sums(cands.size());
    score_candidates(s.setup, cands, sums);
    scored += cands.size();
    for (size_t i = 0; i < cands.size(); ++i) {
      if (sums[i].stage.longest_coast > max_coast) continue;
      const double sc = sure_score_stage(sums[i], s.noise, s.correlated, T, *s.kernel);
      if (sc < best_score) best_score = sc, best = ps[i];
    }
  };
  const double e0 = s.range.exponent(x2.c);
  const double l0 = std::clamp(std::log10(lambda0), -5.0, 1.0);
  std::vector<P> ps;
  for (double e = e0 - 4; e <= e0 + 1 + 1e-9; e += 1.0 / 3)
    if (s.range.contains(e))
      for (double a : s.coarse_alphas)
        for (double G : {3.0, 12.0}) ps.push_back({e, a, l0, G});
  improve(ps);
  VelocityChoice::Gated g;
  if (!std::isfinite(best_score)) return g;
  ps.clear();
  for (double l = -5; l <= 1 + 1e-9; l += 0.5)
    for (double G : {2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 20.0, 30.0})
      ps.push_back({best.e, best.alpha, l, G});
  improve(ps);
  const P b = best;
  ps.clear();
  for (double a : s.alphas)
    for (int i = -3; i <= 3; ++i)
      if (const double e = b.e + i / 12.0; s.range.contains(e)) ps.push_back({e, a, b.l, b.G});
  for (int j = -8; j <= 8; ++j)
    if (j != 0) ps.push_back({b.e, b.alpha, b.l + j / 16.0, b.G});
  improve(ps);
  g.F = std::strtod(num(s.range.c_at(best.e) / T2, 4).c_str(), nullptr);
  g.alpha = best.alpha;
  g.ratio = std::strtod(num(std::pow(10.0, best.l) / T2, 4).c_str(), nullptr);
  g.gate = std::strtod(num(best.G * sigma, 4).c_str(), nullptr);
  g.expected_rmse = std::sqrt(std::max(0.0, best_score));
  score = best_score;
  return g;
}

// F as the result gives it: four significant digits (the search's resolution is 1/48 decade,
// 5 %, so more would only make every format print a long tail).
double rounded_F(double c, double T) { return std::strtod(num(c / (T * T), 4).c_str(), nullptr); }

double root(double ms) { return std::sqrt(std::max(0.0, ms)); }

Pick setting_of(const Choice& ch, double T) {
  return {rounded_F(ch.c, T), ch.alpha, ch.hold, root(ch.s1), root(ch.s2)};
}

// The recommendation: the best choice of the better way (raw on a tie), into r with its
// expected RMSEs and, with sentinels, the best of each way's (in the objective's output: x2 for
// the objective derivative, x1 otherwise).
Choice pick_choice(const std::vector<Choice>& all, bool both_ways, Result& r) {
  Diagnostics& dg = r.diag;
  const Choice raw = best_of(false, 0, all), held = best_of(true, 0, all);
  const bool hold = both_ways && held.score < raw.score;
  const bool x2 = r.objective == Objective::derivative;
  if (r.sentinels_given) {
    dg.expected_rmse_raw = root(x2 ? raw.s2 : raw.s1);
    // No sentinel occurs: holding them is the same filter.
    dg.expected_rmse_held = both_ways ? root(x2 ? held.s2 : held.s1) : dg.expected_rmse_raw;
  }
  const Choice& ch = hold ? held : raw;
  if (!std::isfinite(ch.score) || !(ch.c > 0))
    throw Error("no candidate (F, alpha) could be scored on this recording (too short for " +
                std::string(to_string(r.objective)) + "'s score?)");
  r.F = rounded_F(ch.c, r.T);
  r.alpha = ch.alpha;
  r.hold_sentinels = hold;
  dg.expected_rmse = root(ch.s1);
  dg.expected_rmse_x2 = root(ch.s2);
  return ch;
}

// The objective both: every choice of the two searches (each scored for x1 and x2) ranked by
// the larger of its two mean square errors over each output's own best, the compromise refined
// by a fine pass around it, and both objectives' own choices kept for the result.
std::vector<Choice> compromise_choices(const Search& value, const Search& derivative,
                                       size_t& scored, Result& r) {
  std::vector<Choice> all = search_choices(value, scored);
  const std::vector<Choice> d = search_choices(derivative, scored);
  all.insert(all.end(), d.begin(), d.end());
  Choice b1, b2;
  for (const Choice& c : all) {
    if (c.s1 < b1.s1) b1 = c;
    if (c.s2 < b2.s2) b2 = c;
  }
  // The estimates can come out at or below 0 where the truth is nearly reached (a short or noise-
  // free recording): ratios are taken above a floor of a millionth of the noise's own variance.
  const double g0 = value.noise.gamma0, T = r.T;
  const double f1 = std::max(1e-6 * g0, 1e-300), f2 = std::max(1e-6 * g0 / (T * T), 1e-300);
  auto rank = [&](std::vector<Choice>& v) {
    for (Choice& c : v)
      c.score = std::max(std::max(c.s1, f1) / std::max(b1.s1, f1),
                         std::max(c.s2, f2) / std::max(b2.s2, f2));
  };
  rank(all);
  // Between the two, at every alpha: the compromise lies between the objectives' own c.
  std::vector<Point> pts;
  for (bool h : value.ways)
    for (double a : value.alphas) {
      const Choice v = best_of(h, a, all);
      if (!std::isfinite(v.score)) continue;
      const double e = value.range.exponent(v.c);
      for (int j = -4; j <= 4; ++j)
        if (const double ej = e + j / 48.0; j != 0 && value.range.contains(ej))
          pts.push_back({ej, a, h});
    }
  std::vector<Choice> fine = score_points(value, pts, scored);
  rank(fine);
  all.insert(all.end(), fine.begin(), fine.end());
  r.both.value = setting_of(b1, r.T);
  r.both.derivative = setting_of(b2, r.T);
  return all;
}

// The delay of the recommended filter's own trajectory behind the level, over the scored window.
double lag_of_choice(std::span<const double> u, const Mask& m, const ScoreSetup& setup,
                     const Result& r) {
  const std::vector<double> y = run_filter(u, m.cls, r.T, {r.F, r.alpha, r.hold_sentinels});
  return lag_behind(y, m.level, setup.from, setup.to, std::min<size_t>(2000, setup.to / 4), r.T);
}

// How many distinct values the readings take, and the lattice they lie on (0: none).
struct Lattice {
  size_t distinct = 0;
  double step = 0;
};

Lattice lattice_of(std::vector<double> kept_values, double R) {
  std::sort(kept_values.begin(), kept_values.end());
  kept_values.erase(std::unique(kept_values.begin(), kept_values.end()), kept_values.end());
  return {kept_values.size(), quantisation_step(kept_values, R)};
}

// The readings' steps (steps.hpp, into dg) and the noise (into dg), described on the readings
// without them: a jump left in its residuals reads as noise correlated at lag 1 (rho1 0.26-0.29
// on steps-spikes recordings whose noise is white). lattice: the kept values' step.
struct StepsAndNoise {
  std::vector<Step> steps;
  std::vector<double> steady;  // the samples without the steps (empty where there are none)
  NoiseEstimate noise;
  // The samples without the steps: u itself where there are none.
  std::span<const double> of(std::span<const double> u) const {
    return steps.empty() ? u : std::span<const double>(steady);
  }
};
StepsAndNoise steps_and_noise(std::span<const double> u, const Classified& c, const Options& o,
                              size_t edge, double lattice, Diagnostics& dg) {
  StepsAndNoise s;
  if (o.find_steps)
    s.steps =
        find_steps(u, c.keep, c.mask.level, c.mask.scale, lattice, o.hampel_level_half_window);
  if (!s.steps.empty()) s.steady = without_steps(u, s.steps);
  dg.steps = s.steps.size();
  s.noise = describe_noise(s.of(u), c.keep, edge, o.correlation_threshold, dg);
  return s;
}

// How far the level (the truth's estimate) moves over the readings: a still signal under noise
// spans about 4.7 sigma in its raw samples, but its level hardly moves.
double level_range(const Classified& c) {
  std::vector<double> kept_level;
  for (size_t k = 0; k < c.keep.size(); ++k)
    if (c.keep[k]) kept_level.push_back(c.mask.level[k]);
  return quantile(kept_level, 0.99) - quantile(kept_level, 0.01);
}

// Where the recording cannot support a good choice. e_best is the choice's exponent.
std::vector<std::string> warnings_for(const Result& r, const Classified& c, const ScoreSetup& setup,
                                      size_t distinct, double e_best, double decades,
                                      size_t short_readings) {
  const Diagnostics& dg = r.diag;
  std::vector<std::string> w;
  const size_t kept_scored =
      size_t(std::count(c.keep.begin() + std::ptrdiff_t(setup.from),
                        c.keep.begin() + std::ptrdiff_t(setup.to), uint8_t(1)));
  if (kept_scored < short_readings) {
    // Of a longer recording about 0.85 of the samples are scored (its first tenth is the
    // warm-up, the masked ones and the edges are not readings scored).
    const size_t more = size_t(std::ceil(double(short_readings - kept_scored) / 0.85));
    w.push_back("short recording: " + std::to_string(dg.samples) + " samples (" +
                num(double(dg.samples) * r.T, 3) + " s at T = " + num(r.T, 4) + " s), " +
                std::to_string(kept_scored) + " readings scored: record about " +
                num(double(more) * r.T, 3) + " s more of the motion the filter must follow (" +
                std::to_string(short_readings) +
                " readings); in the validation, 100 samples around the fastest motion gave 1.03 "
                "times the best RMSE (median) but up to 1.7 (x1) and 10 (x2)");
  }
  if (dg.noise_correlated)
    w.push_back("the noise is correlated at lag 1 (rho1 = " + num(dg.noise_rho1, 2) +
                "; an encoder's differenced velocity gives about -0.5): the score was corrected "
                "for it");
  if (!dg.residual_white)
    w.push_back("the noise is correlated beyond lag 1 (residual autocorrelation at lags 1, 2, 3: " +
                num(dg.residual_rho1, 2) + ", " + num(dg.residual_rho2, 2) + ", " +
                num(dg.residual_rho3, 2) +
                "; a sensor that filters before it sends?): the score corrects lag 1 only, so F "
                "may come out too high; check the choice on a plot");
  if (const double lr = level_range(c); lr < 3 * dg.noise_sigma)
    w.push_back("the signal hardly moves (its level spans " + num(lr) + " against noise " +
                num(dg.noise_sigma) +
                "): the data do not determine F; record the motion the filter must follow");
  if (dg.impulse_fraction + dg.sentinel_fraction + double(dg.out_of_range) / double(dg.samples) >
      0.3)
    w.push_back(
        "more than 30 % of the samples are masked: impulses this dense can outvote the signal in "
        "the median windows, and the filter itself is biased by them");
  if (distinct < 32)
    w.push_back("the input takes only " + std::to_string(distinct) +
                " distinct values: quantisation steps as large as the noise make qsmf's output a "
                "staircase; filter the undifferentiated quantity or use a finer sensor");
  else if (dg.lattice_score)
    w.push_back("the input moves in steps of " + num(dg.quantisation_step) +
                " (an encoder's count?), not much smaller than its noise " + num(dg.noise_sigma) +
                ": Stein's identity needs smoothly distributed noise, so x1 was scored against "
                "a line through the readings ahead instead (docs/tuning.md)");
  if (dg.steps > 0 && r.objective != Objective::value)
    w.push_back("the input jumps " + std::to_string(dg.steps) +
                (dg.steps == 1 ? " time" : " times") +
                " by many noise deviations within a sample, flat either side: x2 was scored "
                "taking each as a step, whose velocity is 0, not as a move (docs/tuning.md)");
  if (r.objective == Objective::both && !r.both.served)
    w.push_back("no single (F, alpha) keeps both x1 and x2 close to their own best (x1 " +
                num(r.both.x1_ratio) + ", x2 " + num(r.both.x2_ratio) +
                " times at the best compromise): for the value F = " + num(r.both.value.F, 4) +
                ", alpha = " + num(r.both.value.alpha) + "; for the derivative F = " +
                num(r.both.derivative.F, 4) + ", alpha = " + num(r.both.derivative.alpha));
  if (e_best < 0.25 || e_best > decades - 0.25)
    w.push_back("the best F lies on the edge of the searched range [" + num(dg.F_min) + ", " +
                num(dg.F_max) + "]: the recording does not pin it down");
  if (r.sentinels_given && dg.sentinel == 0)
    w.push_back("no sample equals a sentinel: nothing to hold");
  return w;
}

}  // namespace

const char* to_string(Objective o) {
  switch (o) {
    case Objective::value: return "value";
    case Objective::derivative: return "derivative";
    case Objective::both: return "both";
  }
  return "?";
}

Result tune(std::span<const double> u, double T, const Options& o) {
  check_options(T, o);
  Result r;
  r.T = T;
  r.objective = o.objective;
  r.sentinels_given = !o.sentinels.empty();
  Diagnostics& dg = r.diag;
  dg.samples = u.size();
  require_enough_finite(u, T, o, dg);
  const Classified c = classify_samples(u, T, o, dg);
  const size_t edge = hampel_edge(o, c.mask, u.size());
  const ScoreSetup setup = scored_window(u, T, c.mask, o, edge);
  dg.scored = setup.to - setup.from;
  const std::vector<double> y = readings_or_level(u, c);
  const Lattice lattice = lattice_of(c.kept_values, kept_range(c.kept_values));
  const StepsAndNoise sn = steps_and_noise(u, c, o, edge, lattice.step, dg);
  const std::vector<Step>& steps = sn.steps;
  const NoiseEstimate& noise = sn.noise;
  // The references must not reach into the last Hampel window (hampel_edge).
  const size_t ref_to = u.size() - std::min(u.size() / 4, c.mask.half_window);
  const double g1 = dg.noise_correlated ? noise.gamma1 : 0.0;
  const SearchRange range = search_range(c.kept_values, u.size(), T, dg);
  // x2's reference (every objective reports x2's expected error), on the readings without their
  // steps: the truth's derivative across a jump is 0, not the jump over T (steps.hpp).
  const std::vector<double> yd = steps.empty() ? y : without_steps(y, steps, c.keep);
  const Width wd =
      choose_width(ReferenceKind::derivative, yd, T, noise.gamma0, g1, setup.from, ref_to);
  const DerivativeKernel dkernel = derivative_kernel(wd.h);
  const std::vector<double> dref = derivative_reference(yd, T, dkernel);
  dg.derivative_window = wd.h;
  dg.reference_rmse = wd.rmse;
  ScoreSetup setup_d = setup;
  setup_d.dref = dref;
  setup_d.to2 = std::min(setup.to, ref_to > wd.h + 1 ? ref_to - wd.h - 1 : 0);
  setup_d.stein = true;
  setup_d.lambda = dkernel.lambda;
  if (o.score == Score::prediction) setup_d.ahead = 30;
  std::vector<bool> ways{false};
  if (r.sentinels_given && dg.sentinel > 0) ways.push_back(true);
  std::vector<double> alphas = o.alphas;
  std::sort(alphas.begin(), alphas.end());
  std::vector<double> coarse_alphas = coarse_alphas_of(alphas);
  // On a lattice (steps not much smaller than the noise) x1 is scored against the reference of
  // the readings ahead instead of by Stein's identity (reference.hpp, docs/tuning.md).
  dg.quantisation_step = lattice.step;
  dg.lattice_score = o.score == Score::sure && lattice.step > 0 && dg.noise_sigma > 0 &&
                     lattice.step >= 0.5 * dg.noise_sigma;
  std::vector<double> vref;
  std::vector<SampleClass> vcls;
  double vref_var = 0;
  ScoreSetup setup_v = setup;
  if (dg.lattice_score) {
    const Width wv = choose_width(ReferenceKind::value, y, T, noise.gamma0, g1, setup.from, ref_to);
    const ValueKernel vk = value_kernel(wv.h);
    vref = value_reference(y, vk);
    vref_var = noise.gamma0 * vk.var0 + g1 * vk.var1;
    dg.value_window = wv.h;
    // Every sample is scored against the reference as the masked ones are against the level
    // (the sentinels stay sentinels: they are held or fed as the candidate says).
    vcls.assign(c.mask.cls.begin(), c.mask.cls.end());
    for (SampleClass& x : vcls)
      if (x != SampleClass::sentinel) x = SampleClass::impulse;
    setup_v.cls = vcls;
    setup_v.level = vref;
    const size_t reach = vk.gap + vk.w.size();
    setup_v.to = std::min(setup.to, ref_to > reach ? ref_to - reach : 0);
  }
  auto search = [&](const ScoreSetup& st, Objective ob) {
    return Search{.setup = st,
                  .noise = noise,
                  .correlated = dg.noise_correlated,
                  .score = o.score,
                  .objective = ob,
                  .kernel = &dkernel,
                  .s1_offset = dg.lattice_score ? vref_var : 0.0,
                  .range = range,
                  .ways = ways,
                  .alphas = alphas,
                  .coarse_alphas = coarse_alphas};
  };
  // Scoring x2 needs the reference; the lattice score replaces x1's setup (x2's Stein terms keep
  // the mask's readings: cls2).
  ScoreSetup setup_vd = setup_d;
  setup_vd.cls2 = setup.cls;
  setup_vd.cls = setup_v.cls;
  setup_vd.level = setup_v.level;
  setup_vd.to = setup_v.to;
  const Search s = o.objective == Objective::value        ? search(setup_v, Objective::value)
                   : o.objective == Objective::derivative ? search(setup_d, Objective::derivative)
                                                          : search(setup_vd, Objective::value);
  std::vector<Choice> all;
  if (o.objective == Objective::both)
    all = compromise_choices(s, search(setup_vd, Objective::derivative), dg.candidates, r);
  else
    all = search_choices(s, dg.candidates);
  Choice ch = pick_choice(all, s.ways.size() > 1, r);
  if (o.objective == Objective::value) {
    // The expected error of x2 at the choice: the choice once more, with x2 scored.
    size_t extra = 0;
    const Choice with_x2 = score_points(search(setup_vd, Objective::value),
                                        {{range.exponent(ch.c), ch.alpha, ch.hold}}, extra)
                               .front();
    dg.expected_rmse_x2 = root(with_x2.s2);
  }
  if (o.objective == Objective::both) {
    // As ranked (compromise_choices): above a floor of a millionth of the noise's variance.
    const double f1 = std::max(1e-6 * noise.gamma0, 1e-300), f2 = f1 / (T * T);
    r.both.x1_ratio = root(std::max(ch.s1, f1) / std::max(sqr(r.both.value.expected_rmse_x1), f1));
    r.both.x2_ratio =
        root(std::max(ch.s2, f2) / std::max(sqr(r.both.derivative.expected_rmse_x2), f2));
    r.both.served = std::max(r.both.x1_ratio, r.both.x2_ratio) <= o.both_tolerance;
  }

  dg.expected_lag_s = lag_of_choice(u, c.mask, setup, r);
  r.warnings = warnings_for(r, c, setup, lattice.distinct, range.exponent(ch.c), range.decades,
                            o.short_readings);
  if (o.objective == Objective::derivative) {
    // The velocity: qsmf's x2, the velocity stage or the gated stage, whichever the same score
    // expects to be closer to the truth's derivative (VelocityChoice). The prediction score has
    // no stage.
    VelocityChoice& v = r.velocity;
    v.chosen = true;
    double best_score = ch.score;  // of x2 and the stage, to beat for the gated stage
    if (o.score == Score::sure && o.velocity_stage) {
      const Choice st = search_stage(s, ch, dg.candidates);
      if (std::isfinite(st.score)) {
        best_score = std::min(best_score, st.score);
        v.F = rounded_F(st.c, T);
        v.alpha = st.alpha;
        v.ratio = std::strtod(num(st.ratio, 4).c_str(), nullptr);
        v.tracking_index = v.ratio * T * T;
        v.expected_rmse_x1 = root(st.s1);
        v.expected_rmse = root(st.s2);
        v.stage = st.score < ch.score;
      }
    }
    if (o.score == Score::sure && o.gated_stage) {
      // (Its start from the readings without their steps, which it would read as motion.)
      const double lambda0 = kalman_ratio(sn.of(u), T, c.mask).ratio * T * T;
      // On a lattice the noise estimate can be ~0: the gate takes the step's rounding error then.
      const double sigma =
          std::max(std::sqrt(noise.gamma0), dg.quantisation_step / std::sqrt(12.0));
      double gated_score = inf;
      v.gated = search_gated(s, ch, lambda0, sigma, dg.candidates, gated_score);
      // By the same score as x2 and the stage (docs/tuning.md "The gated stage" measures it);
      // not where its expected mean square is 0 or below: there the score has broken down (on a
      // lattice a search can end at Lambda = 10 with a score of 0 and a velocity 10^3 times off).
      v.gated_chosen = v.gated.ratio > 0 && gated_score > 0 && gated_score < best_score;
    }
  }
  return r;
}

FRange searched_F_range(std::span<const double> u, double T, const Options& o) {
  check_options(T, o);
  Diagnostics dg;
  dg.samples = u.size();
  require_enough_finite(u, T, o, dg);
  const Classified c = classify_samples(u, T, o, dg);
  const size_t edge = hampel_edge(o, c.mask, u.size());
  // dg.noise_sigma, for R
  steps_and_noise(u, c, o, edge, lattice_of(c.kept_values, kept_range(c.kept_values)).step, dg);
  search_range(c.kept_values, u.size(), T, dg);
  return FRange{dg.F_min, dg.F_max};
}

}  // namespace qsmf::tune
