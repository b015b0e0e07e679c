// qsmf::tune's choice in qsmf-sim's tables: in every scenario's table, the headline qsmf row
// where the scenario gives no F (qsmf-tuned beside the scenario's F), its parameters from the
// noisy input alone (and the sensor's "no reading" value), and on the scenarios the README
// recommends qsmf for, closer to the truth than the truth-based rule of the row qsmf-truthF;
// and the qsmf-tuned-d row (the objective derivative), closer in x2.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "qsmf/filter.hpp"
#include "qsmf/sim/evaluate.hpp"
#include "qsmf/sim/scenario.hpp"
#include "qsmf/tune/tune.hpp"

namespace {

using namespace qsmf::sim;

ScenarioResult run(const std::string& name) {
  Scenario s = load_scenario(std::string(QSMF_SIM_DATA_DIR) + "/scenarios/" + name + ".ini");
  return evaluate(s);
}

TEST(SimRow, EveryScenarioHasATunedRowAndTheSentinelsItKnows) {
  for (const std::string& f : scenario_files(std::string(QSMF_SIM_DATA_DIR) + "/scenarios")) {
    Scenario s = load_scenario(f);
    const ScenarioResult r = evaluate(s);
    const std::string row = s.F_fixed > 0 ? "qsmf-tuned" : "qsmf";
    const FilterResult* t = r.find(row);
    ASSERT_NE(t, nullptr) << s.name;
    EXPECT_EQ(t->spec.name, row);
    EXPECT_EQ(t->run.y.size(), r.trace.size()) << s.name;
    const QsmfChoice c = tuned_choice(r.trace.u, r.trace.T, r.sentinels);
    EXPECT_EQ(t->spec.tuning.rfind(qsmf_row("x", c, r.trace.T).tuning, 0), 0u) << s.name;
    if (s.F_fixed <= 0) {  // the headline is the tuner's: the HIL node runs it
      EXPECT_EQ(r.F, c.F) << s.name;
      EXPECT_EQ(r.alpha, c.alpha) << s.name;
      EXPECT_EQ(r.held, c.held) << s.name;
      // No row named qsmf-tuned itself (find() would also take qsmf-tuned-d for it).
      for (const FilterResult& x : r.results) EXPECT_NE(x.spec.name, "qsmf-tuned") << s.name;
    }
    const FilterResult* d = r.find("qsmf-tuned-d");  // the objective derivative (issue 20)
    ASSERT_NE(d, nullptr) << s.name;
    EXPECT_EQ(d->run.y.size(), r.trace.size()) << s.name;
  }
  EXPECT_EQ(sentinels_of(
                load_scenario(std::string(QSMF_SIM_DATA_DIR) + "/scenarios/ultrasonic-80cm.ini")),
            std::vector<double>{80.0});
  EXPECT_EQ(sentinels_of(load_scenario(std::string(QSMF_SIM_DATA_DIR) + "/scenarios/dropouts.ini")),
            std::vector<double>{0.0});
  EXPECT_TRUE(sentinels_of(load_scenario(std::string(QSMF_SIM_DATA_DIR) + "/scenarios/encoder.ini"))
                  .empty());
}

TEST(SimRow, BeatsTheTruthRuleWhereQsmfIsRecommended) {
  for (const char* name :
       {"ultrasonic-0cm", "ultrasonic-80cm", "bursts-dense", "dropouts", "encoder"}) {
    const ScenarioResult r = run(name);
    const FilterResult* rule = r.find("qsmf-truthF");
    const FilterResult* tuned = r.find("qsmf");
    ASSERT_TRUE(rule && tuned) << name;
    EXPECT_LT(tuned->m.rmse, rule->m.rmse) << name;
  }
  // The objective derivative's row: x2 closer to the truth's derivative than the value's row and
  // than the rule, where qsmf is recommended (docs/tuning.md, the qsmf-sim table).
  for (const char* name : {"ultrasonic-0cm", "ultrasonic-80cm", "bursts-dense", "dropouts",
                           "encoder", "encoder-angle"}) {
    const ScenarioResult r = run(name);
    auto exact = [&r](const char* a, const char* b) -> const FilterResult* {
      for (const char* n : {a, b})
        for (const FilterResult& x : r.results)
          if (x.spec.name == n) return &x;
      return nullptr;
    };
    // The rule's row (qsmf-truthF where the headline is tuned, else the headline) and the value
    // objective's (qsmf-tuned beside a scenario's own F, else the headline).
    const FilterResult* rule = exact("qsmf-truthF", "qsmf");
    const FilterResult* tuned = exact("qsmf-tuned", "qsmf");
    const FilterResult* d = exact("qsmf-tuned-d", "qsmf-tuned-d");
    ASSERT_TRUE(rule && tuned && d) << name;
    EXPECT_LT(d->m.deriv_rmse, tuned->m.deriv_rmse) << name;
    EXPECT_LT(d->m.deriv_rmse, rule->m.deriv_rmse) << name;
  }
  // The missing echoes are held (the node's no_echo = no-sample): the row's filter refused them.
  const ScenarioResult us = run("ultrasonic-0cm");
  EXPECT_NE(us.find("qsmf")->spec.tuning.find("held"), std::string::npos);
  EXPECT_GT(us.find("qsmf")->run.rejected, 100u);
}

// The qsmf-auto row (issue 21) in every scenario: its range the tuner's searched range of the
// input, its F over time (Run::F) inside it and starting 7/8 of the way up it (log scale), and until its
// first switch its output is qsmf::Filter's at that F, started as the sim starts every row (at
// rest at zero), sample for sample.
TEST(SimRow, EveryScenarioHasAnAutoRowWithItsFOverTime) {
  for (const std::string& f : scenario_files(std::string(QSMF_SIM_DATA_DIR) + "/scenarios")) {
    Scenario s = load_scenario(f);
    const ScenarioResult r = evaluate(s);
    const FilterResult* a = r.find("qsmf-auto");
    ASSERT_NE(a, nullptr) << s.name;
    const qsmf::tune::FRange range = qsmf::tune::searched_F_range(r.trace.u, r.trace.T);
    const double F0 = std::pow(range.F_min, 0.125) * std::pow(range.F_max, 0.875);
    ASSERT_EQ(a->run.F.size(), r.trace.size()) << s.name;
    size_t first_switch = a->run.F.size();
    for (size_t k = 0; k < a->run.F.size(); ++k) {
      EXPECT_TRUE(a->run.F[k] >= range.F_min && a->run.F[k] <= range.F_max) << s.name << " " << k;
      if (a->run.F[k] != a->run.F[0] && first_switch == a->run.F.size()) first_switch = k;
    }
    EXPECT_DOUBLE_EQ(a->run.F[0], F0) << s.name;
    qsmf::Filter<double> fixed{{a->run.F[0], 4.0, r.trace.T}};
    for (size_t k = 0; k <= first_switch && k < r.trace.size(); ++k) {
      fixed.step(r.trace.u[k]);
      ASSERT_EQ(a->run.y[k], fixed.value()) << s.name << " sample " << k;
    }
  }
}

}  // namespace
