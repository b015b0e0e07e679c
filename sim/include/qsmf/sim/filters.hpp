#pragma once
// The filters the sim compares, behind one small interface, and the rules that tune them.
//
// Tuning rules (none of them looks at a score against the truth):
//   qsmf        F from the scenario (a number, or F_margin * max |d^2 truth/dt^2|), alpha = 4
//               unless the scenario says otherwise. Variants: double, float, q16.16 fixed point.
//   ESDS-BE     qsmf::Filter with the same F and alpha = 1 (the paper's (22)).
//   ESDS-Euler  qsmf::EsdsEuler with the same F (forward Euler; the paper's FCM stands in).
//   BWF         2nd-order Butterworth whose cutoff makes its output as close as possible to
//               qsmf's: minimum RMS difference to the qsmf (double) output over the evaluation
//               window, over a log grid of 60 cutoffs from 0.01 Hz to 0.45/T, then refined by
//               golden-section search between the grid neighbours (the paper's own criterion).
//   BWF-s       the same filter with its cutoff matched on smoothness instead: the cutoff at which
//               its output's roughness (RMS second difference, no truth needed) equals qsmf's,
//               by bisection in log(cutoff) (the comparison "lag at matched smoothness").
//   median-N    N = 2L + 1, L = the 95th percentile of the longest burst (impulse or dropout)
//               length the scenario's noise can produce (1 when it has none), at most 63.
//   1euro       d_cutoff = 1 Hz (its authors' default); min_cutoff and beta minimise the RMS
//               difference to qsmf's output like BWF's cutoff (24 x 13 grid).
//   qsmf-tuned  qsmf with F and alpha from qsmf::tune on the noisy input alone (docs/tuning.md),
//               given only what a user knows about the sensor: its "no reading" values (the
//               ultrasonic no-echo value, a dropout's value); those samples are held (fed as
//               NaN) where the tuner recommends it.
//   qsmf-tuned-d the same with the objective derivative: F and alpha for x2 (its d_rmse).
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
};

struct FilterSpec {
  std::string name;    // qsmf, qsmf-f32, qsmf-q16, ESDS-BE, ESDS-Euler, BWF, median-N, 1euro
  std::string tuning;  // the parameters as chosen, for the table
  std::function<std::unique_ptr<SimFilter>()> make;
};

struct Run {
  std::vector<double> y, dy;
  uint64_t rejected = 0;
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
// qsmf-tuned (above), or qsmf-tuned-d with the objective derivative. Throws qsmf::tune::Error
// where the tuner cannot work with the input.
FilterSpec qsmf_tuned(const std::vector<double>& u, double T, const std::vector<double>& sentinels,
                      bool for_derivative = false);

struct TuneInput {
  const std::vector<double>* u;
  double T;
  double F, alpha;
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
