#pragma once
// Exact instruction counts per filter step under qemu -icount shift=0.
//
// qemu 7.2 does not model the DWT cycle counter (DWT_CTRL and CYCCNT read 0, writes are
// ignored), so SysTick it is. SysTick ticks once per 40 instructions on mps2 (25 MHz; 62.5 on
// the 16 MHz micro:bit), too coarse for one step. So each step is replayed `reps` times from the
// same saved filter state and the same sample (the same path through the code every time), and
// the per-iteration cost of an identical replay of an empty function with the step's signature,
// measured once over many iterations, is subtracted. One reading is uncertain by less than one
// tick, plus the replay's fixed entry/exit instructions (under 32): with reps = 256 (512 at 62.5
// instructions a tick) that is below 0.3 instruction per step, so rounding gives the exact
// integer count; a residual beyond that bound clears `residual_ok` (the run then fails its test).
// The count is the instructions of one call of the out-of-line step (its prologue, body,
// epilogue and return), less those of the empty function (its return).
#include <stdint.h>

#include "board_description.hpp"
#include "systick.hpp"

namespace qsmf::board {

template <class Filter, class Sample> struct StepCounter {
  using Fn = Sample (*)(Filter&, Sample);

  static constexpr uint32_t empty_reps = 8192;
  static constexpr int64_t max_fixed_overhead = 32;  // replay entry/exit instructions, bound

  // noipa: keep the replay loop one function whatever it calls, so step and empty replays run
  // the same loop instructions (no clone specialised on the function pointer).
  __attribute__((noipa)) static uint32_t replay(Fn fn, Filter* work, const Filter* saved, Sample u,
                                                uint32_t n, Sample* sink) {
    const uint32_t t0 = systick::now();
    for (uint32_t r = 0; r < n; ++r) {
      *work = *saved;
      *sink = fn(*work, u);
      asm volatile("" ::: "memory");  // the stores above happen, every iteration
    }
    return systick::elapsed(t0, systick::now());
  }

  // Instructions x2 per replay iteration of the empty function, rounded; `residual_ok` says the
  // measurement came out integral (a sanity check that -icount is on and deterministic).
  uint64_t ipt2;           // instructions per tick, x2
  uint32_t reps;           // replays per step
  uint64_t empty_x2k = 0;  // empty-iteration instructions x 2 x reps
  bool residual_ok = true;
  int64_t worst_residual = 0;  // largest |estimate - integer| seen, in x2 instructions x reps

  explicit StepCounter(const BoardDescription& b)
      : ipt2(twice_instructions_per_tick(b)), reps(ipt2 <= 80 ? 256u : 512u) {}

  // The largest residual (x2 instructions) that one tick plus the fixed overhead explains.
  int64_t residual_limit() const { return int64_t(ipt2) + 2 * max_fixed_overhead; }

  void calibrate(Fn empty, Filter* work, const Filter* saved, Sample u, Sample* sink) {
    const uint64_t t = replay(empty, work, saved, u, empty_reps, sink);
    const uint64_t x2 = t * ipt2;                               // 2 x instructions
    const uint64_t per = (x2 + empty_reps) / (2 * empty_reps);  // rounded instructions/iteration
    const int64_t resid = int64_t(x2) - int64_t(per * 2 * empty_reps);
    note(resid);
    empty_x2k = per * 2 * reps;
  }

  // Runs the step `reps` times from *saved; leaves *work one step ahead of *saved.
  uint32_t count(Fn step, Filter* work, const Filter* saved, Sample u, Sample* sink) {
    const uint64_t x2 = uint64_t(replay(step, work, saved, u, reps, sink)) * ipt2;
    const int64_t net = int64_t(x2) - int64_t(empty_x2k);  // 2 x reps x step instructions
    if (net <= 0) {
      residual_ok = false;
      return 0;
    }
    const uint64_t n = (uint64_t(net) + reps) / (2 * reps);
    const int64_t resid = net - int64_t(n * 2 * reps);
    note(resid);
    return uint32_t(n);
  }

  // A residual beyond one tick plus the fixed overhead means the instruction count was not an
  // integer: the replays were not deterministic, or -icount is not in effect.
  void note(int64_t resid) {
    const int64_t a = resid < 0 ? -resid : resid;
    if (a > worst_residual) worst_residual = a;
    if (a > residual_limit()) residual_ok = false;
  }
};

}  // namespace qsmf::board
