// qsmf-node's configuration parser: good files parse to the values written, and every bad line
// is refused with "file:line: key 'k': why".
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "channel_config.hpp"
#include "config.hpp"
#include "node.hpp"

namespace {

using qsmf::node::NodeConfig;
using qsmf::node::parse_config;
using qsmf::node::Velocity;

const char* const good = R"(# comment
[node]
interface = vcan1
status_id = 0x00000700   # 29-bit
status_period_ms = 250

[channel wheel]
sensor = encoder
input_id = 0x100
output_id = 0x201
mode = angle
counts_per_rev = 1024
unit = rad
max_abs_delta = 50
F = 2000.5
alpha = 4
T = 0.002
policy = fixed
stale_timeout_ms = 20
start_at_first_sample = no

[channel sonar]
sensor = ultrasonic
input_id = 0x1ABCDEF0
output_id = 0x211
temperature = -10.5
no_echo = no-sample
max_range_cm = 120
max_echo_us = 30000
F = 300
alpha = 1
T = from-timestamps
timestamps = receive
nominal_T = 0.02
policy = double
)";

std::string error_of(const std::string& text) {
  NodeConfig c;
  std::string err;
  EXPECT_FALSE(parse_config(text, "n.conf", c, err)) << "accepted:\n" << text;
  return err;
}

const std::string channel_head =
    "[channel a]\nsensor = encoder\ninput_id = 0x100\nF = 10\nalpha = 2\nT = 0.001\n";

TEST(NodeConfig, ParsesEveryKey) {
  NodeConfig c;
  std::string err;
  ASSERT_TRUE(parse_config(good, "good.conf", c, err)) << err;
  EXPECT_EQ(c.interface, "vcan1");
  EXPECT_EQ(c.status_id.id, 0x700u);
  EXPECT_TRUE(c.status_id.extended);
  EXPECT_EQ(c.status_period_ms, 250);
  ASSERT_EQ(c.channels.size(), 2u);
  const auto& w = c.channels[0];
  EXPECT_EQ(w.name, "wheel");
  EXPECT_EQ(w.line, 7);
  EXPECT_EQ(w.sensor, qsmf::node::Sensor::encoder);
  EXPECT_EQ(w.input.id, 0x100u);
  EXPECT_FALSE(w.input.extended);
  EXPECT_EQ(w.output.id, 0x201u);
  EXPECT_EQ(w.encoder.codec.mode, qsmf::hal::EncoderMode::angle);
  EXPECT_EQ(w.encoder.codec.counts_per_rev, 1024u);
  EXPECT_EQ(w.encoder.codec.unit, qsmf::hal::AngleUnit::radians);
  EXPECT_EQ(w.encoder.decoder.max_abs_delta, 50u);
  EXPECT_EQ(w.F, 2000.5);
  EXPECT_EQ(w.alpha, 4.0);
  EXPECT_EQ(w.T, 0.002);
  EXPECT_FALSE(w.from_timestamps);
  EXPECT_EQ(w.policy, qsmf::node::Policy::fixed);
  EXPECT_EQ(w.stale_timeout_ms, 20);
  EXPECT_FALSE(w.start_at_first_sample);
  const auto& s = c.channels[1];
  EXPECT_EQ(s.sensor, qsmf::node::Sensor::ultrasonic);
  EXPECT_EQ(s.input.id, 0x1ABCDEF0u);
  EXPECT_TRUE(s.input.extended);
  EXPECT_EQ(s.ultrasonic.codec.temperature_c, -10.5);
  EXPECT_EQ(s.ultrasonic.codec.no_echo, qsmf::hal::NoEcho::no_sample);
  EXPECT_EQ(s.ultrasonic.codec.max_range_cm, 120.0);
  EXPECT_EQ(s.ultrasonic.decoder.max_echo_us, 30000u);
  EXPECT_TRUE(s.from_timestamps);
  EXPECT_TRUE(s.receive_timestamps);
  EXPECT_EQ(s.T, 0.02);
  EXPECT_EQ(s.policy, qsmf::node::Policy::f64);
}

TEST(NodeConfig, TheExampleFileParsesAndBuildsANode) {
  NodeConfig c;
  std::string err;
  ASSERT_TRUE(qsmf::node::load_config(QSMF_EXAMPLE_CONF, c, err)) << err;
  auto n = qsmf::node::Node::create(c, QSMF_EXAMPLE_CONF, err);
  ASSERT_NE(n, nullptr) << err;
  EXPECT_EQ(n->channel_count(), 2u);
}

