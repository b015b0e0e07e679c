// The scenario files: they parse, they are deterministic, the sensor models produce what the
// HAL decodes, and the paper's qualitative results hold as measured figures.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <qsmf/hal/encoder_codec.hpp>
#include <qsmf/hal/ultrasonic_codec.hpp>
#include <string>

#include "qsmf/sim/evaluate.hpp"
#include "qsmf/sim/scenario.hpp"

using namespace qsmf::sim;

namespace {

const std::string dir = QSMF_SIM_DATA_DIR "/scenarios";

// Each scenario is evaluated once for the whole test program.
const ScenarioResult& result(const std::string& name) {
  static std::map<std::string, ScenarioResult> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    Scenario s = load_scenario(dir + "/" + name + ".ini");
    it = cache.emplace(name, evaluate(s)).first;
  }
  return it->second;
}

const Metrics& m(const std::string& scenario, const std::string& filter) {
  const FilterResult* r = result(scenario).find(filter);
  if (!r) throw std::runtime_error("no filter " + filter + " in " + scenario);
  return r->m;
}

}  // namespace

TEST(Scenarios, EveryFileParsesAndBuildsDeterministically) {
  const auto files = scenario_files(dir);
  ASSERT_GE(files.size(), 10u);
  for (const auto& f : files) {
    Scenario a = load_scenario(f), b = load_scenario(f);
    const Trace ta = build_trace(a), tb = build_trace(b);
    ASSERT_EQ(ta.size(), tb.size()) << f;
    for (size_t k = 0; k < ta.size(); ++k) {
      const bool same = ta.u[k] == tb.u[k] || (std::isnan(ta.u[k]) && std::isnan(tb.u[k]));
      ASSERT_TRUE(same) << f << " sample " << k;
    }
    EXPECT_EQ(ta.raw, tb.raw) << f;
    EXPECT_TRUE(ta.has_truth()) << f;
    EXPECT_GT(a.F(), 0.0) << f;
  }
}

