// Fuzz target: the CAN frame decoders of every sensor layout, end to end through a Channel
// (decoder -> codec -> filter -> output frame), plus the stateless parsers of the output and
// node-status frames a consumer decodes.
//
// Input layout (ByteReader; a short input reads as zeros):
//   byte 0 : channel type: bits 0-2 select encoder float/double/q16_16/q24_8 or ultrasonic
//            float/double/q16_16 (7: output/status parsers only)
//   byte 1 : config flags: bit 0 encoder mode angle, bit 1 radians, bit 2 sensor time source,
//            bits 3-4 no-echo handling, bit 5 start at first sample, bit 6 raw config below,
//            bit 7 receive-time source (each frame record then starts with an int32 step in us)
//   then   : raw config (F, alpha, T, temperature, max range as doubles; counts per rev, max
//            abs delta as uint32; max echo as uint16) when bit 6 is set, else one byte picking a
//            sane config from a table
//   then   : frames to the end, each: header byte (bit 0 extended, 1 rtr, 2 fd, 3 error,
//            4 seal with a correct CRC, 5 use the channel's input identifier, 6 set the alive
//            byte to last + 1, 7 read a 4-byte identifier), a length byte (mod 65), the data.
//
// Invariants, per frame:
//   - the CRC the HAL computes equals an independent bitwise CRC8H2F written here;
//   - the decoder's reject reason is exactly what an independent model of the checks in
//     hal/PROTOCOL.md ("Decoder checks, in order") predicts for identifier, format, length,
//     CRC and repeated alive counter, and lost = alive step - 1;
//   - accounting: accepted + rejected by every reason == frames fed, lost == sum of gaps,
//     frames_out == frames published; nothing rejected is published;
//   - every published frame decodes cleanly as an output frame on the channel's output id,
//     with an alive counter that advances by exactly one;
//   - a float/double channel's value() and derivative() stay finite.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>

#include "byte_reader.hpp"
#include "fuzz_check.hpp"
#include "qsmf/hal/hal.hpp"