// The example file shows every key of the parser's table (docs/node-keys.md, key_reference()).
// Whether text has "key = " with no identifier character just before the key (so that T is not
// found in nominal_T). A plain search: std::regex trips GCC 12's -Wmaybe-uninitialized under
// the asan preset's -O1.
bool sets_key(const std::string& text, const std::string& key) {
  const std::string pattern = key + " = ";
  for (size_t at = text.find(pattern); at != std::string::npos; at = text.find(pattern, at + 1)) {
    const char before = at == 0 ? '\n' : text[at - 1];
    const bool ident =
        (before >= 'A' && before <= 'Z') || (before >= 'a' && before <= 'z') || before == '_';
    if (!ident) return true;
  }
  return false;
}

TEST(NodeConfig, TheExampleFileShowsEveryKey) {
  std::ifstream f(QSMF_EXAMPLE_CONF);
  std::stringstream example;
  example << f.rdbuf();
  std::istringstream ref(qsmf::node::key_reference());
  size_t keys = 0;
  for (std::string row; std::getline(ref, row);) {
    if (row.rfind("| `", 0) != 0) continue;
    const std::string key = row.substr(3, row.find('`', 3) - 3);
    ++keys;
    EXPECT_TRUE(sets_key(example.str(), key)) << key;
  }
  EXPECT_EQ(keys, 41u);
}

// F = auto: the range is required, ordered and only with F = auto; the first F is its geometric
// middle; policy fixed is refused (AutoFilter is float and double).
TEST(NodeConfig, FAutoTakesItsRange) {
  const std::string head =
      "[channel a]\nsensor = encoder\ninput_id = 0x100\nalpha = 2\nT = 0.001\n";
  NodeConfig c;
  std::string err;
  ASSERT_TRUE(parse_config(head + "F = auto\nF_min = 10\nF_max = 1000\n", "n.conf", c, err)) << err;
  EXPECT_TRUE(c.channels[0].F_auto);
  EXPECT_EQ(c.channels[0].F_min, 10.0);
  EXPECT_EQ(c.channels[0].F_max, 1000.0);
  EXPECT_NEAR(c.channels[0].F, std::pow(10.0, 2.75), 1e-9);  // 7/8 up, log scale
  EXPECT_EQ(error_of(head + "F = auto\nF_min = 10\n"),
            "n.conf:6: [channel a]: F = auto needs F_min and F_max (the range the filter may "
            "choose F in)");
  EXPECT_EQ(error_of(head + "F = auto\nF_min = 10\nF_max = 1\n"),
            "n.conf:8: key 'F_max': 1 is below F_min 10");
  EXPECT_EQ(error_of(head + "F = 10\nF_min = 10\n"), "n.conf:7: key 'F_min': only with F = auto");
  EXPECT_EQ(error_of(head + "F = auto\nF_min = 10\nF_max = 100\npolicy = fixed\n"),
            "n.conf:6: [channel a]: F = auto needs policy float or double (qsmf::AutoFilter has "
            "no fixed-point version yet)");
  EXPECT_EQ(error_of(head + "F = auto\nF_min = 0\n"),
            "n.conf:7: key 'F_min': expected a number > 0 (input units/s^2), got 0");
  // objective: what the scores judge, x1 (value, the default) or x2 (derivative), to the filter.
  EXPECT_EQ(c.channels[0].objective, qsmf::node::TuneFor::value);
  EXPECT_EQ(qsmf::node::auto_params(c.channels[0]).objective, qsmf::AutoObjective::value);
  ASSERT_TRUE(parse_config(head + "F = auto\nF_min = 10\nF_max = 1000\nobjective = derivative\n",
                           "n.conf", c, err))
      << err;
  EXPECT_EQ(qsmf::node::auto_params(c.channels[0]).objective, qsmf::AutoObjective::derivative);
  EXPECT_EQ(qsmf::node::AutoFilterOf<double>::check(qsmf::node::auto_params(c.channels[0])),
            qsmf::Status::ok);
  EXPECT_EQ(error_of(head + "F = 10\nobjective = derivative\n"),
            "n.conf:7: key 'objective': only with F = auto");
  EXPECT_EQ(error_of(head + "F = auto\nF_min = 10\nF_max = 100\nobjective = speed\n"),
            "n.conf:9: key 'objective': expected value or derivative, got 'speed'");
  // search: auto (default: the hill search for the objective value), hill or the ladder, to the
  // filter; hill scores the value only.
  EXPECT_EQ(qsmf::node::auto_params(c.channels[0]).search, qsmf::AutoSearch::automatic);
  ASSERT_TRUE(parse_config(head + "F = auto\nF_min = 10\nF_max = 1000\nsearch = ladder\n", "n.conf",
                           c, err))
      << err;
  EXPECT_EQ(qsmf::node::auto_params(c.channels[0]).search, qsmf::AutoSearch::ladder);
  ASSERT_TRUE(
      parse_config(head + "F = auto\nF_min = 10\nF_max = 1000\nsearch = hill\n", "n.conf", c, err))
      << err;
  EXPECT_EQ(qsmf::node::auto_params(c.channels[0]).search, qsmf::AutoSearch::hill);
  EXPECT_EQ(qsmf::node::AutoFilterOf<double>::check(qsmf::node::auto_params(c.channels[0])),
            qsmf::Status::ok);
  EXPECT_EQ(error_of(head + "F = 10\nsearch = hill\n"),
            "n.conf:7: key 'search': only with F = auto");
  EXPECT_EQ(error_of(head + "F = auto\nF_min = 10\nF_max = 100\nsearch = climb\n"),
            "n.conf:9: key 'search': expected auto, ladder or hill, got 'climb'");
  EXPECT_EQ(
      error_of(head + "F = auto\nF_min = 10\nF_max = 100\nobjective = derivative\nsearch = hill\n"),
      "n.conf:10: key 'search': hill scores the value only, not objective = derivative (use "
      "search = ladder)");
}

