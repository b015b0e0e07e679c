// The firmware images against the host: bit-exact outputs on the same scenarios, the budgets on
// the deterministic instruction counts, state and image sizes, and what must not be linked.
// Inputs: the run directories the qemu fixtures fill (tests/boards/run_qemu.py), the images and
// the arm-none-eabi binutils; all paths come from tests/boards/CMakeLists.txt.
#include <gtest/gtest.h>
#include <stdint.h>

#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "auto_channel.hpp"
#include "firmware_report.hpp"
#include "gated_channel.hpp"
#include "qsmf/qsmf.hpp"
#include "scenarios.hpp"
#include "synthetic_sensor.hpp"

namespace {

using qsmf::test::Fnv;
using qsmf::test::Report;

// Budgets on the exact per-step counts (max over every step), about 1.1x the measured maxima so
// that a regression fails (issue 11: M4F float 43, M3 q16_16 153, M0 q16_16 447 instructions;
// they were 59, 200 and 794 before it).
constexpr uint32_t float_step_budget_m4f = 47;
constexpr uint32_t fixed_step_budget_m3 = 168;
// The velocity stage (qsmf then the Kalman filter on its x1) over qsmf's own float step, per
// sample (issue 23).
constexpr uint32_t stage_added_budget_m4f = 15;
constexpr uint32_t fixed_step_budget_m0 = 492;
// The gated stage (qsmf::GatedStage<float>, boards/common/gated_channel.hpp) over qsmf's own
// float step of the same sample, about 1.1x measured: it added 26 to 29 (mean 27.62; within the
// gate 28 to 29, mean 28.48; coasting 26 to 27, mean 26.04), the stage alone 71 at most.
constexpr uint32_t gated_added_max_budget_m4f = 32;
constexpr double gated_added_mean_budget_m4f = 30.5;
constexpr uint32_t gated_step_budget_m4f = 78;
// Its clamp (the Kalman filter's state kept within max_state), which no scenario reaches, from
// gated_channel.hpp's constructed state: 80 measured.
constexpr uint32_t gated_clamp_budget_m4f = 88;
// The auto-tuned channel (boards/common/auto_channel.hpp: qsmf::AutoFilter<float, K> on the
// M4F, qsmf::FixedAutoFilter<q16_16, K> on the M3 and M0), per sample, max and mean over every
// step of the three scenarios, about 1.1x measured (issue 21; the cost does not grow with K):
//   M4F K = 4 max 463 mean 294.74, K = 8 max 463 mean 294.67 (the target: K = 8
//       within about 350, 8 plain float steps: the mean is 7.3, the max 11.4 since the
//       impulse anchor of issue 21's second round; before it max 338 mean 248.77)
//   M3  K = 4 max 1238 mean 827.58, K = 8 max 1258 mean 827.15 (990 and 720.50 before the
//       impulse anchor and the lag guard)
//   M0  K = 4 max 3417 mean 2139.08, K = 8 max 3410 mean 2158.07 (2914 and 1995.11 before;
//       no divide, clz or long multiply: libgcc does them)
// State: the float filter within the 1 KiB (548 B), the fixed-point one within 1152 B
// (1104 B since its impulse anchor; 1008 B before).
struct AutoBudget {
  const char* mcu;
  uint32_t max, mean, state;
};
constexpr AutoBudget auto_budgets[] = {{"cortex-m4f", 495, 315, 1024},
                                       {"cortex-m3", 1385, 910, 1152},
                                       {"cortex-m0", 3760, 2375, 1152}};

std::string run_dir(const std::string& mcu) { return std::string(QSMF_BOARDS_RUN_DIR) + "/" + mcu; }
std::string image(const std::string& mcu, const std::string& kind) {
  return std::string(QSMF_FIRMWARE_ROOT) + "/" + mcu + "/bin/qsmf-fw-" + kind + mcu + ".elf";
}

uint32_t bits(float x) {
  uint32_t b;
  std::memcpy(&b, &x, 4);
  return b;
}
uint32_t bits(qsmf::q16_16 x) { return uint32_t(x.raw); }

std::string hex(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", v);
  return b;
}

static_assert(sizeof(qsmf::State<float>) <= 16, "float state per channel must fit 16 bytes");
static_assert(sizeof(qsmf::FixedState) <= 16, "q16_16 state per channel must fit 16 bytes");

// Steps f over a scenario's samples (each as to_sample gives it, the firmware policy's type) and
// compares each step's value and derivative bits with the firmware's two words out[at] and
// out[at + 1], at advancing; returns the checksums of the samples fed and of the host's outputs.
// The caller checks first that out holds the scenario's 2 n words.
struct Replay {
  uint32_t in, out;
};
template <class Flt, class Scen, class ToSample>
Replay replay_against_firmware(Flt& f, const Scen& sc, ToSample to_sample,
                               const std::vector<uint32_t>& out, size_t& at) {
  Fnv in, host;
  uint32_t mismatches = 0;
  for (uint32_t k = 0; k < sc.n; ++k, at += 2) {
    const auto u = to_sample(sc.samples[k]);
    in.add(bits(u));
    const uint32_t y = bits(f.step(u)), dy = bits(f.derivative());
    host.add(y);
    host.add(dy);
    if ((y != out[at] || dy != out[at + 1]) && mismatches++ < 5)
      ADD_FAILURE() << "step " << k << ": firmware value " << hex(out[at]) << " derivative "
                    << hex(out[at + 1]) << ", host " << hex(y) << " " << hex(dy);
  }
  EXPECT_EQ(mismatches, 0u) << "steps that differ from the host";
  return {in.h, host.h};
}

// The host runs the very filter the firmware runs, on the same generated samples, and the
// firmware's output file must hold the same bits, step by step.
template <class Scen, class MakeFilter, class ToSample>
void expect_outputs_match(const std::string& mcu, const Scen& scenarios, MakeFilter make,
                          ToSample to_sample) {
  const Report r = qsmf::test::read_report(run_dir(mcu) + "/report.txt");
  const auto out = qsmf::test::read_words<uint32_t>(run_dir(mcu) + "/qsmf-out.bin");
  size_t at = 0;
  for (const auto& sc : scenarios) {
    SCOPED_TRACE(mcu + " scenario " + sc.name);
    const std::string key = std::string("QSMF-SCENARIO ") + sc.name;
    auto f = make(sc);
    ASSERT_LE(at + 2 * size_t(sc.n), out.size()) << "qsmf-out.bin is shorter than the scenarios";
    const Replay host = replay_against_firmware(f, sc, to_sample, out, at);
    EXPECT_EQ(r.get(key, "input_fnv"), hex(host.in)) << "the firmware filtered other samples";
    EXPECT_EQ(r.get(key, "output_fnv"), hex(host.out));
    EXPECT_EQ(r.get(key, "last_value"), hex(bits(f.value())));
  }
  EXPECT_EQ(at, out.size()) << "qsmf-out.bin holds more records than the scenarios";
}

TEST(Firmware, M4fFloatOutputsEqualHostFloatFilterBitForBit) {
  expect_outputs_match(
      "cortex-m4f", qsmf_scenarios::f32_scenarios,
      [](const auto& sc) {
        qsmf::Filter<float> f{qsmf::Params<float>{float(sc.F), float(sc.alpha), float(sc.T)}};
        f.reset(sc.x0);
        return f;
      },
      [](float u) { return u; });
}

template <class Scen> void expect_fixed_match(const std::string& mcu, const Scen& scenarios) {
  expect_outputs_match(
      mcu, scenarios,
      [](const auto& sc) {
        qsmf::Filter<qsmf::q16_16> f{qsmf::Params<double>{sc.F, sc.alpha, sc.T}};
        f.reset(qsmf::q16_16::from_raw(sc.x0));
        return f;
      },
      [](int32_t raw) { return qsmf::q16_16::from_raw(raw); });
}

TEST(Firmware, M3FixedOutputsEqualHostFixedFilterBitForBit) {
  expect_fixed_match("cortex-m3", qsmf_scenarios::q16_scenarios);
}
TEST(Firmware, M0FixedOutputsEqualHostFixedFilterBitForBit) {
  expect_fixed_match("cortex-m0", qsmf_scenarios::q16_scenarios);
}

// The saturating scenario must really saturate, and the float one really refuse samples: else
// the extreme paths were not exercised on the target.
TEST(Firmware, ExtremeScenariosExerciseSaturationAndRejection) {
  EXPECT_GT(qsmf::test::read_report(run_dir("cortex-m3") + "/report.txt")
                .num("QSMF-SCENARIO extreme_fixed", "count"),
            0u);
  EXPECT_GT(qsmf::test::read_report(run_dir("cortex-m4f") + "/report.txt")
                .num("QSMF-SCENARIO extreme_float", "count"),
            0u);
}

struct StepFigures {
  uint32_t min = 0xFFFFFFFFu, max = 0;
  double mean = 0;
};

// Per-step counts from qsmf-counts.bin, cross-checked against the report; the counting must
// have come out integral (exact=1) and the replayed outputs equal the real loop's.
StepFigures check_counts(const std::string& mcu, uint32_t budget) {
  const Report r = qsmf::test::read_report(run_dir(mcu) + "/report.txt");
  const auto counts = qsmf::test::read_words<uint16_t>(run_dir(mcu) + "/qsmf-counts.bin");
  EXPECT_EQ(r.num("QSMF-STEPS-ALL", "exact"), 1u)
      << "step counts were not integral: is qemu running with -icount shift=0?";
  StepFigures s;
  uint64_t sum = 0;
  for (uint16_t c : counts) {
    s.min = c < s.min ? c : s.min;
    s.max = c > s.max ? c : s.max;
    sum += c;
  }
  EXPECT_FALSE(counts.empty());
  if (counts.empty()) return s;
  s.mean = double(sum) / double(counts.size());
  EXPECT_EQ(s.max, r.num("QSMF-STEPS-ALL", "max"));
  EXPECT_EQ(s.min, r.num("QSMF-STEPS-ALL", "min"));
  for (const auto& [key, fields] : r.lines) {
    if (key.rfind("QSMF-STEPS ", 0) == 0) {
      EXPECT_EQ(fields.at("replay_matches_loop"), "1") << key << ": replayed outputs differ";
    }
  }
  if (budget != 0) {
    EXPECT_LE(s.max, budget) << mcu << ": the slowest step takes " << s.max
                             << " instructions, over the budget of " << budget;
  }
  std::cout << mcu << " instructions per step: min " << s.min << " mean " << s.mean << " max "
            << s.max << " over " << counts.size() << " steps" << (budget ? " (budget " : "")
            << (budget ? std::to_string(budget) + ")" : "") << "\n";
  return s;
}

TEST(Firmware, M4fFloatStepWithinBudget) { check_counts("cortex-m4f", float_step_budget_m4f); }
TEST(Firmware, M3FixedStepWithinBudget) { check_counts("cortex-m3", fixed_step_budget_m3); }
TEST(Firmware, M0FixedStepWithinBudget) { check_counts("cortex-m0", fixed_step_budget_m0); }

// The stage's count of every step against qsmf's count of the same step (the firmware counts
// both, exactly, on the same samples from the same states).
TEST(Firmware, M4fVelocityStageAddsAtMost15Instructions) {
  const Report r = qsmf::test::read_report(run_dir("cortex-m4f") + "/report.txt");
  EXPECT_EQ(r.num("QSMF-STAGE-STEPS", "exact"), 1u) << "stage counts were not integral";
  EXPECT_EQ(r.num("QSMF-STAGE-STEPS", "same_value"), 1u) << "the stage's x1 is not qsmf's";
  const uint64_t added = r.num("QSMF-STAGE-STEPS", "added_max");
  EXPECT_LE(added, stage_added_budget_m4f)
      << "the velocity stage adds " << added << " instructions to a float step, over the budget";
  std::cout << "cortex-m4f velocity stage: max " << r.num("QSMF-STAGE-STEPS", "max")
            << " instructions per step, adds at most " << added << " to qsmf's float step\n";
}

// The gated stage over every scenario, recomputed here from the same parameters and samples:
// the same bits at every step, the same counts of coasted, refused and saturated samples.
TEST(Firmware, M4fGatedStageOutputsEqualHostBitForBit) {
  const Report r = qsmf::test::read_report(run_dir("cortex-m4f") + "/report.txt");
  const auto out = qsmf::test::read_words<uint32_t>(run_dir("cortex-m4f") + "/qsmf-gated.bin");
  size_t at = 0;
  uint32_t in = 0, coasted = 0;
  for (const auto& sc : qsmf_scenarios::f32_scenarios) {
    SCOPED_TRACE(std::string("gated stage, scenario ") + sc.name);
    qsmf::GatedStage<float> g{qsmf::board::gated_channel_params(
        qsmf::Params<float>{float(sc.F), float(sc.alpha), float(sc.T)}, sc.gate)};
    ASSERT_EQ(g.status(), qsmf::Status::ok);
    g.reset(sc.x0);
    ASSERT_LE(at + 2 * size_t(sc.n), out.size()) << "qsmf-gated.bin is shorter than the runs";
    const Replay host = replay_against_firmware(
        g, sc, [](auto u) { return u; }, out, at);
    const std::string key = std::string("QSMF-GATED ") + sc.name;
    EXPECT_EQ(r.get(key, "output_fnv"), hex(host.out));
    EXPECT_EQ(r.num(key, "coasted"), g.coasted());
    EXPECT_EQ(r.num(key, "refused"), g.rejected());
    EXPECT_EQ(r.num(key, "saturated"), g.saturated());
    EXPECT_EQ(r.num(key, "in") + g.coasted() + g.rejected(), sc.n) << "a step took no branch";
    EXPECT_EQ(r.get(key, "replay_matches_loop"), "1") << "replayed outputs differ";
    in += uint32_t(r.num(key, "in"));
    coasted += g.coasted();
  }
  EXPECT_EQ(at, out.size()) << "qsmf-gated.bin holds more records than the runs";
  EXPECT_GT(in, 0u) << "no sample within the gate: the update branch did not run";
  EXPECT_GT(coasted, 0u) << "no sample outside the gate: the coast did not run";

  // The clamp's case, from the first scenario's stage.
  const auto& sc = qsmf_scenarios::f32_scenarios[0];
  const qsmf::Params<float> p{float(sc.F), float(sc.alpha), float(sc.T)};
  qsmf::GatedStage<float> g{qsmf::board::gated_channel_params(p, sc.gate)};
  g.reset(0.0f, qsmf::board::gated_clamp_x2(p.T));
  g.step(qsmf::board::gated_clamp_u);
  g.step(qsmf::board::gated_clamp_u);
  const std::string key = "QSMF-GATED-CLAMP";
  EXPECT_EQ(g.saturated(), 1u) << "the host's stage did not clamp";
  EXPECT_EQ(r.num(key, "saturated"), g.saturated());
  EXPECT_EQ(r.num(key, "coasted"), g.coasted());
  EXPECT_EQ(r.get(key, "value"), hex(bits(g.value())));
  EXPECT_EQ(r.get(key, "derivative"), hex(bits(g.derivative())));
  EXPECT_EQ(r.get(key, "kalman_value"), hex(bits(g.kalman_value())));
}

// The gated stage's count of every step against qsmf's count of the same step, as the velocity
// stage's; both branches must have been compared. Also the latency floor (one square root in
// the chain), to put the counts as multiples of it.
TEST(Firmware, M4fGatedStageWithinBudget) {
  const Report r = qsmf::test::read_report(run_dir("cortex-m4f") + "/report.txt");
  const std::string key = "QSMF-GATED-STEPS", br = "QSMF-GATED-BRANCHES";
  EXPECT_EQ(r.num(key, "exact"), 1u) << "gated stage counts were not integral";
  EXPECT_EQ(r.num(key, "same_value"), 1u) << "the gated stage's x1 is not qsmf's";
  EXPECT_EQ(r.num(key, "added_negative"), 0u) << "a step cost less than qsmf's";
  EXPECT_GT(r.num(br, "in_n"), 0u) << "no compared step within the gate";
  EXPECT_GT(r.num(br, "coast_n"), 0u) << "no compared step outside the gate";
  const uint64_t added_max = r.num(key, "added_max"), max = r.num(key, "max");
  const double added_mean = std::stod(r.get(key, "added_mean"));
  EXPECT_LE(added_max, gated_added_max_budget_m4f) << "the slowest step's addition, over budget";
  EXPECT_LE(added_mean, gated_added_mean_budget_m4f) << "the mean addition, over budget";
  EXPECT_LE(max, gated_step_budget_m4f) << "the gated stage's slowest step, over budget";
  EXPECT_EQ(r.num("QSMF-GATED-CLAMP", "exact"), 1u) << "the clamp's count was not integral";
  EXPECT_EQ(r.num("QSMF-GATED-CLAMP", "saturated"), 1u) << "the clamp's case did not clamp";
  const uint64_t clamp = r.num("QSMF-GATED-CLAMP", "count");
  EXPECT_LE(clamp, gated_clamp_budget_m4f) << "the clamped step, over budget";
  EXPECT_EQ(r.num("QSMF-FLOOR-STEPS", "exact"), 1u) << "floor counts were not integral";
  const double floor = std::stod(r.get("QSMF-FLOOR-STEPS", "mean"));
  const double plain = std::stod(r.get("QSMF-STEPS-ALL", "mean"));
  std::cout << "cortex-m4f gated stage: max " << max << " instructions per step, adds "
            << r.num(key, "added_min") << " to " << added_max << " (mean " << added_mean
            << ") to qsmf's float step (within the gate mean " << r.get(br, "in_mean") << " max "
            << r.num(br, "in_max") << " over " << r.num(br, "in_n") << " steps; coasting mean "
            << r.get(br, "coast_mean") << " max " << r.num(br, "coast_max") << " over "
            << r.num(br, "coast_n") << "); every step: " << r.num(br, "in") << " within, "
            << r.num(br, "coast") << " coasting, " << r.num(br, "refused")
            << " refused; a clamped step " << clamp << "; latency floor " << floor
            << " (qsmf's float step " << plain / floor << "x it, the gated stage's slowest "
            << double(max) / floor << "x)\n";
}

// The auto-tuned channel, K = 4 then K = 8 over every scenario (on the M4F then K = 8 with the
// objective derivative, "k8d", and with the search AutoParams default to, "hill"), recomputed
// here from the same parameters and samples: the same bits at every step, the same switches and
// final tuning.
template <size_t K, class Scen, class Make, class ToSample, class Tuning>
void expect_auto_matches(const std::string& mcu, const Scen& scenarios, Make make,
                         ToSample to_sample, Tuning tuning, const char* tuning_key,
                         const std::vector<uint32_t>& out, size_t& at, uint32_t& switches,
                         const char* name = K == 4 ? "k4" : "k8") {
  const Report r = qsmf::test::read_report(run_dir(mcu) + "/report.txt");
  for (const auto& sc : scenarios) {
    SCOPED_TRACE(mcu + " K " + std::to_string(K) + " scenario " + sc.name);
    auto a = make(sc);
    ASSERT_EQ(a.status(), qsmf::Status::ok);
    a.reset(to_sample(sc.x0));
    ASSERT_LE(at + 2 * size_t(sc.n), out.size()) << "qsmf-auto.bin is shorter than the runs";
    const Replay host = replay_against_firmware(a, sc, to_sample, out, at);
    const std::string key = std::string("QSMF-AUTO ") + sc.name + "-" + name;
    EXPECT_EQ(r.get(key, "output_fnv"), hex(host.out));
    EXPECT_EQ(r.num(key, "switches"), a.switches());
    EXPECT_EQ(r.get(key, tuning_key), hex(tuning(a)));
    EXPECT_EQ(r.get(key, "replay_matches_loop"), "1") << "replayed outputs differ";
    switches += a.switches();
  }
}

TEST(Firmware, M4fAutoFilterOutputsEqualHostBitForBit) {
  const auto out = qsmf::test::read_words<uint32_t>(run_dir("cortex-m4f") + "/qsmf-auto.bin");
  size_t at = 0;
  uint32_t switches = 0;
  auto run = [&](auto tag, const char* name) {
    constexpr size_t K = decltype(tag)::value;
    const std::string n = name;
    expect_auto_matches<K>(
        "cortex-m4f", qsmf_scenarios::f32_scenarios,
        [n](const auto& sc) {
          const qsmf::Params<float> s{float(sc.F), float(sc.alpha), float(sc.T)};
          qsmf::AutoParams<float> p = n == "hill" ? qsmf::board::auto_channel_default_params(s)
                                                  : qsmf::board::auto_channel_params<K>(s);
          if (n == "k8d") p.objective = qsmf::AutoObjective::derivative;
          qsmf::AutoFilter<float, K> a{p};
          EXPECT_EQ(a.search() == qsmf::AutoSearch::hill, n == "hill") << n;
          return a;
        },
        [](float u) { return u; }, [](const auto& a) { return bits(a.params().F); }, "F", out, at,
        switches, name);
  };
  run(std::integral_constant<size_t, 4>{}, "k4");
  run(std::integral_constant<size_t, 8>{}, "k8");
  run(std::integral_constant<size_t, 8>{}, "k8d");
  run(std::integral_constant<size_t, 8>{}, "hill");
  EXPECT_EQ(at, out.size()) << "qsmf-auto.bin holds more records than the runs";
  EXPECT_GT(switches, 0u) << "no switch: the counts did not see a judgement act";
}

void expect_fixed_auto_matches(const std::string& mcu) {
  const auto out = qsmf::test::read_words<uint32_t>(run_dir(mcu) + "/qsmf-auto.bin");
  size_t at = 0;
  uint32_t switches = 0;
  auto run = [&](auto tag) {
    constexpr size_t K = decltype(tag)::value;
    expect_auto_matches<K>(
        mcu, qsmf_scenarios::q16_scenarios,
        [](const auto& sc) {
          return qsmf::FixedAutoFilter<qsmf::q16_16, K>{
              qsmf::board::fixed_auto_channel_params<K>({sc.F, sc.alpha, sc.T})};
        },
        [](int32_t raw) { return qsmf::q16_16::from_raw(raw); },
        [](const auto& a) { return uint32_t(a.live_c()); }, "c", out, at, switches);
  };
  run(std::integral_constant<size_t, 4>{});
  run(std::integral_constant<size_t, 8>{});
  EXPECT_EQ(at, out.size()) << "qsmf-auto.bin holds more records than the runs";
  EXPECT_GT(switches, 0u) << "no switch: the counts did not see a judgement act";
}
TEST(Firmware, M3FixedAutoFilterOutputsEqualHostBitForBit) {
  expect_fixed_auto_matches("cortex-m3");
}
TEST(Firmware, M0FixedAutoFilterOutputsEqualHostBitForBit) {
  expect_fixed_auto_matches("cortex-m0");
}

TEST(Firmware, AutoFilterWithinBudget) {
  for (const AutoBudget& b : auto_budgets) {
    const Report r = qsmf::test::read_report(run_dir(b.mcu) + "/report.txt");
    for (const char* k : {"k4", "k8"}) {
      const std::string key = std::string("QSMF-AUTO-STEPS ") + k;
      SCOPED_TRACE(std::string(b.mcu) + " " + key);
      EXPECT_EQ(r.num(key, "exact"), 1u) << "counts were not integral";
      const uint64_t max = r.num(key, "max");
      const double mean = std::stod(r.get(key, "mean"));
      EXPECT_LE(max, b.max) << "the slowest sample, over the budget";
      EXPECT_LE(mean, double(b.mean)) << "the mean, over the budget";
      EXPECT_LE(r.num(key, "sizeof_auto"), b.state) << "state beyond its budget";
      std::cout << b.mcu << " AutoFilter " << k << ": instructions per sample min "
                << r.num(key, "min") << " mean " << mean << " max " << max << " (budgets " << b.mean
                << ", " << b.max << "), state " << r.num(key, "sizeof_auto") << " bytes, "
                << r.num(key, "switches") << " switches\n";
    }
  }
}

// The objective derivative (AutoFilter<float, 8> scoring x2, boards/common/firmware_main.cpp
// "k8d") on the M4F: counted as the value's are. Its own budget, from its measurement (378.34
// mean, 532 max with the value's impulse anchor in observe(), which it shares; 360.13 and 474
// before; the scenarios' memory of 400 periods makes its blocks B = 1, a judgement every other
// sample, its dearest case): above the 350, reported in docs/budgets.md.
TEST(Firmware, AutoFilterDerivativeWithinItsBudget) {
  const Report r = qsmf::test::read_report(run_dir("cortex-m4f") + "/report.txt");
  const std::string key = "QSMF-AUTO-STEPS k8d";
  EXPECT_EQ(r.num(key, "exact"), 1u) << "counts were not integral";
  const uint64_t max = r.num(key, "max");
  const double mean = std::stod(r.get(key, "mean"));
  EXPECT_LE(max, 585u);
  EXPECT_LE(mean, 415.0);
  EXPECT_LE(r.num(key, "sizeof_auto"), 1024u) << "state beyond 1 KiB";
  EXPECT_GE(r.num(key, "switches"), 1u) << "no switch: the counts did not see a judgement act";
  for (const char* sc : {"ultrasonic", "encoder", "extreme_float"})
    EXPECT_EQ(r.num(std::string("QSMF-AUTO ") + sc + "-k8d", "replay_matches_loop"), 1u) << sc;
  std::cout << "cortex-m4f AutoFilter k8d (objective derivative): instructions per sample min "
            << r.num(key, "min") << " mean " << mean << " max " << max << ", state "
            << r.num(key, "sizeof_auto") << " bytes, " << r.num(key, "switches") << " switches\n";
}

// The search AutoParams default to, the hill search (AutoFilter<float, 8>, boards/common/
// firmware_main.cpp "hill") on the M4F: within the ladder's budgets (measured 308.50 mean, 490
// max, 872 B since its lag CUSUM, 303.85 and 478 before; the ladder's K = 8 296.36 and 466 in
// the same image).
TEST(Firmware, AutoFilterHillWithinTheBudget) {
  const Report r = qsmf::test::read_report(run_dir("cortex-m4f") + "/report.txt");
  const std::string key = "QSMF-AUTO-STEPS hill";
  const AutoBudget& b = auto_budgets[0];
  EXPECT_EQ(r.num(key, "exact"), 1u) << "counts were not integral";
  const uint64_t max = r.num(key, "max");
  const double mean = std::stod(r.get(key, "mean"));
  EXPECT_LE(max, b.max);
  EXPECT_LE(mean, double(b.mean));
  EXPECT_LE(r.num(key, "sizeof_auto"), b.state) << "state beyond 1 KiB";
  EXPECT_GE(r.num(key, "switches"), 1u) << "no switch: the counts did not see a judgement act";
  for (const char* sc : {"ultrasonic", "encoder", "extreme_float"})
    EXPECT_EQ(r.num(std::string("QSMF-AUTO ") + sc + "-hill", "replay_matches_loop"), 1u) << sc;
  std::cout << "cortex-m4f AutoFilter hill (the default search): instructions per sample min "
            << r.num(key, "min") << " mean " << mean << " max " << max << " (budgets " << b.mean
            << ", " << b.max << "), state " << r.num(key, "sizeof_auto") << " bytes, "
            << r.num(key, "switches") << " switches\n";
}

TEST(Firmware, StatePerChannelAtMost16Bytes) {
  for (const char* mcu : {"cortex-m4f", "cortex-m3", "cortex-m0"}) {
    const Report r = qsmf::test::read_report(run_dir(mcu) + "/report.txt");
    EXPECT_LE(r.num("QSMF-FW", "sizeof_state"), 16u) << mcu;
  }
}

TEST(Firmware, StackStaysWithinItsReservation) {
  for (const char* mcu : {"cortex-m4f", "cortex-m3", "cortex-m0"}) {
    const Report r = qsmf::test::read_report(run_dir(mcu) + "/report.txt");
    const uint64_t used = r.num("QSMF-STACK", "used"), size = r.num("QSMF-STACK", "size");
    EXPECT_LT(used + 512, size) << mcu << ": stack high-water mark " << used << " of " << size;
    std::cout << mcu << " stack high-water mark: " << used << " of " << size << " bytes\n";
  }
}

// The symbol names nm lists (the last field of each line).
std::vector<std::string> symbols(const std::string& elf) {
  std::istringstream in(qsmf::test::capture(std::string(QSMF_ARM_NM) + " " + elf));
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    const auto sp = line.find_last_of(' ');
    names.push_back(sp == std::string::npos ? line : line.substr(sp + 1));
  }
  return names;
}

