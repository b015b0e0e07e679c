#pragma once
// The filters the sim compares, behind one small interface, and the rules that tune them.
//
// Tuning rules (none of them looks at a score against the truth):
//   qsmf        the headline: F and alpha as a user gets them. A scenario that gives F (the
//               paper's F = 200 for its own figures) runs that F and its alpha; otherwise qsmf
//               runs qsmf::tune's choice from the noisy input alone (docs/tuning.md), given only
//               what a user knows about the sensor: its "no reading" values (the ultrasonic
//               no-echo value, a dropout's value), held (fed as NaN, refused) where the tuner
//               recommends it. The HIL node runs the same. Variants: double, float (qsmf-f32)
//               and q16.16 fixed point (qsmf-q16).
//   qsmf-truthF where the headline is tuned and the scenario has a truth: the comparators' own
//               qsmf, F = F_margin * max |d^2 truth/dt^2| (a rule that reads the truth, named
//               so) with the scenario's alpha (4). Where the headline is not tuned, the
//               comparators' qsmf is the headline.
//   ESDS-BE     qsmf::Filter with the comparators' qsmf's F and alpha = 1 (the paper's (22)).
//   ESDS-Euler  qsmf::EsdsEuler with the same F (forward Euler; the paper's FCM stands in).
//   BWF         2nd-order Butterworth whose cutoff makes its output as close as possible to
//               the comparators' qsmf's: minimum RMS difference to its output over the
//               evaluation window, over a log grid of 60 cutoffs from 0.01 Hz to 0.45/T, then
//               refined by golden-section search between the grid neighbours (the paper's own
//               criterion).
//   BWF-s       the same filter with its cutoff matched on smoothness instead: the cutoff at which
//               its output's roughness (RMS second difference, no truth needed) equals that
//               qsmf's, by bisection in log(cutoff) (the comparison "lag at matched smoothness").
//   median-N    N = 2L + 1, L = the 95th percentile of the longest burst (impulse or dropout)
//               length the scenario's noise can produce (1 when it has none), at most 63.
//   1euro       d_cutoff = 1 Hz (its authors' default); min_cutoff and beta minimise the RMS
//               difference to that qsmf's output like BWF's cutoff (24 x 13 grid).
//   qsmf-tuned  where the headline is the scenario's F: qsmf with qsmf::tune's choice, as above.
//   kalman      the constant-velocity Kalman filter on the input, its ratio from the input alone
//               (qsmf::tune::kalman_ratio: the innovations' likelihood over the samples the
//               tuner's mask keeps); the "no reading" values are held (fed as NaN).
//   qsmf+kalman the velocity stage (qsmf/velocity_stage.hpp): the tuner's qsmf, then the Kalman
//               filter with that ratio on its x1; its derivative is the Kalman filter's velocity.
//   qsmf-tuned-d qsmf with the tuner's choice for the objective derivative: F and alpha for x2.
//   qsmf-auto   qsmf::AutoFilter (the registry's kind auto, as qsmf-filter --F auto runs it): F
//               chosen while it runs, in the range qsmf::tune would search on the input
//               (searched_F_range), from qsmf::auto_start_F of it, alpha 4; the input fed raw.
//               Its F over time is Run::F (the trace CSV's F_qsmf-auto, plotted).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace qsmf::sim {

class SimFilter {
 public:
  virtual ~SimFilter() = default;
  virtual double step(double u) = 0;
  virtual double derivative() const = 0;
  virtual uint64_t rejected() const = 0;
  // The F the filter runs at now where it chooses its own (qsmf-auto), else 0.
  virtual double live_F() const { return 0; }
};

struct FilterSpec {
  std::string
      name;  // qsmf, qsmf-f32, qsmf-q16, qsmf-truthF, ESDS-BE, ESDS-Euler, BWF, median-N, ...
  std::string tuning;  // the parameters as chosen, for the table
  std::function<std::unique_ptr<SimFilter>()> make;
};

struct Run {
  std::vector<double> y, dy;
  uint64_t rejected = 0;
  std::vector<double>
      F{};  // the live F after each sample, for a filter that chooses it; else empty
};

Run run_filter(SimFilter& f, const std::vector<double>& u);

// Constructors with the parameters given (they throw std::invalid_argument on a bad status).
FilterSpec qsmf_double(double F, double alpha, double T);
FilterSpec qsmf_float(double F, double alpha, double T);
FilterSpec qsmf_q16(double F, double alpha, double T);
FilterSpec esds_be(double F, double T);
FilterSpec esds_euler(double F, double T);
FilterSpec butterworth(double cutoff_hz, double T);
FilterSpec butterworth_float(double cutoff_hz, double T);
FilterSpec butterworth_q16(double cutoff_hz, double T);
FilterSpec median(uint32_t N, double T);
FilterSpec one_euro(double min_cutoff, double beta, double d_cutoff, double T);
// A qsmf row's parameters: F, alpha, and the input values it holds (refused, as the node's
// no_echo = no-sample does) instead of filtering them.
struct QsmfChoice {
  double F = 0, alpha = 4;
  std::vector<double> held;
};
// qsmf::tune's choice from the noisy input alone, given the sensor's "no reading" values (held
// where the tuner recommends it). Throws qsmf::tune::Error where the tuner cannot work with it.
// With for_derivative, the choice for the objective derivative (F and alpha for x2).
QsmfChoice tuned_choice(const std::vector<double>& u, double T,
                        const std::vector<double>& sentinels, bool for_derivative = false);
// A qsmf row in double with these parameters (its held values fed as NaN), named `name`.
FilterSpec qsmf_row(const std::string& name, const QsmfChoice& q, double T);
FilterSpec kalman(double ratio, double T);
FilterSpec velocity_stage(double F, double alpha, double T, double ratio);
// qsmf-auto (above). Throws qsmf::tune::Error where the tuner reads no range from u.
FilterSpec auto_row(const std::vector<double>& u, double T);
// kalman and qsmf+kalman (above), in that order. Throws qsmf::tune::Error as tuned_choice does.
std::vector<FilterSpec> kalman_tuned(const std::vector<double>& u, double T,
                                     const std::vector<double>& sentinels);

struct TuneInput {
  const std::vector<double>* u;
  double T;
  QsmfChoice qsmf;  // the headline row qsmf and its float and fixed-point rows
  // The comparators' qsmf (ESDS at its F, BWF, BWF-s and 1euro matched to its output): the
  // headline (reference_name empty), or its own row of that name with these parameters.
  std::string reference_name;
  QsmfChoice reference;
  bool tuned_row = false;  // add qsmf-tuned (the headline is not the tuner's choice)
  size_t eval_from;        // evaluation window start (sample index)
  uint32_t longest_burst;  // 95th percentile burst length of the noise (0: no impulsive noise)
  std::vector<double> sentinels;  // the sensor's "no reading" values, for qsmf-tuned
};

struct Bank {
  std::vector<FilterSpec> filters;
  double bwf_cutoff = 0;
  double bwf_smooth_cutoff = 0;
  double euro_min_cutoff = 0, euro_beta = 0;
  uint32_t median_N = 0;
};

// The whole comparison set, tuned by the rules above.
Bank make_bank(const TuneInput& in);

}  // namespace qsmf::sim