TEST(NodeConfig, BadValuesNameFileLineAndKey) {
  EXPECT_EQ(error_of(channel_head + "policy = quad\n"),
            "n.conf:7: key 'policy': expected float, double or fixed, got 'quad'");
  EXPECT_EQ(error_of("[channel a]\nsensor = encoder\ninput_id = 0x100\nF = fast\n"),
            "n.conf:4: key 'F': expected a number > 0 (input units/s^2), or auto, got 'fast'");
  EXPECT_EQ(error_of("[channel a]\nF = -1\n"),
            "n.conf:2: key 'F': expected a number > 0 (input units/s^2), or auto, got -1");
  EXPECT_EQ(error_of("[channel a]\nalpha = 0.5\n"),
            "n.conf:2: key 'alpha': expected a number >= 1, got 0.5");
  EXPECT_EQ(error_of("[channel a]\nT = nan\n"),
            "n.conf:2: key 'T': expected a period in seconds > 0, or from-timestamps, got 'nan'");
  EXPECT_EQ(error_of("[channel a]\nF = 1e999\n"),
            "n.conf:2: key 'F': expected a number > 0 (input units/s^2), or auto, got '1e999'");
  EXPECT_EQ(error_of("[channel a]\nsensor = lidar\n"),
            "n.conf:2: key 'sensor': expected encoder, ultrasonic or dbc, got 'lidar'");
  EXPECT_EQ(error_of("[channel a]\ninput_id = 0x800\n"),
            "n.conf:2: key 'input_id': 11-bit identifier 0x800 is above 0x7FF");
  EXPECT_EQ(error_of("[channel a]\ninput_id = 0x3FFFFFFF\n"),
            "n.conf:2: key 'input_id': 29-bit identifier 0x3FFFFFFF is above 0x1FFFFFFF");
  EXPECT_NE(error_of("[channel a]\ninput_id = 0x12345\n")
                .find("n.conf:2: key 'input_id': write 1 to 3 hex digits"),
            std::string::npos);
  EXPECT_NE(error_of("[channel a]\noutput_id = zz\n")
                .find("n.conf:2: key 'output_id': expected a hex identifier"),
            std::string::npos);
  EXPECT_EQ(error_of("[channel a]\ncounts_per_rev = 0\n"),
            "n.conf:2: key 'counts_per_rev': expected an integer in [1, 4294967295], got '0'");
  EXPECT_EQ(error_of("[channel a]\nmax_echo_us = 65535\n"),
            "n.conf:2: key 'max_echo_us': expected an integer in [1, 65534], got '65535'");
  EXPECT_EQ(error_of("[channel a]\nno_echo = ignore\n"),
            "n.conf:2: key 'no_echo': expected zero, max-range or no-sample, got 'ignore'");
  EXPECT_EQ(
      error_of("[channel a]\ntemperature = -600\n"),
      "n.conf:2: key 'temperature': expected an air temperature in degC above -546, got '-600'");
  EXPECT_EQ(error_of("[channel a]\nstart_at_first_sample = maybe\n"),
            "n.conf:2: key 'start_at_first_sample': expected yes or no, got 'maybe'");
  EXPECT_EQ(error_of("[node]\nstatus_period_ms = -5\n"),
            "n.conf:2: key 'status_period_ms': expected an integer in [0, 3600000], got '-5'");
}

