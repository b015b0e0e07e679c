#pragma once
// SyntheticSensor: an integer-only test signal for the one-channel firmware, so that it needs no
// sample table (its size is the filter's and the board's) and the host reproduces it exactly.
// A triangle wave of +-1 unit and period 1024 samples, +-1/64 unit of xorshift noise and, every
// 97th sample, an outlier of +3 units: raw Q16.16 values. No signed division (the M0 would link
// a helper for it that the filter does not need).
#include <stdint.h>

namespace qsmf::board {

class SyntheticSensor {
 public:
  int32_t read_q16() {
    const uint32_t k = k_++;
    const int32_t phase = int32_t(k & 1023u);
    const int32_t tri = (phase < 512 ? phase : 1024 - phase) * 256 - 65536;
    x_ ^= x_ << 13;
    x_ ^= x_ >> 17;
    x_ ^= x_ << 5;
    const int32_t noise = int32_t(x_ & 0x7FFu) - 0x400;  // +-1/64 unit
    return tri + noise + (k % 97u == 50u ? 3 * 65536 : 0);
  }
  // The same value as float: exact (|raw| < 2^24), then an exact power-of-two scaling.
  float read_float() { return float(read_q16()) * (1.0f / 65536.0f); }

 private:
  uint32_t k_ = 0;
  uint32_t x_ = 2463534242u;
};

}  // namespace qsmf::board
