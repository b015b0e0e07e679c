#pragma once
// A recording with time stamps (a serial logger's, jittered) onto the one period the tuner scores
// at. Why one period: every candidate runs through the filter at its period T (the chosen F is
// for that T), and the references the scores compare with (reference.hpp) weigh the readings by
// their position, which assumes them equally spaced. So the tuner takes T as the median interval
// (or the one given), holds (NaN) the periods missing in gaps of 1.5 T or more, and says how much
// the intervals jitter; the filter itself then steps over the measured dt (qsmf-filter
// --time-column, qsmf.filter(t=...)), which its step(u, dt) handles exactly. The readings are
// interpolated onto the grid t0 + j T (a straight line between two readings; the nearer sample
// where either is NaN or a sentinel, so that a sentinel stays one; NaN, held, in gaps of 1.5 T or
// more): placing them one per period instead would warp the time by the intervals' accumulated
// jitter, a random walk.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "qsmf/tune/tune.hpp"

namespace qsmf::tune {

struct OnPeriod {
  std::vector<double> u;  // one sample per period, NaN for the held ones
  Timing timing;
};

// Throws Error naming the sample (from 0) where t is not finite or not after the one before, or
// if fewer than two samples leave no interval and no T is given.
OnPeriod on_period(std::span<const double> t, std::span<const double> u,
                   std::optional<double> T = std::nullopt, std::span<const double> sentinels = {});

// on_period, then tune(); the result's timing is set, and a warning says how much the intervals
// jitter where they do (more than 5 %) and how many periods the gaps held.
Result tune(std::span<const double> t, std::span<const double> u, std::optional<double> T,
            const Options& options);

}  // namespace qsmf::tune
