// The scenario firmware: a real sample loop (read the sensor, filter, emit the result) over the
// scenarios generated at build time, then exact per-step instruction counts, then a report.
//
// Output over semihosting:
//   stdout           the report, one "QSMF-..." line per fact (tests/boards parses it)
//   qsmf-out.bin     per step: value and derivative as raw 32-bit words (float bits or Q raw)
//   qsmf-counts.bin  per step: instructions of that step (uint16), from step_counter.hpp
//   qsmf-auto.bin    per step of the auto-tuned channel, K = 4 then K = 8 on the ladder over
//                    every scenario (float: then the objective derivative, then the default
//                    search, hill): value and derivative as raw 32-bit words
//   qsmf-gated.bin   (float) per step of the gated stage over every scenario: value and
//                    derivative as float bits
// The policy (float or q16_16) is chosen by QSMF_FW_FIXED, set per MCU by boards/firmware.cmake.
#include <stddef.h>
#include <stdint.h>

#include <array>
#include <utility>

#include "auto_channel.hpp"
#include "board.hpp"
#include "fnv.hpp"
#include "gated_channel.hpp"
#include "qsmf/qsmf.hpp"
#include "scenarios.hpp"
#include "semihosting.hpp"
#include "stack_paint.hpp"
#include "step_counter.hpp"
#include "systick.hpp"
#include "text.hpp"

namespace {

using qsmf::board::Fnv;
using qsmf::board::Line;
namespace sh = qsmf::board::semihosting;
namespace st = qsmf::board::systick;
constexpr auto& board = qsmf::board::this_board;

#if QSMF_FW_FIXED
struct Policy {
  static constexpr const char* name = "q16_16";
  using Sample = qsmf::q16_16;
  using Filter = qsmf::Filter<qsmf::q16_16>;
  using Raw = int32_t;
  using Setup = qsmf::FixedCoeffs<qsmf::q16_16>;
  using State = qsmf::FixedState;
  static constexpr auto& scenarios = qsmf_scenarios::q16_scenarios;
  // Coefficients are built at compile time from Params<double>: no double arithmetic at run time.
  static constexpr Setup setup(const qsmf_scenarios::Scenario<Raw>& s) {
    return Setup{qsmf::Params<double>{s.F, s.alpha, s.T}};
  }
  static constexpr bool ok(const Setup& k) { return k.status() == qsmf::Status::ok; }
  static Sample sample(Raw r) { return Sample::from_raw(r); }
  static Filter make(const Setup& k, Raw x0) {
    Filter f{k};
    f.reset(Sample::from_raw(x0));
    return f;
  }
  static uint32_t bits(Sample s) { return uint32_t(s.raw); }
  static uint32_t counter(const Filter& f) { return f.saturated(); }
  static constexpr const char* counter_name = "saturated";
};
#else
struct Policy {
  static constexpr const char* name = "float";
  using Sample = float;
  using Filter = qsmf::Filter<float>;
  using Raw = float;
  using Setup = qsmf::Params<float>;
  using State = qsmf::State<float>;
  static constexpr auto& scenarios = qsmf_scenarios::f32_scenarios;
  static constexpr Setup setup(const qsmf_scenarios::Scenario<Raw>& s) {
    return Setup{float(s.F), float(s.alpha), float(s.T)};
  }
  static constexpr bool ok(const Setup& p) { return qsmf::check(p) == qsmf::Status::ok; }
  static Sample sample(Raw r) { return r; }
  static Filter make(const Setup& p, Raw x0) {
    Filter f{p};
    f.reset(x0);
    return f;
  }
  static uint32_t bits(Sample s) { return __builtin_bit_cast(uint32_t, s); }
  static uint32_t counter(const Filter& f) { return f.rejected(); }
  static constexpr const char* counter_name = "rejected";
};
#endif

using Sample = Policy::Sample;
using Filter = Policy::Filter;
constexpr size_t n_scenarios = sizeof(Policy::scenarios) / sizeof(Policy::scenarios[0]);

// One T per scenario, made by make(i) at compile time: no setup arithmetic (square roots,
// divisions, the double arithmetic parameters are designed in, which no M4F image may hold, its
// FPU being single precision) at run time. all_valid: every one's status() is ok.
template <class T, class Make, size_t... I>
constexpr std::array<T, sizeof...(I)> per_scenario(Make make, std::index_sequence<I...>) {
  return {make(I)...};
}
template <class T, class Make> constexpr std::array<T, n_scenarios> per_scenario(Make make) {
  return per_scenario<T>(make, std::make_index_sequence<n_scenarios>{});
}
template <class T, size_t N> constexpr bool all_valid(const std::array<T, N>& filters) {
  for (const T& f : filters)
    if (f.status() != qsmf::Status::ok) return false;
  return true;
}

constexpr auto setups =
    per_scenario<Policy::Setup>([](size_t i) { return Policy::setup(Policy::scenarios[i]); });
template <size_t... I> constexpr bool all_ok(std::index_sequence<I...>) {
  return (Policy::ok(setups[I]) && ...);
}
static_assert(
    all_ok(std::make_index_sequence<n_scenarios>{}),
    "a scenario's parameters are refused by this policy's check() (see gen_scenarios.py)");
static_assert(sizeof(Policy::State) <= 16, "per-channel state must stay within 16 bytes");

// The emulated sensor: a volatile read per sample, as from a peripheral's data register.
class ReplaySensor {
 public:
  explicit ReplaySensor(const Policy::Raw* p) : p_(p) {}
  Policy::Raw read() { return static_cast<const volatile Policy::Raw*>(p_)[k_++]; }

