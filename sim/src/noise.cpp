#include "qsmf/sim/noise.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "qsmf/sim/text.hpp"

namespace qsmf::sim {

Dist Dist::parse(const std::string& text, const std::string& where) {
  Dist d;
  const auto parts = split(text, ":");
  if (parts.size() == 1) {
    d.kind = Kind::fixed;
    d.a = d.b = parse_double(parts[0], where);
  } else if (parts[0] == "uniform" && parts.size() == 3) {
    d.kind = Kind::uniform;
    d.a = parse_double(parts[1], where);
    d.b = parse_double(parts[2], where);
    if (!(d.a <= d.b)) throw std::invalid_argument(where + ": uniform:A:B needs A <= B");
  } else if (parts[0] == "geometric" && parts.size() == 2) {
    d.kind = Kind::geometric;
    d.a = parse_double(parts[1], where);
    if (!(d.a >= 1)) throw std::invalid_argument(where + ": geometric:MEAN needs MEAN >= 1");
  } else {
    throw std::invalid_argument(where + ": '" + text +
                                "' is not a distribution (a number, uniform:A:B, geometric:MEAN)");
  }
  return d;
}

double Dist::draw(Rng& r) const {
  switch (kind) {
    case Kind::fixed: return a;
    case Kind::uniform: return r.uniform(a, b);
    case Kind::geometric: return 1.0 + double(r.geometric(1.0 / a));
  }
  return a;
}

uint64_t Dist::draw_len(Rng& r) const {
  switch (kind) {
    case Kind::fixed: return a < 1 ? 1 : uint64_t(std::llround(a));
    case Kind::uniform: {
      const uint64_t lo = a < 1 ? 1 : uint64_t(std::llround(a));
      const uint64_t hi = b < double(lo) ? lo : uint64_t(std::llround(b));
      return lo + r.below(hi - lo + 1);
    }
    case Kind::geometric: return 1 + r.geometric(1.0 / a);  // mean a
  }
  return 1;
}

double Dist::mean_len() const {
  switch (kind) {
    case Kind::fixed: return a < 1 ? 1 : std::round(a);
    case Kind::uniform: return 0.5 * (std::fmax(1, std::round(a)) + std::fmax(1, std::round(b)));
    case Kind::geometric: return a;
  }
  return 1;
}

uint64_t Dist::quantile_len(double q) const {
  switch (kind) {
    case Kind::fixed: return a < 1 ? 1 : uint64_t(std::llround(a));
    case Kind::uniform: {
      const double lo = std::fmax(1, std::round(a)), hi = std::fmax(lo, std::round(b));
      return uint64_t(std::ceil(lo - 1 + q * (hi - lo + 1)));
    }
    case Kind::geometric: {
      // P(len <= L) = 1 - (1 - p)^L with p = 1/mean.
      if (a <= 1) return 1;
      return uint64_t(std::ceil(std::log1p(-q) / std::log1p(-1.0 / a)));
    }
  }
  return 1;
}

NoiseModel NoiseModel::parse(const std::string& text, const std::string& where_in) {
  const std::string where = where_in + " '" + trim(text) + "'";
  const auto w = words(text);
  if (w.empty()) throw std::invalid_argument(where + ": empty noise model");
  NoiseModel m;
  m.text = trim(text);
  if (w[0] == "gaussian")
    m.kind = NoiseKind::gaussian;
  else if (w[0] == "impulse")
    m.kind = NoiseKind::impulse;
  else if (w[0] == "dropout")
    m.kind = NoiseKind::dropout;
  else if (w[0] == "quantize")
    m.kind = NoiseKind::quantize;
  else if (w[0] == "nan")
    m.kind = NoiseKind::nan;
  else if (w[0] == "clip")
    m.kind = NoiseKind::clip;
  else if (w[0] == "pulse")
    m.kind = NoiseKind::pulse;
  else
    throw std::invalid_argument(where + ": unknown model '" + w[0] +
                                "' (gaussian, impulse, dropout, quantize, nan, clip, pulse)");
  bool have_at = false, have_dur = false, have_pamp = false;
  bool have_p = false, have_amp = false, have_sigma = false, have_step = false, have_lo = false,
       have_hi = false;
  for (size_t i = 1; i < w.size(); ++i) {
    const size_t eq = w[i].find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument(where + ": '" + w[i] + "' is not key=value");
    const std::string k = w[i].substr(0, eq), v = w[i].substr(eq + 1);
    const std::string kw = where + " " + k;
    if (k == "p") {
      m.p = parse_double(v, kw);
      if (!(m.p >= 0 && m.p <= 1))
        throw std::invalid_argument(kw + ": a probability must be in [0, 1]");
      have_p = true;
    } else if (k == "sigma") {
      m.sigma = parse_double(v, kw);
      have_sigma = true;
    } else if (k == "len") {
      m.len = Dist::parse(v, kw);
    } else if (k == "amp") {
      if (m.kind == NoiseKind::pulse) {
        m.pulse_amp = parse_double(v, kw);
        have_pamp = true;
      } else {
        m.amp = Dist::parse(v, kw);
        have_amp = true;
      }
    } else if (k == "at") {
      m.at = parse_double(v, kw);
      have_at = true;
    } else if (k == "dur") {
      m.dur = parse_double(v, kw);
      have_dur = true;
      if (!(m.dur > 0)) throw std::invalid_argument(kw + ": the pulse duration must be > 0");
    } else if (k == "pol") {
      if (v == "+")
        m.pol = 1;
      else if (v == "-")
        m.pol = -1;
      else if (v == "+-" || v == "-+" || v == "random")
        m.pol = 0;
      else
        throw std::invalid_argument(kw + ": polarity is +, - or +-");
    } else if (k == "value") {
      if (v == "0")
        m.fill = Fill::zero;
      else if (v == "max")
        m.fill = Fill::max;
      else if (v == "missing")
        m.fill = Fill::missing;
      else {
        m.fill = Fill::number;
        m.fill_value = parse_double(v, kw);
      }
    } else if (k == "step") {
      m.step = parse_double(v, kw);
      have_step = true;
      if (!(m.step > 0)) throw std::invalid_argument(kw + ": the quantization step must be > 0");
    } else if (k == "lo") {
      m.lo = parse_double(v, kw);
      have_lo = true;
    } else if (k == "hi") {
      m.hi = parse_double(v, kw);
      have_hi = true;
    } else {
      throw std::invalid_argument(where + ": unknown key '" + k + "'");
    }
  }
  auto require = [&](bool have, const char* key) {
    if (!have) throw std::invalid_argument(where + ": '" + w[0] + "' needs " + key + "=");
  };
  switch (m.kind) {
    case NoiseKind::gaussian: require(have_sigma, "sigma"); break;
    case NoiseKind::impulse:
      require(have_p, "p");
      require(have_amp, "amp");
      break;
    case NoiseKind::dropout: require(have_p, "p"); break;
    case NoiseKind::quantize: require(have_step, "step"); break;
    case NoiseKind::nan: require(have_p, "p"); break;
    case NoiseKind::pulse:
      require(have_at, "at");
      require(have_dur, "dur");
      require(have_pamp, "amp");
      break;
    case NoiseKind::clip:
      require(have_lo, "lo");
      require(have_hi, "hi");
      if (!(m.lo <= m.hi)) throw std::invalid_argument(where + ": clip needs lo <= hi");
      break;
  }
  return m;
}

void apply_noise(const NoiseModel& m, Rng& rng, double range_max, double T, std::vector<double>& x,
                 std::vector<uint8_t>& missing, NoiseCounts& counts) {
  const size_t n = x.size();
  switch (m.kind) {
    case NoiseKind::pulse:
      for (size_t k = 0; k < n; ++k) {
        const double t = double(k) * T;
        if (t >= m.at - 1e-9 * T && t < m.at + m.dur - 1e-9 * T) {
          x[k] += m.pulse_amp;
          ++counts.impulses;
        }
      }
      return;
    case NoiseKind::gaussian:
      for (double& v : x) v += m.sigma * rng.normal();
      return;
    case NoiseKind::quantize:
      for (double& v : x) v = m.step * std::round(v / m.step);
      return;
    case NoiseKind::clip:
      for (double& v : x) {
        const double c = v < m.lo ? m.lo : (v > m.hi ? m.hi : v);
        if (c != v) ++counts.clipped;
        v = c;
      }
      return;
    case NoiseKind::nan:
      for (size_t k = 0; k < n; ++k)
        if (rng.bernoulli(m.p)) {
          x[k] = std::numeric_limits<double>::quiet_NaN();
          ++counts.nans;
        }
      return;
    case NoiseKind::impulse:
    case NoiseKind::dropout: {
      size_t k = 0;
      while (k < n) {
        if (!rng.bernoulli(m.p)) {
          ++k;
          continue;
        }
        ++counts.bursts;
        const uint64_t len = m.len.draw_len(rng);
        if (m.kind == NoiseKind::impulse) {
          const double a = m.amp.draw(rng);
          const double s = m.pol != 0 ? double(m.pol) : (rng.bernoulli(0.5) ? 1.0 : -1.0);
          for (uint64_t j = 0; j < len && k < n; ++j, ++k) {
            x[k] += s * a;
            ++counts.impulses;
          }
        } else {
          for (uint64_t j = 0; j < len && k < n; ++j, ++k) {
            ++counts.dropped;
            switch (m.fill) {
              case Fill::zero: x[k] = 0; break;
              case Fill::max: x[k] = range_max; break;
              case Fill::number: x[k] = m.fill_value; break;
              case Fill::missing: missing[k] = 1; break;
            }
          }
        }
      }
      return;
    }
  }
}

}  // namespace qsmf::sim