TEST(NodeConfig, StructuralErrorsNameTheLine) {
  EXPECT_EQ(error_of("F = 1\n"),
            "n.conf:1: key 'F': outside a section: put it under [node] or [channel NAME]");
  EXPECT_EQ(error_of("[node]\nspeed = 3\n"),
            "n.conf:2: key 'speed': unknown key in [node] (known: interface, status_id, "
            "status_period_ms)");
  EXPECT_EQ(error_of("[channel a]\ncolour = red\n"),
            "n.conf:2: key 'colour': unknown key in [channel a]");
  EXPECT_EQ(error_of(channel_head + "F = 3\n"), "n.conf:7: key 'F': set twice in this section");
  EXPECT_EQ(error_of(channel_head + "F =\n"), "n.conf:7: key 'F': missing value");
  EXPECT_EQ(error_of("[channel a]\njust words\n"),
            "n.conf:2: expected 'key = value' or a [section], got 'just words'");
  EXPECT_EQ(error_of("[channel a\n"), "n.conf:1: section header must end with ']': '[channel a'");
  EXPECT_EQ(error_of("[sensors]\n"),
            "n.conf:1: unknown section '[sensors]' (expected [node] or [channel NAME])");
  EXPECT_EQ(error_of("[node]\n[node]\n"), "n.conf:2: second [node] section");
  EXPECT_EQ(error_of(channel_head + "[channel a]\n"),
            "n.conf:7: channel 'a' defined twice (first at line 1)");
  EXPECT_EQ(error_of("[node]\n"),
            "n.conf: no [channel NAME] section: the node needs at least one channel");
}

TEST(NodeConfig, MissingAndMisplacedKeysNameTheChannelOrTheKey) {
  EXPECT_EQ(error_of("\n[channel a]\nsensor = encoder\nF = 1\nalpha = 1\nT = 0.01\n"),
            "n.conf:2: [channel a]: missing key 'input_id'");
  EXPECT_EQ(error_of(channel_head + "temperature = 20\n"),
            "n.conf:7: key 'temperature': only for sensor = ultrasonic, this channel is sensor = "
            "encoder");
  EXPECT_EQ(error_of(channel_head + "nominal_T = 0.01\n"),
            "n.conf:7: key 'nominal_T': only with T = from-timestamps (T is the period)");
  EXPECT_EQ(error_of(channel_head + "timestamps = receive\n"),
            "n.conf:7: key 'timestamps': only with T = from-timestamps (T is the period)");
  EXPECT_EQ(error_of("[channel a]\ntimestamps = gps\n"),
            "n.conf:2: key 'timestamps': expected sensor or receive, got 'gps'");
}

// The config parses; building the node refuses it. Identifier clashes are found there, once, on
// the identifiers the channels resolved.
std::string create_error_of(const std::string& text) {
  NodeConfig c;
  std::string err;
  EXPECT_TRUE(parse_config(text, "n.conf", c, err)) << err;
  EXPECT_EQ(qsmf::node::Node::create(c, "n.conf", err), nullptr) << "accepted:\n" << text;
  return err;
}

