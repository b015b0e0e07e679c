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

#include "qsmf/hal/channel.hpp"
#include "qsmf/hal/dbc_channel.hpp"
#include "qsmf/hal/dbc_source.hpp"
#include "qsmf/hal/decode.hpp"
#include "qsmf/hal/encoder_codec.hpp"
#include "qsmf/hal/protocol.hpp"
#include "qsmf/hal/ultrasonic_codec.hpp"

namespace qsmf::node {

enum class Sensor : uint8_t { encoder, ultrasonic, dbc };
enum class Policy : uint8_t { f32, f64, fixed };  // float, double, Q16.16 fixed point
// What qsmf-tune --config ... --write-config chooses F and alpha for: the channel's value x1 or
// its derivative x2 (the node itself filters the same either way).
enum class TuneFor : uint8_t { value, derivative };
// What the output's derivative is: qsmf's x2, the velocity stage's (qsmf/velocity_stage.hpp) or
// the gated stage's (qsmf/gated_stage.hpp).
enum class Velocity : uint8_t { x2, stage, gated };

// A [channel NAME] section. Every key writes one field below (config.cpp's key table says which,
// and docs/node-keys.md lists them); a key not set leaves its field's default, which for every
// sensor's own keys is the HAL's: they are written into the HAL's own configs.
struct ChannelConfig {
  std::string name;
  int line = 0;  // the [channel NAME] line, for errors found after the section is read
  // The keys of every sensor.
  Sensor sensor = Sensor::encoder;
  hal::FrameId input{};
  hal::FrameId output{};  // {0, false}: the protocol default for the sensor and mode
  double F = 0;           // with F = auto: the first F, qsmf::auto_start_F(F_min, F_max)
  double alpha = 0;
  // F = auto: qsmf::AutoFilter chooses F in [F_min, F_max] while the node runs (float, double).
  bool F_auto = false;
  double F_min = 0, F_max = 0;
  TuneFor objective = TuneFor::value;  // F = auto: what its scores estimate the error of
  qsmf::AutoSearch search = qsmf::AutoSearch::automatic;  // F = auto: how it chooses candidates
  double T = 0;                                           // nominal period, s
  bool from_timestamps = false;  // dt from timestamps instead of T (T is then the nominal period)
  bool receive_timestamps = false;  // with from_timestamps: the kernel's receive time (live) or
                                    // the log's (replay) instead of the sensor's own field
  Policy policy = Policy::f32;
  bool start_at_first_sample =
      hal::Channel<hal::EncoderCodec<double>>::Config{}.start_at_first_sample;
  int stale_timeout_ms = 0;           // 0: no stale outputs
  TuneFor tune_for = TuneFor::value;  // read by qsmf-tune --config only
  Velocity velocity = Velocity::x2;
  double velocity_ratio = 0;  // velocity = stage or gated: the Kalman filter's ratio, 1/s^2
  double velocity_gate = 0;   // velocity = gated: the gate on |u - x1|, input units
  // Each sensor's own keys, in the HAL's configs. Their identifier, T and time source are the
  // keys above, which channel_config.hpp sets when it builds the channel.
  struct Encoder {
    hal::EncoderDecoder::Config decoder{};  // max_abs_delta
    hal::EncoderCodecConfig codec{};        // counts_per_rev, unit, mode
  } encoder;
  struct Ultrasonic {
    hal::UltrasonicDecoder::Config decoder{};  // max_echo_us
    hal::UltrasonicCodecConfig codec{};        // temperature, no_echo, max_range_cm
  } ultrasonic;
  // sensor = dbc: a signal of a DBC-described message, resolved from the DBC file when the
  // section is read into dbc.channel.in (its identifier is then also input); the output is
  // qsmf's output frame at output with dbc.channel's value_lsb and derivative_lsb, or the DBC's
  // message output_message (dbc.channel.format dbc, dbc.channel.dbc_out).
  struct Dbc {
    std::string file;       // as resolved (a relative path is taken from the config's directory)
    std::string signal;     // MESSAGE.SIGNAL
    std::string counter;    // a rolling counter signal of the same message, or empty
    hal::DbcRange range{};  // range = LO:HI | off: replaces the signal's [min|max] in channel.in
    std::string output_message;  // empty: qsmf's output frame
    hal::DbcChannelConfig channel{};
  } dbc;
};

struct NodeConfig {
  std::string interface;  // [node] interface: the default for --interface
  hal::FrameId status_id = hal::default_node_status_id;
  int status_period_ms = 1000;  // 0: no status frames
  std::vector<ChannelConfig> channels;
};

// Every key of the file, one row each, from the table the parser reads: as Markdown, the
// reference docs/node-keys.md holds (its defaults are read from the configs above, so the HAL's).
std::string key_reference();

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
