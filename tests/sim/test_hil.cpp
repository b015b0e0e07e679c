// The HIL comparison itself: the wire setup the node gets, the output decoding (lost frames by
// the alive counter), and that a single differing sample is caught.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <qsmf/hal/encode.hpp>
#include <qsmf/hal/protocol.hpp>

#include "qsmf/sim/hil.hpp"

using namespace qsmf::sim;

namespace {
struct Fixture {
  Scenario s;
  ScenarioResult r;
  WireSetup w;
  explicit Fixture(const std::string& name)
      : s(load_scenario(QSMF_SIM_DATA_DIR "/scenarios/" + name + ".ini")) {
    r = evaluate(s);
    w = wire_setup(s, r);
  }
};

std::vector<qsmf::hal::CanFrame> encode_outputs(const WireRun& ref, const WireSetup& w) {
  std::vector<qsmf::hal::CanFrame> out;
  for (size_t k = 0; k < ref.y.size(); ++k) {
    qsmf::hal::OutputMsg m;
    m.value = int32_t(std::llround(ref.y[k] / w.value_lsb));
    m.derivative = int32_t(std::llround(ref.dy[k] / w.derivative_lsb));
    m.alive = uint8_t(k & 0xF);
    out.push_back(qsmf::hal::encode(w.output_id, m));
  }
  return out;
}
}  // namespace

TEST(Hil, NodeConfigCarriesTheExactParameters) {
  Fixture f("ultrasonic-80cm");
  // The headline qsmf is the tuner's choice, which holds the missing echoes (80 cm): the node
  // holds them too.
  ASSERT_EQ(f.r.held, std::vector<double>{80.0});
  EXPECT_NE(f.w.node_config.find("no_echo = no-sample"), std::string::npos);
  EXPECT_NE(f.w.node_config.find("start_at_first_sample = no"), std::string::npos);
  EXPECT_NE(f.w.node_config.find("policy = double"), std::string::npos);
  // F round-trips: 17 significant digits.
  const size_t at = f.w.node_config.find("\nF = ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(std::stod(f.w.node_config.substr(at + 5)), f.r.F);
  const size_t alpha_at = f.w.node_config.find("\nalpha = ");
  ASSERT_NE(alpha_at, std::string::npos);
  EXPECT_EQ(std::stod(f.w.node_config.substr(alpha_at + 9)), f.r.alpha);
  EXPECT_EQ(sensor_frames(f.r.trace, f.w).size(), f.r.trace.size());
  Fixture e("encoder");
  EXPECT_EQ(sensor_frames(e.r.trace, e.w).size(), e.r.trace.size() + 1);  // the priming frame
}

TEST(Hil, DecodingFindsLostFramesAndComparisonFindsOneDifferentSample) {
  Fixture f("ultrasonic-0cm");
  const WireRun ref = offline_wire(f.r, f.w);
  auto frames = encode_outputs(ref, f.w);
  WireRun same = decode_outputs(frames, f.w, ref.y.size());
  EXPECT_EQ(same.lost, 0u);
  EXPECT_EQ(compare(f.r, ref, same).mismatches, 0u);
  frames.erase(frames.begin() + 100);  // one output lost on the way
  WireRun gap = decode_outputs(frames, f.w, ref.y.size());
  EXPECT_EQ(gap.lost, 1u);
  EXPECT_TRUE(std::isnan(gap.y[100]));
  EXPECT_EQ(gap.y[101], ref.y[101]);
  WireRun off = same;
  off.y[2000] += f.w.value_lsb;  // one LSB on one sample
  const HilComparison c = compare(f.r, ref, off);
  EXPECT_EQ(c.mismatches, 1u);
  EXPECT_EQ(c.first_mismatch, 2000u);
}

TEST(Hil, ReplayThroughTheNodeEqualsTheOfflineReference) {
  Fixture f("encoder-angle");
  const WireRun ref = offline_wire(f.r, f.w);
  const auto dir = std::filesystem::temp_directory_path() / "qsmf-sim-hil-test";
  const WireRun got = run_replay(QSMF_NODE, sensor_frames(f.r.trace, f.w), f.w, f.s.T,
                                 f.r.trace.size(), dir.string());
  EXPECT_EQ(got.received, ref.y.size());
  EXPECT_EQ(got.lost, 0u);
  EXPECT_EQ(compare(f.r, ref, got).mismatches, 0u);
  EXPECT_NE(got.node_stats.find("balanced 1"), std::string::npos) << got.node_stats;
}

TEST(Hil, ScenarioWithoutSensorIsRefusedByName) {
  try {
    Fixture g("step");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step: HIL needs a scenario with sensor"),
              std::string::npos)
        << e.what();
  }
}
