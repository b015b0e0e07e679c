// qsmf-node configuration parser: see config.hpp and qsmf-node.example.conf.
#include "config.hpp"

#include <errno.h>
#include <string.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "qsmf/hal/frame_id_text.hpp"
#include "qsmf/hal/host/dbc.hpp"
#include "qsmf/hal/host/text_escape.hpp"

namespace qsmf::node {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

bool parse_double(std::string_view v, double& out) {
  if (v.empty()) return false;
  const char* b = v.data();
  const char* e = v.data() + v.size();
  if (*b == '+') ++b;  // from_chars refuses a leading '+'
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(out);
}

bool parse_u64(std::string_view v, uint64_t& out) {
  if (v.empty()) return false;
  int base = 10;
  if (v.size() > 2 && v[0] == '0' && (v[1] == 'x' || v[1] == 'X')) {
    base = 16;
    v.remove_prefix(2);
  }
  const auto r = std::from_chars(v.data(), v.data() + v.size(), out, base);
  return r.ec == std::errc() && r.ptr == v.data() + v.size();
}

bool parse_bool(std::string_view v, bool& out) {
  if (v == "yes" || v == "true" || v == "on" || v == "1") {
    out = true;
    return true;
  }
  if (v == "no" || v == "false" || v == "off" || v == "0") {
    out = false;
    return true;
  }
  return false;
}

// The shortest text that reads back as x (20, 0.001), as a config would write it.
std::string number_text(double x) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

// ---- The words a setting takes ------------------------------------------------------------------
// One list per setting: it reads the value, words the message that refuses another ("expected
// a, b or c") and names the default in the reference.
template <class T> struct Choice {
  const char* word;
  T value;
};

constexpr Choice<Sensor> sensors[] = {
    {"encoder", Sensor::encoder}, {"ultrasonic", Sensor::ultrasonic}, {"dbc", Sensor::dbc}};
constexpr Choice<Policy> policies[] = {
    {"float", Policy::f32}, {"double", Policy::f64}, {"fixed", Policy::fixed}};
constexpr Choice<bool> time_fields[] = {{"sensor", false},
                                        {"receive", true}};  // receive_timestamps
constexpr Choice<hal::EncoderMode> modes[] = {{"velocity", hal::EncoderMode::velocity},
                                              {"angle", hal::EncoderMode::angle}};
constexpr Choice<hal::AngleUnit> units[] = {{"deg", hal::AngleUnit::degrees},
                                            {"rad", hal::AngleUnit::radians}};
constexpr Choice<hal::NoEcho> no_echoes[] = {{"zero", hal::NoEcho::zero},
                                             {"max-range", hal::NoEcho::max_range},
                                             {"no-sample", hal::NoEcho::no_sample}};
constexpr Choice<bool> yes_no[] = {{"yes", true}, {"no", false}};  // parse_bool reads more words
constexpr Choice<TuneFor> tune_fors[] = {{"value", TuneFor::value},
                                         {"derivative", TuneFor::derivative}};
constexpr Choice<qsmf::AutoSearch> searches[] = {{"auto", qsmf::AutoSearch::automatic},
                                                 {"ladder", qsmf::AutoSearch::ladder},
                                                 {"hill", qsmf::AutoSearch::hill}};
constexpr Choice<Velocity> velocities[] = {
    {"x2", Velocity::x2}, {"stage", Velocity::stage}, {"gated", Velocity::gated}};

template <class T, size_t N> std::string word_of(const Choice<T> (&c)[N], T v) {
  for (const Choice<T>& x : c)
    if (x.value == v) return x.word;
  return "?";
}

// "a, b or c"
template <class T, size_t N> std::string words(const Choice<T> (&c)[N]) {
  std::string s;
  for (size_t i = 0; i < N; ++i)
    s += std::string(i == 0 ? "" : i + 1 == N ? " or " : ", ") + c[i].word;
  return s;
}

struct Parser {
  const std::string& file;
  std::string& error;
  int line = 0;
  std::string_view key;  // the key whose value is being read

  bool fail(std::string_view k, const std::string& msg) {
    error = file + ":" + std::to_string(line) + ": ";
    if (!k.empty()) error += "key '" + hal::escape_text(k) + "': ";
    error += msg;
    return false;
  }
  bool fail(const std::string& msg) { return fail(key, msg); }
  bool fail_line(int at, const std::string& msg) {
    error = file + ":" + std::to_string(at) + ": " + msg;
    return false;
  }
  // "node.conf:5:5: key 'F': control character \x00 in '2\x003'": the byte at column at + 1 of
  // the line, and the value that holds it (or the whole line, when the byte is not in a value).
  bool control_byte(std::string_view body, size_t at) {
    const auto blanks_off = [](std::string_view s) {  // trim() would also drop a final '\r'
      while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
      while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
      return s;
    };
    const std::string_view code = body.substr(0, body.find('#'));
    const size_t eq = code.find('=');
    std::string_view k, shown = blanks_off(body);
    if (at < code.size() && eq != std::string_view::npos && at > eq) {
      k = blanks_off(code.substr(0, eq));
      shown = blanks_off(code.substr(eq + 1));
    }
    error = file + ":" + std::to_string(line) + ":" + std::to_string(at + 1) + ": ";
    if (!k.empty()) error += "key '" + hal::escape_text(k) + "': ";
    error += "control character " + hal::escape_byte(static_cast<unsigned char>(body[at])) +
             " in '" + hal::escape_text(shown) + "'";
    return false;
  }

