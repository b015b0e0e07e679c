// qsmf-node's counters: one table (Node::counter_table) feeds --stats, the summary at exit and the
// status frames. Frames planted with one fault of each reject reason must show up, with the
// same values, in all three; the --stats keys are the documented ones, in their order.
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "config.hpp"
#include "node.hpp"
#include "qsmf/hal/decode.hpp"
#include "qsmf/hal/encode.hpp"

namespace {

using qsmf::hal::CanFrame;
using qsmf::hal::Reject;

struct Collect final : qsmf::node::Sink {
  std::vector<CanFrame> frames;
  void emit(const CanFrame& f, int64_t) override { frames.push_back(f); }
};

const char* const config = R"([node]
status_period_ms = 100
[channel wheel]
sensor = encoder
input_id = 0x100
max_abs_delta = 100
F = 2000
alpha = 4
T = 0.001
)";

std::map<std::string, uint64_t> parse_stats(const std::string& text,
                                            std::vector<std::string>& keys) {
  std::map<std::string, uint64_t> m;
  std::istringstream in(text);
  std::string k;
  uint64_t v = 0;
  while (in >> k >> v) {
    keys.push_back(k);
    m[k] = v;
  }
  return m;
}

// 20 good frames, then three rounds of every reject reason; planted counts them by reason.
struct Planted {
  std::unique_ptr<qsmf::node::Node> node;
  Collect out;
  uint64_t planted[qsmf::hal::reject_reason_count] = {};
};

Planted run() {
  Planted r;
  qsmf::node::NodeConfig cfg;
  std::string err;
  EXPECT_TRUE(qsmf::node::parse_config(config, "t.conf", cfg, err)) << err;
  r.node = qsmf::node::Node::create(cfg, "t.conf", err);
  EXPECT_NE(r.node, nullptr) << err;
  int64_t t = 1000000000;
  r.node->start(t);
  uint8_t alive = 0;
  uint32_t count = 1000;
  auto good = [&] {
    count += 5;
    return qsmf::hal::encode(qsmf::hal::default_encoder_id,
                             qsmf::hal::EncoderMsg{count, uint16_t(t / 1000), alive++});
  };
  auto feed = [&](const CanFrame& f, Reject why) {
    t += 1000000;
    r.node->on_tick(t, r.out);
    r.node->on_frame(f, t, r.out);
    if (why != Reject::none) ++r.planted[uint8_t(why)];
  };
  for (int i = 0; i < 20; ++i) feed(good(), Reject::none);
  for (int i = 0; i < 3; ++i) {  // reason r planted r times a round: distinct counts
    CanFrame f = good();
    f.id = 0x123;
    feed(f, Reject::wrong_id);
    f = good();
    f.extended = true;
    feed(f, Reject::wrong_format);
    feed(f, Reject::wrong_format);
    f = good();
    f.len = 5;
    for (int k = 0; k < 3; ++k) feed(f, Reject::wrong_length);
    f = good();
    f.data[0] ^= 1;
    for (int k = 0; k < 4; ++k) feed(f, Reject::bad_crc);
    f = good();
    feed(f, Reject::none);
    for (int k = 0; k < 5; ++k) feed(f, Reject::repeated);
    for (int k = 0; k < 6; ++k) {
      count += 100000;  // a jump beyond max_abs_delta (from the count before, which it re-primes)
      feed(good(), Reject::out_of_range);
    }
    feed(good(), Reject::none);
  }
  t += 1000000000;  // status frames due
  r.node->on_tick(t, r.out);
  return r;
}

TEST(NodeCounters, StatsKeysAreTheDocumentedOnesInOrder) {
  const Planted r = run();
  std::vector<std::string> keys;
  parse_stats(r.node->stats(), keys);
  const std::vector<std::string> want = {
      "frames_in",      "filtered",        "primed",          "held",         "rejected",
      "rejected_id",    "rejected_format", "rejected_length", "rejected_crc", "rejected_repeated",
      "rejected_range", "filter_refused",  "filter_rejected", "lost",         "bus_errors",
      "frames_out",     "stale",           "saturated",       "status",       "rx_overflow",
      "tx_dropped",     "reloads",         "reload_refused",  "uptime_s",     "balanced"};
  EXPECT_EQ(keys, want);
}

