// qsmf-node configuration parser: see config.hpp and qsmf-node.example.conf.
#include "config.hpp"

#include <errno.h>
#include <string.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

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

struct Parser {
  const std::string& file;
  std::string& error;
  int line = 0;

  bool fail(std::string_view key, const std::string& msg) {
    error = file + ":" + std::to_string(line) + ": ";
    if (!key.empty()) error += "key '" + hal::escape_text(key) + "': ";
    error += msg;
    return false;
  }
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
    std::string_view key, shown = blanks_off(body);
    if (at < code.size() && eq != std::string_view::npos && at > eq) {
      key = blanks_off(code.substr(0, eq));
      shown = blanks_off(code.substr(eq + 1));
    }
    error = file + ":" + std::to_string(line) + ":" + std::to_string(at + 1) + ": ";
    if (!key.empty()) error += "key '" + hal::escape_text(key) + "': ";
    error += "control character " + hal::escape_byte(static_cast<unsigned char>(body[at])) +
             " in '" + hal::escape_text(shown) + "'";
    return false;
  }
  bool number(std::string_view key, std::string_view v, double& out, double lo, bool lo_open,
              const char* what) {
    double x = 0;
    if (!parse_double(v, x))
      return fail(key, std::string("expected ") + what + ", got '" + hal::escape_text(v) + "'");
    if (lo_open ? !(x > lo) : !(x >= lo))
      return fail(key, std::string("expected ") + what + ", got " + hal::escape_text(v));
    out = x;
    return true;
  }
  bool integer(std::string_view key, std::string_view v, uint64_t& out, uint64_t lo, uint64_t hi) {
    uint64_t x = 0;
    if (!parse_u64(v, x) || x < lo || x > hi)
      return fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                           "], got '" + hal::escape_text(v) + "'");
    out = x;
    return true;
  }
  bool frame_id(std::string_view key, std::string_view v, hal::FrameId& out) {
    std::string why;
    if (!parse_frame_id(v, out, why)) return fail(key, why);
    return true;
  }
};

// Which keys a section has set, to find the missing and the repeated ones.
struct Seen {
  std::vector<std::string> keys;
  bool has(std::string_view k) const {
    for (const auto& s : keys)
      if (s == k) return true;
    return false;
  }
};

bool set_node_key(Parser& p, NodeConfig& n, std::string_view key, std::string_view v) {
  if (key == "interface") {
    if (v.empty() || v.size() > 15)
      return p.fail(key, "expected an interface name of 1 to 15 characters, got '" +
                             hal::escape_text(v) + "'");
    n.interface = std::string(v);
    return true;
  }
  if (key == "status_id") return p.frame_id(key, v, n.status_id);
  if (key == "status_period_ms") {
    uint64_t x = 0;
    if (!p.integer(key, v, x, 0, 3600000)) return false;
    n.status_period_ms = int(x);
    return true;
  }
  return p.fail(key, "unknown key in [node] (known: interface, status_id, status_period_ms)");
}

