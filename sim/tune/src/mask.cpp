#include "qsmf/tune/mask.hpp"

#include <algorithm>
#include <cmath>

namespace qsmf::tune {

size_t Mask::count(SampleClass c) const { return size_t(std::count(cls.begin(), cls.end(), c)); }

std::vector<double> running_median(std::span<const double> x, size_t K) {
  const size_t n = x.size();
  std::vector<double> out(n);
  // The window [lo, hi) only moves right (both ends are non-decreasing in k), so it is kept as
  // a sorted vector with one binary-search insert or erase per sample that enters or leaves.
  std::vector<double> win;
  win.reserve(2 * K + 1);
  size_t lo = 0, hi = 0;
  for (size_t k = 0; k < n; ++k) {
    const size_t h = std::min({K, k, n - 1 - k});
    const size_t nlo = k - h, nhi = k + h + 1;
    for (; hi < nhi; ++hi) win.insert(std::upper_bound(win.begin(), win.end(), x[hi]), x[hi]);
    for (; lo < nlo; ++lo) win.erase(std::lower_bound(win.begin(), win.end(), x[lo]));
    out[k] = win[win.size() / 2];  // the size is 2h + 1: odd
  }
  return out;
}

double robust_scale(std::span<double> r) {
  if (r.empty()) return 0;
  for (double& v : r) v = std::fabs(v);
  auto at = [&](double q) {
    const size_t i = std::min(r.size() - 1, size_t(q * double(r.size())));
    std::nth_element(r.begin(), r.begin() + std::ptrdiff_t(i), r.end());
    return r[i];
  };
  const double mad = at(0.5) / 0.6744897501960817;
  const double q75 = at(0.75) / 1.1503493803760079;
  return std::max(mad, q75);
}

size_t longest_cluster(std::span<const uint8_t> flags, size_t gap) {
  size_t best = 0, start = 0, last = 0;
  bool open = false;
  for (size_t k = 0; k < flags.size(); ++k) {
    if (!flags[k]) continue;
    if (!open || k - last > gap + 1) start = k;
    open = true;
    last = k;
    best = std::max(best, k - start + 1);
  }
  return best;
}

namespace {

// The median over `K` neighbours each side of the samples at `pos` (indices into u), then
// linearly interpolated in time at every sample (constant beyond the first and last).
std::vector<double> level_of(std::span<const double> u, const std::vector<size_t>& pos, size_t K) {
  std::vector<double> z(pos.size());
  for (size_t i = 0; i < pos.size(); ++i) z[i] = u[pos[i]];
  const std::vector<double> m = running_median(z, K);
  std::vector<double> lv(u.size());
  size_t j = 0;
  for (size_t k = 0; k < u.size(); ++k) {
    while (j + 1 < pos.size() && pos[j + 1] <= k) ++j;
    if (k <= pos.front())
      lv[k] = m.front();
    else if (k >= pos.back())
      lv[k] = m.back();
    else if (pos[j] == k)
      lv[k] = m[j];
    else {
      const double w = double(k - pos[j]) / double(pos[j + 1] - pos[j]);
      lv[k] = m[j] + w * (m[j + 1] - m[j]);
    }
  }
  return lv;
}

// Flags as impulses the candidates (cls == kept on entry) farther than thr * scale from lv;
// the scale is measured on the samples `scale_from` marks as kept. Returns the scale.
double judge(std::span<const double> u, const std::vector<double>& lv,
             const std::vector<uint8_t>& candidate, const std::vector<uint8_t>& scale_from,
             double thr, std::vector<uint8_t>& keep) {
  std::vector<double> r;
  r.reserve(u.size());
  for (size_t k = 0; k < u.size(); ++k)
    if (scale_from[k]) r.push_back(u[k] - lv[k]);
  const double sc = robust_scale(r);
  for (size_t k = 0; k < u.size(); ++k)
    keep[k] = candidate[k] && std::fabs(u[k] - lv[k]) <= thr * sc;
  return sc;
}

std::vector<size_t> positions(const std::vector<uint8_t>& flags) {
  std::vector<size_t> p;
  for (size_t k = 0; k < flags.size(); ++k)
    if (flags[k]) p.push_back(k);
  return p;
}

}  // namespace

Mask make_mask(std::span<const double> u, const Options& o) {
  const size_t n = u.size();
  Mask m;
  m.cls.assign(n, SampleClass::kept);
  std::vector<uint8_t> good(n, 1);
  for (size_t k = 0; k < n; ++k) {
    const double x = u[k];
    SampleClass c = SampleClass::kept;
    if (!std::isfinite(x))
      c = SampleClass::nonfinite;
    else if (std::find(o.sentinels.begin(), o.sentinels.end(), x) != o.sentinels.end())
      c = SampleClass::sentinel;
    else if (o.range && !(x >= o.range->lo && x <= o.range->hi))
      c = SampleClass::out_of_range;
    m.cls[k] = c;
    good[k] = c == SampleClass::kept;
  }
  const std::vector<size_t> gpos = positions(good);
  if (gpos.empty())
    throw Error("every sample is masked: " + std::to_string(m.count(SampleClass::nonfinite)) +
                " not finite, " + std::to_string(m.count(SampleClass::sentinel)) + " sentinels, " +
                std::to_string(m.count(SampleClass::out_of_range)) + " out of --range");

  // Pass 1 (wide median over the good samples), then twice a short median over those kept so
  // far, with the wide window grown until a cluster of impulses fills at most a quarter of it.
  std::vector<uint8_t> keep(n, 0), flagged(n, 0);
  size_t K = o.hampel_half_window;
  std::vector<double> lv;
  for (int attempt = 0;; ++attempt) {
    lv = level_of(u, gpos, K);
    judge(u, lv, good, good, o.hampel_threshold, keep);
    for (int pass = 0; pass < 2; ++pass) {
      const std::vector<size_t> kp = positions(keep);
      lv = level_of(u, kp.empty() ? gpos : kp, o.hampel_level_half_window);
      const std::vector<uint8_t> before = keep;
      m.scale = judge(u, lv, good, before, o.hampel_threshold, keep);
    }
    for (size_t k = 0; k < n; ++k) flagged[k] = good[k] && !keep[k];
    // Ends are left out of the cluster length: a window shrunk to a few samples flags slopes.
    const size_t edge = std::min(n / 2, K);
    const size_t L =
        longest_cluster(std::span<const uint8_t>(flagged).subspan(edge, n - 2 * edge), 3);
    if (2 * L + 1 <= K || K >= o.hampel_max_half_window || attempt >= 3) break;
    K = std::min(o.hampel_max_half_window, 2 * L + 1);
  }
  m.half_window = K;
  const std::vector<size_t> kpos = positions(keep);
  if (kpos.empty())
    throw Error("every sample is masked: no sample is left after the impulse filter");
  m.level = level_of(u, kpos, o.hampel_level_half_window);
  for (size_t k = 0; k < n; ++k)
    if (good[k] && !keep[k]) m.cls[k] = SampleClass::impulse;
  return m;
}

}  // namespace qsmf::tune