  // The kinds of value a key takes; each writes out only when the value is good.
  bool number(std::string_view v, double& out, double lo, bool lo_open, const char* what) {
    double x = 0;
    if (!parse_double(v, x))
      return fail(std::string("expected ") + what + ", got '" + hal::escape_text(v) + "'");
    if (lo_open ? !(x > lo) : !(x >= lo))
      return fail(std::string("expected ") + what + ", got " + hal::escape_text(v));
    out = x;
    return true;
  }
  template <class U> bool integer(std::string_view v, U& out, uint64_t lo, uint64_t hi) {
    uint64_t x = 0;
    if (!parse_u64(v, x) || x < lo || x > hi)
      return fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got '" + hal::escape_text(v) + "'");
    out = U(x);
    return true;
  }
  bool frame_id(std::string_view v, hal::FrameId& out) {
    std::string why;
    if (!parse_frame_id(v, out, why)) return fail(why);
    return true;
  }
  template <class T, size_t N> bool choice(std::string_view v, const Choice<T> (&c)[N], T& out) {
    for (const Choice<T>& x : c)
      if (v == x.word) {
        out = x.value;
        return true;
      }
    return fail("expected " + words(c) + ", got '" + hal::escape_text(v) + "'");
  }
  bool yes_or_no(std::string_view v, bool& out) {
    if (parse_bool(v, out)) return true;
    return fail("expected " + words(yes_no) + ", got '" + hal::escape_text(v) + "'");
  }
};

// ---- The keys -------------------------------------------------------------------------------
// Every key of the file is one row of `keys` below: its name, where it may stand, whether a
// channel needs it, what it sets and how it reads its value, and its default (read back from a
// default NodeConfig/ChannelConfig, whose sensor fields are the HAL's own configs). The parser,
// its checks and messages, and the reference (key_reference(), docs/node-keys.md) all read it; the
// code below names a key by its K, never by its spelling.

enum class K : uint8_t {
  interface,
  status_id,
  status_period_ms,  // [node]
  sensor,
  input_id,
  output_id,
  F,
  alpha,
  T,
  nominal_T,
  timestamps,
  policy,
  start_at_first_sample,
  tune_for,
  velocity,
  velocity_ratio,
  velocity_gate,
  stale_timeout_ms,  // [channel], every sensor
  counts_per_rev,
  mode,
  unit,
  max_abs_delta,  // sensor = encoder
  temperature,
  no_echo,
  max_range_cm,
  max_echo_us,  // sensor = ultrasonic
  dbc,
  signal,
  counter,
  range,
  value_lsb,
  derivative_lsb,
  output_message,
  output_value,
  output_derivative,
  output_status,
  output_counter,  // sensor = dbc
  F_min,
  F_max,      // [channel] with F = auto
  objective,  // [channel] with F = auto
  search,     // [channel] with F = auto
  count
};
constexpr size_t key_count = size_t(K::count);

enum class Where : uint8_t { node, channel, encoder, ultrasonic, dbc };  // channel: every sensor
enum class Need : uint8_t {
  optional,
  required,         // every [channel] (of its sensor) sets it; input_id: but sensor = dbc's
  from_timestamps,  // only with T = from-timestamps
};

struct Key {
  K id;
  const char* name;
  Where where;
  Need need;
  // Reads the value into the config (false: p.error says why). nullptr: read when the section
  // ends, with the keys it goes with (finish_dbc).
  bool (*set)(Parser& p, NodeConfig& n, ChannelConfig& c, std::string_view v);
  // The key's value in a config, as the file writes it: given the default configs, its default.
  // nullptr: none (a required key, or one without which nothing is set).
  std::string (*value)(const NodeConfig& n, const ChannelConfig& c);
  const char* sets;  // what it sets, for people (Markdown)
};

using NC = NodeConfig;
using CC = ChannelConfig;
using SV = std::string_view;

constexpr Key keys[] = {
    {K::interface, "interface", Where::node, Need::optional,
     [](Parser& p, NC& n, CC&, SV v) {
       if (v.empty() || v.size() > 15)
         return p.fail("expected an interface name of 1 to 15 characters, got '" +
                       hal::escape_text(v) + "'");
       n.interface = std::string(v);
       return true;
     },
     nullptr, "the SocketCAN interface without `--interface` (without either: vcan0)"},
    {K::status_id, "status_id", Where::node, Need::optional,
     [](Parser& p, NC& n, CC&, SV v) { return p.frame_id(v, n.status_id); },
     [](const NC& n, const CC&) { return std::string(hal::frame_id_text(n.status_id).c_str()); },
     "the identifier of the NodeStatus frames (`hal::default_node_status_id`)"},
    {K::status_period_ms, "status_period_ms", Where::node, Need::optional,
     [](Parser& p, NC& n, CC&, SV v) { return p.integer(v, n.status_period_ms, 0, 3600000); },
     [](const NC& n, const CC&) { return std::to_string(n.status_period_ms); },
     "ms between two bursts of status frames (16 multiplexed counters); 0: none"},

    {K::sensor, "sensor", Where::channel, Need::required,
     [](Parser& p, NC&, CC& c, SV v) { return p.choice(v, sensors, c.sensor); }, nullptr,
     "what the channel reads: `encoder` or `ultrasonic` frames (hal/PROTOCOL.md) or a DBC "
     "signal"},
    {K::input_id, "input_id", Where::channel, Need::required,
     [](Parser& p, NC&, CC& c, SV v) { return p.frame_id(v, c.input); }, nullptr,
     "the sensor frames' identifier (the decoder's `id`); not with sensor = dbc, whose "
     "message's identifier it is"},
    {K::output_id, "output_id", Where::channel, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) { return p.frame_id(v, c.output); },
     [](const NC&, const CC&) {
       return std::string("the protocol's: ") +
              hal::frame_id_text(hal::default_encoder_velocity_out_id).c_str() +
              " (encoder velocity), " +
              hal::frame_id_text(hal::default_encoder_angle_out_id).c_str() + " (angle), " +
              hal::frame_id_text(hal::default_ultrasonic_out_id).c_str() +
              " (ultrasonic); sensor = dbc: this or output_message";
     },
     "the identifier of qsmf's output frame (`Channel::Config::out`)"},
    {K::F, "F", Where::channel, Need::required,
     [](Parser& p, NC&, CC& c, SV v) {
       if (v == "auto") {
         c.F_auto = true;
         return true;
       }
       return p.number(v, c.F, 0, true, "a number > 0 (input units/s^2), or auto");
     },
     nullptr,
     "the filter's F, the acceleration bound (input units/s²); `auto`: chosen while the node "
     "runs, in [F_min, F_max] (`qsmf::AutoFilter`, policy float or double)"},
    {K::alpha, "alpha", Where::channel, Need::required,
     [](Parser& p, NC&, CC& c, SV v) { return p.number(v, c.alpha, 1, false, "a number >= 1"); },
     nullptr, "the filter's α (1: ESDS-BE)"},
    {K::T, "T", Where::channel, Need::required,
     [](Parser& p, NC&, CC& c, SV v) {
       if (v == "from-timestamps") {
         c.from_timestamps = true;
         return true;
       }
       return p.number(v, c.T, 0, true, "a period in seconds > 0, or from-timestamps");
     },
     nullptr,
     "the sample period in s (the filter's and the codec's T), or `from-timestamps`: each "
     "step's dt from the frames' times"},
    {K::nominal_T, "nominal_T", Where::channel, Need::from_timestamps,
     [](Parser& p, NC&, CC& c, SV v) {
       return p.number(v, c.T, 0, true, "a period in seconds > 0");
     },
     [](const NC&, const CC& c) {
       return number_text(c.encoder.codec.T) + " (encoder), " + number_text(c.ultrasonic.codec.T) +
              " (ultrasonic): the codecs' T; sensor = dbc: required";
     },
     "with T = from-timestamps, the period to assume (after lost frames, and as the filter's T)"},
    {K::timestamps, "timestamps", Where::channel, Need::from_timestamps,
     [](Parser& p, NC&, CC& c, SV v) { return p.choice(v, time_fields, c.receive_timestamps); },
     [](const NC&, const CC& c) { return word_of(time_fields, c.receive_timestamps); },
     "with T = from-timestamps, whose time: the frame's own field (`sensor`) or the kernel's "
     "receive time, the log's in a replay (`receive`, the only one for sensor = dbc)"},
    {K::policy, "policy", Where::channel, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) { return p.choice(v, policies, c.policy); },
     [](const NC&, const CC& c) { return word_of(policies, c.policy); },
     "the filter's number type: `float`, `double` or `fixed` (Q16.16)"},
    {K::start_at_first_sample, "start_at_first_sample", Where::channel, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) { return p.yes_or_no(v, c.start_at_first_sample); },
     [](const NC&, const CC& c) { return word_of(yes_no, c.start_at_first_sample); },
     "start the filter at the first sample, at rest (no: at rest at 0, as the paper)"},
    {K::tune_for, "tune_for", Where::channel, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) { return p.choice(v, tune_fors, c.tune_for); },
     [](const NC&, const CC& c) { return word_of(tune_fors, c.tune_for); },
     "what `qsmf-tune --config` chooses F and alpha for: `value` (x1) or `derivative` (x2, a "
     "velocity); the node itself does not read it"},
    {K::velocity, "velocity", Where::channel, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) { return p.choice(v, velocities, c.velocity); },
     [](const NC&, const CC& c) { return word_of(velocities, c.velocity); },
     "the derivative the output publishes: `x2` (qsmf's), `stage` (the velocity stage's: a "
     "constant-velocity Kalman filter on x1) or `gated` (the gated stage's: the Kalman filter on "
     "the input, fed the samples within velocity_gate of x1); what `qsmf-tune --objective "
     "derivative` may choose; stage and gated: float and double policies"},
    {K::velocity_ratio, "velocity_ratio", Where::channel, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) {
       return p.number(v, c.velocity_ratio, 0, true, "a ratio > 0 (1/s^2)");
     },
     nullptr,
     "with velocity = stage or gated, the Kalman filter's ratio sigma_a/sigma_n in 1/s² (ratio T² "
     "from 1e-20 to 1000)"},
    {K::velocity_gate, "velocity_gate", Where::channel, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) {
       return p.number(v, c.velocity_gate, 0, true, "a gate > 0 (input units)");
     },
     nullptr,
     "with velocity = gated, the gate in input units: the Kalman filter takes the samples u with "
     "|u - x1| <= gate and coasts through the others"},
    {K::stale_timeout_ms, "stale_timeout_ms", Where::channel, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) { return p.integer(v, c.stale_timeout_ms, 0, 3600000); },
     [](const NC&, const CC& c) { return std::to_string(c.stale_timeout_ms); },
     "ms without an accepted frame after which a Stale output is published, and again every "
     "as long; 0: never"},

    {K::counts_per_rev, "counts_per_rev", Where::encoder, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) {
       return p.integer(v, c.encoder.codec.counts_per_rev, 1, 0xFFFFFFFFu);
     },
     [](const NC&, const CC& c) { return std::to_string(c.encoder.codec.counts_per_rev); },
     "`EncoderCodecConfig::counts_per_rev`: counts per revolution, after quadrature ×4 decoding"},
    {K::mode, "mode", Where::encoder, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) { return p.choice(v, modes, c.encoder.codec.mode); },
     [](const NC&, const CC& c) { return word_of(modes, c.encoder.codec.mode); },
     "`EncoderCodecConfig::mode`: filter the differentiated `velocity` or the `angle` (x2 is "
     "then the velocity)"},
    {K::unit, "unit", Where::encoder, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) { return p.choice(v, units, c.encoder.codec.unit); },
     [](const NC&, const CC& c) { return word_of(units, c.encoder.codec.unit); },
     "`EncoderCodecConfig::unit`: the filter's unit, `deg` or `rad` (the wire is in degrees)"},
    {K::max_abs_delta, "max_abs_delta", Where::encoder, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) {
       return p.integer(v, c.encoder.decoder.max_abs_delta, 1, 0x7FFFFFFFu);
     },
     [](const NC&, const CC& c) { return std::to_string(c.encoder.decoder.max_abs_delta); },
     "`EncoderDecoder::Config::max_abs_delta`: counts per frame beyond which a jump is "
     "rejected as out of range (the default: any)"},

    {K::temperature, "temperature", Where::ultrasonic, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) {
       double t = 0;
       if (!parse_double(v, t) || !(hal::speed_of_sound(t) > 0))
         return p.fail("expected an air temperature in degC above -546, got '" +
                       hal::escape_text(v) + "'");
       c.ultrasonic.codec.temperature_c = t;
       return true;
     },
     [](const NC&, const CC& c) { return number_text(c.ultrasonic.codec.temperature_c); },
     "`UltrasonicCodecConfig::temperature_c`: the air temperature in °C (c = 331.3 + 0.606 θ "
     "m/s)"},
    {K::no_echo, "no_echo", Where::ultrasonic, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) { return p.choice(v, no_echoes, c.ultrasonic.codec.no_echo); },
     [](const NC&, const CC& c) { return word_of(no_echoes, c.ultrasonic.codec.no_echo); },
     "`UltrasonicCodecConfig::no_echo`: a missing echo read as `zero`, as `max-range`, or "
     "`no-sample` (the filter holds)"},
    {K::max_range_cm, "max_range_cm", Where::ultrasonic, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) {
       return p.number(v, c.ultrasonic.codec.max_range_cm, 0, true, "a distance in cm > 0");
     },
     [](const NC&, const CC& c) { return number_text(c.ultrasonic.codec.max_range_cm); },
     "`UltrasonicCodecConfig::max_range_cm`: what no_echo = max-range reads, cm"},
    {K::max_echo_us, "max_echo_us", Where::ultrasonic, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) {
       return p.integer(v, c.ultrasonic.decoder.max_echo_us, 1, 0xFFFE);
     },
     [](const NC&, const CC& c) { return std::to_string(c.ultrasonic.decoder.max_echo_us); },
     "`UltrasonicDecoder::Config::max_echo_us`: a longer echo time (but \"no echo\") is "
     "rejected as out of range"},

    {K::dbc, "dbc", Where::dbc, Need::required,
     [](Parser& p, NC&, CC& c, SV v) {
       c.dbc.file = std::string(v);
       if (c.dbc.file.front() != '/') {  // relative to the config file, as an include would be
         const size_t slash = p.file.rfind('/');
         if (slash != std::string::npos) c.dbc.file = p.file.substr(0, slash + 1) + c.dbc.file;
       }
       return true;
     },
     nullptr, "the DBC file (a relative path: from the config file's directory)"},
    {K::signal, "signal", Where::dbc, Need::required,
     [](Parser&, NC&, CC& c, SV v) {
       c.dbc.signal = std::string(v);
       return true;
     },
     nullptr, "the signal filtered, `MESSAGE.SIGNAL` (the message's identifier is the input)"},
    {K::counter, "counter", Where::dbc, Need::optional,
     [](Parser&, NC&, CC& c, SV v) {
       c.dbc.counter = std::string(v);
       return true;
     },
     nullptr, "a rolling counter signal of the same message: gaps counted lost, repeats rejected"},
    {K::range, "range", Where::dbc, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) {
       std::string why;
       if (!hal::parse_range(v, c.dbc.range, why)) return p.fail(why);
       return true;
     },
     [](const NC&, const CC&) { return std::string("the DBC's [min|max]"); },
     "`LO:HI`: the values accepted instead of the signal's [min|max]; `off`: any (NaN and "
     "infinities are still refused)"},
    {K::value_lsb, "value_lsb", Where::dbc, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) {
       return p.number(v, c.dbc.channel.value_lsb, 0, true,
                       "a number > 0 (signal units per LSB)");
     },
     [](const NC&, const CC& c) { return number_text(c.dbc.channel.value_lsb); },
     "`DbcChannelConfig::value_lsb`: signal units per LSB of the output frame's value"},
    {K::derivative_lsb, "derivative_lsb", Where::dbc, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) {
       return p.number(v, c.dbc.channel.derivative_lsb, 0, true,
                       "a number > 0 (signal units/s per LSB)");
     },
     [](const NC&, const CC& c) { return number_text(c.dbc.channel.derivative_lsb); },
     "`DbcChannelConfig::derivative_lsb`: signal units/s per LSB of its derivative"},
    {K::output_message, "output_message", Where::dbc, Need::optional, nullptr, nullptr,
     "instead of output_id and the LSBs: the output is this message of the DBC"},
    {K::output_value, "output_value", Where::dbc, Need::optional, nullptr, nullptr,
     "with output_message (required): the signal that receives the filtered value"},
    {K::output_derivative, "output_derivative", Where::dbc, Need::optional, nullptr, nullptr,
     "with output_message: the signal that receives the derivative"},
    {K::output_status, "output_status", Where::dbc, Need::optional, nullptr, nullptr,
     "with output_message: the signal that receives the status bits (Rejected 1, Stale 2, "
     "Saturated 4, Lost 8)"},
    {K::output_counter, "output_counter", Where::dbc, Need::optional, nullptr, nullptr,
     "with output_message: a rolling counter signal, +1 per output"},
    {K::F_min, "F_min", Where::channel, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) {
       return p.number(v, c.F_min, 0, true, "a number > 0 (input units/s^2)");
     },
     [](const NC&, const CC&) { return std::string("with F = auto: required"); },
     "with F = auto: the least F the filter may choose (it starts 7/8 of the way up, on a log scale, of "
     "[F_min, F_max])"},
    {K::F_max, "F_max", Where::channel, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) {
       return p.number(v, c.F_max, 0, true, "a number > 0 (input units/s^2)");
     },
     [](const NC&, const CC&) { return std::string("with F = auto: required"); },
     "with F = auto: the largest F the filter may choose"},
    {K::objective, "objective", Where::channel, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) { return p.choice(v, tune_fors, c.objective); },
     [](const NC&, const CC& c) { return word_of(tune_fors, c.objective); },
     "with F = auto: the error the filter's scores estimate, `value` (x1's) or `derivative` "
     "(x2's, a velocity: its F ends lower)"},
    {K::search, "search", Where::channel, Need::optional,
     [](Parser& p, NC&, CC& c, SV v) { return p.choice(v, searches, c.search); },
     [](const NC&, const CC& c) { return word_of(searches, c.search); },
     "with F = auto: how the candidates are chosen, `hill` (two lanes beside the live F that "
     "climb towards the better one; objective = value only), `ladder` (8 taken in turns) or "
     "`auto`, the default (hill for objective = value, else ladder)"},
};