bool set_channel_key(Parser& p, ChannelConfig& c, std::string_view key, std::string_view v) {
  uint64_t u = 0;
  if (key == "sensor") {
    if (v == "encoder")
      c.sensor = Sensor::encoder;
    else if (v == "ultrasonic")
      c.sensor = Sensor::ultrasonic;
    else if (v == "dbc")
      c.sensor = Sensor::dbc;
    else
      return p.fail(key, "expected encoder, ultrasonic or dbc, got '" + hal::escape_text(v) + "'");
    return true;
  }
  if (key == "input_id") return p.frame_id(key, v, c.input);
  if (key == "output_id") return p.frame_id(key, v, c.output);
  if (key == "F") return p.number(key, v, c.F, 0, true, "a number > 0 (input units/s^2)");
  if (key == "alpha") return p.number(key, v, c.alpha, 1, false, "a number >= 1");
  if (key == "T") {
    if (v == "from-timestamps") {
      c.from_timestamps = true;
      return true;
    }
    return p.number(key, v, c.T, 0, true, "a period in seconds > 0, or from-timestamps");
  }
  if (key == "timestamps") {
    if (v == "sensor")
      c.receive_timestamps = false;
    else if (v == "receive")
      c.receive_timestamps = true;
    else
      return p.fail(key, "expected sensor or receive, got '" + hal::escape_text(v) + "'");
    return true;
  }
  if (key == "nominal_T") return p.number(key, v, c.T, 0, true, "a period in seconds > 0");
  if (key == "policy") {
    if (v == "float")
      c.policy = Policy::f32;
    else if (v == "double")
      c.policy = Policy::f64;
    else if (v == "fixed")
      c.policy = Policy::fixed;
    else
      return p.fail(key, "expected float, double or fixed, got '" + hal::escape_text(v) + "'");
    return true;
  }
  if (key == "start_at_first_sample") {
    if (!parse_bool(v, c.start_at_first_sample))
      return p.fail(key, "expected yes or no, got '" + hal::escape_text(v) + "'");
    return true;
  }
  if (key == "tune_for") {
    if (v == "value")
      c.tune_for = TuneFor::value;
    else if (v == "derivative")
      c.tune_for = TuneFor::derivative;
    else
      return p.fail(key, "expected value or derivative, got '" + hal::escape_text(v) + "'");
    return true;
  }
  if (key == "stale_timeout_ms") {
    if (!p.integer(key, v, u, 0, 3600000)) return false;
    c.stale_timeout_ms = int(u);
    return true;
  }
  if (key == "counts_per_rev") {
    if (!p.integer(key, v, u, 1, 0xFFFFFFFFu)) return false;
    c.counts_per_rev = uint32_t(u);
    return true;
  }
  if (key == "mode") {
    if (v == "velocity")
      c.mode = hal::EncoderMode::velocity;
    else if (v == "angle")
      c.mode = hal::EncoderMode::angle;
    else
      return p.fail(key, "expected velocity or angle, got '" + hal::escape_text(v) + "'");
    return true;
  }
  if (key == "unit") {
    if (v == "deg")
      c.unit = hal::AngleUnit::degrees;
    else if (v == "rad")
      c.unit = hal::AngleUnit::radians;
    else
      return p.fail(key, "expected deg or rad, got '" + hal::escape_text(v) + "'");
    return true;
  }
  if (key == "max_abs_delta") {
    if (!p.integer(key, v, u, 1, 0x7FFFFFFFu)) return false;
    c.max_abs_delta = uint32_t(u);
    return true;
  }
  if (key == "temperature") {
    double t = 0;
    if (!parse_double(v, t) || !(hal::speed_of_sound(t) > 0))
      return p.fail(
          key, "expected an air temperature in degC above -546, got '" + hal::escape_text(v) + "'");
    c.temperature_c = t;
    return true;
  }
  if (key == "no_echo") {
    if (v == "zero")
      c.no_echo = hal::NoEcho::zero;
    else if (v == "max-range")
      c.no_echo = hal::NoEcho::max_range;
    else if (v == "no-sample")
      c.no_echo = hal::NoEcho::no_sample;
    else
      return p.fail(key,
                    "expected zero, max-range or no-sample, got '" + hal::escape_text(v) + "'");
    return true;
  }
  if (key == "max_range_cm")
    return p.number(key, v, c.max_range_cm, 0, true, "a distance in cm > 0");
  if (key == "max_echo_us") {
    if (!p.integer(key, v, u, 1, 0xFFFE)) return false;
    c.max_echo_us = uint16_t(u);
    return true;
  }
  if (key == "dbc") {
    c.dbc_file = std::string(v);
    if (c.dbc_file.front() != '/') {  // relative to the config file, as an include would be
      const size_t slash = p.file.rfind('/');
      if (slash != std::string::npos) c.dbc_file = p.file.substr(0, slash + 1) + c.dbc_file;
    }
    return true;
  }
  if (key == "signal") {
    c.signal = std::string(v);
    return true;
  }
  if (key == "counter") {
    c.counter = std::string(v);
    return true;
  }
  if (key == "range") {
    std::string why;
    if (!hal::parse_range(v, c.range, why)) return p.fail(key, why);
    return true;
  }
  if (key == "value_lsb")
    return p.number(key, v, c.value_lsb, 0, true, "a number > 0 (signal units per LSB)");
  if (key == "derivative_lsb")
    return p.number(key, v, c.derivative_lsb, 0, true, "a number > 0 (signal units/s per LSB)");
  for (const char* k :
       {"output_message", "output_value", "output_derivative", "output_status", "output_counter"})
    if (key == k) return true;  // read by finish_dbc(), which needs the whole section
  return p.fail(key, "unknown key in [channel " + c.name + "]");
}

