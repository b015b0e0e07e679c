#pragma once
// qsmf-filter's clock for time-stamped samples (--time-column; --candump with --T
// from-timestamps), one rule for both readers and the playground: the first sample the filter
// takes steps with T (the filter starts there); each later one steps over the time since the last
// sample the filter took, so a refused sample's interval is not lost; an interval that is not
// > 0 (a repeated or earlier stamp) gives -1, which the filter refuses and counts, as it refuses
// any dt <= 0 (time did not pass, so there is no step to take).
// Stamps are ticks of 1 / per_second s: seconds for a CSV's time column, whole microseconds for
// a log (exact in a double, so the interval is the log's integer one).
namespace qsmf::cli {

class StepClock {
 public:
  explicit StepClock(double per_second = 1) : per_second_(per_second) {}
  // The dt to step the sample stamped t with, for Runner::step: 0 means a step of T.
  double dt(double t) const {
    if (!have_last_) return 0.0;
    const double d = t - last_;
    return d > 0 ? d / per_second_ : -1.0;
  }
  // The filter took the sample stamped t.
  void taken(double t) {
    have_last_ = true;
    last_ = t;
  }

 private:
  double per_second_;
  bool have_last_ = false;
  double last_ = 0;
};

}  // namespace qsmf::cli
