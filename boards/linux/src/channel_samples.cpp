#include "channel_samples.hpp"

#include "channel_config.hpp"
#include "qsmf/hal/channel.hpp"

namespace qsmf::node {
namespace {

template <class Codec> class SamplesOf final : public ChannelSamples {
 public:
  using Ch = hal::Channel<Codec>;
  explicit SamplesOf(const typename Ch::Config& k) : k_(k), decoder_(k.decoder), codec_(k.codec) {}
  hal::FrameId input_id() const override { return k_.decoder.id; }
  // The input half of hal::Channel::on_frame (channel.hpp), in the same order: decode, let the
  // codec follow an authentic out-of-range frame, update the codec.
  DecodedSample on_frame(const hal::CanFrame& f, uint64_t rx_time_us) override {
    DecodedSample s;
    const auto d = decoder_.decode(f);
    s.reject = d.reject;
    s.lost = d.lost;
    if (!d.ok()) {
      if (d.reject == hal::Reject::out_of_range) codec_.resync(d.msg, rx_time_us);
      return s;
    }
    const hal::Sample<double> x = codec_.update(d.msg, d.lost, rx_time_us);
    s.kind = x.kind;
    s.value = x.value;
    s.periods = x.periods;
    s.dt_us = x.dt_us;
    return s;
  }

 private:
  typename Ch::Config k_;
  typename Ch::decoder_type decoder_;
  Codec codec_;
};

// sensor = dbc: the input half of hal::DbcChannel::on_frame (dbc_channel.hpp), in its order.
class DbcSamples final : public ChannelSamples {
 public:
  explicit DbcSamples(const hal::DbcChannel<double>::Config& k) : k_(k), decoder_(k.in) {}
  hal::FrameId input_id() const override { return k_.in.id; }
  DecodedSample on_frame(const hal::CanFrame& f, uint64_t rx_time_us) override {
    DecodedSample s;
    const hal::DbcReading r = decoder_.decode(f);
    s.reject = r.reject;
    s.lost = r.lost;
    if (!r.ok()) {
      if (r.reject == hal::Reject::out_of_range) clock_.tick(k_.time, 0, rx_time_us);
      return s;
    }
    if (!r.selected) return s;  // the multiplexor selects another signal: primed, no sample
    const bool first = !clock_.primed();
    s.dt_us = clock_.tick(k_.time, 0, rx_time_us);
    if (k_.time != hal::TimeSource::nominal && !first && s.dt_us == 0) {
      s.kind = hal::SampleKind::hold;
      return s;
    }
    s.kind = hal::SampleKind::sample;
    s.value = r.value;
    s.periods = r.lost + 1;
    return s;
  }

 private:
  hal::DbcChannel<double>::Config k_;
  hal::DbcDecoder decoder_;
  hal::SampleClock clock_{};
};

template <class Codec>
std::unique_ptr<ChannelSamples> make(const typename hal::Channel<Codec>::Config& k,
                                     const ChannelConfig& c, std::string& error) {
  const hal::Channel<Codec> check{k};  // the node's own setup checks
  if (const char* e = check.setup_error()) {
    error = "[channel " + c.name + "]: " + e;
    return nullptr;
  }
  return std::make_unique<SamplesOf<Codec>>(k);
}

}  // namespace

std::unique_ptr<ChannelSamples> ChannelSamples::create(const ChannelConfig& c, std::string& error) {
  switch (c.sensor) {
    case Sensor::encoder:
      return make<hal::EncoderCodec<double>>(encoder_config<double>(c), c, error);
    case Sensor::ultrasonic:
      return make<hal::UltrasonicCodec<double>>(ultrasonic_config<double>(c), c, error);
    case Sensor::dbc: break;
  }
  const hal::DbcChannelConfig k = dbc_config(c);
  const hal::DbcChannel<double> check{k};  // the node's own setup checks
  if (const char* e = check.setup_error()) {
    error = "[channel " + c.name + "]: " + e;
    return nullptr;
  }
  return std::make_unique<DbcSamples>(k);
}

}  // namespace qsmf::node