namespace {

using namespace qsmf::hal;
using qsmf::fuzz::ByteReader;

// CRC-8/AUTOSAR (poly 0x2F, init 0xFF, xorout 0xFF, not reflected), bit by bit: an independent
// reference for the HAL's table-driven crc8.
uint8_t ref_crc8(const uint8_t* p, size_t n, uint8_t crc = 0xFF) {
  for (size_t i = 0; i < n; ++i) {
    crc = uint8_t(crc ^ p[i]);
    for (int b = 0; b < 8; ++b) crc = uint8_t((crc & 0x80) ? (crc << 1) ^ 0x2F : crc << 1);
  }
  return crc;
}
uint8_t ref_frame_crc(const CanFrame& f) {
  const uint32_t did = f.extended ? (f.id | 0x80000000u) : f.id;
  const uint8_t idb[4] = {uint8_t(did), uint8_t(did >> 8), uint8_t(did >> 16), uint8_t(did >> 24)};
  const uint8_t c = ref_crc8(idb, 4);
  return uint8_t(ref_crc8(f.data, size_t(f.len - 1u), c) ^ 0xFF);
}

struct Raw {
  uint8_t type = 0;
  uint8_t flags = 0;
};

struct SaneConfig {
  double F, alpha, T;
  uint32_t counts_per_rev;
};
constexpr SaneConfig sane[] = {
    {200.0, 4.0, 0.001, 4096}, {2000.0, 4.0, 0.001, 1024},      {50.0, 1.0, 0.01, 360},
    {1e5, 8.0, 0.0005, 1},     {200.0, 2.0, 0.01, 0x80000000u}, {1.0, 1.5, 0.1, 100000},
};

// Model of the alive-counter rule: step = (new - last) mod M; 0 is a repeat, else lost = step-1.
struct AliveModel {
  bool have = false;
  unsigned last = 0;
};

template <class Ch> void run_channel(ByteReader& in, uint8_t flags, bool is_encoder) {
  typename Ch::Config cfg{};
  double temperature = 20.0, max_range = 80.0;
  uint32_t max_abs_delta = 0x7FFFFFFFu;
  uint16_t max_echo = 60000;
  if ((flags & 0x40) != 0) {
    cfg.params = {in.take<double>(), in.take<double>(), in.take<double>()};
    temperature = in.take<double>();
    max_range = in.take<double>();
    const uint32_t cpr = in.take<uint32_t>();
    max_abs_delta = in.take<uint32_t>();
    max_echo = in.take<uint16_t>();
    if constexpr (requires { cfg.codec.counts_per_rev; }) cfg.codec.counts_per_rev = cpr;
  } else {
    const SaneConfig& s = sane[in.byte() % (sizeof sane / sizeof sane[0])];
    cfg.params = {s.F, s.alpha, s.T};
    if constexpr (requires { cfg.codec.counts_per_rev; })
      cfg.codec.counts_per_rev = s.counts_per_rev;
    if (in.byte() & 1) max_abs_delta = 1000;
  }
  cfg.codec.T = cfg.params.T;
  cfg.codec.time = (flags & 0x80) ? TimeSource::receive
                   : (flags & 4)  ? TimeSource::sensor
                                  : TimeSource::nominal;
  if constexpr (requires { cfg.codec.mode; }) {
    cfg.codec.mode = (flags & 1) ? EncoderMode::angle : EncoderMode::velocity;
    cfg.codec.unit = (flags & 2) ? AngleUnit::radians : AngleUnit::degrees;
    cfg.decoder.max_abs_delta = max_abs_delta;
  } else {
    cfg.codec.temperature_c = temperature;
    cfg.codec.max_range_cm = max_range;
    const unsigned ne = (flags >> 3) & 3u;
    cfg.codec.no_echo = ne == 0 ? NoEcho::zero : (ne == 1 ? NoEcho::max_range : NoEcho::no_sample);
    cfg.decoder.max_echo_us = max_echo;
  }
  cfg.start_at_first_sample = (flags & 0x20) != 0;

  Ch ch{cfg};
  if (!ch.ok()) {
    FUZZ_CHECK(ch.setup_error() != nullptr && ch.setup_error()[0] != '\0',
               "refused setup without a message");
    return;  // the node refuses such a config; nothing to run
  }
  const FrameId want = ch.input_id();
  const uint8_t want_len = is_encoder ? encoder_layout::len : ultrasonic_layout::len;
  const uint8_t alive_at = is_encoder ? encoder_layout::alive : ultrasonic_layout::alive;
  OutputDecoder out_dec{ch.output_id()};

  AliveModel alive;
  uint32_t fed = 0, published = 0, lost_sum = 0;
  uint64_t rx_us = 1000000;
  while (!in.empty()) {
    // Receive time: any step, including 0 and (by wrap-around of the sum) backwards.
    if (cfg.codec.time == TimeSource::receive) rx_us += uint64_t(int64_t(in.take<int32_t>()));
    const uint8_t h = in.byte();
    CanFrame f{};
    f.extended = (h & 1) != 0;
    f.rtr = (h & 2) != 0;
    f.fd = (h & 4) != 0;
    f.error = (h & 8) != 0;
    if (h & 0x80) {
      const uint32_t id = in.take<uint32_t>();
      f.id = id & (f.extended || f.error ? eff_mask : sff_mask);
    }
    if (h & 0x20) {
      f.id = want.id;
      f.extended = want.extended;
    }
    f.len = uint8_t(in.byte() % 65u);
    for (uint8_t i = 0; i < f.len; ++i) f.data[i] = in.byte();
    if ((h & 0x40) && f.len > alive_at) f.data[alive_at] = uint8_t(alive.last + 1u);
    if ((h & 0x10) && f.len >= 1) f.data[f.len - 1] = ref_frame_crc(f);
    if (f.len >= 1) {
      FUZZ_CHECK(
          frame_crc8(crc_data_id(f.id, f.extended), f.data, size_t(f.len - 1u)) == ref_frame_crc(f),
          "HAL CRC differs from the bitwise reference");
    }

    // The stateless checks, in the documented order.
    Reject expect = Reject::none;
    if (f.error)
      expect = Reject::wrong_format;
    else if (f.id != want.id)
      expect = Reject::wrong_id;
    else if (f.extended != want.extended || f.rtr || f.fd)
      expect = Reject::wrong_format;
    else if (f.len != want_len)
      expect = Reject::wrong_length;
    else if (f.data[f.len - 1] != ref_frame_crc(f))
      expect = Reject::bad_crc;
    uint32_t expect_lost = 0;
    if (expect == Reject::none) {
      const unsigned a = f.data[alive_at];
      if (alive.have) {
        const unsigned step = (a + 256u - alive.last) % 256u;
        if (step == 0)
          expect = Reject::repeated;
        else
          expect_lost = step - 1u;
      }
      if (expect == Reject::none) {
        alive.have = true;
        alive.last = a;
      }
    }

    CanFrame out{};
    const ChannelEvent ev = ch.on_frame(f, rx_us, out);
    ++fed;
    if (expect != Reject::none) {
      FUZZ_CHECK(ev.reject == expect, "reject %s, expected %s (id %x len %u)", to_string(ev.reject),
                 to_string(expect), unsigned(f.id), unsigned(f.len));
    } else {
      // Only the range check can still refuse a frame that passed everything above.
      FUZZ_CHECK(ev.reject == Reject::none || ev.reject == Reject::out_of_range,
                 "reject %s, expected accepted or out of range", to_string(ev.reject));
      FUZZ_CHECK(ev.lost == expect_lost, "lost %u, expected %u", unsigned(ev.lost),
                 unsigned(expect_lost));
    }
    lost_sum += ev.lost;
    if (ev.reject != Reject::none) FUZZ_CHECK(!ev.published, "a rejected frame was published");
    if (ev.published) {
      ++published;
      const Decoded<OutputMsg> d = out_dec.decode(out);
      FUZZ_CHECK(d.ok(), "published frame does not decode: %s", to_string(d.reject));
      FUZZ_CHECK(d.lost == 0, "published alive counter skipped %u", unsigned(d.lost));
    }
    if constexpr (!qsmf::is_q<typename Ch::value_type>) {
      FUZZ_CHECK(std::isfinite(ch.value()) && std::isfinite(ch.derivative()),
                 "value %g derivative %g", ch.value(), ch.derivative());
    }
    const ChannelCounters c = ch.counters();
    FUZZ_CHECK(uint64_t(c.decode.accepted) + c.decode.rejected_total() == fed,
               "accepted %u + rejected %u != fed %u", unsigned(c.decode.accepted),
               unsigned(c.decode.rejected_total()), unsigned(fed));
    FUZZ_CHECK(c.decode.lost == lost_sum, "lost counter %u, gaps sum %u", unsigned(c.decode.lost),
               unsigned(lost_sum));
    FUZZ_CHECK(c.frames_out == published, "frames_out %u, published %u", unsigned(c.frames_out),
               unsigned(published));
  }
}

// The consumer-side parsers on arbitrary frames: never crash, reasons consistent with the CRC.
void run_parsers(ByteReader& in) {
  while (!in.empty()) {
    CanFrame f{};
    const uint8_t h = in.byte();
    f.extended = (h & 1) != 0;
    f.rtr = (h & 2) != 0;
    f.fd = (h & 4) != 0;
    f.error = (h & 8) != 0;
    f.id = in.take<uint32_t>() & (f.extended ? eff_mask : sff_mask);
    f.len = uint8_t(in.byte() % 65u);
    for (uint8_t i = 0; i < f.len; ++i) f.data[i] = in.byte();
    if ((h & 0x10) && f.len >= 1) f.data[f.len - 1] = ref_frame_crc(f);
    const FrameId id{f.id, f.extended};
    OutputMsg om;
    StatusMsg sm;
    EncoderMsg em;
    UltrasonicMsg um;
    const Reject ro = parse(f, id, om), rs = parse(f, id, sm), re = parse(f, id, em),
                 ru = parse(f, id, um);
    const bool plain = !f.error && !f.rtr && !f.fd;
    const bool crc_ok = f.len >= 1 && f.data[f.len - 1] == ref_frame_crc(f);
    for (Reject r : {ro, rs, re, ru}) {
      FUZZ_CHECK(to_string(r) != nullptr, "no name for a reject reason");
      if (r == Reject::none) FUZZ_CHECK(plain && crc_ok, "a frame with a bad CRC or format parsed");
    }
    if (plain && crc_ok && f.len == 8) {
      FUZZ_CHECK(ro == Reject::none && re == Reject::none, "a sealed 8-byte frame was refused");
      FUZZ_CHECK((rs == Reject::none) == (f.data[0] < status_counter_count),
                 "status multiplexor check");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ByteReader in(data, size);
  const uint8_t type = in.byte();
  const uint8_t flags = in.byte();
  switch (type & 7) {
    case 0: run_channel<Channel<EncoderCodec<float>>>(in, flags, true); break;
    case 1: run_channel<Channel<EncoderCodec<double>>>(in, flags, true); break;
    case 2: run_channel<Channel<EncoderCodec<qsmf::q16_16>>>(in, flags, true); break;
    case 3: run_channel<Channel<EncoderCodec<qsmf::q24_8>>>(in, flags, true); break;
    case 4: run_channel<Channel<UltrasonicCodec<float>>>(in, flags, false); break;
    case 5: run_channel<Channel<UltrasonicCodec<double>>>(in, flags, false); break;
    case 6: run_channel<Channel<UltrasonicCodec<qsmf::q16_16>>>(in, flags, false); break;
    case 7: run_parsers(in); break;
  }
  return 0;
}
