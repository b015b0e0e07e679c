#pragma once
// Steps: where the level (the tuner's estimate of the truth, mask.hpp) jumps within one sample by
// many of its robust deviations and stays there, flat on both sides, with no reading on the way.
// A setpoint, a sensor switching surfaces or a load change does that; the truth's derivative is
// then 0 on both sides, and the jump itself is a discontinuity, which no velocity estimate should
// report. x2's reference (reference.hpp) is therefore computed on the readings with every step
// taken out (without_steps): without that it reads a jump J as a velocity J/T spread over its
// width, and the derivative's score then prefers the velocity that follows the jump, the worst one
// by the truth (docs/tuning.md, steps-spikes). A real move made within 4 samples (a fast
// actuator sampled slowly) is taken for a step too: its velocity is then underestimated. A jump
// and its return within about 17 samples (a pulse) are not found: the sides are not flat.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace qsmf::tune {

struct Step {
  size_t at = 0;      // the first sample after the jump
  double jump = 0;    // the level after minus the level before
  double before = 0;  // the levels either side
  double after = 0;
  size_t lo = 0, hi = 0;  // the samples [lo, hi) the jump was placed among
};

// The steps of a recording, in order: u = the samples (NaN where none), kept = 1 for a reading,
// level and scale as the mask has them (all of one length), half = the
// level's median half window, lattice = the kept values' quantisation step (0: none). A step is a
// change of the level across 2 half + 2 samples of more than 8 scale and 4 lattice steps, made
// for at least half within 3 samples, with the level on either side moving by at most a fifth of
// it over the 2 half + 2 samples before and after, and at most one reading among the 2 half
// samples around it lying between the two sides (more than max(3 scale, lattice / 2) from each;
// a reading or a flagged sample: a fast move's readings are flagged as often).
std::vector<Step> find_steps(std::span<const double> u, std::span<const uint8_t> kept,
                             std::span<const double> level, double scale, double lattice,
                             size_t half);

// y with every step's jump subtracted from the samples at and after it (steps in order, as
// find_steps gives them; kept empty or of y's length). With `kept` (1 for a
// reading), the samples that are not readings among a step's [lo, hi) first take the level of
// their side: the mask flags the readings at a jump as impulses more often than not (the wide
// median lags it), and the level interpolated across them runs up the jump, which would leave
// half of it in one sample.
std::vector<double> without_steps(std::span<const double> y, std::span<const Step> steps,
                                  std::span<const uint8_t> kept = {});

}  // namespace qsmf::tune
