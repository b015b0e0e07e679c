// The CAN-node firmware: the HAL end to end on the target, as a product's CAN sensor node runs
// it. Each loop iteration "receives" one raw frame (volatile reads from the generated table, as
// from a CAN controller's receive mailbox), routes it by identifier to one of two
// qsmf::hal::Channel objects (encoder in velocity mode, ultrasonic), and "transmits" every output
// frame a channel publishes. The loop is then run again without the channels, so that the
// difference is the channels' cost per frame (decode + codec + filter + encode); then each
// channel alone, on a copy taken before the first loop, for its own cost per frame.
//
// Output over semihosting:
//   stdout            the report, one "QSMF-CAN..." line per fact (tests/boards parses it)
//   qsmf-can-out.bin  per transmitted frame, 16 bytes: id (uint32 LE), dlc (uint8), 3 zero bytes,
//                     data[8]; in transmit order
// The policy (float or q16_16 codecs and filters) is chosen by QSMF_FW_FIXED, per MCU by
// boards/firmware.cmake, as in firmware_main.cpp.
#include <stdint.h>

#include "board.hpp"
#include "can_channels.hpp"
#include "can_frames.hpp"
#include "fnv.hpp"
#include "qsmf/hal/channel.hpp"
#include "semihosting.hpp"
#include "stack_paint.hpp"
#include "systick.hpp"
#include "text.hpp"

namespace {

namespace qh = qsmf::hal;
namespace cf = qsmf::board::can_frames;
namespace sh = qsmf::board::semihosting;
namespace st = qsmf::board::systick;
using qsmf::board::Fnv;
using qsmf::board::Line;
constexpr auto& board = qsmf::board::this_board;

#if QSMF_FW_FIXED
using V = qsmf::q16_16;
constexpr const char* policy_name = "q16_16";
#else
using V = float;
constexpr const char* policy_name = "float";
#endif
using EncoderChannel = qsmf::board::EncoderChannel<V>;
using UltrasonicChannel = qsmf::board::UltrasonicChannel<V>;
using qsmf::board::encoder_config;
using qsmf::board::ultrasonic_config;

static_assert(EncoderChannel{encoder_config<V>()}.ok(), "the encoder channel's setup fails");
static_assert(UltrasonicChannel{ultrasonic_config<V>()}.ok(),
              "the ultrasonic channel's setup fails");

// constinit: the setup (scales and coefficients, in double) runs in the compiler; the target
// only ever runs the per-frame path.
constinit EncoderChannel encoder{encoder_config<V>()};
constinit UltrasonicChannel ultrasonic{ultrasonic_config<V>()};
constexpr uint32_t n_channels = 2;
qh::ChannelInterface* const channels[n_channels] = {&encoder, &ultrasonic};
constexpr const char* channel_names[n_channels] = {"encoder", "ultrasonic"};

// The emulated CAN controller: one receive mailbox whose registers are read per frame.
class Mailbox {
 public:
  bool receive(qh::CanFrame& f) {
    if (k_ == cf::n_frames) return false;
    const volatile cf::RawFrame& r = static_cast<const volatile cf::RawFrame*>(cf::frames)[k_++];
    f.id = r.id;
    f.len = r.dlc;
    for (uint32_t i = 0; i < 8; ++i) f.data[i] = r.data[i];
    return true;
  }

 private:
  uint32_t k_ = 0;
};

// The emulated transmit path: records buffered and written to a semihosting file (handle < 0:
// discard, for the loop without channels). One checksum per channel.
class Transmitter {
 public:
  explicit Transmitter(int handle) : h_(handle) {}
  void send(uint32_t channel, const qh::CanFrame& f) {
    uint32_t* w = buf_ + 4 * n_;
    w[0] = f.id;
    w[1] = f.len;
    w[2] = qh::load_u32_le(f.data);
    w[3] = qh::load_u32_le(f.data + 4);
    for (int i = 0; i < 4; ++i) fnv[channel].add(w[i]);
    if (++n_ == records) flush();
  }
  void reset_checksums() {
    for (Fnv& f : fnv) f = Fnv{};
  }
  void flush() {
    if (h_ >= 0 && n_ != 0 && !sh::write(h_, buf_, n_ * 16u)) ok = false;
    n_ = 0;
  }
  Fnv fnv[n_channels];
  bool ok = true;

