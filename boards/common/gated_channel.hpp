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

}  // namespace qsmf::board
