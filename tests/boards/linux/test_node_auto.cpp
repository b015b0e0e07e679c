// qsmf-node's F = auto channel, offline: it runs qsmf::AutoFilter (started 7/8 of the way up its
// range it re-chooses F on a constant speed under noise), reports the live tuning in
// --stats, the summary and STATUS= with the values Node::tuning() has, its outputs until the
// first switch are the fixed-F channel's at the start F, bit for bit, and --write-config's text
// is a fixed-tuning config with the learned F and alpha exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "config.hpp"
#include "learned_config.hpp"
#include "node.hpp"
#include "qsmf/hal/encode.hpp"

namespace {

using qsmf::hal::CanFrame;

struct Collect final : qsmf::node::Sink {
  std::vector<CanFrame> frames;
  void emit(const CanFrame& f, int64_t) override {
    if (f.id == 0x201) frames.push_back(f);
  }
};

const std::string head = R"([node]
status_period_ms = 0
[channel wheel]
sensor = encoder
input_id = 0x100
output_id = 0x201
mode = velocity
alpha = 4
T = 0.001
policy = double
)";
const std::string auto_conf = head + "F = auto\nF_min = 1\nF_max = 1e8\n";  // starts at 1e7
// A range whose start (10^3) is far below what this encoder's counts make it choose: it switches.
const std::string switching_conf = head + "F = auto\nF_min = 1e-4\nF_max = 1e4\n";

std::unique_ptr<qsmf::node::Node> node_of(const std::string& text) {
  qsmf::node::NodeConfig cfg;
  std::string err;
  EXPECT_TRUE(qsmf::node::parse_config(text, "t.conf", cfg, err)) << err;
  auto n = qsmf::node::Node::create(cfg, "t.conf", err);
  EXPECT_NE(n, nullptr) << err;
  return n;
}

// n frames of an encoder turning at 5 counts per ms with +-2 counts of noise per frame.
Collect run(qsmf::node::Node& node, int n) {
  Collect out;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> noise(-2, 2);
  int64_t t = 1000000000;
  node.start(t);
  uint32_t count = 1000;
  uint8_t alive = 0;
  for (int i = 0; i < n; ++i) {
    count += uint32_t(5 + noise(rng));
    t += 1000000;
    node.on_frame(qsmf::hal::encode(qsmf::hal::default_encoder_id,
                                    qsmf::hal::EncoderMsg{count, uint16_t(t / 1000), alive++}),
                  t, out);
  }
  return out;
}

TEST(NodeAuto, ReportsItsLiveTuning) {
  auto node = node_of(switching_conf);
  run(*node, 20000);
  const qsmf::node::ChannelTuning k = node->tuning(0);
  ASSERT_TRUE(k.is_auto);
  EXPECT_GE(k.switches, 1u);
  EXPECT_NE(k.F, qsmf::auto_start_F(1e-4, 1e4));  // moved from the start
  EXPECT_EQ(k.alpha, 4.0);
  char F[40];
  snprintf(F, sizeof F, "%.17g", k.F);
  const std::string stats = node->stats();
  EXPECT_NE(stats.find(std::string("channel.wheel.F ") + F + "\n"), std::string::npos) << stats;
  EXPECT_NE(stats.find("channel.wheel.alpha 4\n"), std::string::npos) << stats;
  EXPECT_NE(stats.find("channel.wheel.switches " + std::to_string(k.switches) + "\n"),
            std::string::npos);
  char line[512];
  node->status_line(line, sizeof line);
  snprintf(F, sizeof F, "%.6g", k.F);
  EXPECT_NE(std::string(line).find(std::string("; wheel F ") + F + " alpha 4 switches " +
                                   std::to_string(k.switches)),
            std::string::npos)
      << line;
  EXPECT_NE(node->summary().find("channel wheel: F = auto: F "), std::string::npos);
  // A fixed-F channel reports no tuning.
  EXPECT_FALSE(node_of(head + "F = 100\n")->tuning(0).is_auto);
}

TEST(NodeAuto, UntilItsFirstSwitchItIsTheFixedChannelAtTheStartF) {
  auto a = node_of(auto_conf);
  auto f = node_of(head + "F = 10000000\n");  // auto_conf's start, exactly
  const int n = 2000;  // the first epoch decides nothing: no switch before 2.5 s
  const Collect oa = run(*a, n), of = run(*f, n);
  ASSERT_EQ(a->tuning(0).switches, 0u);
  ASSERT_EQ(oa.frames.size(), of.frames.size());
  ASSERT_GT(oa.frames.size(), 1000u);
  for (size_t i = 0; i < oa.frames.size(); ++i)
    ASSERT_TRUE(
        oa.frames[i].len == of.frames[i].len &&
        std::equal(oa.frames[i].data, oa.frames[i].data + oa.frames[i].len, of.frames[i].data))
        << "output frame " << i;
}