 private:
  static constexpr uint32_t records = 16;
  int h_;
  uint32_t buf_[4 * records];
  uint32_t n_ = 0;
};

// The receive filter: identifier -> channel index, n_channels for "no channel consumes it".
struct Router {
  qh::FrameId ids[n_channels];
  uint32_t route(const qh::CanFrame& f) const {
    for (uint32_t i = 0; i < n_channels; ++i)
      if (f.id == ids[i].id && f.extended == ids[i].extended) return i;
    return n_channels;
  }
};

[[noreturn]] void fail(const char* what) {
  Line{}.str("QSMF-FW-FAIL ").str(what).emit();
  sh::exit(2);
}

// Frames routed to each channel; [n_channels]: frames no channel consumes.
struct Routed {
  uint32_t n[n_channels + 1] = {};
};

// The product's loop: receive, route, run the channel, transmit what it publishes. A null
// channel's frames are routed and dropped (the per-channel measurement). Returns SysTick ticks.
__attribute__((noinline)) uint32_t run_loop(const Router& router,
                                            qh::ChannelInterface* const (&chs)[n_channels],
                                            Transmitter& can_tx, Routed& routed) {
  Mailbox rx;
  qh::CanFrame in{};
  qh::CanFrame tx{};
  const uint32_t t0 = st::now();
  while (rx.receive(in)) {
    const uint32_t i = router.route(in);
    ++routed.n[i];
    if (i != n_channels && chs[i] != nullptr && chs[i]->on_frame(in, tx).published)
      can_tx.send(i, tx);
  }
  return st::elapsed(t0, st::now());
}

// The same loop without the channels: each routed frame of an `active` channel is transmitted as
// received. Subtracted from run_loop's ticks it leaves decode + codec + filter + encode.
__attribute__((noinline)) uint32_t run_empty_loop(const Router& router,
                                                  const bool (&active)[n_channels],
                                                  Transmitter& discard, Routed& routed) {
  Mailbox rx;
  qh::CanFrame in{};
  const uint32_t t0 = st::now();
  while (rx.receive(in)) {
    const uint32_t i = router.route(in);
    ++routed.n[i];
    if (i != n_channels && active[i]) discard.send(i, in);
  }
  return st::elapsed(t0, st::now());
}

// Instructions per frame, in hundredths, from the two loops' ticks.
uint64_t centi_per_frame(uint32_t t_loop, uint32_t t_empty, uint32_t frames) {
  const uint64_t ipt2 = qsmf::board::twice_instructions_per_tick(board);
  const uint64_t net = t_loop > t_empty ? uint64_t(t_loop - t_empty) : 0;
  return frames == 0 ? 0 : (net * ipt2 * 50u + frames / 2) / frames;
}

}  // namespace

