// Fuzz target: qsmf-node's configuration parser (qsmf::node_lib), and building a Node from what
// it accepts, then running a few frames through it.
//
// Input: the whole input is the config text.
// Invariants:
//   - parse_config either succeeds or fails with an error that starts with "<file>:", holds no
//     raw control byte (the text it quotes is escaped) and, when it names a line, that line
//     exists in the text; a text with a control byte in a line (other than a CRLF's '\r') is
//     always refused;
//   - a parsed config either builds a Node or fails with an error naming the file;
//   - a built Node takes a valid frame for each of its inputs, error frames and garbage, and its
//     counters balance (in = filtered + primed + held + rejected);
//   - parse_frame_id round-trips through hal::frame_id_text.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "config.hpp"
#include "fuzz_check.hpp"
#include "node.hpp"
#include "qsmf/hal/encode.hpp"
#include "qsmf/hal/frame_id_text.hpp"
#include "qsmf/hal/host/text_escape.hpp"

namespace {

struct NullSink final : qsmf::node::Sink {
  uint64_t frames = 0;
  void emit(const qsmf::hal::CanFrame&, int64_t) override { ++frames; }
};

size_t count_lines(std::string_view t) {
  size_t n = 1;
  for (char c : t) n += c == '\n';
  return n;
}

// "fuzz.conf:12: ..." -> 12, or 0 if the message has no line number there.
size_t line_of(const std::string& err, const std::string& file) {
  if (err.rfind(file + ":", 0) != 0) return 0;
  size_t i = file.size() + 1, n = 0;
  bool any = false;
  while (i < err.size() && err[i] >= '0' && err[i] <= '9') {
    n = n * 10 + size_t(err[i] - '0');
    ++i;
    any = true;
  }
  return any && i < err.size() && err[i] == ':' ? n : 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string file = "fuzz.conf";
  qsmf::node::NodeConfig cfg;
  std::string err;
  if (!qsmf::node::parse_config(text, file, cfg, err)) {
    FUZZ_CHECK(err.rfind(file + ":", 0) == 0, "error does not name the file: %s", err.c_str());
    FUZZ_CHECK(qsmf::hal::find_control_byte(err) == std::string::npos,
               "raw control byte in the error: %s", err.c_str());
    const size_t line = line_of(err, file);
    FUZZ_CHECK(line <= count_lines(text), "error names line %zu of %zu: %s", line,
               count_lines(text), err.c_str());
    return 0;
  }
  for (std::string_view rest = text; !rest.empty();) {
    const size_t nl = rest.find('\n');
    std::string_view line = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    FUZZ_CHECK(qsmf::hal::find_control_byte(line) == std::string_view::npos,
               "a config with a control byte was accepted");
  }
  for (const auto& ch : cfg.channels) {
    const std::string s = qsmf::hal::frame_id_text(ch.input).c_str();
    qsmf::hal::FrameId back{};
    std::string why;
    FUZZ_CHECK(qsmf::node::parse_frame_id(s, back, why) && back == ch.input,
               "id %s does not round-trip", s.c_str());
  }
  auto node = qsmf::node::Node::create(cfg, file, err);
  if (!node) {
    FUZZ_CHECK(err.rfind(file + ":", 0) == 0, "create error does not name the file: %s",
               err.c_str());
    return 0;
  }
  NullSink sink;
  int64_t t = 1000000000;
  node->start(t);
  const auto ids = node->input_ids();
  for (int k = 0; k < 4; ++k) {
    for (const auto& id : ids) {
      t += 1000000;
      node->on_tick(t, sink);
      node->on_frame(qsmf::hal::encode(id, qsmf::hal::EncoderMsg{uint32_t(100 * k),
                                                                 uint16_t(1000 * k), uint8_t(k)}),
                     t, sink);
      node->on_frame(
          qsmf::hal::encode(
              id, qsmf::hal::UltrasonicMsg{uint16_t(2900 + k), uint16_t(1000 * k), uint8_t(k)}),
          t, sink);
      qsmf::hal::CanFrame err_frame{};
      err_frame.error = true;
      err_frame.id = 0x40;
      err_frame.len = 8;
      node->on_frame(err_frame, t, sink);
    }
  }
  node->on_tick(t + 10000000000, sink);
  FUZZ_CHECK(node->counters().balanced(), "counters do not balance");
  FUZZ_CHECK(!node->summary().empty() && !node->stats().empty(), "empty summary");
  return 0;
}