TEST(Scenarios, ErrorsNameFileLineAndKey) {
  auto msg = [](const std::string& text) {
    try {
      parse_scenario(text, "x.ini");
    } catch (const std::runtime_error& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  EXPECT_EQ(msg("signal = set 1; hold 1\nT = -1\n"), "x.ini:2: T: must be finite and > 0");
  EXPECT_NE(msg("signal = set 1; hold 1\nwhatever = 3\n").find("x.ini:2: whatever: unknown key"),
            std::string::npos);
  EXPECT_NE(msg("T = 0.01\n").find("no 'signal =' line"), std::string::npos);
  EXPECT_NE(msg("signal = set 1; hold 1\nsensor = ultrasonic\n").find("needs range_max"),
            std::string::npos);
  EXPECT_NE(msg("signal = set 1; hold 1\nnoise = impulse p=0.1\n").find("x.ini:2: noise"),
            std::string::npos);
  Scenario flat = parse_scenario("signal = set 1; hold 1\nF = auto\n", "flat.ini");
  try {
    build_trace(flat);
    ADD_FAILURE() << "F = auto on a constant truth must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("give F a value"), std::string::npos) << e.what();
  }
}

TEST(Scenarios, UltrasonicInputIsWhatTheHalDecodesFromTheFrames) {
  Scenario s = load_scenario(dir + "/ultrasonic-0cm.ini");
  const Trace tr = build_trace(s);
  ASSERT_EQ(tr.raw_kind, RawKind::ultrasonic_echo_us);
  qsmf::hal::UltrasonicCodecConfig cfg;
  cfg.temperature_c = 20;
  cfg.max_range_cm = 80;
  cfg.no_echo = qsmf::hal::NoEcho::zero;
  cfg.T = 0.01;
  qsmf::hal::UltrasonicCodec<double> codec{cfg};
  size_t no_echo = 0;
  for (size_t k = 0; k < tr.size(); ++k) {
    qsmf::hal::UltrasonicMsg msg;
    msg.echo_us = uint16_t(tr.raw[k]);
    EXPECT_EQ(codec.update(msg, 0).value, tr.u[k]) << k;
    if (tr.raw[k] == qsmf::hal::no_echo) {
      ++no_echo;
      EXPECT_EQ(tr.u[k], 0.0);
    }
  }
  // Dropouts p = 0.08, mean length 1.5: about 11.5 % of the samples have no echo.
  EXPECT_NEAR(double(no_echo) / double(tr.size()), 0.12 / 1.04, 0.02);
  // An echo from 56 cm at 20 degC takes 2 * 0.56 / 343.42 s = 3261 us.
  EXPECT_NEAR(double(tr.raw[100]), 3261.0, 20.0);
  Scenario s80 = load_scenario(dir + "/ultrasonic-80cm.ini");
  const Trace t80 = build_trace(s80);
  for (size_t k = 0; k < t80.size(); ++k) {
    if (t80.raw[k] == qsmf::hal::no_echo) { EXPECT_EQ(t80.u[k], 80.0); }
  }
}

TEST(Scenarios, EncoderVelocityIsTheCountDifferenceWithOnePrimingFrame) {
  Scenario s = load_scenario(dir + "/encoder.ini");
  const Trace tr = build_trace(s);
  ASSERT_EQ(tr.raw_kind, RawKind::encoder_count);
  ASSERT_EQ(tr.raw_lead, 1u);
  ASSERT_EQ(tr.raw.size(), tr.size() + 1);
  const double q = 360.0 / 1e6 / 1e-3;  // deg/s per count and sample
  double biggest = 0;
  size_t at = 0;
  for (size_t k = 0; k < tr.size(); ++k) {
    const double v = double(qsmf::hal::count_delta(tr.raw[k + 1], tr.raw[k])) * q;
    EXPECT_NEAR(tr.u[k], v, 1e-9) << k;
    if (std::fabs(tr.u[k] - tr.truth[k]) > biggest) {
      biggest = std::fabs(tr.u[k] - tr.truth[k]);
      at = k;
    }
  }
  EXPECT_EQ(at, 1554u);  // the paper's impulse at t = 1.554 s is the largest deviation
  EXPECT_GT(biggest, 250.0);
}

// ---- The paper's qualitative results, as measured by the sim ----
// The comparators' qsmf (alpha = 4 at the F the comparators share or are matched to): the
// headline qsmf where a scenario gives F (step, disturbed-steps), qsmf-truthF where the headline
// is tuned (the scenarios with F = auto).
const char* const ref = "qsmf-truthF";

TEST(PaperResults, NoChatteringWhereEsdsEulerChatters) {
  EXPECT_EQ(m("step", "qsmf").chatter, 0.0);
  EXPECT_EQ(m("step", "qsmf").tv_rest, 0.0);
  EXPECT_GT(m("step", "ESDS-Euler").chatter, 50.0);
  EXPECT_EQ(m("step", "qsmf-q16").chatter, 0.0);
}

TEST(PaperResults, StepReachesTheTargetExactlyWithoutOvershoot) {
  const FilterResult* q = result("step").find("qsmf");
  ASSERT_NE(q, nullptr);
  EXPECT_EQ(q->run.y.back(), 1.0);
  EXPECT_EQ(q->run.dy.back(), 0.0);
  EXPECT_LT(m("step", "qsmf").overshoot, 1e-12);
  EXPECT_GT(m("step", "ESDS-Euler").overshoot, 1e-3);
  EXPECT_GT(m("step", "BWF").overshoot, 0.03);  // a 2nd-order Butterworth overshoots ~4 %
  // Bang-bang: reaches the unit step in 2 sqrt(1/F) = 0.1414 s; it enters the 5 % band when
  // F tau^2 / 2 = 0.05 is left, tau = sqrt(0.1 / F), i.e. at 0.1414 - 0.0224 = 0.119 s.
  EXPECT_NEAR(m("step", "qsmf").settling, 2 * std::sqrt(1.0 / 200.0) - std::sqrt(0.1 / 200.0),
              0.003);
}

TEST(PaperResults, LessOvershootThanEsdsBe) {
  EXPECT_LT(m("disturbed-steps", "qsmf").overshoot,
            0.5 * m("disturbed-steps", "ESDS-BE").overshoot);
  EXPECT_LT(m("ultrasonic-0cm", ref).overshoot, m("ultrasonic-0cm", "ESDS-BE").overshoot);
  EXPECT_LT(m("ultrasonic-80cm", ref).overshoot, 0.2 * m("ultrasonic-80cm", "ESDS-BE").overshoot);
}

TEST(PaperResults, LessOscillatoryThanBwfAndEsdsInTheSteadyState) {
  for (const char* s : {"ultrasonic-0cm", "ultrasonic-80cm"}) {
    EXPECT_LT(m(s, ref).tv_rest, m(s, "BWF").tv_rest) << s;
    EXPECT_LT(m(s, ref).tv_rest, m(s, "ESDS-BE").tv_rest) << s;
    EXPECT_LT(m(s, ref).tv_rest, m(s, "ESDS-Euler").tv_rest) << s;
  }
  EXPECT_LT(m("encoder", ref).tv_rest, 0.5 * m("encoder", "ESDS-BE").tv_rest);
}

TEST(PaperResults, SmallerLagThanBwfAtMatchedSmoothnessUnderImpulses) {
  for (const char* s : {"bursts-dense", "dropouts", "spikes-isolated"}) {
    EXPECT_LT(m(s, ref).lag, 0.6 * m(s, "BWF-s").lag) << s;
    EXPECT_LT(m(s, ref).rmse, m(s, "BWF-s").rmse) << s;
  }
}

TEST(PaperResults, BwfDoesNotRemoveTheEncoderImpulseQsmfDoes) {
  // Fig. 15: the impulse at 1.554 s leaves a bump in BWF's output, not in qsmf's.
  EXPECT_LT(m("encoder", ref).max_err, 0.7 * m("encoder", "BWF").max_err);
}

TEST(HonestResults, WhereQsmfWinsAndWhereAShortMedianIsHardToBeat) {
  // Dense bursts and dropouts: qsmf beats the linear filters, the 1-euro filter and the median
  // sized by the burst rule, on the value and on the derivative.
  for (const char* s : {"bursts-dense", "dropouts"}) {
    for (const char* f : {"BWF", "BWF-s", "median", "1euro"}) {
      EXPECT_LT(m(s, ref).rmse, m(s, f).rmse) << s << " vs " << f;
      EXPECT_LT(m(s, ref).deriv_rmse, m(s, f).deriv_rmse) << s << " vs " << f;
    }
  }
  // Isolated single-sample spikes: median-3 wins by far on the value.
  EXPECT_LT(m("spikes-isolated", "median").rmse, 0.3 * m("spikes-isolated", ref).rmse);
  // The fixed-point and float policies track the double filter: the comparators' qsmf (alpha =
  // 4) in Q16.16 and in float against its double row. (The tables' qsmf-q16 and qsmf-f32 rows
  // are the headline's, which on the encoder, F = 15 440 and alpha = 1, differ by 1-3 %.)
  for (const char* s : {"ultrasonic-0cm", "encoder", "bursts-dense"}) {
    const ScenarioResult& r = result(s);
    const auto rmse_of = [&](const FilterSpec& spec) {
      auto f = spec.make();
      const qsmf::sim::Run run = run_filter(*f, r.trace.u);
      return score(run.y, run.dy, r.trace.truth, r.trace.truth_d, r.windows).rmse;
    };
    const QsmfChoice& q = r.reference;
    const double want = m(s, ref).rmse;
    EXPECT_NEAR(rmse_of(qsmf_q16(q.F, q.alpha, r.trace.T)), want, 0.01 * want + 1e-4) << s;
    EXPECT_NEAR(rmse_of(qsmf_float(q.F, q.alpha, r.trace.T)), want, 0.01 * want) << s;
  }
}
