#pragma once
// Noise models, applied in the order a scenario lists them; each draws from its own seeded
// stream. Text form (one model per `noise =` / `input_noise =` line, key=value words):
//   gaussian sigma=S                          additive white Gaussian noise
//   impulse  p=P len=DIST amp=DIST pol=+|-|+-  bursts: a burst starts at a sample with
//                                              probability P (when none is running); it lasts
//                                              len samples (>= 1) and adds pol*amp to each
//   dropout  p=P len=DIST value=0|max|missing|<number>
//                                              bursts of samples replaced by a fixed value;
//                                              "missing" leaves it to the sensor (no echo)
//   quantize step=Q                           rounds to multiples of Q
//   nan      p=P                               single samples replaced by NaN
//   clip     lo=A hi=B                         saturation to [A, B]
//   pulse    at=S dur=S amp=A                  a deterministic pulse: adds A from time `at` for
//                                              `dur` seconds (the paper's Fig. 8 disturbances)
// DIST: a number (fixed), uniform:A:B (integers for len), or geometric:MEAN (len >= 1, mean MEAN).
#include <cstdint>
#include <string>
#include <vector>

#include "qsmf/sim/rng.hpp"

namespace qsmf::sim {

struct Dist {
  enum class Kind { fixed, uniform, geometric } kind = Kind::fixed;
  double a = 1, b = 1;  // fixed: a; uniform: [a, b]; geometric: mean a (>= 1)
  static Dist parse(const std::string& text, const std::string& where);
  double draw(Rng& r) const;
  uint64_t draw_len(Rng& r) const;  // >= 1
  double mean_len() const;
  uint64_t quantile_len(double q) const;  // smallest L with P(len <= L) >= q
};

enum class NoiseKind { gaussian, impulse, dropout, quantize, nan, clip, pulse };
enum class Fill { number, zero, max, missing };

struct NoiseModel {
  NoiseKind kind = NoiseKind::gaussian;
  double sigma = 0;
  double p = 0;
  Dist len;
  Dist amp;
  int pol = 0;  // +1, -1, 0 = random sign per burst
  Fill fill = Fill::zero;
  double fill_value = 0;
  double step = 0;
  double lo = 0, hi = 0;
  double at = 0, dur = 0, pulse_amp = 0;
  std::string text;  // as written, for reports

  static NoiseModel parse(const std::string& text, const std::string& where);
  // The value a dropout writes; `max` is the scenario's sensor maximum.
  bool burst_kind() const { return kind == NoiseKind::impulse || kind == NoiseKind::dropout; }
};

// What a noise model did, for the report and for tests of density.
struct NoiseCounts {
  uint64_t impulses = 0;  // samples hit by impulse bursts
  uint64_t bursts = 0;    // bursts started (impulse and dropout)
  uint64_t dropped = 0;   // samples dropped out
  uint64_t nans = 0;
  uint64_t clipped = 0;
};

// Applies the model to x in place. `missing[k]` is set for dropouts with value=missing (and for
// value=max when the sensor decides what its maximum is: then x[k] is left unchanged).
void apply_noise(const NoiseModel& m, Rng& rng, double range_max, double T, std::vector<double>& x,
                 std::vector<uint8_t>& missing, NoiseCounts& counts);

}  // namespace qsmf::sim
