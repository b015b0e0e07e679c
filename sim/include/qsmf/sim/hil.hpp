#pragma once
// Hardware in the loop: the sim plays a scenario's sensor frames onto a SocketCAN interface at
// the scenario's rate, qsmf-node filters them, and the sim listens to the node's output frames
// and scores them against the truth exactly as offline. The same frames also go through
// qsmf-node --replay (no bus) for a check that needs no vcan.
//
// "Exactly as offline": the offline reference for the node is the table's headline qsmf row,
// qsmf::Filter<double> with its F, alpha and T (the scenario's F, else qsmf::tune's choice from
// the noisy input), started at rest at 0, fed the same decoded samples (the HAL's codec), the
// missing echoes held where that row holds them (the node's no_echo = no-sample), and quantized
// by the wire's output scale (hal::output_scale); the HIL output must equal it sample for
// sample, and then every metric is equal too.
#include <cstdint>
#include <string>
#include <vector>

#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/protocol.hpp"
#include "qsmf/sim/evaluate.hpp"
#include "qsmf/sim/scenario.hpp"

namespace qsmf::sim {

struct WireSetup {
  hal::FrameId input_id, output_id;
  double value_lsb = 0, derivative_lsb = 0;  // physical units per wire LSB
  std::string node_config;                   // a qsmf-node config with one channel
};

// Refuses (std::invalid_argument) a scenario without a sensor: the node only takes sensor frames.
WireSetup wire_setup(const Scenario& s, const ScenarioResult& r);
// The sensor frames of the trace (alive counter, CRC), priming frame included.
std::vector<hal::CanFrame> sensor_frames(const Trace& tr, const WireSetup& w);

// What came back (or what should come back, for the offline reference).
struct WireRun {
  std::vector<double> y, dy;    // per sample; NaN where no output arrived
  std::vector<uint8_t> status;  // out_status bits per sample
  size_t expected = 0, received = 0, lost = 0, late = 0, rejected_frames = 0, bad = 0;
  std::vector<double> latency_us;  // output kernel time - input send time, per received output
  std::string node_stats;          // qsmf-node --stats
};

// The offline reference: what the node must publish for these samples.
WireRun offline_wire(const ScenarioResult& r, const WireSetup& w);
// Decodes output frames, in arrival order, into per-sample values (alive gaps count as lost).
WireRun decode_outputs(const std::vector<hal::CanFrame>& out, const WireSetup& w, size_t expected);

// Runs qsmf-node --replay on the frames; throws std::runtime_error with the node's message.
WireRun run_replay(const std::string& node, const std::vector<hal::CanFrame>& frames,
                   const WireSetup& w, double T, size_t expected, const std::string& work_dir);

struct LiveOptions {
  std::string node;          // qsmf-node executable
  std::string interface;     // e.g. vcan0
  double speed = 1.0;        // 1 = the scenario's rate; 10 = ten times faster (the node uses
                             // the nominal T, so the results do not change)
  double late_factor = 1.0;  // an output later than late_factor * T (at the played rate) is late
  std::string work_dir;
  bool quiet = false;
};
// Starts qsmf-node on the interface, plays the frames, collects the outputs, stops the node.
WireRun run_live(const std::vector<hal::CanFrame>& frames, const WireSetup& w, double T,
                 size_t expected, const LiveOptions& o);

// The HIL row of the table: the scores of a wire run, and whether it equals the reference.
struct HilComparison {
  Metrics offline, hil;
  size_t mismatches = 0;  // samples whose value or derivative differs from the reference
  size_t first_mismatch = 0;
};
HilComparison compare(const ScenarioResult& r, const WireRun& reference, const WireRun& got);

}  // namespace qsmf::sim
