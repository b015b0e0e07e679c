// The CAN-node firmware (boards/common/can_node_main.cpp) against the host: the same raw frames
// (can_frames.hpp, written by boards/common/gen_can_frames.py from hal/PROTOCOL.md) run through
// the same qsmf::hal::Channel types compiled here, and the firmware's transmitted frames must be
// the host's, byte for byte. The decoder counters must equal what the generator planted, and
// every received frame must be accounted for exactly once. Inputs: the run directories of the
// boards.<mcu>.run_can fixtures and the images; paths from tests/boards/CMakeLists.txt.
#include <gtest/gtest.h>
#include <stdint.h>

#include <array>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "can_channels.hpp"
#include "can_frames.hpp"
#include "firmware_report.hpp"
#include "qsmf/hal/channel.hpp"

namespace {

namespace qh = qsmf::hal;
namespace cf = qsmf::board::can_frames;
using qsmf::test::Fnv;
using qsmf::test::Report;

constexpr const char* mcus[] = {"cortex-m4f", "cortex-m3", "cortex-m0"};
constexpr const char* channel_names[] = {"encoder", "ultrasonic"};

std::string run_dir(const std::string& mcu) {
  return std::string(QSMF_BOARDS_RUN_DIR) + "/" + mcu + "-can";
}
std::string image(const std::string& mcu) {
  return std::string(QSMF_FIRMWARE_ROOT) + "/" + mcu + "/bin/qsmf-fw-can-" + mcu + ".elf";
}
std::string hex(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", v);
  return b;
}

using qsmf::board::encoder_config;  // the firmware's own configuration (can_channels.hpp)
using qsmf::board::ultrasonic_config;

// One transmitted frame as the firmware writes it: id, dlc, data bytes 0..3, 4..7 (LE words).
using Record = std::array<uint32_t, 4>;

struct HostRun {
  std::vector<Record> records;
  std::vector<uint32_t> channel_of;  // per record
  qh::ChannelCounters counters[2];
  uint32_t frames_in[2] = {};
  uint32_t unrouted = 0;
  Fnv fnv[2];
};

// The firmware's loop on the host: the same frames, the same routing, the same Channel types.
template <class V> HostRun run_on_host() {
  qh::Channel<qh::EncoderCodec<V>> enc{encoder_config<V>()};
  qh::Channel<qh::UltrasonicCodec<V>> us{ultrasonic_config<V>()};
  EXPECT_TRUE(enc.ok()) << enc.setup_error();
  EXPECT_TRUE(us.ok()) << us.setup_error();
  qh::ChannelInterface* channels[2] = {&enc, &us};
  HostRun r;
  for (const cf::RawFrame& raw : cf::frames) {
    qh::CanFrame in{};
    in.id = raw.id;
    in.len = raw.dlc;
    for (int i = 0; i < 8; ++i) in.data[i] = raw.data[i];
    uint32_t ch = 2;
    for (uint32_t i = 0; i < 2; ++i)
      if (channels[i]->input_id() == qh::FrameId{in.id, in.extended}) ch = i;
    if (ch == 2) {
      ++r.unrouted;
      continue;
    }
    ++r.frames_in[ch];
    qh::CanFrame out{};
    if (!channels[ch]->on_frame(in, out).published) continue;
    const Record rec{out.id, out.len, qh::load_u32_le(out.data), qh::load_u32_le(out.data + 4)};
    for (uint32_t w : rec) r.fnv[ch].add(w);
    r.records.push_back(rec);
    r.channel_of.push_back(ch);
  }
  for (uint32_t i = 0; i < 2; ++i) r.counters[i] = channels[i]->counters();
  return r;
}

const HostRun& host_float() {
  static const HostRun r = run_on_host<float>();
  return r;
}
const HostRun& host_fixed() {
  static const HostRun r = run_on_host<qsmf::q16_16>();
  return r;
}
const HostRun& host_for(const std::string& mcu) {
  return mcu == "cortex-m4f" ? host_float() : host_fixed();
}

std::string describe(const Record& r) {
  std::ostringstream s;
  s << "id " << hex(r[0]) << " dlc " << r[1] << " data " << hex(r[2]) << " " << hex(r[3]);
  return s.str();
}

// (a) The firmware transmitted exactly the host's frames, in the same order, byte for byte.
void expect_frames_equal_host(const std::string& mcu) {
  const HostRun& host = host_for(mcu);
  const auto words = qsmf::test::read_words<uint32_t>(run_dir(mcu) + "/qsmf-can-out.bin");
  ASSERT_EQ(words.size() % 4, 0u) << "qsmf-can-out.bin is not whole 16-byte records";
  const size_t n = words.size() / 4;
  EXPECT_EQ(n, host.records.size()) << mcu << ": transmitted frames, firmware vs host";
  uint32_t mismatches = 0;
  for (size_t k = 0; k < n && k < host.records.size(); ++k) {
    const Record fw{words[4 * k], words[4 * k + 1], words[4 * k + 2], words[4 * k + 3]};
    if (fw != host.records[k] && mismatches++ < 5)
      ADD_FAILURE() << mcu << " output frame " << k << " (" << channel_names[host.channel_of[k]]
                    << "): firmware " << describe(fw) << ", host " << describe(host.records[k]);
  }
  EXPECT_EQ(mismatches, 0u) << mcu << ": output frames that differ from the host's";
  const Report rep = qsmf::test::read_report(run_dir(mcu) + "/report.txt");
  for (uint32_t i = 0; i < 2; ++i)
    EXPECT_EQ(rep.get(std::string("QSMF-CAN-OUT ") + channel_names[i], "output_fnv"),
              hex(host.fnv[i].h))
        << mcu << " " << channel_names[i] << ": the report's checksum is not the host's";
  std::cout << mcu << ": " << n << " output frames, all equal to the host's ("
            << (mcu == "cortex-m4f" ? "float" : "q16_16") << " channels)\n";
}

TEST(CanFirmware, M4fFloatOutputFramesEqualHostFloatChannels) {
  expect_frames_equal_host("cortex-m4f");
}
TEST(CanFirmware, M3FixedOutputFramesEqualHostFixedChannels) {
  expect_frames_equal_host("cortex-m3");
}
TEST(CanFirmware, M0FixedOutputFramesEqualHostFixedChannels) {
  expect_frames_equal_host("cortex-m0");
}

const cf::Expected& expected(uint32_t ch) {
  return ch == 0 ? cf::expected_encoder : cf::expected_ultrasonic;
}

constexpr const char* reason_fields[qh::reject_reason_count] = {
    nullptr, "wrong_id", "wrong_format", "wrong_length", "bad_crc", "repeated", "out_of_range"};

// (b) The counters equal what the generator planted, per reason, on every target and on the
// host; (c) every frame is accepted or rejected for exactly one reason, and every frame of the
// table was either routed to one channel or counted as unrouted.
TEST(CanFirmware, CountersEqualPlantedFaultsAndEveryFrameIsAccountedForOnce) {
  for (const HostRun* host : {&host_float(), &host_fixed()}) {
    EXPECT_EQ(host->unrouted, cf::expected_unrouted);
    for (uint32_t i = 0; i < 2; ++i) {
      const qh::DecodeCounters& d = host->counters[i].decode;
      SCOPED_TRACE(std::string("host ") + channel_names[i]);
      EXPECT_EQ(host->frames_in[i], expected(i).frames_in);
      EXPECT_EQ(d.accepted, expected(i).accepted);
      for (uint8_t r = 1; r < qh::reject_reason_count; ++r)
        EXPECT_EQ(d.rejected[r], expected(i).rejected[r]) << reason_fields[r];
      EXPECT_EQ(d.lost, expected(i).lost);
      EXPECT_EQ(host->counters[i].frames_out, expected(i).frames_out);
    }
  }
  for (const char* mcu : mcus) {
    const Report rep = qsmf::test::read_report(run_dir(mcu) + "/report.txt");
    const HostRun& host = host_for(mcu);
    uint64_t routed = 0;
    for (uint32_t i = 0; i < 2; ++i) {
      SCOPED_TRACE(std::string(mcu) + " " + channel_names[i]);
      const std::string key = std::string("QSMF-CAN-CHANNEL ") + channel_names[i];
      const std::string out_key = std::string("QSMF-CAN-OUT ") + channel_names[i];
      const cf::Expected& e = expected(i);
      const uint64_t in = rep.num(key, "frames_in"), acc = rep.num(key, "accepted");
      routed += in;
      EXPECT_EQ(in, e.frames_in);
      EXPECT_EQ(acc, e.accepted);
      uint64_t rejected = 0;
      for (uint8_t r = 1; r < qh::reject_reason_count; ++r) {
        const uint64_t n = rep.num(key, reason_fields[r]);
        rejected += n;
        EXPECT_EQ(n, e.rejected[r]) << reason_fields[r] << " (planted by gen_can_frames.py)";
      }
      EXPECT_EQ(acc + rejected, in) << "frames neither accepted nor rejected exactly once";
      EXPECT_EQ(rep.num(key, "lost"), e.lost) << "alive-counter gaps planted";
      EXPECT_EQ(rep.num(out_key, "frames_out"), e.frames_out);
      // The rest of the counters as the host's same channel counts them.
      const qh::ChannelCounters& hc = host.counters[i];
      EXPECT_EQ(rep.num(out_key, "filter_rejected"), hc.filter_rejected);
      EXPECT_EQ(rep.num(out_key, "saturated"), hc.saturated);
      EXPECT_EQ(rep.num(out_key, "stale"), 0u);
    }
    EXPECT_EQ(rep.num("QSMF-CAN-LOOP", "unrouted"), cf::expected_unrouted) << mcu;
    EXPECT_EQ(routed + rep.num("QSMF-CAN-LOOP", "unrouted"), cf::n_frames) << mcu;
    EXPECT_EQ(rep.num("QSMF-CAN-LOOP", "empty_loop_same_routing"), 1u) << mcu;
  }
}

// The planted faults must reach the consumer as status bits: the encoder stream has rejections
// and gaps, the ultrasonic one also no-echo impulses. A consumer decoding the transmitted frames
// sees valid CRCs and an unbroken 4-bit alive sequence per output identifier.
TEST(CanFirmware, OutputFramesDecodeForAConsumerWithTheFaultsFlagged) {
  for (const char* mcu : mcus) {
    const auto words = qsmf::test::read_words<uint32_t>(run_dir(mcu) + "/qsmf-can-out.bin");
    qh::OutputDecoder dec[2] = {qh::OutputDecoder{qh::default_encoder_velocity_out_id},
                                qh::OutputDecoder{qh::default_ultrasonic_out_id}};
    uint32_t rejected_bits[2] = {}, lost_bits[2] = {};
    for (size_t k = 0; k + 4 <= words.size(); k += 4) {
      qh::CanFrame f{};
      f.id = words[k];
      f.len = uint8_t(words[k + 1]);
      qh::store_u32_le(f.data, words[k + 2]);
      qh::store_u32_le(f.data + 4, words[k + 3]);
      const uint32_t ch = f.id == qh::default_ultrasonic_out_id.id ? 1 : 0;
      const auto d = dec[ch].decode(f);
      ASSERT_TRUE(d.ok()) << mcu << " output frame " << k / 4 << ": " << qh::to_string(d.reject);
      EXPECT_EQ(d.lost, 0u) << mcu << " output frame " << k / 4 << ": alive sequence broken";
      if ((d.msg.status & qh::out_status::rejected) != 0) ++rejected_bits[ch];
      if ((d.msg.status & qh::out_status::lost) != 0) ++lost_bits[ch];
    }
    for (uint32_t i = 0; i < 2; ++i) {
      SCOPED_TRACE(std::string(mcu) + " " + channel_names[i]);
      EXPECT_EQ(dec[i].counters().accepted, expected(i).frames_out);
      // One Lost flag per planted gap at most (several frames dropped in a row flag one output).
      EXPECT_GT(lost_bits[i], 0u);
      EXPECT_LE(lost_bits[i], expected(i).lost);
      EXPECT_GT(rejected_bits[i], 0u);
    }
  }
}

// (d) Instructions per routed frame (decode + codec + filter + encode, the loop without the
// channels subtracted) under -icount shift=0, deterministic; also each channel alone (a second
// run on fresh copies, which must give the same outputs); and the image's sections. The budgets
// are the counts measured with the leaner filter steps of issue 11 (M4F 554.3, M3 767.8,
// M0 1711.6; before it 561.4, 816.5, 2037.3) plus about 10 %: a regression of that size (a CRC
// gone bitwise, a double helper on the frame path, a slower step) fails here.
struct CanBudget {
  const char* mcu;
  double instructions_per_frame;
};
constexpr CanBudget can_budgets[] = {
    {"cortex-m4f", 610.0}, {"cortex-m3", 845.0}, {"cortex-m0", 1885.0}};

// Bytes of the image's qsmf functions and objects (nm -S; the HAL and the core: decoders,
// codecs, filters, encoders, CRC table), apart from the harness (report, semihosting, table).
uint64_t qsmf_bytes(const std::string& elf) {
  std::istringstream in(qsmf::test::capture(std::string(QSMF_ARM_NM) + " -C -S " + elf));
  uint64_t sum = 0;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string addr, size, type;
    if (!(row >> addr >> size >> type)) continue;
    std::string name;
    std::getline(row, name);
    if (name.find(" qsmf::") == 0) sum += std::stoull(size, nullptr, 16);
  }
  return sum;
}

