#pragma once
// The channel bank's rows of qsmf-bench (bench_bank.cpp): throughput per channel-sample of
// qsmf::Bank against N scalar Filters, a vectorised biquad bank and the one-square-root floor,
// and single-channel latency against the latency floor and a plain biquad on each input class.
namespace qsmf::bench {

void register_bank_rows();

// "native" when this binary was built with -march=native (qsmf-bench-native), else "default":
// ratios.py picks the bar that applies (2.5x the floor native, 3x at the default flags).
extern const char* const build_flags;

}  // namespace qsmf::bench
