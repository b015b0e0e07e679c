// What a user's program does with the installed package: a qsmf::Filter<float> on a noisy step
// and a qsmf::hal::Channel on encoder frames. Freestanding: <stdint.h> only, no heap, no libm.
#include "consumer.hpp"

#include <qsmf/hal/channel.hpp>
#include <qsmf/hal/encode.hpp>
#include <qsmf/qsmf.hpp>
#include <qsmf/version.hpp>

namespace {

// The generated header reaches every way of consuming qsmf (package, firmware, FetchContent,
// pkg-config), and with a find_package the version that package file states.
static_assert(qsmf::version_string[0] >= '0' && qsmf::version_string[0] <= '9');
#ifdef QSMF_CONSUMER_EXPECT_MAJOR
static_assert(qsmf::version_major == QSMF_CONSUMER_EXPECT_MAJOR &&
                  qsmf::version_minor == QSMF_CONSUMER_EXPECT_MINOR &&
                  qsmf::version_patch == QSMF_CONSUMER_EXPECT_PATCH,
              "qsmf/version.hpp differs from the version find_package(qsmf) found");
#endif

using Enc = qsmf::hal::Channel<qsmf::hal::EncoderCodec<float>>;
constexpr Enc::Config enc_config() {
  Enc::Config c;
  c.codec.mode = qsmf::hal::EncoderMode::velocity;
  c.params = {200000.0, 4.0, 0.001};
  return c;
}
static_assert(Enc{enc_config()}.ok(), "the encoder channel's setup is refused");
constinit Enc encoder{enc_config()};
constinit qsmf::Filter<float> filter{qsmf::Params<float>{200.0f, 4.0f, 0.001f}};

uint32_t mix(uint32_t h, uint32_t v) {
  for (int i = 0; i < 4; ++i) h = (h ^ ((v >> (8 * i)) & 0xFFu)) * 0x01000193u;
  return h;
}

}  // namespace

ConsumerResult consumer_run() {
  ConsumerResult r;
  r.fnv = 0x811C9DC5u;
  // A unit step at k = 100 with an impulse every 37 samples (a linear congruential sign).
  uint32_t lcg = 12345u;
  float y = 0.0f;
  for (uint32_t k = 0; k < 3000u; ++k) {
    lcg = lcg * 1664525u + 1013904223u;
    float u = k >= 100u ? 1.0f : 0.0f;
    if (k % 37u == 0u && k < 2000u) u += (lcg >> 31) != 0u ? 0.5f : -0.5f;
    y = filter.step(u);
    r.fnv = mix(r.fnv, __builtin_bit_cast(uint32_t, y));
  }
  r.step_settled = y == 1.0f && filter.derivative() == 0.0f;

  // An encoder turning at 300 counts per ms, through decode, codec, filter and encode.
  qsmf::hal::CanFrame out{};
  uint32_t count = 0xFFFFF000u;  // wraps on the way
  for (uint32_t k = 0; k < 500u; ++k) {
    count += 300u + (k % 7u);
    qsmf::hal::EncoderMsg m;
    m.count = count;
    m.timestamp_us = uint16_t(k * 1000u);
    m.alive = uint8_t(k);
    const qsmf::hal::CanFrame in = qsmf::hal::encode(qsmf::hal::default_encoder_id, m);
    if (encoder.on_frame(in, out).published) {
      ++r.frames;
      for (uint8_t i = 0; i < out.len; ++i) r.fnv = mix(r.fnv, out.data[i]);
    }
  }
  return r;
}
