// qsmf-sim's qsmf-tuned and qsmf-tuned-d rows: in every scenario's table, their parameters from
// the noisy input alone (and the sensor's "no reading" value), and on the scenarios the README
// recommends qsmf for, closer to the truth (x1, and x2 for qsmf-tuned-d) than the sim's own F
// rule.
#include <gtest/gtest.h>

#include <string>

#include "qsmf/sim/evaluate.hpp"
#include "qsmf/sim/scenario.hpp"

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
    const FilterResult* t = r.find("qsmf-tuned");
    ASSERT_NE(t, nullptr) << s.name;
    EXPECT_EQ(t->spec.name, "qsmf-tuned");
    EXPECT_EQ(t->run.y.size(), r.trace.size()) << s.name;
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
    const FilterResult* rule = r.find("qsmf");
    const FilterResult* tuned = r.find("qsmf-tuned");
    ASSERT_TRUE(rule && tuned) << name;
    EXPECT_LT(tuned->m.rmse, rule->m.rmse) << name;
  }
  // The objective derivative's row: x2 closer to the truth's derivative than the value's row and
  // than the rule, where qsmf is recommended (docs/tuning.md, the qsmf-sim table).
  for (const char* name : {"ultrasonic-0cm", "ultrasonic-80cm", "bursts-dense", "dropouts",
                           "encoder", "encoder-angle"}) {
    const ScenarioResult r = run(name);
    const FilterResult* rule = r.find("qsmf");
    const FilterResult* tuned = r.find("qsmf-tuned");
    const FilterResult* d = r.find("qsmf-tuned-d");
    ASSERT_TRUE(rule && tuned && d) << name;
    EXPECT_LT(d->m.deriv_rmse, tuned->m.deriv_rmse) << name;
    EXPECT_LT(d->m.deriv_rmse, rule->m.deriv_rmse) << name;
  }
  // The missing echoes are held (the node's no_echo = no-sample): the row's filter refused them.
  const ScenarioResult us = run("ultrasonic-0cm");
  EXPECT_NE(us.find("qsmf-tuned")->spec.tuning.find("held"), std::string::npos);
  EXPECT_GT(us.find("qsmf-tuned")->run.rejected, 100u);
}

}  // namespace