 private:
  const Policy::Raw* p_;
  uint32_t k_ = 0;
};

// Buffers records and writes them to a semihosting file (handle < 0: discard, for the empty loop).
class Sink {
 public:
  explicit Sink(int handle) : h_(handle) {}
  void put(uint32_t a, uint32_t b) {
    buf_[n_++] = a;
    buf_[n_++] = b;
    fnv.add(a);
    fnv.add(b);
    if (n_ == 128) flush();
  }
  void flush() {
    if (h_ >= 0 && n_ != 0 && !sh::write(h_, buf_, n_ * 4)) ok = false;
    n_ = 0;
  }
  Fnv fnv;
  bool ok = true;

 private:
  int h_;
  uint32_t buf_[128];
  uint32_t n_ = 0;
};

Filter make_filter(size_t i) { return Policy::make(setups[i], Policy::scenarios[i].x0); }

__attribute__((noipa)) Sample step_fn(Filter& f, Sample u) { return f.step(u); }
__attribute__((noipa)) Sample empty_fn(Filter&, Sample u) { return u; }

[[noreturn]] void fail(const char* what) {
  Line{}.str("QSMF-FW-FAIL ").str(what).emit();
  sh::exit(2);
}

#if !QSMF_FW_FIXED
// The velocity stage (qsmf/velocity_stage.hpp) on the same scenarios: its step against qsmf's
// alone, sample by sample (the stage's qsmf sees the same samples from the same state). The
// Kalman filter's step has no data-dependent branch, so the ratio does not change the count.
using Stage = qsmf::VelocityStage<float>;
constexpr float stage_ratio = 1e4f;
__attribute__((noipa)) Sample stage_step_fn(Stage& s, Sample u) { return s.step(u); }
__attribute__((noipa)) Sample stage_empty_fn(Stage&, Sample u) { return u; }
// (The Kalman filter's gains are designed in double: per_scenario builds them at compile time.)
constexpr auto stages = per_scenario<Stage>([](size_t i) {
  return Stage{{setups[i], stage_ratio}};
});
static_assert(all_valid(stages), "the velocity stage does not validate for a scenario");
Stage make_stage(size_t i) {
  Stage s = stages[i];
  s.reset(Policy::scenarios[i].x0);
  return s;
}
#endif

#if !QSMF_FW_FIXED
// The gated stage (qsmf/gated_stage.hpp; parameters in gated_channel.hpp), counted as the
// velocity stage is, and its outputs written for the host to recompute (qsmf-gated.bin).
using Gated = qsmf::GatedStage<float>;
__attribute__((noipa)) Sample gated_step_fn(Gated& g, Sample u) { return g.step(u); }
__attribute__((noipa)) Sample gated_empty_fn(Gated&, Sample u) { return u; }
constexpr auto gateds = per_scenario<Gated>([](size_t i) {
  return Gated{qsmf::board::gated_channel_params(setups[i], Policy::scenarios[i].gate)};
});
static_assert(all_valid(gateds), "the gated stage does not validate for a scenario");
Gated make_gated(size_t i) {
  Gated g = gateds[i];
  g.reset(Policy::scenarios[i].x0);
  return g;
}

// The physical limit of a step whose loop-carried chain holds a square root of its last output
// (tools/qsmf-bench/bench_bank.cpp's LatencyFloor: sub, abs, add, sqrt, mul, sub, add), counted
// as a step is, so that the stages' counts can be put as multiples of it.
struct Floor {
  float x1 = 0.0f, c = 0.0f, h = 0.0f, s = 0.0f;
  float step(float u) {
    const float a = qsmf::detail::abs(x1 - u);
    x1 = x1 + (c - s * qsmf::detail::sqrt(a + h));
    return x1;
  }
};
__attribute__((noipa)) Sample floor_step_fn(Floor& f, Sample u) { return f.step(u); }
__attribute__((noipa)) Sample floor_empty_fn(Floor&, Sample u) { return u; }
#endif

struct Totals {
  uint32_t min = 0xFFFFFFFFu, max = 0;
  uint64_t sum = 0, n = 0;
  void add(uint32_t c) {
    min = c < min ? c : min;
    max = c > max ? c : max;
    sum += c;
    ++n;
  }
  uint64_t mean100() const { return n == 0 ? 0 : (sum * 100u + n / 2) / n; }
};

// The firmware loop as a product would run it, timed as a whole against the same loop without
// the filter; returns the output checksum.
uint32_t run_loop(size_t i, int out_handle) {
  const auto& sc = Policy::scenarios[i];
  Filter f = make_filter(i);
  Fnv in;
  for (uint32_t k = 0; k < sc.n; ++k) in.add(Policy::bits(Policy::sample(sc.samples[k])));

  Sink out{out_handle};
  ReplaySensor sensor{sc.samples};
  const uint32_t t0 = st::now();
  for (uint32_t k = 0; k < sc.n; ++k) {
    const Sample u = Policy::sample(sensor.read());
    const Sample y = f.step(u);
    out.put(Policy::bits(y), Policy::bits(f.derivative()));
  }
  const uint32_t t_loop = st::elapsed(t0, st::now());
  out.flush();

  Sink discard{-1};
  ReplaySensor sensor2{sc.samples};
  const uint32_t t1 = st::now();
  for (uint32_t k = 0; k < sc.n; ++k) {
    const Sample u = Policy::sample(sensor2.read());
    discard.put(Policy::bits(u), Policy::bits(u));
  }
  const uint32_t t_empty = st::elapsed(t1, st::now());
  if (!out.ok) fail("semihosting write to qsmf-out.bin failed");

  const uint64_t ipt2 = qsmf::board::twice_instructions_per_tick(board);
  const uint64_t net = t_loop > t_empty ? uint64_t(t_loop - t_empty) : 0;
  Line{}
      .str("QSMF-SCENARIO")
      .ks("name", sc.name)
      .kv("n", sc.n)
      .kx("input_fnv", in.h)
      .kx("output_fnv", out.fnv.h)
      .ks("counter", Policy::counter_name)
      .kv("count", Policy::counter(f))
      .kx("last_value", Policy::bits(f.value()))
      .kx("last_derivative", Policy::bits(f.derivative()))
      .emit();
  Line{}
      .str("QSMF-LOOP")
      .ks("name", sc.name)
      .kv("loop_ticks", t_loop)
      .kv("empty_ticks", t_empty)
      .centi("instructions_per_sample", (net * ipt2 * 50u + sc.n / 2) / sc.n)
      .emit();
  return out.fnv.h;
}

// Exact per-step counts (step_counter.hpp); also re-derives the outputs and checks that they are
// the ones the real loop produced.
void run_counts(size_t i, int counts_handle, uint32_t loop_fnv,
                qsmf::board::StepCounter<Filter, Sample>& counter, Totals& all) {
  const auto& sc = Policy::scenarios[i];
  Filter work = make_filter(i);
  Filter saved = work;
  Sample sink{};
  Totals t;
  uint32_t argmax = 0;
  Fnv replayed;
  uint16_t buf[256];
  uint32_t nb = 0;
  for (uint32_t k = 0; k < sc.n; ++k) {
    saved = work;
    const uint32_t c = counter.count(step_fn, &work, &saved, Policy::sample(sc.samples[k]), &sink);
    if (c > t.max) argmax = k;
    t.add(c);
    all.add(c);
    replayed.add(Policy::bits(work.value()));
    replayed.add(Policy::bits(work.derivative()));
    buf[nb++] = uint16_t(c > 0xFFFFu ? 0xFFFFu : c);
    if (nb == 256 || k + 1 == sc.n) {
      if (!sh::write(counts_handle, buf, nb * 2))
        fail("semihosting write to qsmf-counts.bin failed");
      nb = 0;
    }
  }
  Line{}
      .str("QSMF-STEPS")
      .ks("name", sc.name)
      .kv("min", t.min)
      .centi("mean", t.mean100())
      .kv("max", t.max)
      .kv("argmax", argmax)
      .kv("replay_matches_loop", replayed.h == loop_fnv)
      .emit();
}

#if !QSMF_FW_FIXED
struct StageTotals {
  Totals stage;
  int32_t added_min = 0x7FFFFFFF, added_max = -0x7FFFFFFF;
  int64_t added_sum = 0;
  uint64_t n = 0;          // steps compared
  uint32_t diverged = 0;   // steps after a sample the stage refuses and qsmf takes (not compared)
  bool same_value = true;  // the stage's value is qsmf's, bit for bit, where compared
};

// The stage's exact per-step counts, and what it adds to qsmf's count of the same step. Once a
// scenario has had a sample the stage refuses and qsmf takes (beyond the stage's max/2^32, the
// extreme scenario), the two states differ and so may their paths: those steps are counted for
// the stage but not compared.
void run_stage_counts(size_t i, qsmf::board::StepCounter<Filter, Sample>& counter,
                      qsmf::board::StepCounter<Stage, Sample>& stage_counter, StageTotals& all) {
  const auto& sc = Policy::scenarios[i];
  Filter work = make_filter(i);
  Filter saved = work;
  Stage swork = make_stage(i);
  Stage ssaved = swork;
  Sample sink{};
  bool diverged = false;
  for (uint32_t k = 0; k < sc.n; ++k) {
    const Sample u = Policy::sample(sc.samples[k]);
    saved = work;
    ssaved = swork;
    const uint32_t c = counter.count(step_fn, &work, &saved, u, &sink);
    const uint32_t cs = stage_counter.count(stage_step_fn, &swork, &ssaved, u, &sink);
    all.stage.add(cs);
    const float a = u < 0 ? -u : u;
    if (!(a <= Stage::max_sample) && a <= qsmf::max_sample<float>) diverged = true;
    if (diverged) {
      ++all.diverged;
      continue;
    }
    const int32_t d = int32_t(cs) - int32_t(c);
    all.added_min = d < all.added_min ? d : all.added_min;
    all.added_max = d > all.added_max ? d : all.added_max;
    all.added_sum += d;
    ++all.n;
    if (Policy::bits(swork.value()) != Policy::bits(work.value())) all.same_value = false;
  }
}
#endif

#if !QSMF_FW_FIXED
// What the gated stage adds to qsmf's count of the same step, by the branch the step took: the
// sample within the gate (the Kalman update) or outside it (the coast); a sample the stage
// refuses takes neither.
struct Added {
  int32_t min = 0x7FFFFFFF, max = -0x7FFFFFFF;
  int64_t sum = 0;
  uint32_t n = 0;
  void add(int32_t d) {
    min = d < min ? d : min;
    max = d > max ? d : max;
    sum += d;
    ++n;
  }
  uint64_t mean100() const {  // 0 if negative: reported apart (added_negative)
    const int64_t m = n == 0 ? 0 : (sum * 100 + int64_t(n / 2)) / int64_t(n);
    return uint64_t(m < 0 ? 0 : m);
  }
};
struct GatedTotals {
  Totals gated;                      // the stage's own counts, every step
  Added all, in_gate, coasted;       // over qsmf's, where compared
  uint32_t n_in = 0, n_coasted = 0;  // every step, by branch
  uint32_t n_refused = 0;            // steps the stage refused (neither branch)
  uint32_t diverged = 0;             // steps not compared (as run_stage_counts says)
  bool same_value = true;            // the stage's value is qsmf's, bit for bit, where compared
};

// A real loop (its outputs' checksum), then every step counted beside qsmf's from the same
// states, its outputs written to qsmf-gated.bin for the host to recompute.
void run_gated(size_t i, int out_handle, qsmf::board::StepCounter<Filter, Sample>& counter,
               qsmf::board::StepCounter<Gated, Sample>& gated_counter, GatedTotals& all) {
  const auto& sc = Policy::scenarios[i];
  Fnv loop_fnv;
  {
    Gated g = make_gated(i);
    for (uint32_t k = 0; k < sc.n; ++k) {
      loop_fnv.add(Policy::bits(g.step(Policy::sample(sc.samples[k]))));
      loop_fnv.add(Policy::bits(g.derivative()));
    }
  }
  Filter work = make_filter(i);
  Filter saved = work;
  Gated gwork = make_gated(i);
  Gated gsaved = gwork;
  Sample sink{};
  Sink out{out_handle};
  bool diverged = false;
  uint32_t in = 0, coasted = 0, refused = 0;
  Totals t;
  for (uint32_t k = 0; k < sc.n; ++k) {
    const Sample u = Policy::sample(sc.samples[k]);
    saved = work;
    gsaved = gwork;
    const uint32_t c = counter.count(step_fn, &work, &saved, u, &sink);
    const uint32_t cg = gated_counter.count(gated_step_fn, &gwork, &gsaved, u, &sink);
    all.gated.add(cg);
    t.add(cg);
    out.put(Policy::bits(gwork.value()), Policy::bits(gwork.derivative()));
    const bool was_refused = gwork.rejected() != gsaved.rejected();
    const bool was_coasted = gwork.coasted() != gsaved.coasted();
    refused += was_refused;
    coasted += was_coasted;
    in += !was_refused && !was_coasted;
    const float a = u < 0 ? -u : u;
    if (!(a <= Gated::max_sample) && a <= qsmf::max_sample<float>) diverged = true;
    if (diverged) {
      ++all.diverged;
      continue;
    }
    const int32_t d = int32_t(cg) - int32_t(c);
    all.all.add(d);
    if (was_coasted) all.coasted.add(d);
    if (!was_refused && !was_coasted) all.in_gate.add(d);
    if (Policy::bits(gwork.value()) != Policy::bits(work.value())) all.same_value = false;
  }
  out.flush();
  if (!out.ok) fail("semihosting write to qsmf-gated.bin failed");
  all.n_in += in;
  all.n_coasted += coasted;
  all.n_refused += refused;
  // in, coasted, refused: the steps by branch (coasted and refused are the stage's counters).
  Line{}
      .str("QSMF-GATED")
      .ks("name", sc.name)
      .kv("min", t.min)
      .centi("mean", t.mean100())
      .kv("max", t.max)
      .kv("in", in)
      .kv("coasted", coasted)
      .kv("refused", refused)
      .kv("saturated", gwork.saturated())
      .kx("output_fnv", out.fnv.h)
      .kv("replay_matches_loop", out.fnv.h == loop_fnv.h)
      .emit();
}

void report_gated(const GatedTotals& t, const qsmf::board::StepCounter<Gated, Sample>& counter) {
  Line{}
      .str("QSMF-GATED-STEPS")
      .kv("min", t.gated.min)
      .centi("mean", t.gated.mean100())
      .kv("max", t.gated.max)
      .kv("added_min", uint32_t(t.all.min < 0 ? 0 : t.all.min))
      .kv("added_negative", t.all.min < 0)
      .centi("added_mean", t.all.mean100())
      .kv("added_max", uint32_t(t.all.max < 0 ? 0 : t.all.max))
      .kv("same_value", t.same_value)
      .kv("compared", t.all.n)
      .kv("not_compared", t.diverged)
      .kv("exact", counter.residual_ok)
      .kv("sizeof_gated", uint32_t(sizeof(Gated)))
      .emit();
  Line{}  // by branch: every step, then over qsmf's where compared
      .str("QSMF-GATED-BRANCHES")
      .kv("in", t.n_in)
      .kv("coast", t.n_coasted)
      .kv("refused", t.n_refused)
      .kv("in_n", t.in_gate.n)
      .centi("in_mean", t.in_gate.mean100())
      .kv("in_max", uint32_t(t.in_gate.max < 0 ? 0 : t.in_gate.max))
      .kv("coast_n", t.coasted.n)
      .centi("coast_mean", t.coasted.mean100())
      .kv("coast_max", uint32_t(t.coasted.max < 0 ? 0 : t.coasted.max))
      .kv("in_min", uint32_t(t.in_gate.min < 0 ? 0 : t.in_gate.min))
      .kv("coast_min", uint32_t(t.coasted.min < 0 ? 0 : t.coasted.min))
      .emit();
}

// The clamp (gated_channel.hpp's case, from scenario 0's stage): the second step counted, its
// outputs and counters reported for the host to recompute.
void run_gated_clamp(qsmf::board::StepCounter<Gated, Sample>& counter) {
  Gated work = gateds[0];
  work.reset(0.0f, qsmf::board::gated_clamp_x2(setups[0].T));
  Sample sink{};
  sink = work.step(qsmf::board::gated_clamp_u);
  const Gated saved = work;
  const uint32_t c = counter.count(gated_step_fn, &work, &saved, qsmf::board::gated_clamp_u, &sink);
  Line{}
      .str("QSMF-GATED-CLAMP")
      .kv("count", c)
      .kv("coasted", work.coasted())
      .kv("saturated", work.saturated())
      .kx("value", Policy::bits(work.value()))
      .kx("derivative", Policy::bits(work.derivative()))
      .kx("kalman_value", Policy::bits(work.kalman_value()))
      .kv("exact", counter.residual_ok)
      .emit();
}

// The floor's count over every scenario's samples (it has no branch: one count, checked).
void run_floor(const qsmf::board::BoardDescription& b) {
  qsmf::board::StepCounter<Floor, Sample> counter{b};
  // Scenario 0's (F, T): c = F T^2, h = c / 2, s = sqrt(2 c), as the host bench sets them.
  Floor work{0.0f, 8e-4f, 4e-4f, 0.04f};
  Floor saved = work;
  Sample sink{};
  counter.calibrate(floor_empty_fn, &work, &saved, Policy::sample(Policy::scenarios[0].samples[0]),
                    &sink);
  Totals t;
  for (size_t i = 0; i < n_scenarios; ++i) {
    const auto& sc = Policy::scenarios[i];
    for (uint32_t k = 0; k < sc.n; ++k) {
      saved = work;
      t.add(counter.count(floor_step_fn, &work, &saved, Policy::sample(sc.samples[k]), &sink));
    }
  }
  Line{}
      .str("QSMF-FLOOR-STEPS")
      .kv("min", t.min)
      .centi("mean", t.mean100())
      .kv("max", t.max)
      .kv("exact", counter.residual_ok)
      .emit();
}
#endif

// The auto-tuned channel for K = 4 and K = 8 on the same scenarios: qsmf/auto_filter.hpp on the
// float image, qsmf/fixed_auto_filter.hpp (q16_16) on the fixed ones, parameters in
// auto_channel.hpp. A real loop, then every step counted exactly (the counting replays each step
// from a saved copy, as run_counts does), its outputs written for the host to recompute.
#if QSMF_FW_FIXED
template <size_t K> using Auto = qsmf::FixedAutoFilter<qsmf::q16_16, K>;
template <size_t K> constexpr Auto<K> make_auto_at(size_t i) {
  const auto& s = Policy::scenarios[i];
  return Auto<K>{qsmf::board::fixed_auto_channel_params<K>({s.F, s.alpha, s.T})};
}
template <size_t K> uint32_t live_tuning(const Auto<K>& a) { return uint32_t(a.live_c()); }
constexpr const char* live_tuning_name = "c";
#else
template <size_t K> using Auto = qsmf::AutoFilter<float, K>;
template <size_t K> constexpr Auto<K> make_auto_at(size_t i) {
  return Auto<K>{qsmf::board::auto_channel_params<K>(setups[i])};
}
template <size_t K> uint32_t live_tuning(const Auto<K>& a) { return Policy::bits(a.params().F); }
constexpr const char* live_tuning_name = "F";
#endif
template <size_t K> constexpr auto autos = per_scenario<Auto<K>>(make_auto_at<K>);
static_assert(all_valid(autos<4>) && all_valid(autos<8>),
              "the auto-tuned channel's parameters are refused for a scenario");
// 1 KiB for the float filter; the fixed-point one has 1128 B since its impulse anchor.
static_assert(sizeof(Auto<8>) <= 1152, "the auto-tuned channel's state must fit 1.125 KiB");
#if !QSMF_FW_FIXED
// The objective derivative (K = 8), for its instruction counts: the same channels scoring x2.
constexpr Auto<8> make_auto_derivative_at(size_t i) {
  qsmf::AutoParams<float> p = qsmf::board::auto_channel_params<8>(setups[i]);
  p.objective = qsmf::AutoObjective::derivative;
  return Auto<8>{p};
}
constexpr auto autos_derivative = per_scenario<Auto<8>>(make_auto_derivative_at);
static_assert(all_valid(autos_derivative),
              "the objective derivative's parameters are refused for a scenario");
// The search AutoParams default to (the hill search, for the objective value), "hill".
constexpr Auto<8> make_auto_default_at(size_t i) {
  return Auto<8>{qsmf::board::auto_channel_default_params(setups[i])};
}
constexpr auto autos_default = per_scenario<Auto<8>>(make_auto_default_at);
static_assert(all_valid(autos_default), "the default search's parameters are refused");
#endif
// The working copies in static storage, not on the stack: the copies a count needs of a filter
// of up to 1 KiB would overflow the M0's 4 KiB stack.
template <size_t K> Auto<K> auto_work = autos<K>[0];
template <size_t K> Auto<K> auto_saved = autos<K>[0];
template <size_t K> using Autos = std::array<Auto<K>, n_scenarios>;
template <size_t K> void load_auto(Auto<K>& a, size_t i, const Autos<K>& from = autos<K>) {
  a = from[i];
  a.reset(Policy::sample(Policy::scenarios[i].x0));
}
template <size_t K> __attribute__((noipa)) Sample auto_step_fn(Auto<K>& a, Sample u) {
  return a.step(u);
}
template <size_t K> __attribute__((noipa)) Sample auto_empty_fn(Auto<K>&, Sample u) { return u; }

// `from`: the filters to run (by default the value objective's, autos<K>); `name` the report's
// name for them. Their outputs go to qsmf-auto.bin in the order run, for the host to recompute.
template <size_t K>
void run_auto(int out_handle, const Autos<K>& from = autos<K>, const char* name = nullptr) {
  if (name == nullptr) name = K == 4 ? "k4" : "k8";
  qsmf::board::StepCounter<Auto<K>, Sample> counter{board};
  Auto<K>& work = auto_work<K>;
  Auto<K>& saved = auto_saved<K>;
  {
    load_auto<K>(work, 0, from);
    saved = work;
    Sample sink{};
    counter.calibrate(auto_empty_fn<K>, &work, &saved,
                      Policy::sample(Policy::scenarios[0].samples[0]), &sink);
  }
  Totals all;
  uint32_t switches = 0;
  for (size_t i = 0; i < n_scenarios; ++i) {
    const auto& sc = Policy::scenarios[i];
    load_auto<K>(work, i, from);
    Fnv loop_fnv;
    for (uint32_t k = 0; k < sc.n; ++k) {
      loop_fnv.add(Policy::bits(work.step(Policy::sample(sc.samples[k]))));
      loop_fnv.add(Policy::bits(work.derivative()));
    }
    load_auto<K>(work, i, from);
    Sample sink{};
    Sink out{out_handle};
    Totals t;
    for (uint32_t k = 0; k < sc.n; ++k) {
      saved = work;
      const uint32_t c =
          counter.count(auto_step_fn<K>, &work, &saved, Policy::sample(sc.samples[k]), &sink);
      t.add(c);
      all.add(c);
      out.put(Policy::bits(work.value()), Policy::bits(work.derivative()));
    }
    out.flush();
    if (!out.ok) fail("semihosting write to qsmf-auto.bin failed");
    switches += work.switches();
    Line{}
        .str("QSMF-AUTO")
        .ks("name", sc.name)
        .str("-")
        .str(name)
        .kv("min", t.min)
        .centi("mean", t.mean100())
        .kv("max", t.max)
        .kv("switches", work.switches())
        .kv("rejected", work.rejected())
        .kx(live_tuning_name, live_tuning<K>(work))
        .kx("output_fnv", out.fnv.h)
        .kv("replay_matches_loop", out.fnv.h == loop_fnv.h)
        .emit();
  }
  Line{}
      .str("QSMF-AUTO-STEPS")
      .ks("name", name)
      .kv("min", all.min)
      .centi("mean", all.mean100())
      .kv("max", all.max)
      .kv("switches", switches)
      .kv("exact", counter.residual_ok)
      .kv("sizeof_auto", uint32_t(sizeof(Auto<K>)))
      .emit();
}

}  // namespace