bool starts(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

// nm of every product image (scenario, one-channel, CAN node): no allocator, no exception or RTTI
// support, and no double-precision helper (coefficients and the CAN channels' scales are computed
// at compile time); the fixed-point images use no float at all.
TEST(Firmware, NoHeapNoExceptionsNoSoftDouble) {
  const std::vector<std::string> heap = {"malloc",  "free",  "calloc",  "realloc", "_malloc_r",
                                         "_free_r", "_sbrk", "_sbrk_r", "sbrk",    "end"};
  const std::vector<std::string> eh = {"__cxa_throw",
                                       "__cxa_allocate_exception",
                                       "__gxx_personality_v0",
                                       "__aeabi_unwind_cpp_pr0",
                                       "__aeabi_unwind_cpp_pr1",
                                       "__aeabi_unwind_cpp_pr2"};
  for (const char* mcu : {"cortex-m4f", "cortex-m3", "cortex-m0"}) {
    for (const char* kind : {"", "min-", "can-"}) {
      const std::string elf = image(mcu, kind);
      const auto names = symbols(elf);
      EXPECT_GT(names.size(), 10u) << elf << ": nm listed almost nothing";
      for (const std::string& n : names) {
        for (const auto& h : heap) EXPECT_NE(n, h) << elf << " links the heap";
        for (const auto& e : eh) EXPECT_NE(n, e) << elf << " links exception support";
        EXPECT_FALSE(starts(n, "_Znw") || starts(n, "_Zna") || starts(n, "_Zdl") ||
                     starts(n, "_Zda"))
            << elf << " links operator new/delete: " << n;
        EXPECT_FALSE(starts(n, "_ZTI")) << elf << " links RTTI: " << n;
        // __aeabi_d*: double arithmetic; __aeabi_f2d / __aeabi_[u]i2d / __aeabi_l2d: to double.
        const bool to_double =
            n.size() > 2 && starts(n, "__aeabi_") && n.substr(n.size() - 2) == "2d";
        EXPECT_FALSE(starts(n, "__aeabi_d") || to_double)
            << elf << " links double-precision arithmetic: " << n;
        if (std::string(mcu) != "cortex-m4f") {
          const bool to_float =
              starts(n, "__aeabi_") && n.size() > 2 && n.substr(n.size() - 2) == "2f";
          EXPECT_FALSE(starts(n, "__aeabi_f") || to_float)
              << elf << " (fixed point) links float arithmetic: " << n;
        }
      }
    }
  }
}

// GCC contracts a*b+c into vfma even in ISO C++ mode; the firmware builds with
// -ffp-contract=off, and this proves no fused operation reached the image (the host has none).
TEST(Firmware, M4fImageHasNoFusedMultiplyAdd) {
  const std::string dis =
      qsmf::test::capture(std::string(QSMF_ARM_OBJDUMP) + " -d " + image("cortex-m4f", ""));
  EXPECT_NE(dis.find("vsqrt.f32"), std::string::npos) << "expected the hardware square root";
  for (const char* op : {"vfma", "vfms", "vfnma", "vfnms"})
    EXPECT_EQ(dis.find(op), std::string::npos) << op << " in the M4F image";
}

// The one-channel firmware: flash = .text + .data (its initial values), RAM = .data + .bss (the
// stack reservation is reported apart). Loose ceilings: a library dragged in by accident (printf,
// soft double) costs kilobytes and fails here.
TEST(Firmware, OneChannelImageSizes) {
  for (const char* mcu : {"cortex-m4f", "cortex-m3", "cortex-m0"}) {
    const qsmf::test::Sizes s = qsmf::test::image_sizes(QSMF_ARM_SIZE, image(mcu, "min-"));
    std::cout << mcu << " one-channel firmware: .text " << s.text << " .data " << s.data << " .bss "
              << s.bss << " (flash " << s.text + s.data << ", RAM " << s.data + s.bss << " + stack "
              << s.stack << ")\n";
    EXPECT_LT(s.text + s.data, 8192u) << mcu;
    EXPECT_LT(s.data + s.bss, 256u) << mcu;
    EXPECT_GT(s.text, 0u) << mcu;
  }
}

// The one-channel firmware filters an integer-only synthetic signal the host reproduces.
TEST(Firmware, OneChannelImageOutputsEqualHost) {
  for (const char* mcu : {"cortex-m4f", "cortex-m3", "cortex-m0"}) {
    const Report r = qsmf::test::read_report(run_dir(std::string(mcu) + "-min") + "/report.txt");
    qsmf::board::SyntheticSensor sensor;
    Fnv h;
    const uint32_t n = uint32_t(r.num("QSMF-MIN", "n"));
    if (std::string(mcu) == "cortex-m4f") {
      qsmf::Filter<float> f{qsmf::Params<float>{200.0f, 4.0f, 0.001f}};
      for (uint32_t k = 0; k < n; ++k) h.add(bits(f.step(sensor.read_float())));
    } else {
      qsmf::Filter<qsmf::q16_16> f{qsmf::Params<double>{200.0, 4.0, 0.001}};
      for (uint32_t k = 0; k < n; ++k)
        h.add(bits(f.step(qsmf::q16_16::from_raw(sensor.read_q16()))));
    }
    EXPECT_EQ(r.get("QSMF-MIN", "output_fnv"), hex(h.h)) << mcu;
  }
}

}  // namespace
