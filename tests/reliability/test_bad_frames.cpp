// Bad-input table: CAN frames, through a Channel (decoder -> codec -> filter -> output), for
// both sensor layouts. Every row is one frame sent after a valid one and names the counted
// rejection it must produce: wrong_id / wrong_format / wrong_length / bad_crc / repeated /
// out_of_range, with nothing published and the filter untouched. The rows include every wrong
// length 0..8 and every single-bit flip of a valid frame (payload and CRC bits, identifier bits,
// the 11/29-bit flag): each flip must be caught by the CRC (the data ID puts the identifier
// inside it) or by the identifier / format check.
#include <gtest/gtest.h>

#include <cstring>
#include <ostream>
#include <string>
#include <vector>

#include "qsmf/hal/channel.hpp"
#include "qsmf/hal/encode.hpp"

namespace {

using namespace qsmf::hal;

enum class Sensor { encoder, ultrasonic };

struct FrameRow {
  std::string name;
  Sensor sensor;
  CanFrame frame;  // sent as the second frame, after a valid one with alive = 0
  Reject want;
  bool resume_from_frame = false;  // the next valid frame continues from this one (a jump the
                                   // decoder refused as out_of_range re-primes the history)
};
// gtest prints a row by its name (in ctest names and failure messages).
inline void PrintTo(const FrameRow& r, std::ostream* os) { *os << r.name; }

CanFrame valid_frame(Sensor s, uint8_t alive) {
  if (s == Sensor::encoder)
    return encode(default_encoder_id, EncoderMsg{1000u + alive, uint16_t(1000u * alive), alive});
  return encode(default_ultrasonic_id, UltrasonicMsg{2900, uint16_t(10000u * alive), alive});
}

std::vector<FrameRow> frame_rows() {
  std::vector<FrameRow> rows;
  for (Sensor s : {Sensor::encoder, Sensor::ultrasonic}) {
    const std::string tag = s == Sensor::encoder ? "encoder_" : "ultrasonic_";
    const CanFrame good = valid_frame(s, 1);
    rows.push_back({tag + "valid", s, good, Reject::none});
    // Every wrong length, the bytes that are there being those of a valid frame.
    for (uint8_t len = 0; len <= 8; ++len) {
      if (len == good.len) continue;
      CanFrame f = good;
      f.len = len;
      rows.push_back({tag + "length_" + std::to_string(len), s, f, Reject::wrong_length});
    }
    // Every single-bit flip of the payload, CRC byte included.
    for (uint8_t byte = 0; byte < good.len; ++byte)
      for (int bit = 0; bit < 8; ++bit) {
        CanFrame f = good;
        f.data[byte] = uint8_t(f.data[byte] ^ (1u << bit));
        rows.push_back({tag + "flip_byte" + std::to_string(byte) + "_bit" + std::to_string(bit), s,
                        f, Reject::bad_crc});
      }
    // Every single-bit flip of the 11-bit identifier: another identifier, not this channel's.
    for (int bit = 0; bit < 11; ++bit) {
      CanFrame f = good;
      f.id ^= 1u << bit;
      rows.push_back({tag + "flip_id_bit" + std::to_string(bit), s, f, Reject::wrong_id});
    }
    CanFrame ext = good;
    ext.extended = true;
    rows.push_back({tag + "flip_ide_29bit", s, ext, Reject::wrong_format});
    CanFrame rtr = good;
    rtr.rtr = true;
    rows.push_back({tag + "remote_frame", s, rtr, Reject::wrong_format});
    CanFrame fd = good;
    fd.fd = true;
    rows.push_back({tag + "can_fd", s, fd, Reject::wrong_format});
    CanFrame err{};
    err.error = true;
    err.id = 0x004;  // CAN_ERR_CRTL
    err.len = 8;
    rows.push_back({tag + "error_frame", s, err, Reject::wrong_format});
    // The same payload re-sealed for the 29-bit identifier of the same number: the CRC is
    // right for it, the format is not.
    CanFrame ext_sealed = good;
    ext_sealed.extended = true;
    ext_sealed.data[good.len - 1] =
        frame_crc8(crc_data_id(ext_sealed.id, true), ext_sealed.data, size_t(good.len - 1));
    rows.push_back({tag + "sealed_29bit_same_number", s, ext_sealed, Reject::wrong_format});
    // A valid frame of the OTHER sensor type on this channel's identifier: wrong length.
    CanFrame other = valid_frame(s == Sensor::encoder ? Sensor::ultrasonic : Sensor::encoder, 1);
    other.id = good.id;
    rows.push_back({tag + "other_layout_on_this_id", s, other,
                    s == Sensor::encoder ? Reject::wrong_length : Reject::wrong_length});
    rows.push_back({tag + "repeated_alive", s, valid_frame(s, 0), Reject::repeated});
  }
  // Range checks: an encoder jump beyond max_abs_delta, an echo beyond max_echo_us.
  rows.push_back({"encoder_jump_beyond_max_delta", Sensor::encoder,
                  encode(default_encoder_id, EncoderMsg{1000u + 5000u, 1000, 1}),
                  Reject::out_of_range, true});
  rows.push_back({"ultrasonic_echo_beyond_max", Sensor::ultrasonic,
                  encode(default_ultrasonic_id, UltrasonicMsg{60001, 10000, 1}),
                  Reject::out_of_range});
  rows.push_back({"ultrasonic_no_echo_marker_is_valid", Sensor::ultrasonic,
                  encode(default_ultrasonic_id, UltrasonicMsg{no_echo, 10000, 1}), Reject::none});
  return rows;
}

class BadFrames : public ::testing::TestWithParam<FrameRow> {};

template <class Ch> void run_row(const FrameRow& row, typename Ch::Config cfg) {
  Ch ch{cfg};
  ASSERT_TRUE(ch.ok()) << ch.setup_error();
  CanFrame out{};
  ASSERT_TRUE(ch.on_frame(valid_frame(row.sensor, 0), out).published);
  const double v0 = ch.value(), d0 = ch.derivative();
  const ChannelEvent ev = ch.on_frame(row.frame, out);
  const ChannelCounters c = ch.counters();
  EXPECT_EQ(ev.reject, row.want) << row.name << ": got \"" << to_string(ev.reject) << "\", want \""
                                 << to_string(row.want) << "\"";
  EXPECT_EQ(c.decode.accepted + c.decode.rejected_total(), 2u)
      << row.name << ": not every frame counted";
  if (row.want == Reject::none) {
    EXPECT_EQ(c.decode.accepted, 2u) << row.name;
    return;
  }
  EXPECT_EQ(c.decode.rejected_by(row.want), 1u) << row.name << ": not counted under its reason";
  EXPECT_FALSE(ev.published) << row.name << ": a rejected frame was published";
  EXPECT_EQ(c.frames_out, 1u) << row.name;
  EXPECT_EQ(ch.value(), v0) << row.name << ": a rejected frame reached the filter";
  EXPECT_EQ(ch.derivative(), d0) << row.name;
  // The next valid frame is accepted and its output carries the Rejected bit (except for a
  // foreign identifier, which is not this channel's business).
  const CanFrame next = row.resume_from_frame
                            ? encode(default_encoder_id, EncoderMsg{6002u, 2000, 2})
                            : valid_frame(row.sensor, 2);
  ASSERT_TRUE(ch.on_frame(next, out).published) << row.name;
  const bool flagged = (out.data[output_layout::status_alive] & out_status::rejected) != 0;
  EXPECT_EQ(flagged, row.want != Reject::wrong_id) << row.name;
}

TEST_P(BadFrames, CountedUnderItsReasonAndNeverFiltered) {
  const FrameRow& row = GetParam();
  if (row.sensor == Sensor::encoder) {
    using Ch = Channel<EncoderCodec<float>>;
    Ch::Config cfg;
    cfg.codec.mode = EncoderMode::angle;
    cfg.decoder.max_abs_delta = 1000;
    run_row<Ch>(row, cfg);
  } else {
    using Ch = Channel<UltrasonicCodec<float>>;
    Ch::Config cfg;
    cfg.params = {200.0, 4.0, 0.01};
    run_row<Ch>(row, cfg);
  }
}

INSTANTIATE_TEST_SUITE_P(Table, BadFrames, ::testing::ValuesIn(frame_rows()),
                         [](const auto& i) { return i.param.name; });

}  // namespace