constexpr bool keys_in_order() {
  for (size_t i = 0; i < key_count; ++i)
    if (size_t(keys[i].id) != i) return false;
  return true;
}
static_assert(std::size(keys) == key_count && keys_in_order(), "keys: row i must be K(i)");

const Key& key(K k) { return keys[size_t(k)]; }
std::string name(K k) { return key(k).name; }

// The row of a key that may stand in a section ([node] or [channel]), or nullptr.
const Key* find_key(std::string_view name, bool in_node) {
  for (const Key& k : keys)
    if (name == k.name && (k.where == Where::node) == in_node) return &k;
  return nullptr;
}

// The sensor a key is only for (where is encoder, ultrasonic or dbc).
Sensor sensor_of(Where w) {
  return w == Where::encoder      ? Sensor::encoder
         : w == Where::ultrasonic ? Sensor::ultrasonic
                                  : Sensor::dbc;
}
bool for_one_sensor(Where w) { return w != Where::node && w != Where::channel; }

// The keys a section has set: the line of each (0: not set) and its value (a view of the text).
struct Seen {
  int line[key_count] = {};
  std::string_view value[key_count];
  bool has(K k) const { return line[size_t(k)] != 0; }
  int at(K k) const { return line[size_t(k)]; }
  std::string_view of(K k) const { return value[size_t(k)]; }
};

