// Every Channel the node and the firmware instantiate, compiled freestanding: the templates'
// bodies use nothing hosted. f() takes the per-frame path so the optimizer keeps it.
#include "qsmf/hal/hal.hpp"

namespace qh = qsmf::hal;
template class qh::Channel<qh::EncoderCodec<float>>;
template class qh::Channel<qh::EncoderCodec<double>>;
template class qh::Channel<qh::EncoderCodec<qsmf::q16_16>>;
template class qh::Channel<qh::UltrasonicCodec<float>>;
template class qh::Channel<qh::UltrasonicCodec<double>>;
template class qh::Channel<qh::UltrasonicCodec<qsmf::q16_16>>;
template class qh::DbcChannel<float>;
template class qh::DbcChannel<double>;
template class qh::DbcChannel<qsmf::q16_16>;

bool qsmf_hal_freestanding_step(qh::ChannelInterface& ch, const qh::CanFrame& in,
                                qh::CanFrame& out);
bool qsmf_hal_freestanding_step(qh::ChannelInterface& ch, const qh::CanFrame& in,
                                qh::CanFrame& out) {
  return ch.on_frame(in, out).published;
}
