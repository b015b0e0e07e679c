#pragma once
// RollingCounter<Bits>: a sender's rolling (alive) counter, modulus 2^Bits: qsmf's own frames'
// 8-bit (sensor) and 4-bit (output) alive counters with the width fixed at compile time, so the
// modulus folds into an AND; Bits = 0 for a width of 1 to 32 bits set at run time (a DBC counter
// signal). One rule at any width: step = (new - last) mod 2^bits; a step of 0 is a repeated
// frame (rejected), a step of k >= 1 means k - 1 frames were lost. Gaps of 2^bits frames or more
// alias (a sensor timestamp or the stale timeout catches those); a 1-bit counter can only tell a
// repeat from a new frame.
#include <stdint.h>

namespace qsmf::hal {

namespace detail {
constexpr uint32_t counter_mask(unsigned bits) {
  return bits >= 32 ? 0xFFFFFFFFu : (1u << bits) - 1u;
}
// The run-time width's mask; nothing at all for a fixed width (an empty base).
template <bool RunTime> struct CounterWidth { uint32_t mask = 0xFFu; };
template <> struct CounterWidth<false> {};
}  // namespace detail

template <unsigned Bits = 0> class RollingCounter : detail::CounterWidth<Bits == 0> {
  static_assert(Bits <= 32,
                "RollingCounter<Bits>: a counter of at most 32 bits (0: set at run time)");

 public:
  constexpr RollingCounter() = default;
  // The run-time width (RollingCounter<0> only): 1 to 32 bits.
  constexpr explicit RollingCounter(unsigned bits) { this->mask = detail::counter_mask(bits); }

  // false for a repeat (nothing changes); otherwise lost is the gap (0 for the first frame).
  constexpr bool accept(uint32_t counter, uint32_t& lost) {
    const uint32_t m = modulus_mask();
    const uint32_t c = counter & m;
    lost = 0;
    if (have_) {
      const uint32_t step = (c - last_) & m;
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
  constexpr uint32_t modulus_mask() const {
    if constexpr (Bits == 0)
      return this->mask;
    else
      return detail::counter_mask(Bits);
  }

 private:
  uint32_t last_ = 0;
  bool have_ = false;
};

}  // namespace qsmf::hal