TEST(NodeAuto, WriteConfigKeepsTheLearnedTuning) {
  auto node = node_of(auto_conf + "# a comment\n");
  run(*node, 20000);
  const qsmf::node::ChannelTuning k = node->tuning(0);
  const std::string text = qsmf::node::with_learned_tuning(auto_conf + "# a comment\n", *node);
  qsmf::node::NodeConfig cfg;
  std::string err;
  ASSERT_TRUE(qsmf::node::parse_config(text, "learned.conf", cfg, err)) << err << "\n" << text;
  EXPECT_FALSE(cfg.channels[0].F_auto);
  EXPECT_EQ(cfg.channels[0].F, k.F);
  EXPECT_EQ(cfg.channels[0].alpha, k.alpha);
  EXPECT_NE(text.find("# F_min = 1  # F = auto's range"), std::string::npos) << text;
  EXPECT_NE(text.find("# a comment\n"), std::string::npos);
  EXPECT_EQ(text.substr(0, head.size()), head);
  // A config without F = auto comes back as it was.
  auto fixed = node_of(head + "F = 100\n");
  EXPECT_EQ(qsmf::node::with_learned_tuning(head + "F = 100\n", *fixed), head + "F = 100\n");
}

// switching_conf with `key` (an F = auto key) against switching_conf alone, on the same frames:
// the two are deterministic and equal until one switches, so frames differ where the key reaches
// the channel's AutoFilter; and --write-config writes a fixed F that loads, the key commented out
// with the range (a fixed F refuses it). *tuned: the keyed channel's live tuning at the end.
void reaches_the_filter(const std::string& key, qsmf::node::ChannelTuning* tuned) {
  const std::string conf = switching_conf + key + "\n";
  auto k = node_of(conf);
  auto plain = node_of(switching_conf);
  const Collect ok = run(*k, 20000), op = run(*plain, 20000);
  ASSERT_EQ(ok.frames.size(), op.frames.size());
  ASSERT_TRUE(k->tuning(0).is_auto);
  size_t differ = 0;
  for (size_t i = 0; i < ok.frames.size(); ++i)
    if (std::memcmp(ok.frames[i].data, op.frames[i].data, sizeof ok.frames[i].data) != 0) ++differ;
  EXPECT_GT(differ, 0u) << key;
  std::printf("%s: F %.4g, %u switches; without it: F %.4g, %u switches; %zu frames differ\n",
              key.c_str(), k->tuning(0).F, k->tuning(0).switches, plain->tuning(0).F,
              plain->tuning(0).switches, differ);
  const std::string text = qsmf::node::with_learned_tuning(conf, *k);
  qsmf::node::NodeConfig cfg;
  std::string err;
  ASSERT_TRUE(qsmf::node::parse_config(text, "learned.conf", cfg, err)) << err << "\n" << text;
  EXPECT_FALSE(cfg.channels[0].F_auto);
  EXPECT_EQ(cfg.channels[0].F, k->tuning(0).F);
  EXPECT_NE(text.find("# " + key + "  # F = auto's range"), std::string::npos) << text;
  *tuned = k->tuning(0);
}

// objective = derivative: the filter scores x2 and so chooses otherwise than the objective value.
// (On this encoder's noise, 126 deg/s a frame, x2's reference is too noisy for its 1.25 s windows
// to rank the rungs: it keeps its start F. A longer memory_s would.)
TEST(NodeAuto, ObjectiveDerivativeReachesTheFilter) {
  qsmf::node::ChannelTuning tuned{};
  reaches_the_filter("objective = derivative", &tuned);
}

// search = ladder: the ladder chooses otherwise than the default (auto: the hill search for the
// objective value), and switches.
TEST(NodeAuto, SearchLadderReachesTheFilter) {
  qsmf::node::ChannelTuning tuned{};
  reaches_the_filter("search = ladder", &tuned);
  EXPECT_GE(tuned.switches, 1u);
}

// sensor = dbc takes F = auto too (DbcChannel<V, AutoFilter>): the diffdrive example's left
// wheel, in float, builds and reports its start.
TEST(NodeAuto, ADbcChannelTakesFAuto) {
  const std::string dir = QSMF_DIFFDRIVE_DIR;
  const std::string text =
      "[channel left]\nsensor = dbc\ndbc = " + dir +
      "/diffdrive.dbc\nsignal = WheelSpeeds.LeftSpeed\noutput_id = 0x310\n"
      "F = auto\nF_min = 1\nF_max = 1e4\nalpha = 4\nT = 0.01\npolicy = float\n";
  auto node = node_of(text);
  ASSERT_NE(node, nullptr);
  const qsmf::node::ChannelTuning k = node->tuning(0);
  EXPECT_TRUE(k.is_auto);
  EXPECT_FLOAT_EQ(float(k.F), float(std::pow(10.0, 3.5)));  // 7/8 up [1, 1e4], as float
  EXPECT_EQ(k.switches, 0u);
}

}  // namespace