// sensor = dbc: the DBC file read, the signal (and counter) resolved into the channel's
// DbcSource, the output resolved; every error at the line of the key it concerns.
bool finish_dbc(Parser& p, ChannelConfig& c, const Seen& seen) {
  const auto at_key = [&](K k, const std::string& why) {
    return p.fail_line(seen.at(k), "key '" + name(k) + "': " + why);
  };
  for (const Key& k : keys)
    if (k.where == Where::dbc && k.need == Need::required && !seen.has(k.id))
      return p.fail_line(c.line, "[channel " + c.name + "]: missing key '" + k.name +
                                     "' (sensor = dbc needs " + name(K::dbc) + " = FILE and " +
                                     name(K::signal) + " = MESSAGE.SIGNAL)");
  if (seen.has(K::input_id))
    return at_key(K::input_id, "not for sensor = dbc (the message's identifier is the input)");
  if (c.from_timestamps && !c.receive_timestamps && seen.has(K::timestamps))
    return at_key(K::timestamps, "a DBC signal has no sensor time field: use " +
                                     name(K::timestamps) + " = " + word_of(time_fields, true));
  c.receive_timestamps = c.from_timestamps;  // a DBC signal's time is its frame's receive time
  hal::Dbc dbc;
  std::string why;
  if (!hal::load_dbc(c.dbc.file, dbc, why)) return at_key(K::dbc, why);
  hal::DbcChannelConfig& k = c.dbc.channel;
  if (!hal::resolve_signal(dbc, c.dbc.signal, c.dbc.counter, c.dbc.range, k.in, why))
    return at_key(seen.has(K::counter) ? K::counter : K::signal, why);
  c.input = k.in.id;
  if (!seen.has(K::output_message)) {
    k.format = hal::DbcOutputFormat::qsmf;
    for (K o : {K::output_value, K::output_derivative, K::output_status, K::output_counter})
      if (seen.has(o)) return at_key(o, "only with " + name(K::output_message));
    if (!seen.has(K::output_id))
      return p.fail_line(c.line, "[channel " + c.name + "]: sensor = dbc needs " +
                                     name(K::output_id) + " (qsmf's output frame) or " +
                                     name(K::output_message) + " (a message of the DBC)");
    return true;
  }
  for (K o : {K::output_id, K::value_lsb, K::derivative_lsb})
    if (seen.has(o))
      return at_key(o, "not with " + name(K::output_message) + " (the DBC message says it)");
  if (!seen.has(K::output_value))
    return at_key(K::output_message, "needs " + name(K::output_value) +
                                         " = SIGNAL (the signal that receives the filtered "
                                         "value)");
  k.format = hal::DbcOutputFormat::dbc;
  c.dbc.output_message = std::string(seen.of(K::output_message));
  if (!hal::resolve_output(dbc, seen.of(K::output_message), seen.of(K::output_value),
                           seen.of(K::output_derivative), seen.of(K::output_status),
                           seen.of(K::output_counter), k.dbc_out, why))
    return at_key(K::output_message, why);
  return true;
}

