// qsmf-node's sensor = dbc channels in the configuration: the signal and the output resolved from
// the DBC file (diffdrive.dbc of the worked example), and every bad key refused with
// "file:line: key 'k': why", the DBC's own errors quoted with their file and line.
#include <gtest/gtest.h>

#include <string>

#include "config.hpp"
#include "node.hpp"

namespace {

using qsmf::node::NodeConfig;
using qsmf::node::parse_config;

// The config names the DBC relative to its own directory: the example's.
const std::string conf = std::string(QSMF_DIFFDRIVE_DIR) + "/t.conf";

std::string channel(const std::string& extra) {
  return "[channel a]\nsensor = dbc\ndbc = diffdrive.dbc\nsignal = WheelSpeeds.LeftSpeed\nF = 200\n"
         "alpha = 4\nT = 0.01\n" +
         extra;
}

std::string error_of(const std::string& text) {
  NodeConfig c;
  std::string err;
  EXPECT_FALSE(parse_config(text, conf, c, err)) << "accepted:\n" << text;
  return err;
}

TEST(NodeConfigDbc, ResolvesTheSignalAndAQsmfOutput) {
  NodeConfig c;
  std::string err;
  ASSERT_TRUE(parse_config(
      channel("counter = Counter\noutput_id = 0x310\nvalue_lsb = 0.0001\nderivative_lsb = 0.01\n"),
      conf, c, err))
      << err;
  const auto& ch = c.channels.at(0);
  EXPECT_EQ(ch.sensor, qsmf::node::Sensor::dbc);
  EXPECT_EQ(ch.input.id, 0x120u);  // WheelSpeeds, BO_ 288
  EXPECT_EQ(ch.dbc.channel.in.id.id, 0x120u);
  EXPECT_EQ(ch.dbc.channel.in.value.start_bit, 7u);  // LeftSpeed : 7|16@0-
  EXPECT_EQ(ch.dbc.channel.in.value.length, 16u);
  EXPECT_EQ(ch.dbc.channel.in.value.order, qsmf::hal::ByteOrder::motorola);
  EXPECT_TRUE(ch.dbc.channel.in.has_counter);
  EXPECT_EQ(ch.dbc.channel.format, qsmf::hal::DbcOutputFormat::qsmf);  // no output_message
  EXPECT_EQ(ch.output.id, 0x310u);
  EXPECT_DOUBLE_EQ(ch.dbc.channel.value_lsb, 0.0001);
  EXPECT_DOUBLE_EQ(ch.dbc.channel.derivative_lsb, 0.01);
  EXPECT_EQ(ch.dbc.file, std::string(QSMF_DIFFDRIVE_DIR) + "/diffdrive.dbc");
  auto node = qsmf::node::Node::create(c, conf, err);
  ASSERT_TRUE(node) << err;
  EXPECT_EQ(node->channel(0).output_id().id, 0x310u);
}

TEST(NodeConfigDbc, ResolvesADbcOutputMessage) {
  NodeConfig c;
  std::string err;
  ASSERT_TRUE(parse_config(channel("output_message = RightWheelFiltered\noutput_value = Speed\n"
                                   "output_derivative = Accel\noutput_status = Status\n"
                                   "output_counter = Counter\n"),
                           conf, c, err))
      << err;
  const auto& ch = c.channels.at(0);
  EXPECT_EQ(ch.dbc.channel.format, qsmf::hal::DbcOutputFormat::dbc);  // output_message
  EXPECT_EQ(ch.dbc.channel.dbc_out.id.id, 0x311u);
  EXPECT_TRUE(ch.dbc.channel.dbc_out.has_derivative && ch.dbc.channel.dbc_out.has_status &&
              ch.dbc.channel.dbc_out.has_counter);
  auto node = qsmf::node::Node::create(c, conf, err);
  ASSERT_TRUE(node) << err;
  EXPECT_EQ(node->channel(0).output_id().id, 0x311u);
}

TEST(NodeConfigDbc, TwoSignalsOfOneMessageShareItsIdentifier) {
  NodeConfig c;
  std::string err;
  ASSERT_TRUE(parse_config(channel("output_id = 0x310\n") +
                               "[channel b]\nsensor = dbc\ndbc = diffdrive.dbc\n"
                               "signal = WheelSpeeds.RightSpeed\nF = 200\nalpha = 4\nT = 0.01\n"
                               "output_id = 0x312\n",
                           conf, c, err))
      << err;
  EXPECT_TRUE(qsmf::node::Node::create(c, conf, err)) << err;
  // ... but not with an encoder on the same identifier.
  ASSERT_TRUE(parse_config(channel("output_id = 0x310\n") +
                               "[channel e]\nsensor = encoder\ninput_id = 0x120\nF = 1\nalpha = 1\n"
                               "T = 0.001\noutput_id = 0x312\n",
                           conf, c, err))
      << err;
  EXPECT_FALSE(qsmf::node::Node::create(c, conf, err));
  EXPECT_EQ(err, conf + ":9: [channel e]: input_id 0x120 is already channel 'a''s input");
}

TEST(NodeConfigDbc, ErrorsNameTheLineAndKey) {
  EXPECT_EQ(error_of(channel("")), conf +
                                       ":1: [channel a]: sensor = dbc needs output_id (qsmf's "
                                       "output frame) or output_message (a message of the DBC)");
  EXPECT_EQ(error_of("[channel a]\nsensor = dbc\nF = 1\nalpha = 1\nT = 0.01\n"),
            conf +
                ":1: [channel a]: missing key 'dbc' (sensor = dbc needs dbc = FILE and signal = "
                "MESSAGE.SIGNAL)");
  EXPECT_EQ(
      error_of(channel("output_id = 0x310\ninput_id = 0x120\n")),
      conf + ":9: key 'input_id': not for sensor = dbc (the message's identifier is the input)");
  EXPECT_EQ(error_of(channel("output_id = 0x310\nmode = angle\n")),
            conf + ":9: key 'mode': only for sensor = encoder, this channel is sensor = dbc");
  EXPECT_EQ(error_of("[channel a]\nsensor = encoder\ninput_id = 0x100\nF = 1\nalpha = 1\n"
                     "T = 0.001\nsignal = M.S\n"),
            conf + ":7: key 'signal': only for sensor = dbc, this channel is sensor = encoder");
  const std::string no_msg =
      error_of(channel("output_id = 0x310\n")
                   .replace(channel("").find("WheelSpeeds.LeftSpeed"), 21, "Wheels.LeftSpeed"));
  EXPECT_NE(no_msg.find(conf + ":4: key 'signal': no message 'Wheels' in "), std::string::npos)
      << no_msg;
  const std::string no_counter = error_of(channel("output_id = 0x310\ncounter = Alive\n"));
  EXPECT_NE(no_counter.find(conf + ":9: key 'counter': "), std::string::npos) << no_counter;
  const std::string no_file = error_of(
      channel("output_id = 0x310\n").replace(channel("").find("diffdrive.dbc"), 13, "x.dbc"));
  EXPECT_NE(no_file.find(conf + ":3: key 'dbc': " + QSMF_DIFFDRIVE_DIR + "/x.dbc"),
            std::string::npos)
      << no_file;
  EXPECT_EQ(error_of(channel("output_value = Speed\noutput_id = 0x310\n")),
            conf + ":8: key 'output_value': only with output_message");
  EXPECT_EQ(error_of(channel("output_message = RightWheelFiltered\n")),
            conf +
                ":8: key 'output_message': needs output_value = SIGNAL (the signal that receives "
                "the filtered value)");
  EXPECT_EQ(error_of(channel("output_message = RightWheelFiltered\noutput_value = Speed\n"
                             "value_lsb = 0.1\n")),
            conf + ":10: key 'value_lsb': not with output_message (the DBC message says it)");
  const std::string bad_out =
      error_of(channel("output_message = RightWheelFiltered\noutput_value = Nope\n"));
  EXPECT_NE(bad_out.find(conf + ":8: key 'output_message': "), std::string::npos) << bad_out;
  EXPECT_EQ(error_of(channel("output_id = 0x310\n")
                         .replace(channel("").find("T = 0.01"), 8, "T = from-timestamps")),
            conf +
                ":1: [channel a]: T = from-timestamps needs nominal_T (the signal's period in s) "
                "for sensor = dbc");
  EXPECT_EQ(error_of(channel("output_id = 0x310\nnominal_T = 0.01\ntimestamps = sensor\n")
                         .replace(channel("").find("T = 0.01"), 8, "T = from-timestamps")),
            conf +
                ":10: key 'timestamps': a DBC signal has no sensor time field: use timestamps = "
                "receive");
}

// range = LO:HI | off replaces LeftSpeed's [-20|20] in the channel's decoder (issue 18).
TEST(NodeConfigDbc, RangeReplacesTheSignalsRange) {
  struct Case {
    const char* line;
    double min, max;
  } cases[] = {{"", -20, 20}, {"range = -55:55\n", -55, 55}, {"range = off\n", 0, 0}};
  for (const Case& k : cases) {
    NodeConfig c;
    std::string err;
    ASSERT_TRUE(parse_config(channel(std::string("output_id = 0x310\n") + k.line), conf, c, err))
        << err;
    const auto& ch = c.channels.at(0);
    EXPECT_EQ(ch.dbc.channel.in.value.min, k.min) << k.line;
    EXPECT_EQ(ch.dbc.channel.in.value.max, k.max) << k.line;
    EXPECT_EQ(ch.dbc.channel.in.value.length, 16u);  // the rest is the DBC's
    ASSERT_TRUE(qsmf::node::Node::create(c, conf, err)) << err;
  }
}

TEST(NodeConfigDbc, RangeErrorsNameTheLine) {
  EXPECT_EQ(error_of(channel("output_id = 0x310\nrange = 5:1\n")),
            conf + ":9: key 'range': '5:1' needs finite LO < HI (or off: no range)");
  EXPECT_EQ(error_of(channel("output_id = 0x310\nrange = abc\n")),
            conf + ":9: key 'range': 'abc' is not LO:HI or off");
  EXPECT_EQ(error_of(channel("range = nan:1\noutput_id = 0x310\n")),
            conf + ":8: key 'range': 'nan:1' needs finite LO < HI (or off: no range)");
  EXPECT_EQ(error_of(channel("output_id = 0x310\nrange = -1:inf\n")),
            conf + ":9: key 'range': '-1:inf' needs finite LO < HI (or off: no range)");
  EXPECT_EQ(error_of("[channel a]\nsensor = encoder\ninput_id = 0x100\nF = 1\nalpha = 1\n"
                     "T = 0.001\nrange = off\n"),
            conf + ":7: key 'range': only for sensor = dbc, this channel is sensor = encoder");
}

TEST(NodeConfigDbc, ABadDbcLineIsQuotedWithItsFileAndLine) {
  // The DBC is read when the section ends; its error keeps the DBC's own file:line.
  const std::string bad = std::string(QSMF_DIFFDRIVE_DIR) + "/diffdrive.conf";  // not a DBC
  const std::string err =
      error_of(channel("output_id = 0x310\n")
                   .replace(channel("").find("diffdrive.dbc"), 13, "diffdrive.conf"));
  EXPECT_NE(err.find(conf + ":3: key 'dbc': " + bad + ":"), std::string::npos) << err;
}

}  // namespace