TEST(NodeConfig, IdentifierClashesAreRefused) {
  const std::string b =
      "[channel b]\nsensor = encoder\ninput_id = 0x100\nF = 10\nalpha = 2\nT = 0.001\n";
  EXPECT_EQ(create_error_of(channel_head + b),
            "n.conf:7: [channel b]: input_id 0x100 is already channel 'a''s input");
  EXPECT_EQ(
      create_error_of(channel_head + "output_id = 0x100\n"),
      "n.conf:1: [channel a]: output_id 0x100 is channel 'a''s input_id (it would loop back)");
  EXPECT_EQ(create_error_of("[node]\nstatus_id = 0x100\n" + channel_head),
            "n.conf:3: [channel a]: input_id 0x100 is the node's status_id");
  EXPECT_EQ(create_error_of(channel_head + "output_id = 0x700\n"),
            "n.conf:1: [channel a]: output_id 0x700 is the node's status_id");
  // Both outputs written: the second names the first.
  const std::string b2 =
      "[channel b]\nsensor = encoder\ninput_id = 0x101\nF = 10\nalpha = 2\nT = 0.001\n";
  EXPECT_EQ(create_error_of(channel_head + "output_id = 0x300\n" + b2 + "output_id = 0x300\n"),
            "n.conf:8: [channel b]: output_id 0x300 is already channel 'a''s output");
  // A 29-bit input with the same number as an 11-bit output is no clash.
  NodeConfig c;
  std::string err;
  ASSERT_TRUE(parse_config(channel_head + "output_id = 0x00000100\n", "n.conf", c, err)) << err;
  EXPECT_NE(qsmf::node::Node::create(c, "n.conf", err), nullptr) << err;
}

TEST(NodeConfig, SetupErrorsFoundByTheNodeNameTheChannelLine) {
  NodeConfig c;
  std::string err;
  // Fixed point cannot take the sensor's timestamps (the fixed filter has no step(u, dt)).
  ASSERT_TRUE(parse_config("\n" + channel_head + "policy = fixed\n", "n.conf", c, err)) << err;
  c.channels[0].from_timestamps = true;
  EXPECT_EQ(qsmf::node::Node::create(c, "n.conf", err), nullptr);
  EXPECT_EQ(err, std::string("n.conf:2: [channel a]: ") +
                     qsmf::hal::to_string(qsmf::hal::CodecStatus::bad_time_source));
}

// Outputs without output_id are the protocol's defaults: the clash names them and asks for one.
TEST(NodeConfig, ClashesOfDefaultedOutputsAskForOutputId) {
  // Two encoder channels in velocity mode without output_id both default to 0x201.
  const std::string b =
      "[channel b]\nsensor = encoder\ninput_id = 0x101\nF = 10\nalpha = 2\nT = 0.001\n";
  EXPECT_EQ(create_error_of(channel_head + b),
            "n.conf:7: [channel b]: output 0x201 is also channel 'a''s output (set output_id)");
  EXPECT_EQ(create_error_of(channel_head + "mode = angle\n" +
                            "[channel b]\nsensor = encoder\ninput_id = 0x200\nF = 10\nalpha = "
                            "2\nT = 0.001\noutput_id = 0x300\n"),
            "n.conf:1: [channel a]: output 0x200 is channel 'b''s input_id (set output_id)");
  EXPECT_EQ(create_error_of("[node]\nstatus_id = 0x201\n" + channel_head),
            "n.conf:3: [channel a]: output 0x201 is the node's status_id (set output_id)");
}

TEST(NodeConfig, LoadNamesAMissingFile) {
  NodeConfig c;
  std::string err;
  EXPECT_FALSE(qsmf::node::load_config("/nonexistent/q.conf", c, err));
  EXPECT_EQ(err,
            "/nonexistent/q.conf: cannot open the configuration file: No such file or directory");
}

}  // namespace