TEST(CanFirmware, InstructionsPerFrameAndImageSizes) {
  for (const CanBudget& b : can_budgets) {
    const Report rep = qsmf::test::read_report(run_dir(b.mcu) + "/report.txt");
    const double ipf = std::stod(rep.get("QSMF-CAN-LOOP", "instructions_per_frame"));
    const qsmf::test::Sizes s = qsmf::test::image_sizes(QSMF_ARM_SIZE, image(b.mcu));
    const uint64_t table = rep.num("QSMF-CAN", "table_bytes");
    EXPECT_GT(ipf, 50.0) << b.mcu << ": the channels cannot cost almost nothing";
    EXPECT_LE(ipf, b.instructions_per_frame) << b.mcu << " (" << rep.get("QSMF-CAN", "policy")
                                             << "): instructions per frame over the budget";
    EXPECT_GT(s.text, table) << b.mcu;
    std::cout << b.mcu << " " << rep.get("QSMF-CAN", "policy") << " CAN node: " << ipf
              << " instructions per frame (budget " << b.instructions_per_frame << "; "
              << rep.num("QSMF-CAN-LOOP", "routed") << " frames)";
    for (const char* name : channel_names) {
      const std::string key = std::string("QSMF-CAN-CHANNEL-LOOP ") + name;
      EXPECT_EQ(rep.num(key, "same_outputs"), 1u)
          << b.mcu << " " << name << ": the channel's fresh copy gave other outputs";
      EXPECT_EQ(rep.num(key, "frames_in"),
                rep.num(std::string("QSMF-CAN-CHANNEL ") + name, "frames_in"));
      std::cout << ", " << name << " alone " << rep.get(key, "instructions_per_frame");
    }
    std::cout << "\n  .text " << s.text << " (frame table " << table << ", qsmf functions "
              << qsmf_bytes(image(b.mcu)) << ") .data " << s.data << " .bss " << s.bss
              << " + stack " << s.stack << "; channel objects "
              << rep.num("QSMF-CAN", "sizeof_encoder_channel") << " + "
              << rep.num("QSMF-CAN", "sizeof_ultrasonic_channel") << " bytes\n";
  }
}

// The image's symbols (no heap, exceptions, RTTI or soft double) are checked with the other
// product images: test_firmware.cpp, Firmware.NoHeapNoExceptionsNoSoftDouble.

TEST(CanFirmware, StackStaysWithinItsReservation) {
  for (const char* mcu : mcus) {
    const Report rep = qsmf::test::read_report(run_dir(mcu) + "/report.txt");
    const uint64_t used = rep.num("QSMF-STACK", "used"), size = rep.num("QSMF-STACK", "size");
    EXPECT_LT(used + 512, size) << mcu << ": stack high-water mark " << used << " of " << size;
    std::cout << mcu << " CAN node stack high-water mark: " << used << " of " << size << " bytes\n";
  }
}

}  // namespace
