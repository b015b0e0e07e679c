#pragma once
// Recordings with known truth for validating the tuner: one generator per class of sensor and
// noise, each a template of a sim scenario (sim/scenarios/README.md) whose free numbers (levels,
// move durations, noise level and density) are drawn from the recording's seed with the sim's own
// Rng, so a (class, seed) pair gives the same samples on every machine. The scenario text itself
// goes through qsmf::sim::parse_scenario and build_trace: the same signal, noise and sensor
// models (ultrasonic echo times, encoder counts through the HAL's codecs) as qsmf-sim.
#include <cstdint>
#include <string>
#include <vector>

#include "qsmf/sim/trace.hpp"

namespace qsmf::tune::validate {

struct RecordingClass {
  std::string name;
  std::string description;
  // qsmf is what the README recommends for this class (the targets apply to these).
  bool recommended = false;
  // Values the sensor writes for "no reading", as a user would pass --sentinel (empty: none).
  std::vector<double> sentinels;
  // The scenario text for a seed.
  std::string (*scenario)(uint64_t seed) = nullptr;
};

const std::vector<RecordingClass>& classes();
const RecordingClass* find_class(const std::string& name);

struct Recording {
  const RecordingClass* cls = nullptr;
  uint64_t seed = 0;
  std::string scenario_text;
  qsmf::sim::Trace trace;  // u (the filter's input), truth, T
};

Recording make_recording(const RecordingClass& c, uint64_t seed);

}  // namespace qsmf::tune::validate