namespace {

// velocity = stage with its ratio reaches the channel's HAL config (the published derivative is
// the stage's: tests/hal/test_channel.cpp); the ratio is needed with stage and only there, and
// the fixed-point policy refuses the stage.
TEST(NodeConfig, VelocityStageAndItsRatio) {
  NodeConfig c;
  std::string err;
  ASSERT_TRUE(
      parse_config(channel_head + "velocity = stage\nvelocity_ratio = 3e4\n", "n.conf", c, err))
      << err;
  ASSERT_EQ(c.channels.size(), 1u);
  EXPECT_EQ(c.channels[0].velocity, Velocity::stage);
  EXPECT_EQ(c.channels[0].velocity_ratio, 3e4);
  EXPECT_EQ(qsmf::node::encoder_config<float>(c.channels[0]).velocity_ratio, 3e4);
  ASSERT_TRUE(parse_config(channel_head, "n.conf", c, err)) << err;
  EXPECT_EQ(c.channels[0].velocity, Velocity::x2);
  EXPECT_EQ(qsmf::node::encoder_config<float>(c.channels[0]).velocity_ratio, 0.0);
  EXPECT_EQ(error_of(channel_head + "velocity = stage\n"),
            "n.conf:7: [channel a]: velocity = stage needs velocity_ratio");
  EXPECT_EQ(error_of(channel_head + "velocity_ratio = 3e4\n"),
            "n.conf:7: key 'velocity_ratio': only with velocity = stage or gated");
  EXPECT_EQ(error_of(channel_head + "velocity = stage\nvelocity_ratio = 3e4\npolicy = fixed\n"),
            "n.conf:7: key 'velocity': stage needs policy = float or double (the stage has no "
            "fixed point)");
  EXPECT_EQ(error_of(channel_head + "velocity = kalman\n"),
            "n.conf:7: key 'velocity': expected x2, stage or gated, got 'kalman'");
  EXPECT_EQ(error_of(channel_head + "velocity = stage\nvelocity_ratio = 0\n"),
            "n.conf:8: key 'velocity_ratio': expected a ratio > 0 (1/s^2), got 0");
}

// velocity = gated with its ratio and gate reaches the channel's HAL config (the published
// derivative is the gated stage's: tests/hal/test_channel.cpp); it needs both, the gate is for
// gated only, and the fixed-point policy refuses it, as velocity = stage's rules.
TEST(NodeConfig, VelocityGatedItsRatioAndGate) {
  NodeConfig c;
  std::string err;
  ASSERT_TRUE(
      parse_config(channel_head + "velocity = gated\nvelocity_ratio = 3e4\nvelocity_gate = 0.5\n",
                   "n.conf", c, err))
      << err;
  ASSERT_EQ(c.channels.size(), 1u);
  EXPECT_EQ(c.channels[0].velocity, Velocity::gated);
  EXPECT_EQ(c.channels[0].velocity_ratio, 3e4);
  EXPECT_EQ(c.channels[0].velocity_gate, 0.5);
  EXPECT_EQ(qsmf::node::encoder_config<float>(c.channels[0]).velocity_ratio, 3e4);
  EXPECT_EQ(qsmf::node::encoder_config<float>(c.channels[0]).velocity_gate, 0.5);
  EXPECT_EQ(qsmf::node::ultrasonic_config<double>(c.channels[0]).velocity_gate, 0.5);
  EXPECT_EQ(qsmf::node::dbc_config(c.channels[0]).velocity_gate, 0.5);
  EXPECT_EQ(qsmf::node::dbc_config(c.channels[0]).velocity_ratio, 3e4);
  // velocity = stage passes no gate to the HAL (it would make the channel's stage the gated one).
  ASSERT_TRUE(
      parse_config(channel_head + "velocity = stage\nvelocity_ratio = 3e4\n", "n.conf", c, err))
      << err;
  EXPECT_EQ(qsmf::node::encoder_config<float>(c.channels[0]).velocity_gate, 0.0);
  EXPECT_EQ(qsmf::node::dbc_config(c.channels[0]).velocity_gate, 0.0);
  EXPECT_EQ(error_of(channel_head + "velocity = gated\nvelocity_gate = 0.5\n"),
            "n.conf:7: [channel a]: velocity = gated needs velocity_ratio");
  EXPECT_EQ(error_of(channel_head + "velocity = gated\nvelocity_ratio = 3e4\n"),
            "n.conf:7: [channel a]: velocity = gated needs velocity_gate (input units)");
  EXPECT_EQ(error_of(channel_head + "velocity_gate = 0.5\n"),
            "n.conf:7: key 'velocity_gate': only with velocity = gated");
  EXPECT_EQ(
      error_of(channel_head + "velocity = stage\nvelocity_ratio = 3e4\nvelocity_gate = 0.5\n"),
      "n.conf:9: key 'velocity_gate': only with velocity = gated");
  EXPECT_EQ(
      error_of(channel_head +
               "velocity = gated\nvelocity_ratio = 3e4\nvelocity_gate = 0.5\npolicy = fixed\n"),
      "n.conf:7: key 'velocity': gated needs policy = float or double (the gated stage has "
      "no fixed point)");
  for (const char* bad : {"0", "-1", "nan", "inf", "wide"})
    EXPECT_EQ(
        error_of(channel_head + "velocity = gated\nvelocity_ratio = 3e4\nvelocity_gate = " + bad +
                 "\n"),
        std::string("n.conf:9: key 'velocity_gate': expected a gate > 0 (input units), got ") +
            (std::string(bad) == "0" || std::string(bad) == "-1" ? "" : "'") + bad +
            (std::string(bad) == "0" || std::string(bad) == "-1" ? "" : "'"))
        << bad;
}

}  // namespace