// The value of a key the section set, and its line (0: not set).
std::string_view value_of(const Seen& seen, const std::vector<std::string>& values,
                          const std::vector<int>& lines, std::string_view key, int& line) {
  for (size_t i = 0; i < seen.keys.size(); ++i)
    if (seen.keys[i] == key) {
      line = lines[i];
      return values[i];
    }
  line = 0;
  return {};
}

// sensor = dbc: the DBC file read, the signal (and counter) resolved into the channel's
// DbcSource, the output resolved; every error at the line of the key it concerns.
bool finish_dbc(Parser& p, ChannelConfig& c, const Seen& seen,
                const std::vector<std::string>& values, const std::vector<int>& lines) {
  int at = 0;
  for (const char* k : {"dbc", "signal"})
    if (!seen.has(k))
      return p.fail_line(c.line,
                         "[channel " + c.name + "]: missing key '" + k +
                             "' (sensor = dbc needs dbc = FILE and signal = MESSAGE.SIGNAL)");
  if (seen.has("input_id")) {
    value_of(seen, values, lines, "input_id", at);
    return p.fail_line(at,
                       "key 'input_id': not for sensor = dbc (the message's identifier is "
                       "the input)");
  }
  if (c.from_timestamps && !c.receive_timestamps && seen.has("timestamps")) {
    value_of(seen, values, lines, "timestamps", at);
    return p.fail_line(at,
                       "key 'timestamps': a DBC signal has no sensor time field: use "
                       "timestamps = receive");
  }
  c.receive_timestamps = c.from_timestamps;  // a DBC signal's time is its frame's receive time
  value_of(seen, values, lines, "dbc", at);
  hal::Dbc dbc;
  std::string why;
  if (!hal::load_dbc(c.dbc_file, dbc, why)) return p.fail_line(at, "key 'dbc': " + why);
  value_of(seen, values, lines, seen.has("counter") ? "counter" : "signal", at);
  if (!hal::resolve_signal(dbc, c.signal, c.counter, c.range, c.dbc_in, why))
    return p.fail_line(
        at, std::string("key '") + (seen.has("counter") ? "counter" : "signal") + "': " + why);
  c.input = c.dbc_in.id;
  const std::string_view message = value_of(seen, values, lines, "output_message", at);
  c.dbc_output_message = at != 0;
  if (!c.dbc_output_message) {
    for (const char* k : {"output_value", "output_derivative", "output_status", "output_counter"})
      if (seen.has(k)) {
        value_of(seen, values, lines, k, at);
        return p.fail_line(at, std::string("key '") + k + "': only with output_message");
      }
    if (!seen.has("output_id"))
      return p.fail_line(c.line, "[channel " + c.name +
                                     "]: sensor = dbc needs output_id (qsmf's output frame) or "
                                     "output_message (a message of the DBC)");
    return true;
  }
  for (const char* k : {"output_id", "value_lsb", "derivative_lsb"})
    if (seen.has(k)) {
      value_of(seen, values, lines, k, at);
      return p.fail_line(
          at, std::string("key '") + k + "': not with output_message (the DBC message says it)");
    }
  int line = 0;
  const std::string_view value = value_of(seen, values, lines, "output_value", line);
  if (line == 0)
    return p.fail_line(at,
                       "key 'output_message': needs output_value = SIGNAL (the signal that "
                       "receives the filtered value)");
  int unused = 0;
  c.output_message = std::string(message);
  if (!hal::resolve_output(dbc, message, value,
                           value_of(seen, values, lines, "output_derivative", unused),
                           value_of(seen, values, lines, "output_status", unused),
                           value_of(seen, values, lines, "output_counter", unused), c.dbc_out, why))
    return p.fail_line(at, "key 'output_message': " + why);
  return true;
}

