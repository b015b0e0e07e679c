#pragma once
// Scenarios are data: one INI-style file each (sim/scenarios/*.ini), `key = value` lines, '#'
// comments, `noise` and `input_noise` may repeat. See sim/scenarios/README.md for every key.
#include <cstdint>
#include <string>
#include <vector>

#include "qsmf/sim/noise.hpp"
#include "qsmf/sim/signal.hpp"
#include "qsmf/sim/trace.hpp"

namespace qsmf::sim {

enum class SensorKind { none, ultrasonic, encoder };
enum class NoEcho { zero, max };
enum class EncoderOutput { velocity, angle };

struct Scenario {
  std::string name;
  std::string description;
  std::string file;        // where it was read from
  std::string units = "";  // of the filter's input, for plots and tables
  double T = 0.001;
  double duration = 0;  // 0: the signal's own duration
  uint64_t seed = 1;
  Signal signal;
  std::string signal_text;
  SensorKind sensor = SensorKind::none;
  double range_max = 0;           // sensor maximum (dropout value=max, ultrasonic range)
  double temperature_c = 20;      // ultrasonic: speed of sound c = 331.3 + 0.606 theta m/s
  NoEcho no_echo = NoEcho::zero;  // ultrasonic: what a missing echo reads as (paper 4.1)
  uint32_t counts_per_rev = 10000;
  EncoderOutput encoder_output = EncoderOutput::velocity;
  std::vector<NoiseModel> noise;        // on the physical quantity, before the sensor
  std::vector<NoiseModel> input_noise;  // on the filter's input, after the sensor
  // F = F_fixed if given: the headline qsmf's and the comparators'. Else (F = auto) the headline
  // runs qsmf::tune's choice and the comparators' qsmf-truthF F_margin * max |d^2 truth / dt^2|
  // (F_auto), at alpha.
  double F_fixed = 0;
  double F_margin = 10;
  double alpha = 4;
  double settle = 0;                // s: metrics are computed from here on
  double max_lag = 0.25;            // s: largest delay the lag search tries
  double settle_band = 0.05;        // settling time band, fraction of the step
  double zoom_t0 = 0, zoom_t1 = 0;  // plot zoom window (0, 0: none)

  double F() const;   // needs build() first when the rule is automatic
  double F_auto = 0;  // filled by build()
};

// Parses a scenario file. Throws std::runtime_error("<file>:<line>: <key>: <what>").
Scenario load_scenario(const std::string& path);
// Parses scenario text (the same format); `origin` is used in messages.
Scenario parse_scenario(const std::string& text, const std::string& origin);
// Generates the trace; deterministic for a given scenario (seed included).
Trace build_trace(Scenario& s);
// Every *.ini in dir, sorted by name.
std::vector<std::string> scenario_files(const std::string& dir);

// Speed of sound (m/s) at theta degrees C, as the HAL's ultrasonic codec uses it.
constexpr double speed_of_sound(double theta_c) { return 331.3 + 0.606 * theta_c; }

}  // namespace qsmf::sim
