// qsmf-bench-tune: how long qsmf::tune takes on 10^5 samples (issue 10 asks <= 1 s on this
// 2-core machine), and the cost of its one hot loop, score_candidates, per sample and candidate.
// Run it in a Release/RelWithDebInfo build:
//   build/<dir>/bin/qsmf-bench-tune --benchmark_repetitions=5
// Each tune benchmark also times one plain qsmf::Filter<double> pass over the same samples in the
// same iteration and reports the ratio of the two CPU times (filter_passes): the baseline
// measured in the same run. The table in docs/tuning.md uses Google Benchmark's CPU time.
#include <benchmark/benchmark.h>
#include <time.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "bench_signal.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/tune/mask.hpp"
#include "qsmf/tune/score.hpp"
#include "qsmf/tune/tune.hpp"

namespace {

constexpr double T = 0.001;
constexpr double sentinel = 5.0;  // outside the signal's range (+-1.5)

// The bench signal (a sine with steps, Gaussian noise, 3 % outliers at T = 1 ms); with
// `dropouts`, 1 % of the samples start a burst of 1-4 samples that read the sentinel.
std::vector<double> recording(size_t n, bool dropouts) {
  std::vector<double> u = qsmf::bench::noisy_impulsive(n, 0x7E57'0F'7E57ull);
  if (dropouts)
    for (size_t k = 0; k < n; ++k)
      if (std::fmod(std::sin(double(k) * 12.9898) * 43758.5453, 1.0) > 0.99)  // deterministic
        for (size_t j = 0; j < 1 + k % 4 && k < n; ++j) u[k++] = sentinel;
  return u;
}

// This thread's CPU time: on a machine shared with other builds, wall time mostly measures them.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double filter_pass_seconds(const std::vector<double>& u) {
  qsmf::Filter<double> f{{200.0, 4.0, T}};
  const double t0 = cpu_seconds();
  double s = 0;
  for (double x : u) s += f.step(x);
  benchmark::DoNotOptimize(s);
  return cpu_seconds() - t0;
}

void tune_bench(benchmark::State& st, bool dropouts,
                qsmf::tune::Objective objective = qsmf::tune::Objective::value,
                bool gated_stage = true) {
  const std::vector<double> u = recording(size_t(st.range(0)), dropouts);
  qsmf::tune::Options o;
  o.objective = objective;
  o.gated_stage = gated_stage;
  if (dropouts) o.sentinels = {sentinel};
  double tune_s = 0, pass_s = 0;
  size_t candidates = 0;
  for (auto _ : st) {
    const double t0 = cpu_seconds();
    const qsmf::tune::Result r = qsmf::tune::tune(u, T, o);
    tune_s += cpu_seconds() - t0;
    benchmark::DoNotOptimize(r.F);
    candidates = r.diag.candidates;
    pass_s += filter_pass_seconds(u);
  }
  st.counters["candidates"] = double(candidates);
  st.counters["filter_passes"] = tune_s / pass_s;
  st.counters["ns_per_sample_candidate"] =
      1e9 * tune_s / double(st.iterations()) / double(u.size()) / double(candidates);
}

void score_bench(benchmark::State& st) {
  const std::vector<double> u = recording(size_t(st.range(0)), false);
  const qsmf::tune::Mask m = qsmf::tune::make_mask(u, {});
  qsmf::tune::ScoreSetup s{u, T, m.cls, m.level, u.size() / 10, u.size()};
  std::vector<qsmf::tune::Candidate> c;
  for (int i = 0; i < 64; ++i)
    c.push_back({200.0 * std::pow(10.0, (i - 32) / 16.0), 1.0 + (i % 4), false});
  std::vector<qsmf::tune::CandidateSums> out(c.size());
  for (auto _ : st) {
    qsmf::tune::score_candidates(s, c, out);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * int64_t(u.size()) * int64_t(c.size()));
}

void filter_bench(benchmark::State& st) {
  const std::vector<double> u = recording(size_t(st.range(0)), false);
  for (auto _ : st) benchmark::DoNotOptimize(filter_pass_seconds(u));
  st.SetItemsProcessed(int64_t(st.iterations()) * int64_t(u.size()));
}

BENCHMARK_CAPTURE(tune_bench, raw, false)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tune_bench, sentinels, true)->Arg(100000)->Unit(benchmark::kMillisecond);
// The objectives derivative and both (issue 20): x2's reference and its width are chosen once,
// then the same search scores x2 (both runs the two searches and a fine pass between them).
BENCHMARK_CAPTURE(tune_bench, derivative, false, qsmf::tune::Objective::derivative)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tune_bench, derivative_sentinels, true, qsmf::tune::Objective::derivative)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);
// Without the gated stage's search (Options::gated_stage false: a fixed-point node channel), for
// its cost.
BENCHMARK_CAPTURE(tune_bench, derivative_ungated, false, qsmf::tune::Objective::derivative, false)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tune_bench, both, false, qsmf::tune::Objective::both)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(score_bench)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(filter_bench)->Arg(100000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