// F = auto: its range, both keys, 0 < F_min <= F_max, a float policy; F is then the first F,
// qsmf::auto_start_F of the range (what the registry's kind auto starts at). F_min and F_max
// without F = auto are refused, as a key of another sensor is.
bool finish_F_auto(Parser& p, ChannelConfig& c, const Seen& seen) {
  const std::string section = "[channel " + c.name + "]: ";
  if (!c.F_auto) {
    for (K k : {K::F_min, K::F_max, K::objective, K::search})
      if (seen.has(k)) return p.fail_line(seen.at(k), "key '" + name(k) + "': only with F = auto");
    return true;
  }
  if (c.search == qsmf::AutoSearch::hill && c.objective == TuneFor::derivative)
    return p.fail_line(seen.at(K::search),
                       "key 'search': hill scores the value only, not "
                       "objective = derivative (use search = ladder)");
  for (K k : {K::F_min, K::F_max})
    if (!seen.has(k))
      return p.fail_line(seen.at(K::F), section +
                                            "F = auto needs F_min and F_max (the range "
                                            "the filter may choose F in)");
  if (!(c.F_min <= c.F_max))
    return p.fail_line(seen.at(K::F_max), "key 'F_max': " + number_text(c.F_max) +
                                              " is below F_min " + number_text(c.F_min));
  if (c.policy == Policy::fixed)
    return p.fail_line(seen.at(K::F), section +
                                          "F = auto needs policy float or double (qsmf::AutoFilter "
                                          "has no fixed-point version yet)");
  c.F = qsmf::auto_start_F(c.F_min, c.F_max,
                           c.objective == TuneFor::derivative ? qsmf::AutoObjective::derivative
                                                              : qsmf::AutoObjective::value);
  return true;
}