// Keys that only make sense for one sensor type.
bool sensor_specific_ok(Parser& p, const ChannelConfig& c, const Seen& seen,
                        const std::vector<int>& lines) {
  struct Only {
    Sensor sensor;
    const char* name;  // "sensor = NAME"
    std::vector<const char*> keys;
  };
  static const Only only[] = {
      {Sensor::encoder, "encoder", {"counts_per_rev", "mode", "unit", "max_abs_delta"}},
      {Sensor::ultrasonic, "ultrasonic", {"temperature", "no_echo", "max_range_cm", "max_echo_us"}},
      {Sensor::dbc,
       "dbc",
       {"dbc", "signal", "counter", "range", "value_lsb", "derivative_lsb", "output_message",
        "output_value", "output_derivative", "output_status", "output_counter"}},
  };
  const char* is = "?";
  for (const Only& o : only)
    if (o.sensor == c.sensor) is = o.name;
  for (const Only& o : only) {
    if (o.sensor == c.sensor) continue;
    for (const char* k : o.keys)
      for (size_t i = 0; i < seen.keys.size(); ++i)
        if (seen.keys[i] == k)
          return p.fail_line(lines[i], std::string("key '") + k + "': only for sensor = " + o.name +
                                           ", this channel is sensor = " + is);
  }
  return true;
}

bool finish_channel(Parser& p, ChannelConfig& c, const Seen& seen,
                    const std::vector<std::string>& values, const std::vector<int>& lines) {
  for (const char* k : {"sensor", "input_id", "F", "alpha", "T"})
    if (!seen.has(k) && !(c.sensor == Sensor::dbc && std::string_view(k) == "input_id"))
      return p.fail_line(c.line, "[channel " + c.name + "]: missing key '" + k + "'");
  if (c.from_timestamps && !seen.has("nominal_T")) {
    if (c.sensor == Sensor::dbc)
      return p.fail_line(c.line, "[channel " + c.name +
                                     "]: T = from-timestamps needs nominal_T (the signal's period "
                                     "in s) for sensor = dbc");
    c.T = c.sensor == Sensor::encoder ? 0.001 : 0.01;  // the codecs' defaults
  }
  for (const char* k : {"nominal_T", "timestamps"})
    if (!c.from_timestamps && seen.has(k))
      for (size_t i = 0; i < seen.keys.size(); ++i)
        if (seen.keys[i] == k)
          return p.fail_line(lines[i], std::string("key '") + k +
                                           "': only with T = from-timestamps (T is the period)");
  if (!sensor_specific_ok(p, c, seen, lines)) return false;
  return c.sensor != Sensor::dbc || finish_dbc(p, c, seen, values, lines);
}

}  // namespace

bool needs_can_fd(const NodeConfig& cfg) {
  for (const ChannelConfig& c : cfg.channels)
    if (c.sensor == Sensor::dbc && (c.dbc_in.fd || (c.dbc_output_message && c.dbc_out.fd)))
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
  Parser p{filename, error};
  NodeConfig n;
  enum class In { nothing, node, channel } in = In::nothing;
  Seen seen;
  std::vector<int> seen_lines;
  std::vector<std::string> seen_values;
  bool node_seen = false;

  auto close_section = [&]() -> bool {
    if (in == In::channel && !finish_channel(p, n.channels.back(), seen, seen_values, seen_lines))
      return false;
    seen = Seen{};
    seen_lines.clear();
    seen_values.clear();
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
    if (seen.has(key)) return p.fail(key, "set twice in this section");
    seen.keys.emplace_back(key);
    seen_lines.push_back(p.line);
    seen_values.emplace_back(value);
    if (in == In::node ? !set_node_key(p, n, key, value)
                       : !set_channel_key(p, n.channels.back(), key, value))
      return false;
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
