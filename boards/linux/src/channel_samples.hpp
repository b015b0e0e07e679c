#pragma once
// The samples a channel's filter would step, without the filter: a [channel] section's decoder
// and codec, configured by the node's own channel_config.hpp, fed the channel's frames. qsmf-tune
// tunes a channel from a candump log with it. The value type is double (the node's float and
// Q16.16 policies decode the same frames to the nearest float or Q16.16 of these).
#include <stdint.h>

#include <memory>
#include <string>

#include "config.hpp"
#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/decode.hpp"
#include "qsmf/hal/sample.hpp"

namespace qsmf::node {

struct DecodedSample {
  hal::Reject reject = hal::Reject::none;  // why the decoder refused the frame (none: accepted)
  uint32_t lost = 0;                       // frames lost just before it (alive-counter gap)
  hal::SampleKind kind = hal::SampleKind::none;  // none (primed), sample, hold (no sample)
  double value = 0;                              // the sample, when kind == sample
  uint32_t periods = 1;                          // nominal periods since the previous sample
  uint32_t dt_us = 0;                            // from timestamps, else 0
};

class ChannelSamples {
 public:
  // The channel's setup refused (the same checks as the node's, F and alpha included): nullptr
  // and error "[channel NAME]: why".
  static std::unique_ptr<ChannelSamples> create(const ChannelConfig& c, std::string& error);
  virtual ~ChannelSamples() = default;
  virtual hal::FrameId input_id() const = 0;
  // rx_time_us: the frame's receive time (a log's timestamp), for TimeSource::receive channels.
  virtual DecodedSample on_frame(const hal::CanFrame& f, uint64_t rx_time_us) = 0;
};

}  // namespace qsmf::node