// velocity = stage and gated: their keys (the ratio for both, the gate for gated only), refused
// without them and in fixed point, which has neither stage.
bool finish_velocity(Parser& p, const ChannelConfig& c, const Seen& seen) {
  const std::string v = word_of(velocities, c.velocity);
  if (c.velocity != Velocity::x2 && !seen.has(K::velocity_ratio))
    return p.fail_line(seen.at(K::velocity), "[channel " + c.name + "]: velocity = " + v +
                                                 " needs " + name(K::velocity_ratio));
  if (c.velocity == Velocity::gated && !seen.has(K::velocity_gate))
    return p.fail_line(seen.at(K::velocity), "[channel " + c.name + "]: velocity = gated needs " +
                                                 name(K::velocity_gate) + " (input units)");
  if (c.velocity == Velocity::x2 && seen.has(K::velocity_ratio))
    return p.fail_line(seen.at(K::velocity_ratio), "key '" + name(K::velocity_ratio) +
                                                       "': only with velocity = stage or gated");
  if (c.velocity != Velocity::gated && seen.has(K::velocity_gate))
    return p.fail_line(seen.at(K::velocity_gate),
                       "key '" + name(K::velocity_gate) + "': only with velocity = gated");
  if (c.velocity != Velocity::x2 && c.policy == Policy::fixed)
    return p.fail_line(seen.at(K::velocity), "key '" + name(K::velocity) + "': " + v +
                                                 " needs policy = float or double (the " +
                                                 (c.velocity == Velocity::gated ? "gated " : "") +
                                                 "stage has no fixed point)");
  return true;
}

