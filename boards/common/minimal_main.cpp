// The one-channel firmware: what a product's image with one qsmf filter costs in flash and RAM.
// The filter is a statically initialised object (constinit: its coefficients are computed at
// compile time, no double arithmetic on the target); the loop reads a sensor, filters and writes
// the result to an output register. Its report (a checksum the host recomputes) is one line.
#include <stdint.h>

#include "board.hpp"
#include "qsmf/qsmf.hpp"
#include "semihosting.hpp"
#include "stack_paint.hpp"
#include "synthetic_sensor.hpp"
#include "text.hpp"

namespace {

#if QSMF_FW_FIXED
constexpr qsmf::FixedCoeffs<qsmf::q16_16> coeffs{qsmf::Params<double>{200.0, 4.0, 0.001}};
static_assert(coeffs.status() == qsmf::Status::ok, "the tuning does not fit q16_16");
constinit qsmf::Filter<qsmf::q16_16> filter{coeffs};
inline qsmf::q16_16 read(qsmf::board::SyntheticSensor& s) {
  return qsmf::q16_16::from_raw(s.read_q16());
}
inline uint32_t bits(qsmf::q16_16 y) { return uint32_t(y.raw); }
#else
constinit qsmf::Filter<float> filter{qsmf::Params<float>{200.0f, 4.0f, 0.001f}};
static_assert(qsmf::Filter<float>::check({200.0f, 4.0f, 0.001f}) == qsmf::Status::ok);
inline float read(qsmf::board::SyntheticSensor& s) { return s.read_float(); }
inline uint32_t bits(float y) { return __builtin_bit_cast(uint32_t, y); }
#endif

volatile uint32_t output_register;  // stands in for a DAC / CAN mailbox

}  // namespace

int main() {
  qsmf::board::SyntheticSensor sensor;
  uint32_t fnv = 0x811C9DC5u;
  for (uint32_t k = 0; k < 5000u; ++k) {
    const uint32_t y = bits(filter.step(read(sensor)));
    output_register = y;
    for (int i = 0; i < 4; ++i) fnv = (fnv ^ ((y >> (8 * i)) & 0xFFu)) * 0x01000193u;
  }
  qsmf::board::Line{}
      .str("QSMF-MIN")
      .ks("board", qsmf::board::this_board.name)
      .kv("n", 5000u)
      .kx("output_fnv", fnv)
      .kv("stack_used", qsmf::board::stack_used())
      .emit();
  return 0;
}
