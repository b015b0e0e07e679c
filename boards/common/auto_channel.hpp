#pragma once
// The auto-tuned channel of the scenario firmware (qsmf/auto_filter.hpp): its parameters from a
// scenario's, in one place for the firmware and for the host test that recomputes its outputs.
// It starts 16 times above the scenario's F, so that it must switch within the scenario (the
// counts then include the samples that judge and switch), in a range of 1000 either way. A
// memory of 400 periods: an epoch of 100 samples, windows of 50, so the 2000-sample scenarios
// see about 20 rounds (K = 4) or 10 (K = 8). K = 4 on a ladder of ratio 4, K = 8 of ratio 2, as
// tests/core/test_auto_filter.cpp runs them; and the channel as AutoParams leave the search,
// AutoSearch::automatic (the hill search for the objective value), from K = 8's parameters.
#include <stddef.h>

#include "qsmf/auto_filter.hpp"
#include "qsmf/fixed_auto_filter.hpp"
#include "qsmf/fixed_filter.hpp"

namespace qsmf::board {

template <size_t K> constexpr AutoParams<float> auto_channel_params(const Params<float>& p) {
  AutoParams<float> a{{16.0f * p.F, p.alpha, p.T}, p.F / 1000.0f, p.F * 1000.0f};
  a.ratio = K == 4 ? 4.0f : 2.0f;
  a.memory_s = 400.0f * p.T;
  a.search = AutoSearch::ladder;
  return a;
}

constexpr AutoParams<float> auto_channel_default_params(const Params<float>& p) {
  AutoParams<float> a = auto_channel_params<8>(p);
  a.search = AutoSearch::automatic;  // AutoParams' default
  return a;
}

// The fixed-point channel (qsmf/fixed_auto_filter.hpp, q16_16): the same, within what q16_16
// holds at the scenario's T ((alpha + 1) F T^2 below 4 units: the extreme scenario, at 3 units
// already, starts at its F and may only go down) and a range of 32 either way, which the grid's
// 24 levels hold for both ladders.
template <size_t K>
constexpr AutoParams<double> fixed_auto_channel_params(const Params<double>& p) {
  double F_max = 32.0 * p.F;
  while (F_max > p.F &&
         FixedCoeffs<q16_16>{Params<double>{F_max, p.alpha, p.T}}.status() != Status::ok)
    F_max = F_max / 2.0;
  AutoParams<double> a{{16.0 * p.F < F_max ? 16.0 * p.F : F_max, p.alpha, p.T}, p.F / 32.0, F_max};
  a.ratio = K == 4 ? 4.0 : 2.0;
  a.memory_s = 400.0 * p.T;
  return a;
}

}  // namespace qsmf::board
