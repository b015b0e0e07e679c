#include "recordings.hpp"

#include <cmath>
#include <stdexcept>

#include "qsmf/sim/rng.hpp"
#include "qsmf/sim/scenario.hpp"
#include "qsmf/sim/text.hpp"

namespace qsmf::tune::validate {
namespace {

using qsmf::sim::fmt;

// The free numbers of one recording, drawn in a fixed order from the seed's own stream (a
// sub-stream apart from the scenario's noise seed, so the two never share draws). One draw per
// declaration: the operands of a + b are evaluated in an unspecified order (GCC and clang
// differ), so two draws in one expression would make different recordings.
class Draw {
 public:
  explicit Draw(uint64_t seed) : rng_(qsmf::sim::substream_seed(seed, 77)) {}
  double u(double a, double b) { return rng_.uniform(a, b); }
  std::string s(double a, double b, int digits = 4) { return fmt(u(a, b), digits); }
  bool coin() { return rng_.bernoulli(0.5); }
  uint64_t pick(uint64_t n) { return rng_.below(n); }

 private:
  qsmf::sim::Rng rng_;
};

// "noise = dropout p=P len=geometric:L value=V": P in [p0, p1], mean length L in [l0, l1].
std::string dropout(Draw& d, double p0, double p1, const char* value, double l0 = 1.3,
                    double l1 = 3) {
  const std::string p = d.s(p0, p1), len = d.s(l0, l1);
  return "noise = dropout p=" + p + " len=geometric:" + len + " value=" + value + "\n";
}

std::string header(uint64_t seed, const std::string& T) {
  // F is not used by the validation (it tunes, the oracle searches): a number keeps the
  // scenario parser from asking the truth for an acceleration a step does not have.
  return "T = " + T + "\nseed = " + std::to_string(seed) + "\nF = 1\n";
}

// A chair moved slowly in front of the sensor (the paper's 4.1): three rest positions between
// 25 and 70 cm joined by minimum-jerk moves of 3-10 s.
std::string chair_motion(Draw& d) {
  const double a = d.u(45, 70), b = d.u(25, 42), c = d.u(30, 70);
  const std::string h0 = d.s(4, 10), m1 = d.s(3, 10), h1 = d.s(4, 10), m2 = d.s(3, 10),
                    h2 = d.s(4, 10);
  return "signal = set " + fmt(a, 4) + "; hold " + h0 + "; minjerk " + fmt(b, 4) + " " + m1 +
         "; hold " + h1 + "; minjerk " + fmt(c, 4) + " " + m2 + "; hold " + h2 + "\n";
}

std::string ultrasonic(uint64_t seed, const char* no_echo) {
  Draw d(seed);
  std::string s = header(seed, "0.01") + "units = cm\n" + chair_motion(d);
  s +=
      "sensor = ultrasonic\nrange_max = 80\ntemperature_c = 20\nno_echo = " + std::string(no_echo) +
      "\n";
  s += "noise = gaussian sigma=" + d.s(0.15, 0.5) + "\n";
  s += dropout(d, 0.03, 0.08, "missing");
  return s;
}

std::string ultrasonic_0cm(uint64_t seed) { return ultrasonic(seed, "zero"); }
std::string ultrasonic_80cm(uint64_t seed) { return ultrasonic(seed, "max"); }

// False echoes: a second reflector at a fixed, plausible distance answers now and then (bursts),
// so the impulses cannot be told by their value; no missing echoes.
std::string false_echoes(uint64_t seed) {
  Draw d(seed);
  std::string s = header(seed, "0.01") + "units = cm\n" + chair_motion(d);
  s += "sensor = ultrasonic\nrange_max = 80\ntemperature_c = 20\nno_echo = zero\n";
  s += "noise = gaussian sigma=" + d.s(0.15, 0.5) + "\n";
  const std::string p = d.s(0.03, 0.06), len = d.s(1.3, 3), value = d.s(12, 22);
  s += "noise = dropout p=" + p + " len=geometric:" + len + " value=" + value + "\n";
  return s;
}

// The paper's 4.2: the velocity differenced from a joint encoder's counts during two
// minimum-jerk moves, with single-sample spikes; 10^5 to 10^6 counts/rev.
std::string encoder_moves(Draw& d) {
  const double a0 = d.u(-60, 60);
  const double s1 = d.coin() ? 1 : -1, da1 = d.u(40, 160), s2 = d.coin() ? 1 : -1,
               da2 = d.u(40, 160);
  const double a1 = a0 + s1 * da1, a2 = a1 + s2 * da2;
  const std::string h0 = d.s(0.2, 0.5), m1 = d.s(0.8, 2.5), h1 = d.s(0.2, 0.5), m2 = d.s(0.8, 2.5);
  return "signal = set " + fmt(a0, 4) + "; hold " + h0 + "; minjerk " + fmt(a1, 4) + " " + m1 +
         "; hold " + h1 + "; minjerk " + fmt(a2, 4) + " " + m2 + "; hold 0.3\n";
}

std::string encoder_velocity(uint64_t seed) {
  Draw d(seed);
  static const char* const counts[] = {"100000", "250000", "1000000"};
  std::string s = header(seed, "0.001") + "units = deg/s\n" + encoder_moves(d);
  s += "sensor = encoder\nencoder_output = velocity\ncounts_per_rev = " +
       std::string(counts[d.pick(3)]) + "\n";
  s += "noise = gaussian sigma=" + d.s(0.0005, 0.003) + "\n";
  s += "input_noise = impulse p=" + d.s(0.0005, 0.002) + " len=1 amp=uniform:100:300 pol=+-\n";
  return s;
}

// The README's "coarse encoder" case: 10^4 counts/rev, 36 deg/s per count and sample.
std::string encoder_coarse(uint64_t seed) {
  Draw d(seed);
  std::string s = header(seed, "0.001") + "units = deg/s\n" + encoder_moves(d);
  s += "sensor = encoder\nencoder_output = velocity\ncounts_per_rev = 10000\n";
  s += "noise = gaussian sigma=" + d.s(0.0005, 0.003) + "\n";
  s += "input_noise = impulse p=" + d.s(0.0005, 0.002) + " len=1 amp=uniform:100:300 pol=+-\n";
  return s;
}

// Filtering the angle and reading x2 as the velocity (the sliding mode differentiator's classic
// use; issue 20): counts of 10^4 to 10^6 per revolution (log-uniform), read every 1, 2, 5 or
// 10 ms, as the angle in degrees. Four minimum-jerk moves of 60-300 deg in 0.8-3 s with rests
// between them, so that even at 10 ms a recording has several hundred samples; the only noise
// besides the counts' own quantisation is a vibration of 0.05-0.5 counts (Gaussian, on the
// angle before the encoder).
std::string encoder_counts(uint64_t seed) {
  Draw d(seed);
  static const char* const periods[] = {"0.001", "0.002", "0.005", "0.01"};
  const std::string T = periods[d.pick(4)];
  const double cpr = std::round(std::pow(10.0, d.u(4, 6)));
  double at = d.u(-60, 60);
  std::string sig = "signal = set " + fmt(at, 4) + "; hold " + d.s(0.2, 0.6);
  for (int i = 0; i < 4; ++i) {
    const double sign = d.coin() ? 1 : -1, by = d.u(60, 300);
    at += sign * by;
    const std::string dur = d.s(0.8, 3), rest = d.s(0.2, 1);
    sig += "; minjerk " + fmt(at, 6) + " " + dur + "; hold " + rest;
  }
  std::string s = header(seed, T) + "units = deg\n" + sig + "\n";
  s += "sensor = encoder\nencoder_output = angle\ncounts_per_rev = " + fmt(cpr, 8) + "\n";
  s += "noise = gaussian sigma=" + fmt(d.u(0.05, 0.5) * 360.0 / cpr, 4) + "\n";
  return s;
}

std::string sine_20(Draw& d, double duration) {
  const std::string amp = d.s(5, 15), freq = d.s(0.3, 1.0), phase = d.s(0, 360);
  return "signal = set 20; sine " + amp + " " + freq + " " + fmt(duration, 3) + " " + phase + "\n";
}

std::string bursts_dense(uint64_t seed) {
  Draw d(seed);
  std::string s = header(seed, "0.001") + sine_20(d, 6);
  s += "noise = gaussian sigma=" + d.s(0.03, 0.1) + "\n";
  const std::string p = d.s(0.02, 0.04), len = d.s(3, 5);
  s += "noise = impulse p=" + p + " len=geometric:" + len + " amp=uniform:5:20 pol=+-\n";
  return s;
}

std::string dropouts(uint64_t seed) {
  Draw d(seed);
  std::string s = header(seed, "0.001") + sine_20(d, 6);
  s += "noise = gaussian sigma=" + d.s(0.03, 0.1) + "\n";
  s += dropout(d, 0.01, 0.03, "0", 2, 4);
  return s;
}

// Band-limited motion (a random walk of minimum-jerk moves, 0.3-1 s each) under contaminated
// Gaussian noise: 5-12 % of the samples carry an extra error uniform up to 15 sigma.
std::string heavy_tailed(uint64_t seed) {
  Draw d(seed);
  std::string sig = "signal = set 0";
  for (int i = 0; i < 8; ++i) {
    const std::string to = d.s(-1, 1), dur = d.s(0.3, 1.0);
    sig += "; minjerk " + to + " " + dur;
  }
  std::string s = header(seed, "0.001") + sig + "\n";
  const double sigma = d.u(0.01, 0.03);
  s += "noise = gaussian sigma=" + fmt(sigma, 4) + "\n";
  s += "noise = impulse p=" + d.s(0.05, 0.12) + " len=1 amp=uniform:0:" + fmt(15 * sigma, 4) +
       " pol=+-\n";
  return s;
}

std::string gaussian(uint64_t seed) {
  Draw d(seed);
  std::string s = header(seed, "0.001");
  const double amp = d.u(0.5, 2);
  const std::string freq = d.s(0.3, 3), phase = d.s(0, 360);
  s += "signal = set 0; sine " + fmt(amp, 4) + " " + freq + " 4 " + phase + "\n";
  s += "noise = gaussian sigma=" + fmt(amp * d.u(0.005, 0.05), 4) + "\n";
  return s;
}

// Steps between random levels, held 0.3-0.8 s, with isolated single-sample spikes.
std::string steps_spikes(uint64_t seed) {
  Draw d(seed);
  std::string sig = "signal = hold 0.2";
  double level = 0;
  for (int i = 0; i < 5; ++i) {
    double next = d.u(-1, 1);
    if (std::fabs(next - level) < 0.3) next = level + (next >= level ? 0.3 : -0.3);
    level = next;
    sig += "; set " + fmt(level, 4) + "; hold " + d.s(0.3, 0.8);
  }
  std::string s = header(seed, "0.001") + sig + "\n";
  s += "noise = gaussian sigma=" + d.s(0.005, 0.03) + "\n";
  s += "noise = impulse p=" + d.s(0.005, 0.02) + " len=1 amp=uniform:0.3:2 pol=+-\n";
  return s;
}

}  // namespace

const std::vector<RecordingClass>& classes() {
  static const std::vector<RecordingClass> all = {
      {"ultrasonic-0cm",
       "ultrasonic, missing echoes (bursts) read 0 cm",
       true,
       {0.0},
       ultrasonic_0cm},
      {"ultrasonic-80cm",
       "ultrasonic, missing echoes (bursts) read the 80 cm maximum",
       true,
       {80.0},
       ultrasonic_80cm},
      {"false-echoes",
       "ultrasonic, bursts of echoes from a second reflector at 12-22 cm",
       true,
       {},
       false_echoes},
      {"encoder-velocity",
       "velocity differenced from 1e5-1e6 counts/rev, single spikes",
       true,
       {},
       encoder_velocity},
      {"bursts-dense",
       "sine, impulse bursts (3 % starts, mean length 3-5)",
       true,
       {},
       bursts_dense},
      {"dropouts",
       "sine, dropout bursts to 0 (1-3 % starts, mean length 2-4)",
       true,
       {0.0},
       dropouts},
      {"heavy-tailed",
       "minimum-jerk random walk, contaminated Gaussian noise (5-12 %)",
       true,
       {},
       heavy_tailed},
      {"gaussian", "sine, Gaussian noise only", false, {}, gaussian},
      {"steps-spikes", "steps, isolated single-sample spikes", false, {}, steps_spikes},
      {"encoder-coarse",
       "velocity from a 1e4 counts/rev encoder (36 deg/s per count)",
       false,
       {},
       encoder_coarse},
      // Added by issue 20; last, so that every earlier class keeps its seeds (make_recording).
      {"encoder-counts",
       "the angle from 1e4-1e6 counts/rev read every 1-10 ms (x2: the velocity)",
       true,
       {},
       encoder_counts},
  };
  return all;
}

const RecordingClass* find_class(const std::string& name) {
  for (const auto& c : classes())
    if (c.name == name) return &c;
  return nullptr;
}

Recording make_recording(const RecordingClass& c, uint64_t seed) {
  Recording r;
  r.cls = &c;
  r.seed = seed;
  // Each class draws from its own seeds (seed 1 of two classes is not the same motion and noise).
  size_t index = 0;
  while (index < classes().size() && classes()[index].name != c.name) ++index;
  r.scenario_text = c.scenario(seed * 16 + index);
  qsmf::sim::Scenario s =
      qsmf::sim::parse_scenario(r.scenario_text, c.name + "-" + std::to_string(seed) + ".ini");
  r.trace = qsmf::sim::build_trace(s);
  return r;
}

}  // namespace qsmf::tune::validate
