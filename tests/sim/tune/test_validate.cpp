// The validation's own machinery (sim/tune/validate): recordings are deterministic and differ
// between classes, and the oracle's fast sums equal the RMSE of the filter run on its own.
#include <gtest/gtest.h>

#include <cmath>

#include "qsmf/tune/score.hpp"
#include "recordings.hpp"
#include "validate.hpp"

namespace {

using namespace qsmf::tune;
using namespace qsmf::tune::validate;

TEST(Recordings, AreDeterministicAndEachClassHasItsOwn) {
  const RecordingClass& a = *find_class("ultrasonic-0cm");
  const RecordingClass& b = *find_class("ultrasonic-80cm");
  const Recording r1 = make_recording(a, 3), r2 = make_recording(a, 3), r3 = make_recording(b, 3);
  EXPECT_EQ(r1.trace.u, r2.trace.u);
  EXPECT_EQ(r1.trace.truth, r2.trace.truth);
  EXPECT_NE(r1.trace.truth, r3.trace.truth);
  EXPECT_EQ(find_class("no-such-class"), nullptr);
  for (const RecordingClass& c : classes()) {
    const Recording r = make_recording(c, 1);
    EXPECT_GT(r.trace.size(), 2000u) << c.name;
    EXPECT_TRUE(r.trace.has_truth()) << c.name;
  }
}

TEST(Validate, TheOracleSumsAreTheFilterRunOnItsOwn) {
  const Recording r = make_recording(*find_class("dropouts"), 2);
  const Row row = qsmf::tune::validate::validate(r);
  for (const Setting& s : {row.oracle, row.oracle_raw, row.tuned}) {
    std::vector<SampleClass> cls(r.trace.size(), SampleClass::kept);
    for (size_t k = 0; k < cls.size(); ++k)
      if (r.trace.u[k] == 0.0) cls[k] = SampleClass::sentinel;
    const std::vector<double> y = run_filter(r.trace.u, cls, r.trace.T, {s.F, s.alpha, s.hold});
    EXPECT_NEAR(rmse_after_warmup(y, r.trace.truth) / s.rmse, 1.0, 1e-12);
  }
  EXPECT_TRUE(row.oracle.hold);  // dropouts are better held
  EXPECT_LT(row.oracle.rmse, row.oracle_raw.rmse);
  EXPECT_GE(row.ratio(), 0.99);
}

}  // namespace