int main() {
  st::start();
  Line{}
      .str("QSMF-CAN")
      .ks("board", board.name)
      .ks("core", board.core)
      .ks("policy", policy_name)
      .kv("frames", cf::n_frames)
      .kv("table_bytes", uint32_t(sizeof(cf::frames)))
      .kv("sizeof_encoder_channel", uint32_t(sizeof(EncoderChannel)))
      .kv("sizeof_ultrasonic_channel", uint32_t(sizeof(UltrasonicChannel)))
      .emit();
  const int out = sh::open_write("qsmf-can-out.bin");
  if (out < 0) fail("cannot open qsmf-can-out.bin over semihosting");

  Router router;
  for (uint32_t i = 0; i < n_channels; ++i) router.ids[i] = channels[i]->input_id();
  // Fresh copies for the per-channel measurement below (the channels are stateful).
  EncoderChannel encoder_copy = encoder;
  UltrasonicChannel ultrasonic_copy = ultrasonic;

  Routed routed;
  Transmitter can_tx{out};
  const uint32_t t_loop = run_loop(router, channels, can_tx, routed);
  can_tx.flush();
  sh::close(out);
  if (!can_tx.ok) fail("semihosting write to qsmf-can-out.bin failed");
  Routed routed_empty;
  Transmitter discard{-1};
  const uint32_t t_empty = run_empty_loop(router, {true, true}, discard, routed_empty);

  for (uint32_t i = 0; i < n_channels; ++i) {
    const qh::ChannelCounters c = channels[i]->counters();
    const qh::DecodeCounters& d = c.decode;
    Line{}
        .str("QSMF-CAN-CHANNEL")
        .ks("name", channel_names[i])
        .kx("in_id", channels[i]->input_id().id)
        .kx("out_id", channels[i]->output_id().id)
        .kv("frames_in", routed.n[i])
        .kv("accepted", d.accepted)
        .kv("wrong_id", d.rejected_by(qh::Reject::wrong_id))
        .kv("wrong_format", d.rejected_by(qh::Reject::wrong_format))
        .kv("wrong_length", d.rejected_by(qh::Reject::wrong_length))
        .kv("bad_crc", d.rejected_by(qh::Reject::bad_crc))
        .kv("repeated", d.rejected_by(qh::Reject::repeated))
        .kv("out_of_range", d.rejected_by(qh::Reject::out_of_range))
        .kv("lost", d.lost)
        .emit();
    // A second line: one Line holds 200 characters.
    Line{}
        .str("QSMF-CAN-OUT")
        .ks("name", channel_names[i])
        .kv("frames_out", c.frames_out)
        .kv("filter_rejected", c.filter_rejected)
        .kv("saturated", c.saturated)
        .kv("stale", c.stale)
        .kx("output_fnv", can_tx.fnv[i].h)
        .emit();
  }
  const uint32_t n_routed = routed.n[0] + routed.n[1];
  Line{}
      .str("QSMF-CAN-LOOP")
      .kv("routed", n_routed)
      .kv("unrouted", routed.n[n_channels])
      .kv("empty_loop_same_routing",
          routed_empty.n[0] == routed.n[0] && routed_empty.n[1] == routed.n[1])
      .kv("loop_ticks", t_loop)
      .kv("empty_ticks", t_empty)
      .centi("instructions_per_frame", centi_per_frame(t_loop, t_empty, n_routed))
      .emit();

  // Each channel alone, on its fresh copy: the same frames must give the same output checksum.
  qh::ChannelInterface* const copies[n_channels] = {&encoder_copy, &ultrasonic_copy};
  for (uint32_t i = 0; i < n_channels; ++i) {
    qh::ChannelInterface* const only[n_channels] = {i == 0 ? copies[0] : nullptr,
                                                    i == 1 ? copies[1] : nullptr};
    const bool active[n_channels] = {i == 0, i == 1};
    Routed r1, r2;
    discard.reset_checksums();
    const uint32_t t1 = run_loop(router, only, discard, r1);
    const uint32_t same = discard.fnv[i].h == can_tx.fnv[i].h;
    const uint32_t t2 = run_empty_loop(router, active, discard, r2);
    Line{}
        .str("QSMF-CAN-CHANNEL-LOOP")
        .ks("name", channel_names[i])
        .kv("frames_in", r1.n[i])
        .kv("loop_ticks", t1)
        .kv("empty_ticks", t2)
        .kv("same_outputs", same)
        .centi("instructions_per_frame", centi_per_frame(t1, t2, r1.n[i]))
        .emit();
  }
  Line{}
      .str("QSMF-STACK")
      .kv("used", qsmf::board::stack_used())
      .kv("size", qsmf::board::stack_size())
      .emit();
  Line{}.str("QSMF-CAN-DONE").emit();
  return 0;
}
