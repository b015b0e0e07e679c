// The per-frame path alone (Channel::on_frame and stale, not the setup): cross_compile.cmake
// checks its undefined symbols, so a float or double helper that slips into the fixed-point
// path on Cortex-M3, or a double helper into the float path on Cortex-M4F, fails the test.
#include "qsmf/hal/channel.hpp"

namespace qh = qsmf::hal;

#if defined(QSMF_PER_FRAME_FIXED)
using Enc = qh::Channel<qh::EncoderCodec<qsmf::q16_16>>;
using Us = qh::Channel<qh::UltrasonicCodec<qsmf::q16_16>>;
#else
using Enc = qh::Channel<qh::EncoderCodec<float>>;
using Us = qh::Channel<qh::UltrasonicCodec<float>>;
#endif

bool qsmf_per_frame_enc(Enc& ch, const qh::CanFrame& in, uint64_t t, qh::CanFrame& out);
bool qsmf_per_frame_enc(Enc& ch, const qh::CanFrame& in, uint64_t t, qh::CanFrame& out) {
  return ch.Enc::on_frame(in, t, out).published;
}
bool qsmf_per_frame_us(Us& ch, const qh::CanFrame& in, uint64_t t, qh::CanFrame& out);
bool qsmf_per_frame_us(Us& ch, const qh::CanFrame& in, uint64_t t, qh::CanFrame& out) {
  return ch.Us::on_frame(in, t, out).published;
}
void qsmf_per_frame_stale(Enc& e, Us& u, qh::CanFrame& out);
void qsmf_per_frame_stale(Enc& e, Us& u, qh::CanFrame& out) {
  e.Enc::stale(out);
  u.Us::stale(out);
}
