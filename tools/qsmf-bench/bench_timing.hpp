#pragma once
// What every qsmf-bench row shares: the time stamp counter, the fastest-block measure and the
// counters each row reports (see bench_filters.cpp for what they mean).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstddef>
#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

#include "qsmf/q.hpp"

namespace qsmf::bench {

// Samples per benchmark iteration (one "block"): 64 KiB of float in and out, L2-resident.
constexpr std::size_t samples_per_iteration = 16384;

inline uint64_t ticks() {
#if defined(__x86_64__) || defined(__i386__)
  return __rdtsc();
#else
  return uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

template <class S> S from_double(double x) {
  if constexpr (qsmf::is_q<S>)
    return S::from_double(x);
  else
    return static_cast<S>(x);
}

// items_per_second counts samples (channel-samples for a bank); tsc/sample is wall-clock ticks
// over the whole run, tsc_min/sample the fastest block's ticks per sample.
inline void report(benchmark::State& st, uint64_t tsc, uint64_t tsc_min_block) {
  const double samples = double(st.iterations()) * double(samples_per_iteration);
  st.SetItemsProcessed(int64_t(samples));
  st.counters["tsc/sample"] = benchmark::Counter(double(tsc) / samples);
  st.counters["tsc_min/sample"] =
      benchmark::Counter(double(tsc_min_block) / double(samples_per_iteration));
}

// Ticks of the fastest block so far.
struct MinBlock {
  uint64_t best = ~uint64_t{0};
  uint64_t start = 0;
  void begin() { start = ticks(); }
  void end() {
    const uint64_t t = ticks() - start;
    if (t < best) best = t;
  }
};

// Runs `block` (one iteration's samples) under the benchmark loop and reports the counters.
template <class Block> void run_blocks(benchmark::State& st, Block&& block) {
  MinBlock best;
  const uint64_t t0 = ticks();
  for (auto _ : st) {
    best.begin();
    block();
    benchmark::ClobberMemory();
    best.end();
  }
  report(st, ticks() - t0, best.best);
}

}  // namespace qsmf::bench