int main() {
  st::start();
  Line{}
      .str("QSMF-FW")
      .ks("board", board.name)
      .ks("core", board.core)
      .ks("policy", Policy::name)
      .kv("sizeof_state", uint32_t(sizeof(Policy::State)))
      .kv("sizeof_filter", uint32_t(sizeof(Filter)))
      .kv("scenarios", uint32_t(n_scenarios))
      .emit();
  const int out = sh::open_write("qsmf-out.bin");
  const int counts = sh::open_write("qsmf-counts.bin");
  if (out < 0 || counts < 0) fail("cannot open the output files over semihosting");

  qsmf::board::StepCounter<Filter, Sample> counter{board};
  {
    Filter work = make_filter(0);
    const Filter saved = work;
    Sample sink{};
    counter.calibrate(empty_fn, &work, &saved, Policy::sample(Policy::scenarios[0].samples[0]),
                      &sink);
  }
  Totals all;
  for (size_t i = 0; i < n_scenarios; ++i) {
    const uint32_t fnv = run_loop(i, out);
    run_counts(i, counts, fnv, counter, all);
  }
  sh::close(out);
  sh::close(counts);
  {
    const int auto_out = sh::open_write("qsmf-auto.bin");
    if (auto_out < 0) fail("cannot open qsmf-auto.bin over semihosting");
    run_auto<4>(auto_out);
    run_auto<8>(auto_out);
#if !QSMF_FW_FIXED
    run_auto<8>(auto_out, autos_derivative, "k8d");  // after the value's: the host reads them so
    run_auto<8>(auto_out, autos_default, "hill");
#endif
    sh::close(auto_out);
  }
#if !QSMF_FW_FIXED
  {
    qsmf::board::StepCounter<Stage, Sample> stage_counter{board};
    Stage work = make_stage(0);
    const Stage saved = work;
    Sample sink{};
    stage_counter.calibrate(stage_empty_fn, &work, &saved,
                            Policy::sample(Policy::scenarios[0].samples[0]), &sink);
    StageTotals st_all;
    for (size_t i = 0; i < n_scenarios; ++i) run_stage_counts(i, counter, stage_counter, st_all);
    const int64_t mean100 =
        st_all.n == 0 ? 0 : (st_all.added_sum * 100 + int64_t(st_all.n / 2)) / int64_t(st_all.n);
    Line{}
        .str("QSMF-STAGE-STEPS")
        .kv("min", st_all.stage.min)
        .centi("mean", st_all.stage.mean100())
        .kv("max", st_all.stage.max)
        .kv("added_min", uint32_t(st_all.added_min < 0 ? 0 : st_all.added_min))
        .kv("added_negative", st_all.added_min < 0)
        .centi("added_mean", uint64_t(mean100 < 0 ? 0 : mean100))
        .kv("added_max", uint32_t(st_all.added_max < 0 ? 0 : st_all.added_max))
        .kv("same_value", st_all.same_value)
        .kv("compared", uint32_t(st_all.n))
        .kv("not_compared", st_all.diverged)
        .kv("exact", stage_counter.residual_ok)
        .kv("sizeof_stage", uint32_t(sizeof(Stage)))
        .emit();
  }
#endif
#if !QSMF_FW_FIXED
  {
    const int gated_out = sh::open_write("qsmf-gated.bin");
    if (gated_out < 0) fail("cannot open qsmf-gated.bin over semihosting");
    qsmf::board::StepCounter<Gated, Sample> gated_counter{board};
    Gated work = make_gated(0);
    const Gated saved = work;
    Sample sink{};
    gated_counter.calibrate(gated_empty_fn, &work, &saved,
                            Policy::sample(Policy::scenarios[0].samples[0]), &sink);
    GatedTotals g_all;
    for (size_t i = 0; i < n_scenarios; ++i) run_gated(i, gated_out, counter, gated_counter, g_all);
    sh::close(gated_out);
    report_gated(g_all, gated_counter);
    run_gated_clamp(gated_counter);
    run_floor(board);
  }
#endif
  Line{}
      .str("QSMF-STEPS-ALL")
      .kv("min", all.min)
      .centi("mean", all.mean100())
      .kv("max", all.max)
      .kv64("empty_call", counter.empty_x2k / (2 * counter.reps))
      .kv("exact", counter.residual_ok)
      .kv64("worst_residual", uint64_t(counter.worst_residual))
      .kv64("residual_limit", uint64_t(counter.residual_limit()))
      .kv("reps", counter.reps)
      .emit();
  Line{}
      .str("QSMF-STACK")
      .kv("used", qsmf::board::stack_used())
      .kv("size", qsmf::board::stack_size())
      .emit();
  Line{}.str("QSMF-FW-DONE").emit();
  return 0;
}
