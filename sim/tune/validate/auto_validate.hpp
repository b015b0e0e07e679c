#pragma once
// qsmf::AutoFilter against the truth (issue 21), three ways:
//  - changing recordings (auto_recordings.hpp): in each regime, after a settling window, its
//    RMSE against the best fixed (F, alpha) for that regime alone (a grid that sees that regime's
//    truth), and the same for the best single fixed (F, alpha) of the whole recording (which sees
//    the truth too); a recording's figure is its worst regime;
//  - stationary recordings (recordings.hpp): its RMSE after the warm-up against the offline
//    tuner's (qsmf::tune, objective value) on the same recording;
//  - started 100 times too high or too low: how long until it stays within 1.10 of the offline
//    choice's error.
// AutoFilter<double, 8> starts as qsmf-filter --F auto does: at the first sample it accepts, at
// rest, at qsmf::auto_start_F of the tuner's searched range [F_min, F_max] (which is also its
// range), with its default ratio, memory and margin; sentinels are held.
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "auto_recordings.hpp"
#include "qsmf/auto_filter.hpp"
#include "recordings.hpp"

namespace qsmf::tune::validate {

struct AutoOptions {
  double memory_s = 10;        // AutoParams::memory_s
  double memory_fraction = 0;  // > 0: memory_s is this fraction of each recording's length
  double settle = 0.05;        // the settling window after the start and after a change: a fraction
                               // of the recording
  // The start F: this far from F_min to F_max on a log scale; < 0: as the front ends start it,
  // qsmf::auto_start_F (7/8 of the way for the value, half-way for the derivative).
  double start = -1;
  // The objective derivative: AutoFilter scores x2, and every RMSE here is x2's against the
  // truth's derivative (the regimes' best fixed are x2's best, the offline tuner's choice is
  // qsmf-tune --objective derivative's x2).
  bool derivative = false;
  // alpha chosen too (AutoParams::adapt_alpha, qsmf-filter --alpha auto), from 4.
  bool adapt_alpha = false;
  // AutoParams::search (qsmf-auto-validate --search): automatic, as AutoParams default it.
  AutoSearch search = AutoSearch::automatic;
};

struct Regime {
  size_t from = 0, to = 0;  // the samples judged: [from, to)
  double auto_rmse = 0;
  double best_rmse = 0, best_F = 0, best_alpha = 0;  // the regime's own best fixed
  double best_at_alpha = 0, best_F_at_alpha = 0;     // ... at AutoFilter's alpha
  double single_rmse = 0;                            // the whole recording's best fixed
};

struct ChangingRow {
  std::string cls;
  uint64_t seed = 0;
  double T = 0;
  std::vector<Regime> regimes;
  double single_F = 0, single_alpha = 0;
  double start_F = 0;
  unsigned switches = 0;
  std::vector<std::pair<double, double>> F_trace;  // (time s, live F) at the start and each switch
  double auto_worst() const;                       // max over regimes of auto_rmse / best_rmse
  double single_worst() const;                     // max over regimes of single_rmse / best_rmse
};

ChangingRow validate_changing(const ChangingRecording& r, const AutoOptions& o = {});

struct StationaryRow {
  std::string cls;
  uint64_t seed = 0;
  bool recommended = false;
  double seconds = 0;   // the recording's length
  double memory_s = 0;  // AutoFilter's memory on it
  // Both RMSEs are taken from here (s): after the tenth of the recording the offline tuner's
  // table leaves out, and after three of AutoFilter's memories (its warm-up: the first epoch
  // settles the noise estimate, a switch needs two more). NaN ratios where that leaves less than
  // half the recording.
  double from_s = 0;
  double auto_rmse = 0, tuned_rmse = 0;
  double tuned_F = 0, auto_F = 0;  // the offline choice; AutoFilter's F at the end
  double tuned_alpha = 0;
  unsigned switches = 0;
  // Started at tuned_F x 100 and / 100: the first time (s) from which its RMSE over the rest of
  // the recording stays within 1.10 of the offline choice's over the same samples (NaN: never).
  double converge_high_s = 0, converge_low_s = 0;
  double ratio() const { return from_s <= seconds / 2 ? auto_rmse / tuned_rmse : std::nan(""); }
};

StationaryRow validate_stationary(const Recording& r, const AutoOptions& o = {});

}  // namespace qsmf::tune::validate
