// channel_cost KIND N: runs N sensor frames through one Channel inside qsmf_run_frames(), the only
// function measure_channel_cost.py lets callgrind count, so the count is the per-frame path alone
// (decode + codec + filter + output encode), without making the frames.
// KIND: enc-angle-float enc-vel-float enc-vel-double enc-vel-q16 us-float us-double us-q16
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "qsmf/hal/channel.hpp"

using namespace qsmf::hal;

extern "C" __attribute__((noinline)) unsigned qsmf_run_frames(ChannelInterface& ch,
                                                              const CanFrame* in, size_t n,
                                                              CanFrame* out) {
  unsigned published = 0;
  for (size_t i = 0; i < n; ++i) published += ch.on_frame(in[i], out[i]).published;
  return published;
}

template <class Ch> int run(typename Ch::Config c, bool ultrasonic, size_t n) {
  Ch ch{c};
  if (!ch.ok()) {
    std::fprintf(stderr, "setup: %s\n", ch.setup_error());
    return 1;
  }
  std::vector<CanFrame> in(n), out(n);
  for (size_t k = 0; k < n; ++k) {
    const double s = std::sin(0.003 * double(k));
    if (ultrasonic) {
      const uint16_t t = k % 29 == 3 ? no_echo : uint16_t(3000 + 1000 * s);
      in[k] = encode(default_ultrasonic_id, UltrasonicMsg{t, uint16_t(k * 10000), uint8_t(k)});
    } else {
      const uint32_t count = uint32_t(int64_t(4096.0 * s) - 100);  // crosses the 32-bit wrap
      in[k] = encode(default_encoder_id, EncoderMsg{count, uint16_t(k * 1000), uint8_t(k)});
    }
  }
  const unsigned p = qsmf_run_frames(ch, in.data(), n, out.data());
  std::printf("%u published, last value %.6g\n", p, ch.value());
  return 0;
}

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: channel_cost KIND N\n");
    return 2;
  }
  const char* kind = argv[1];
  const size_t n = size_t(std::strtoul(argv[2], nullptr, 10));
  auto enc = [](EncoderMode m) {
    EncoderCodecConfig e;
    e.counts_per_rev = 16384;
    e.mode = m;
    e.T = 0.001;
    return e;
  };
  const qsmf::Params<double> pe{20000.0, 4.0, 0.001};
  const qsmf::Params<double> pu{500.0, 4.0, 0.01};
  if (!std::strcmp(kind, "enc-angle-float")) {
    Channel<EncoderCodec<float>>::Config c;
    c.codec = enc(EncoderMode::angle);
    c.params = pe;
    return run<Channel<EncoderCodec<float>>>(c, false, n);
  }
  if (!std::strcmp(kind, "enc-vel-float")) {
    Channel<EncoderCodec<float>>::Config c;
    c.codec = enc(EncoderMode::velocity);
    c.params = pe;
    return run<Channel<EncoderCodec<float>>>(c, false, n);
  }
  if (!std::strcmp(kind, "enc-vel-double")) {
    Channel<EncoderCodec<double>>::Config c;
    c.codec = enc(EncoderMode::velocity);
    c.params = pe;
    return run<Channel<EncoderCodec<double>>>(c, false, n);
  }
  if (!std::strcmp(kind, "enc-vel-q16")) {
    Channel<EncoderCodec<qsmf::q16_16>>::Config c;
    c.codec = enc(EncoderMode::velocity);
    c.params = pe;
    return run<Channel<EncoderCodec<qsmf::q16_16>>>(c, false, n);
  }
  if (!std::strcmp(kind, "us-float")) {
    Channel<UltrasonicCodec<float>>::Config c;
    c.params = pu;
    return run<Channel<UltrasonicCodec<float>>>(c, true, n);
  }
  if (!std::strcmp(kind, "us-double")) {
    Channel<UltrasonicCodec<double>>::Config c;
    c.params = pu;
    return run<Channel<UltrasonicCodec<double>>>(c, true, n);
  }
  if (!std::strcmp(kind, "us-q16")) {
    Channel<UltrasonicCodec<qsmf::q16_16>>::Config c;
    c.params = pu;
    return run<Channel<UltrasonicCodec<qsmf::q16_16>>>(c, true, n);
  }
  std::fprintf(stderr, "unknown KIND %s\n", kind);
  return 2;
}
