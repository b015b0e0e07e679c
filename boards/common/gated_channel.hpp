#pragma once
// The gated stage of the scenario firmware (qsmf/gated_stage.hpp): its parameters from a
// scenario's, in one place for the firmware and for the host test that recomputes its outputs.
// The scenario's F, alpha and T for qsmf, the gate the scenario names (gen_scenarios.py: wide
// enough for the readings' noise, narrow enough that its dropouts, glitches and steps fall
// outside, so that both branches run), and one ratio for all: the Kalman filter's update has no
// data-dependent branch, so the ratio does not change a count.
#include "qsmf/gated_stage.hpp"
#include "qsmf/params.hpp"

namespace qsmf::board {

inline constexpr float gated_channel_ratio = 1e4f;  // 1/s^2, as the velocity stage's

constexpr GatedStageParams<float> gated_channel_params(const Params<float>& p, double gate) {
  return GatedStageParams<float>{p, gated_channel_ratio, float(gate)};
}

// The clamp that keeps the Kalman filter's state within max_state, which no scenario reaches:
// the stage at rest at 0 with v = 3/4 max_state (reset(0, x2)), then two samples outside the
// gate: the first coast takes x to 3/4 max_state, the second beyond it, clamped.
constexpr float gated_clamp_x2(float T) { return 0.75f * GatedStage<float>::max_state / T; }
inline constexpr float gated_clamp_u = 1.0f;

}  // namespace qsmf::board
