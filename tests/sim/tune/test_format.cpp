// The result's text forms (qsmf/tune/format.hpp). The JSON is parsed by Python's json module in
// tests/tools/test_qsmf_tune.py; here: the numbers round-trip, NaN becomes null, strings are
// escaped, and the ini lines read back as the result's numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "qsmf/sim/rng.hpp"
#include "qsmf/tune/format.hpp"

namespace {

using namespace qsmf::tune;

TEST(Shortest, ReadsBackExactlyAndHasNoNeedlessExponent) {
  qsmf::sim::Rng rng(1);
  for (int i = 0; i < 20000; ++i) {
    const double m = rng.uniform() - 0.5;  // one draw per statement: argument order is unspecified
    const double x = std::ldexp(m, int(rng.below(120)) - 60);
    const std::string s = shortest(x);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), x) << s;
  }
  EXPECT_EQ(shortest(5800), "5800");
  EXPECT_EQ(shortest(0.01), "0.01");
  EXPECT_EQ(shortest(134300), "134300");
  EXPECT_EQ(shortest(1.5), "1.5");
}

Result sample() {
  Result r;
  r.F = 140.4;
  r.alpha = 2;
  r.T = 0.01;
  r.sentinels_given = true;
  r.hold_sentinels = true;
  r.diag.expected_rmse = 0.116;
  r.diag.noise_rho1 = std::nan("");
  r.warnings = {"a \"quoted\" word\tand a tab"};
  return r;
}

TEST(Json, HasTheNumbersNullForNaNAndEscapedStrings) {
  const std::string j = to_json(sample());
  EXPECT_EQ(j.rfind("{\"F\": 140.4, \"alpha\": 2, \"T\": 0.01, \"hold_sentinels\": true, ", 0), 0u)
      << j;
  EXPECT_NE(j.find("\"noise_rho1\": null"), std::string::npos) << j;
  EXPECT_NE(j.find("\"a \\\"quoted\\\" word\\u0009and a tab\""), std::string::npos) << j;
  EXPECT_EQ(j.back(), '\n');
  Result no_sentinels = sample();
  no_sentinels.sentinels_given = false;
  EXPECT_EQ(to_json(no_sentinels).find("hold_sentinels"), std::string::npos);
}

TEST(Ini, HasTheChannelLines) {
  const std::string s = to_ini(sample());
  EXPECT_NE(s.find("\nF = 140.4\nalpha = 2\nT = 0.01\n"), std::string::npos) << s;
  EXPECT_NE(s.find("no_echo = no-sample"), std::string::npos) << s;
}

TEST(Text, GivesACommandThatHoldsTheSentinels) {
  const std::string s = to_text(sample(), {{0.0, 80.0}, ""});
  EXPECT_NE(
      s.find(
          "awk '{ print ($1 == 0 || $1 == 80) ? \"nan\" : $1 }' RECORDING | qsmf-filter --F 140.4 "
          "--alpha 2 --T 0.01"),
      std::string::npos)
      << s;
  EXPECT_NE(s.find("warning    a \"quoted\""), std::string::npos) << s;
}

}  // namespace
