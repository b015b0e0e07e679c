#pragma once
// RollingCounter: a sender's rolling (alive) counter of 1 to 32 bits, modulus 2^bits, checked as
// qsmf's own alive counters are (AliveTracker in decode.hpp, which is fixed at 16 or 256):
// step = (new - last) mod 2^bits; a step of 0 is a repeated frame (rejected), a step of k >= 1
// means k - 1 frames were lost. Gaps of 2^bits frames or more alias; a 1-bit counter can only
// tell a repeat from a new frame.
#include <stdint.h>

namespace qsmf::hal {

class RollingCounter {
 public:
  constexpr RollingCounter() = default;
  constexpr explicit RollingCounter(unsigned bits)
      : mask_(bits >= 32 ? 0xFFFFFFFFu : (1u << bits) - 1u) {}

  // false for a repeat (nothing changes); otherwise lost is the gap (0 for the first frame).
  constexpr bool accept(uint32_t counter, uint32_t& lost) {
    const uint32_t c = counter & mask_;
    lost = 0;
    if (have_) {
      const uint32_t step = (c - last_) & mask_;
      if (step == 0) return false;
      lost = step - 1u;
    }
    last_ = c;
    have_ = true;
    return true;
  }
  constexpr void reset() { have_ = false; }
  constexpr bool primed() const { return have_; }
  constexpr uint32_t last() const { return last_; }
  constexpr uint32_t modulus_mask() const { return mask_; }

 private:
  uint32_t mask_ = 0xFFu;
  uint32_t last_ = 0;
  bool have_ = false;
};

}  // namespace qsmf::hal