bool finish_channel(Parser& p, ChannelConfig& c, const Seen& seen) {
  for (const Key& k : keys)
    if (k.where == Where::channel && k.need == Need::required && !seen.has(k.id) &&
        !(c.sensor == Sensor::dbc && k.id == K::input_id))
      return p.fail_line(c.line, "[channel " + c.name + "]: missing key '" + k.name + "'");
  if (c.from_timestamps && !seen.has(K::nominal_T)) {
    if (c.sensor == Sensor::dbc)
      return p.fail_line(c.line, "[channel " + c.name + "]: T = from-timestamps needs " +
                                     name(K::nominal_T) +
                                     " (the signal's period in s) for sensor = dbc");
    // The codec's own nominal period.
    c.T = c.sensor == Sensor::encoder ? c.encoder.codec.T : c.ultrasonic.codec.T;
  }
  if (!finish_F_auto(p, c, seen)) return false;
  for (const Key& k : keys)
    if (k.need == Need::from_timestamps && !c.from_timestamps && seen.has(k.id))
      return p.fail_line(seen.at(k.id), std::string("key '") + k.name +
                                            "': only with T = from-timestamps (T is the period)");
  // Keys that only make sense for one sensor type.
  for (const Key& k : keys)
    if (for_one_sensor(k.where) && sensor_of(k.where) != c.sensor && seen.has(k.id))
      return p.fail_line(seen.at(k.id),
                         std::string("key '") + k.name +
                             "': only for sensor = " + word_of(sensors, sensor_of(k.where)) +
                             ", this channel is sensor = " + word_of(sensors, c.sensor));
  if (!finish_velocity(p, c, seen)) return false;
  return c.sensor != Sensor::dbc || finish_dbc(p, c, seen);
}

}  // namespace

std::string key_reference() {
  const NodeConfig n{};
  const ChannelConfig c{};
  std::string s =
      "| key | in | default | what it sets |\n"
      "|---|---|---|---|\n";
  for (const Key& k : keys) {
    const char* in = k.where == Where::node         ? "[node]"
                     : k.where == Where::channel    ? "[channel]"
                     : k.where == Where::encoder    ? "sensor = encoder"
                     : k.where == Where::ultrasonic ? "sensor = ultrasonic"
                                                    : "sensor = dbc";
    const std::string def = k.need == Need::required ? "required"
                            : k.value != nullptr     ? k.value(n, c)
                                                     : "–";
    const auto cell = [](std::string_view t) {  // a '|' in a Markdown table's cell is "\|"
      std::string e;
      for (char ch : t) e += ch == '|' ? std::string("\\|") : std::string(1, ch);
      return e;
    };
    s += std::string("| `") + k.name + "` | " + in + " | " + cell(def) + " | " + cell(k.sets) +
         " |\n";
  }
  return s;
}

namespace {

// A line "key = value" of a section: its key read into the config, or an error.
bool read_key(Parser& p, NodeConfig& n, bool in_node, std::string_view key, std::string_view value,
              Seen& seen) {
  const Key* k = find_key(key, in_node);
  if (k == nullptr) {
    if (!in_node) return p.fail(key, "unknown key in [channel " + n.channels.back().name + "]");
    std::string known;
    for (const Key& r : keys)
      if (r.where == Where::node) known += std::string(known.empty() ? "" : ", ") + r.name;
    return p.fail(key, "unknown key in [node] (known: " + known + ")");
  }
  if (seen.has(k->id)) return p.fail(key, "set twice in this section");
  seen.line[size_t(k->id)] = p.line;
  seen.value[size_t(k->id)] = value;
  if (k->set == nullptr) return true;  // read when the section ends
  p.key = key;
  if (!in_node) return k->set(p, n, n.channels.back(), value);
  ChannelConfig none;  // a [node] key sets nothing of a channel
  return k->set(p, n, none, value);
}

}  // namespace

