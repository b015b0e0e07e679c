#include "auto_recordings.hpp"

#include <cmath>
#include <stdexcept>

#include "qsmf/sim/rng.hpp"
#include "qsmf/sim/scenario.hpp"
#include "qsmf/sim/text.hpp"

namespace qsmf::tune::validate {
namespace {

using qsmf::sim::fmt;

// Every recording is 120 s at 100 Hz: long enough for a 10 s memory to learn each regime
// several times over, and the length of "a quiet minute, then dropouts".
constexpr double T = 0.01, seconds = 120;
constexpr size_t N = size_t(seconds / T);

// The free numbers of one recording, drawn in a fixed order from the seed's own stream (one
// draw per statement: the order of evaluation inside an expression is unspecified).
struct Draw {
  explicit Draw(uint64_t seed) : rng(qsmf::sim::substream_seed(seed, 91)) {}
  double u(double a, double b) { return rng.uniform(a, b); }
  qsmf::sim::Rng rng;
};

std::string header(uint64_t seed) {
  // F is not used (AutoFilter chooses it, the oracle searches): a number keeps the parser from
  // asking the truth for an acceleration.
  return "T = " + fmt(T, 4) + "\nseed = " + std::to_string(seed) + "\nF = 1\n";
}

qsmf::sim::Trace trace_of(const std::string& text, const std::string& name) {
  qsmf::sim::Scenario s = qsmf::sim::parse_scenario(text, name + ".ini");
  return qsmf::sim::build_trace(s);
}

// The input of `a` up to sample `at`, of `b` from there: two scenarios with the same signal and
// seed, so the truth and every noise model they share draw the same numbers (each model has its
// own sub-stream), and only what `b` adds appears at the change.
qsmf::sim::Trace splice(qsmf::sim::Trace a, const qsmf::sim::Trace& b, size_t at) {
  if (a.size() != b.size() || a.truth != b.truth)
    throw std::logic_error("auto_recordings: spliced scenarios differ in their truth");
  for (size_t k = at; k < a.size(); ++k) a.u[k] = b.u[k];
  a.raw.clear();
  return a;
}

ChangingRecording recording(const char* cls, uint64_t seed, qsmf::sim::Trace tr,
                            std::vector<size_t> changes, std::vector<double> sentinels = {}) {
  if (tr.size() < N) throw std::logic_error("auto_recordings: a recording is shorter than 120 s");
  // The signal's last segment ends on sample N (t = 120 s) or just after: cut at N.
  for (auto* v : {&tr.t, &tr.u, &tr.truth, &tr.truth_d, &tr.truth_dd})
    if (v->size() > N) v->resize(N);
  return {cls, seed, std::move(sentinels), std::move(changes), std::move(tr)};
}

// Holds and minimum-jerk moves from t s to the recording's end, each hold in [h0, h1] s, each move
// in [m0, m1] s to a level in [l0, l1], then a last hold to exactly 120 s: the segments after a
// signal's start, "; hold H; minjerk TO D ...; hold REST\n".
std::string moves_to_end(Draw& d, double t, double h0, double h1, double m0, double m1, double l0,
                         double l1) {
  std::string sig;
  while (t + h1 + m1 < seconds) {  // so that the last hold is >= 0
    const double hold = d.u(h0, h1), move = d.u(m0, m1), to = d.u(l0, l1);
    sig += "; hold " + fmt(hold, 4) + "; minjerk " + fmt(to, 4) + " " + fmt(move, 4);
    t += hold + move;
  }
  return sig + "; hold " + fmt(seconds - t, 6) + "\n";
}

// A slow sine (0.1-0.4 Hz, amplitude 5-20) for the whole recording.
std::string slow_sine(Draw& d, double& amp) {
  amp = d.u(5, 20);
  const double f = d.u(0.1, 0.4);
  return "signal = set 0; sine " + fmt(amp, 4) + " " + fmt(f, 4) + " " + fmt(seconds, 4) + "\n";
}

// The noise's level times 6 half-way (a motor starts, a surface changes).
ChangingRecording noise_x6(uint64_t seed) {
  Draw d(seed);
  double amp = 0;
  const std::string sig = header(seed) + slow_sine(d, amp);
  const double sigma = amp * d.u(0.005, 0.02);
  const auto a = trace_of(sig + "noise = gaussian sigma=" + fmt(sigma, 4) + "\n", "noise-x6");
  const auto b = trace_of(sig + "noise = gaussian sigma=" + fmt(6 * sigma, 4) + "\n", "noise-x6");
  return recording("noise-x6", seed, splice(a, b, N / 2), {N / 2});
}

// At rest with a slow drift for a minute, then fast moves (a joint starts working): the drift
// wants a low F, the moves a high one.
ChangingRecording drift_then_moves(uint64_t seed) {
  Draw d(seed);
  const double level = d.u(20, 60), drift = d.u(1, 4);
  const std::string sig = "signal = set " + fmt(level, 4) + "; ramp " + fmt(level + drift, 4) +
                          " 60" + moves_to_end(d, 60, 1, 3, 0.5, 1.5, 10, 70);
  const double sigma = d.u(0.1, 0.3);
  const auto tr = trace_of(header(seed) + sig + "noise = gaussian sigma=" + fmt(sigma, 4) + "\n",
                           "drift-then-moves");
  return recording("drift-then-moves", seed, tr, {N / 2});
}

// Impulse bursts (EMI from a motor) start at 40 % of a Gaussian-noise recording.
ChangingRecording bursts_onset(uint64_t seed) {
  Draw d(seed);
  double amp = 0;
  const std::string sig = header(seed) + slow_sine(d, amp);
  const double sigma = amp * d.u(0.005, 0.02), p = d.u(0.005, 0.02);
  const double lo = amp * 0.3, hi = amp * 1.0;
  const std::string base = sig + "noise = gaussian sigma=" + fmt(sigma, 4) + "\n";
  const auto a = trace_of(base, "bursts-onset");
  const auto b =
      trace_of(base + "noise = impulse p=" + fmt(p, 4) +
                   " len=geometric:3 amp=uniform:" + fmt(lo, 4) + ":" + fmt(hi, 4) + " pol=+-\n",
               "bursts-onset");
  const size_t at = N * 2 / 5;
  return recording("bursts-onset", seed, splice(a, b, at), {at});
}

// An ultrasonic sensor watching a chair moved about: a quiet minute, then missed echoes
// (reported as 0 cm, held as a sentinel) for the second minute.
ChangingRecording ultrasonic_late_dropouts(uint64_t seed) {
  Draw d(seed);
  const std::string start = "signal = set " + fmt(d.u(30, 70), 4);
  const std::string sig = start + moves_to_end(d, 0, 4, 10, 3, 8, 25, 70);
  const std::string base = header(seed) + "units = cm\n" + sig +
                           "sensor = ultrasonic\nrange_max = 80\ntemperature_c = 20\n"
                           "no_echo = zero\nnoise = gaussian sigma=" +
                           fmt(d.u(0.15, 0.5), 4) + "\n";
  const double p = d.u(0.03, 0.08);
  const auto a = trace_of(base, "ultrasonic-late-dropouts");
  const auto b =
      trace_of(base + "noise = dropout p=" + fmt(p, 4) + " len=geometric:2 value=missing\n",
               "ultrasonic-late-dropouts");
  return recording("ultrasonic-late-dropouts", seed, splice(a, b, N / 2), {N / 2}, {0.0});
}

// Noise that grows steadily from its level to 6 times it (a bearing wearing, a cable warming):
// the Gaussian noise of one scenario, scaled by a ramp. Three regimes: the thirds.
ChangingRecording noise_growing(uint64_t seed) {
  Draw d(seed);
  double amp = 0;
  const std::string sig = header(seed) + slow_sine(d, amp);
  const double sigma = amp * d.u(0.005, 0.02);
  auto tr = trace_of(sig + "noise = gaussian sigma=" + fmt(sigma, 4) + "\n", "noise-growing");
  for (size_t k = 0; k < N; ++k) {
    const double gain = 1 + 5 * double(k) / double(N - 1);
    tr.u[k] = tr.truth[k] + gain * (tr.u[k] - tr.truth[k]);
  }
  return recording("noise-growing", seed, tr, {N / 3, 2 * N / 3});
}

}  // namespace

const std::vector<ChangingClass>& changing_classes() {
  static const std::vector<ChangingClass> all = {
      {"noise-x6", "slow sine, Gaussian noise x6 half-way", noise_x6},
      {"drift-then-moves", "a slow drift at rest for 60 s, then fast moves", drift_then_moves},
      {"bursts-onset", "slow sine, Gaussian noise; impulse bursts from 40 %", bursts_onset},
      {"ultrasonic-late-dropouts", "ultrasonic, a quiet minute, then missed echoes (0 cm held)",
       ultrasonic_late_dropouts},
      {"noise-growing", "slow sine, Gaussian noise growing steadily to 6 times", noise_growing},
  };
  return all;
}

}  // namespace qsmf::tune::validate
