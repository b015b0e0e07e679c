#include "qsmf/sim/signal.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "qsmf/sim/text.hpp"

namespace qsmf::sim {

namespace {
constexpr double two_pi = 6.283185307179586;
}

Sample3 minjerk_shape(double tau) {
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  return {10 * t3 - 15 * t4 + 6 * t5, 30 * t2 - 60 * t3 + 30 * t4, 60 * tau - 180 * t2 + 120 * t3};
}

void Signal::add(Segment s) {
  s.t0 = end_t_;
  s.start = end_x_;
  if (s.kind == SegKind::set) s.duration = 0;
  if (!(s.duration >= 0) || !std::isfinite(s.duration))
    throw std::invalid_argument("segment duration must be finite and >= 0");
  end_t_ += s.duration;
  switch (s.kind) {
    case SegKind::set:
    case SegKind::ramp:
    case SegKind::minjerk: end_x_ = s.to; break;
    case SegKind::hold: break;
    case SegKind::sine:
    case SegKind::chirp: end_x_ = end_x_at(s); break;
  }
  segs_.push_back(s);
}

Signal Signal::parse(const std::string& text) {
  Signal sig;
  for (const std::string& item : split(text, ";\n")) {
    const std::vector<std::string> w = words(item);
    if (w.empty()) continue;
    auto need = [&](size_t lo, size_t hi) {
      if (w.size() - 1 < lo || w.size() - 1 > hi)
        throw std::invalid_argument("signal segment '" + trim(item) + "': '" + w[0] + "' takes " +
                                    std::to_string(lo) +
                                    (hi > lo ? ".." + std::to_string(hi) : "") + " numbers");
    };
    auto num = [&](size_t i) { return parse_double(w[i], "signal segment '" + trim(item) + "'"); };
    Segment s{};
    if (w[0] == "set" || w[0] == "step") {
      need(1, 1);
      s.kind = SegKind::set;
      s.to = num(1);
    } else if (w[0] == "hold") {
      need(1, 1);
      s.kind = SegKind::hold;
      s.duration = num(1);
    } else if (w[0] == "ramp") {
      need(2, 2);
      s.kind = SegKind::ramp;
      s.to = num(1);
      s.duration = num(2);
    } else if (w[0] == "minjerk") {
      need(2, 2);
      s.kind = SegKind::minjerk;
      s.to = num(1);
      s.duration = num(2);
    } else if (w[0] == "sine") {
      need(3, 4);
      s.kind = SegKind::sine;
      s.amp = num(1);
      s.f0 = num(2);
      s.duration = num(3);
      if (w.size() == 5) s.phase = num(4) * two_pi / 360.0;
    } else if (w[0] == "chirp") {
      need(4, 4);
      s.kind = SegKind::chirp;
      s.amp = num(1);
      s.f0 = num(2);
      s.f1 = num(3);
      s.duration = num(4);
    } else {
      throw std::invalid_argument("signal segment '" + trim(item) + "': unknown kind '" + w[0] +
                                  "' (set, hold, ramp, minjerk, sine, chirp)");
    }
    try {
      sig.add(s);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("signal segment '" + trim(item) + "': " + e.what());
    }
  }
  if (sig.segs_.empty()) throw std::invalid_argument("signal is empty");
  return sig;
}

Sample3 Signal::at(double t) const {
  // The segment that holds t: the last one starting at or before t (a later 'set' at the same
  // instant wins, so the value at a step's instant is already the new level).
  const Segment* s = &segs_.front();
  for (const Segment& g : segs_) {
    if (g.t0 <= t)
      s = &g;
    else
      break;
  }
  const double tl = std::fmin(t - s->t0, s->duration);
  switch (s->kind) {
    case SegKind::set: return {s->to, 0, 0};
    case SegKind::hold: return {s->start, 0, 0};
    case SegKind::ramp: {
      const double slope = (s->to - s->start) / s->duration;
      if (t - s->t0 >= s->duration) return {s->to, 0, 0};
      return {s->start + slope * tl, slope, 0};
    }
    case SegKind::minjerk: {
      if (t - s->t0 >= s->duration) return {s->to, 0, 0};
      const double D = s->duration, A = s->to - s->start;
      const Sample3 m = minjerk_shape(tl / D);
      return {s->start + A * m.x, A * m.v / D, A * m.a / (D * D)};
    }
    case SegKind::sine: {
      if (t - s->t0 >= s->duration) return {end_x_at(*s), 0, 0};
      const double w = two_pi * s->f0, ph = w * tl + s->phase;
      return {s->start + s->amp * (std::sin(ph) - std::sin(s->phase)), s->amp * w * std::cos(ph),
              -s->amp * w * w * std::sin(ph)};
    }
    case SegKind::chirp: {
      if (t - s->t0 >= s->duration) return {end_x_at(*s), 0, 0};
      const double k = (s->f1 - s->f0) / s->duration;
      const double ph = two_pi * (s->f0 * tl + 0.5 * k * tl * tl);
      const double w = two_pi * (s->f0 + k * tl);
      return {s->start + s->amp * std::sin(ph), s->amp * w * std::cos(ph),
              -s->amp * w * w * std::sin(ph) + s->amp * two_pi * k * std::cos(ph)};
    }
  }
  return {0, 0, 0};
}

double Signal::end_x_at(const Segment& s) {
  switch (s.kind) {
    case SegKind::sine:
      return s.start + s.amp * (std::sin(two_pi * s.f0 * s.duration + s.phase) - std::sin(s.phase));
    case SegKind::chirp:
      return s.start +
             s.amp * std::sin(two_pi * (s.f0 * s.duration + 0.5 * (s.f1 - s.f0) * s.duration));
    default: return s.to;
  }
}

double Signal::max_abs_accel(double dt) const {
  double m = 0;
  for (double t = 0; t <= end_t_; t += dt) m = std::fmax(m, std::fabs(at(t).a));
  return m;
}

double Signal::max_abs_jerk(double dt) const {
  // Central difference of the analytic acceleration, within segments only.
  double m = 0;
  for (const Segment& s : segs_) {
    for (double tl = dt; tl < s.duration - dt; tl += dt) {
      const double t = s.t0 + tl;
      m = std::fmax(m, std::fabs((at(t + dt).a - at(t - dt).a) / (2 * dt)));
    }
  }
  return m;
}

}  // namespace qsmf::sim