bool needs_can_fd(const NodeConfig& cfg) {
  for (const ChannelConfig& c : cfg.channels)
    if (c.sensor == Sensor::dbc &&
        (c.dbc.channel.in.fd ||
         (c.dbc.channel.format == hal::DbcOutputFormat::dbc && c.dbc.channel.dbc_out.fd)))
      return true;
  return false;
}

bool parse_frame_id(std::string_view v, hal::FrameId& out, std::string& why) {
  std::string_view d = v;
  if (d.size() > 2 && d[0] == '0' && (d[1] == 'x' || d[1] == 'X')) d.remove_prefix(2);
  uint64_t x = 0;
  const auto r = std::from_chars(d.data(), d.data() + d.size(), x, 16);
  if (d.empty() || r.ec != std::errc() || r.ptr != d.data() + d.size()) {
    why = "expected a hex identifier such as 0x100 (11-bit) or 0x00000100 (29-bit), got '" +
          hal::escape_text(v) + "'";
    return false;
  }
  if (d.size() <= 3) {
    if (x > 0x7FF) {
      why = "11-bit identifier " + hal::escape_text(v) + " is above 0x7FF";
      return false;
    }
    out = {uint32_t(x), false};
    return true;
  }
  if (d.size() == 8) {
    if (x > 0x1FFFFFFF) {
      why = "29-bit identifier " + hal::escape_text(v) + " is above 0x1FFFFFFF";
      return false;
    }
    out = {uint32_t(x), true};
    return true;
  }
  why =
      "write 1 to 3 hex digits for an 11-bit identifier (0x100) or exactly 8 for a 29-bit one "
      "(0x00000100), as candump does; got '" +
      hal::escape_text(v) + "'";
  return false;
}

bool parse_config(std::string_view text, const std::string& filename, NodeConfig& out,
                  std::string& error) {
  Parser p{filename, error, 0, {}};
  NodeConfig n;
  enum class In { nothing, node, channel } in = In::nothing;
  Seen seen;
  bool node_seen = false;

  auto close_section = [&]() -> bool {
    if (in == In::channel && !finish_channel(p, n.channels.back(), seen)) return false;
    seen = Seen{};
    return true;
  };

  size_t pos = 0;
  while (pos <= text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view raw = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++p.line;
    // No control byte anywhere in a line (a NUL would cut every message that quotes the value);
    // only the '\r' of a CRLF line end is allowed.
    const std::string_view body =
        !raw.empty() && raw.back() == '\r' ? raw.substr(0, raw.size() - 1) : raw;
    if (const size_t at = hal::find_control_byte(body); at != std::string_view::npos)
      return p.control_byte(body, at);
    if (const size_t hash = raw.find('#'); hash != std::string_view::npos)
      raw = raw.substr(0, hash);
    const std::string_view l = trim(raw);
    if (l.empty()) {
      if (eol == text.size()) break;
      continue;
    }
    if (l.front() == '[') {
      if (l.back() != ']')
        return p.fail({}, "section header must end with ']': '" + hal::escape_text(l) + "'");
      if (!close_section()) return false;
      const std::string_view name = trim(l.substr(1, l.size() - 2));
      if (name == "node") {
        if (node_seen) return p.fail({}, "second [node] section");
        node_seen = true;
        in = In::node;
      } else if (name.substr(0, 8) == "channel " && !trim(name.substr(8)).empty()) {
        ChannelConfig c;
        c.name = std::string(trim(name.substr(8)));
        c.line = p.line;
        for (const auto& o : n.channels)
          if (o.name == c.name)
            return p.fail({}, "channel '" + c.name + "' defined twice (first at line " +
                                  std::to_string(o.line) + ")");
        n.channels.push_back(std::move(c));
        in = In::channel;
      } else {
        return p.fail({}, "unknown section '" + hal::escape_text(l) +
                              "' (expected [node] or [channel NAME])");
      }
      continue;
    }
    const size_t eq = l.find('=');
    if (eq == std::string_view::npos)
      return p.fail({}, "expected 'key = value' or a [section], got '" + hal::escape_text(l) + "'");
    const std::string_view key = trim(l.substr(0, eq));
    const std::string_view value = trim(l.substr(eq + 1));
    if (key.empty()) return p.fail({}, "missing key before '='");
    if (in == In::nothing)
      return p.fail(key, "outside a section: put it under [node] or [channel NAME]");
    if (value.empty()) return p.fail(key, "missing value");
    if (!read_key(p, n, in == In::node, key, value, seen)) return false;
  }
  ++p.line;
  if (!close_section()) return false;
  if (n.channels.empty()) {
    error = filename + ": no [channel NAME] section: the node needs at least one channel";
    return false;
  }
  // Identifier clashes are checked by Node::create, on the identifiers the channels resolve.
  out = std::move(n);
  return true;
}

bool load_config(const std::string& path, NodeConfig& out, std::string& error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = path + ": cannot open the configuration file: " + strerror(errno);
    return false;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) {
    error = path + ": cannot read the configuration file: " + strerror(errno);
    return false;
  }
  return parse_config(ss.str(), path, out, error);
}

}  // namespace qsmf::node
