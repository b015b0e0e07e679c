#pragma once
// Truth signals as a sequence of segments, each continuing from where the previous one ended:
//   set V                jump to V (zero duration: a step)
//   hold D               stay for D seconds
//   ramp TO D            straight line to TO in D seconds
//   minjerk TO D         minimum-jerk point-to-point move to TO in D seconds (smooth: zero
//                        velocity and acceleration at both ends)
//   sine AMP FREQ D [PHASE_DEG]   AMP*sin(2 pi FREQ t + PHASE) added to the current level
//   chirp AMP F0 F1 D    linear chirp from F0 to F1 Hz added to the current level
// Every segment gives the value and its first two time derivatives analytically, so the metrics
// score derivatives against the exact velocity and the tuning rule knows the largest acceleration.
#include <string>
#include <vector>

namespace qsmf::sim {

enum class SegKind { set, hold, ramp, minjerk, sine, chirp };

struct Segment {
  SegKind kind;
  double to = 0;     // set/ramp/minjerk: target level
  double amp = 0;    // sine/chirp
  double f0 = 0;     // sine: frequency; chirp: start frequency (Hz)
  double f1 = 0;     // chirp: end frequency
  double phase = 0;  // sine: radians
  double duration = 0;
  double t0 = 0;     // filled by Signal: start time
  double start = 0;  // filled by Signal: level at the start
};

struct Sample3 {
  double x;  // value
  double v;  // first derivative
  double a;  // second derivative
};

class Signal {
 public:
  Signal() = default;
  // Parses "set 56; hold 3; minjerk 30 8" (segments separated by ';' or newlines). Throws
  // std::invalid_argument naming the segment and what is wrong.
  static Signal parse(const std::string& text);
  void add(Segment s);

  double duration() const { return end_t_; }
  double end_value() const { return end_x_; }
  Sample3 at(double t) const;
  const std::vector<Segment>& segments() const { return segs_; }
  // Largest |second derivative| over the continuous parts, sampled every dt (jumps excluded:
  // no finite acceleration bound can follow a step).
  double max_abs_accel(double dt) const;
  double max_abs_jerk(double dt) const;

 private:
  static double end_x_at(const Segment& s);
  std::vector<Segment> segs_;
  double end_t_ = 0;
  double end_x_ = 0;
};

// Minimum-jerk shape s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 and its derivatives, tau in [0, 1].
Sample3 minjerk_shape(double tau);

}  // namespace qsmf::sim