TEST(NodeCounters, StatsSummaryAndStatusFramesShowThePlantedRejections) {
  const Planted r = run();
  std::vector<std::string> keys;
  auto st = parse_stats(r.node->stats(), keys);
  EXPECT_EQ(st["balanced"], 1u);
  uint64_t rejected = 0;
  std::string by_reason = "rejected by reason:";
  for (const qsmf::hal::RejectReason& reason : qsmf::hal::reject_reasons) {
    const uint64_t n = r.planted[uint8_t(reason.value)];
    EXPECT_EQ(st[qsmf::hal::to_string(reason.counter)], n) << reason.key;
    by_reason += std::string(" ") + reason.key + " " + std::to_string(n);
    rejected += n;
  }
  EXPECT_EQ(st["rejected"], rejected);
  const std::string summary = r.node->summary();
  EXPECT_NE(summary.find(by_reason + "\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("frames_in " + std::to_string(st["frames_in"]) + " = filtered " +
                         std::to_string(st["filtered"])),
            std::string::npos)
      << summary;

  // The last burst of status frames carries the same counts.
  std::map<qsmf::hal::StatusCounter, uint32_t> last;
  for (const CanFrame& f : r.out.frames) {
    qsmf::hal::StatusMsg m;
    if (qsmf::hal::parse(f, qsmf::hal::default_node_status_id, m) == Reject::none)
      last[m.counter] = m.value;
  }
  ASSERT_EQ(last.size(), size_t(qsmf::hal::status_counter_count));
  for (const qsmf::hal::RejectReason& reason : qsmf::hal::reject_reasons)
    EXPECT_EQ(last[reason.counter], r.planted[uint8_t(reason.value)]) << reason.key;
  EXPECT_EQ(last[qsmf::hal::StatusCounter::frames_in], st["frames_in"]);
  EXPECT_EQ(last[qsmf::hal::StatusCounter::frames_out], st["frames_out"]);
  EXPECT_EQ(last[qsmf::hal::StatusCounter::filter_rejected], st["held"] + st["filter_refused"]);
  // One name from the frame to the stats file: every status counter is the --stats key of the
  // same name, with the same value.
  for (uint8_t i = 0; i < qsmf::hal::status_counter_count; ++i) {
    const auto k = qsmf::hal::StatusCounter(i);
    ASSERT_EQ(st.count(qsmf::hal::to_string(k)), 1u) << qsmf::hal::to_string(k);
    EXPECT_EQ(last[k], st[qsmf::hal::to_string(k)]) << qsmf::hal::to_string(k);
  }
  EXPECT_EQ(st["uptime_s"], 1u);  // the last status frames went 1.089 s after the start
}

// A reload (SIGHUP): the node built from the new config takes over the old node's counts, one
// reload more, and the status frames' alive counter and uptime go on; its channels are new (their
// own counters start at zero) and publish on the new identifiers. A refused reload is counted.
TEST(NodeCounters, AReloadCarriesTheCountsOnWithNewChannels) {
  Planted before = run();
  before.node->count_refused_reload();
  const qsmf::node::NodeCounters c0 = before.node->counters();
  const std::string b_config = R"([node]
status_period_ms = 100
[channel wheel]
sensor = encoder
input_id = 0x100
output_id = 0x301
max_abs_delta = 100
F = 4000
alpha = 2
T = 0.001
)";
  qsmf::node::NodeConfig cfg;
  std::string err;
  ASSERT_TRUE(qsmf::node::parse_config(b_config, "b.conf", cfg, err)) << err;
  std::unique_ptr<qsmf::node::Node> after = qsmf::node::Node::create(cfg, "b.conf", err);
  ASSERT_NE(after, nullptr) << err;
  const int64_t t = 1000000000 + 10000000000;  // well after run()'s frames
  after->continue_from(*before.node, t);
  const qsmf::node::NodeCounters c1 = after->counters();
  EXPECT_EQ(c1.frames_in, c0.frames_in);
  EXPECT_EQ(c1.filtered, c0.filtered);
  EXPECT_EQ(c1.rejected_total(), c0.rejected_total());
  EXPECT_EQ(c1.status, c0.status);
  EXPECT_EQ(c1.reloads, c0.reloads + 1);
  EXPECT_EQ(c1.reload_refused, 1u);
  EXPECT_TRUE(c1.balanced());
  EXPECT_EQ(after->channel(0).counters().decode.accepted, 0u);  // a new channel

  // The next status burst continues the alive counter and the uptime of the node before.
  Collect out;
  after->on_tick(t + 100000000, out);
  ASSERT_FALSE(out.frames.empty());
  const uint8_t last_alive = before.out.frames.empty() ? 0 : [&] {
    for (auto it = before.out.frames.rbegin(); it != before.out.frames.rend(); ++it)
      if (it->id == qsmf::hal::default_node_status_id.id) {
        qsmf::hal::StatusMsg m;
        EXPECT_EQ(qsmf::hal::parse(*it, qsmf::hal::default_node_status_id, m), Reject::none);
        return m.alive;
      }
    return uint8_t(0);
  }();
  qsmf::hal::StatusMsg first;
  ASSERT_EQ(qsmf::hal::parse(out.frames[0], qsmf::hal::default_node_status_id, first),
            Reject::none);
  EXPECT_EQ(first.alive, uint8_t(last_alive + 1));

  // Frames now go through the new channel, to its output identifier, on top of the old counts.
  uint32_t count = 5000;
  for (uint8_t k = 0; k < 10; ++k) {
    count += 5;
    after->on_frame(qsmf::hal::encode(qsmf::hal::default_encoder_id,
                                      qsmf::hal::EncoderMsg{count, uint16_t(k * 1000), k}),
                    t + 200000000 + k * 1000000, out);
  }
  EXPECT_EQ(after->counters().frames_in, c0.frames_in + 10);
  EXPECT_TRUE(after->counters().balanced());
  size_t on_new = 0;
  for (const CanFrame& f : out.frames) on_new += f.id == 0x301 ? 1u : 0u;
  EXPECT_EQ(on_new, 9u);  // the first frame primes the velocity
  std::vector<std::string> keys;
  auto st = parse_stats(after->stats(), keys);
  EXPECT_EQ(st["reloads"], 1u);
  EXPECT_EQ(st["reload_refused"], 1u);
  EXPECT_NE(after->summary().find("reloads 1, reload_refused 1 (SIGHUP)"), std::string::npos);
  char line[400];
  after->status_line(line, sizeof line);
  EXPECT_NE(std::string(line).find("frames_in " + std::to_string(c0.frames_in + 10) + " "),
            std::string::npos)
      << line;
  EXPECT_NE(std::string(line).find("reloads 1 reload_refused 1"), std::string::npos) << line;
}

}  // namespace
