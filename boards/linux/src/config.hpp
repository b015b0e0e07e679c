#pragma once
// qsmf-node's configuration file: an INI-like text, one "key = value" per line, grouped in
// sections [node] and [channel NAME]; '#' starts a comment. qsmf-node.example.conf beside this
// directory documents every key. Every error names the file, the line and the key:
//   node.conf:12: key 'F': expected a number > 0, got 'fast'
// A line may hold no control byte (0x00-0x1F but tab, and DEL; the '\r' of a CRLF line end is
// fine); one that does is refused naming its column, the byte escaped:
//   node.conf:5:6: key 'F': control character \x00 in '2\x003'
#include <stdint.h>

#include <string>
#include <string_view>
#include <vector>

#include "qsmf/hal/dbc_output.hpp"
#include "qsmf/hal/dbc_source.hpp"
#include "qsmf/hal/encoder_codec.hpp"
#include "qsmf/hal/protocol.hpp"
#include "qsmf/hal/ultrasonic_codec.hpp"

namespace qsmf::node {

enum class Sensor : uint8_t { encoder, ultrasonic, dbc };
enum class Policy : uint8_t { f32, f64, fixed };  // float, double, Q16.16 fixed point
// What qsmf-tune --config ... --write-config chooses F and alpha for: the channel's value x1 or
// its derivative x2 (the node itself filters the same either way).
enum class TuneFor : uint8_t { value, derivative };

struct ChannelConfig {
  std::string name;
  int line = 0;  // the [channel NAME] line, for errors found after the section is read
  Sensor sensor = Sensor::encoder;
  hal::FrameId input{};
  hal::FrameId output{};  // {0, false}: the protocol default for the sensor and mode
  double F = 0;
  double alpha = 0;
  double T = 0;                  // nominal period, s
  bool from_timestamps = false;  // dt from timestamps instead of T (T is then the nominal period)
  bool receive_timestamps = false;  // with from_timestamps: the kernel's receive time (live) or
                                    // the log's (replay) instead of the sensor's own field
  Policy policy = Policy::f32;
  bool start_at_first_sample = true;
  int stale_timeout_ms = 0;  // 0: no stale outputs
  TuneFor tune_for = TuneFor::value;
  // encoder
  uint32_t counts_per_rev = 4096;
  hal::EncoderMode mode = hal::EncoderMode::velocity;
  hal::AngleUnit unit = hal::AngleUnit::degrees;
  uint32_t max_abs_delta = 0x7FFFFFFFu;
  // ultrasonic
  double temperature_c = 20.0;
  hal::NoEcho no_echo = hal::NoEcho::max_range;
  double max_range_cm = 80.0;
  uint16_t max_echo_us = 60000;
  // dbc: a signal of a DBC-described message (input_id is the message's identifier), resolved
  // from the DBC file when the section is read; the output is qsmf's output frame at output_id
  // with value_lsb / derivative_lsb, or the DBC's output_message.
  std::string dbc_file;   // as resolved (a relative path is taken from the config's directory)
  std::string signal;     // MESSAGE.SIGNAL
  std::string counter;    // a rolling counter signal of the same message, or empty
  hal::DbcRange range{};  // range = LO:HI | off: replaces the signal's [min|max] in dbc_in
  hal::DbcSource dbc_in{};
  double value_lsb = 0.001;         // physical units per LSB of the int24 value
  double derivative_lsb = 0.001;    // ... and of the derivative (units/s)
  bool dbc_output_message = false;  // output_message set: the output is that DBC message
  std::string output_message;
  hal::DbcOutput dbc_out{};
};

struct NodeConfig {
  std::string interface;  // [node] interface: the default for --interface
  hal::FrameId status_id = hal::default_node_status_id;
  int status_period_ms = 1000;  // 0: no status frames
  std::vector<ChannelConfig> channels;
};

// Parses text read from filename (used in messages only). On error returns false and error is
// "filename:line: ..." naming the key where there is one.
bool parse_config(std::string_view text, const std::string& filename, NodeConfig& out,
                  std::string& error);
// Reads and parses a file; a file that cannot be read is an error naming it and strerror.
bool load_config(const std::string& path, NodeConfig& out, std::string& error);

// Whether a channel reads or writes CAN FD frames (a DBC message of VFrameFormat ..._CAN_FD):
// the node's socket then enables CAN_RAW_FD_FRAMES and needs an interface with MTU 72.
bool needs_can_fd(const NodeConfig& cfg);

// "0x100" (1..3 hex digits: 11-bit) or "0x00000100" (8 hex digits: 29-bit), as candump writes
// identifiers; the "0x" is optional. false with a reason on anything else.
// hal::frame_id_text() writes them back.
bool parse_frame_id(std::string_view text, hal::FrameId& out, std::string& why);

}  // namespace qsmf::node
