// qsmf-bench: time per sample of qsmf and its comparators, one channel and 64 channels, on a
// pre-generated noisy impulsive signal. Run it in a Release/RelWithDebInfo build:
//   build/<dir>/bin/qsmf-bench --benchmark_repetitions=5 --benchmark_min_time=0.2
// and for the qsmf / Butterworth ratio table of that same run:
//   ... --benchmark_format=json --benchmark_out=bench.json; python3 tools/qsmf-bench/ratios.py bench.json
//
// Per benchmark: items_per_second (samples per second of CPU time; ns/sample = 1e9 / it) and two
// time stamp counter figures (x86 rdtsc, which ticks at the nominal frequency reported as tsc_ghz
// in the context, not at the momentary core clock):
//   tsc/sample      wall-clock ticks over the whole run / samples: includes any preemption;
//   tsc_min/sample  the fastest block of 16384 samples / 16384: what a core of its own would
//                   see, and robust when the machine is loaded (blocks take ~0.1 ms, far less
//                   than a scheduler slice, so most run undisturbed).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "bench_bank.hpp"
#include "bench_signal.hpp"
#include "bench_timing.hpp"
#include "program.hpp"
#include "qsmf/comparators.hpp"
#include "qsmf/qsmf.hpp"

namespace {

using qsmf::bench::from_double;
using qsmf::bench::samples_per_iteration;
using qsmf::bench::ticks;
constexpr std::size_t channels = 64;
constexpr std::size_t steps_per_channel = samples_per_iteration / channels;
constexpr uint64_t seed = 0x5EED'0F'05'F1'17E5ull;

// Single channel: the signal in time order. Many channels: interleaved by time step
// (in[t * channels + c]), channel c playing its own stretch of the signal.
template <class S> std::vector<S> input(bool interleaved) {
  const std::vector<double> u = qsmf::bench::noisy_impulsive(samples_per_iteration, seed);
  std::vector<S> in(samples_per_iteration);
  for (std::size_t i = 0; i < samples_per_iteration; ++i) {
    const std::size_t src = interleaved ? (i % channels) * steps_per_channel + i / channels : i;
    in[i] = from_double<S>(u[src]);
  }
  return in;
}

// One filter object, one sample after the other: the latency of the step's dependency chain.
// The filter stays where it is (a member of the benchmark's frame, behind a pointer), as these
// rows always measured it; the issue-11 latency rows (bench_bank.cpp) copy it into a local.
template <class S, class Flt> void single(benchmark::State& st, const Flt& proto) {
  const std::vector<S> in = input<S>(false);
  std::vector<S> out(samples_per_iteration);
  Flt f = proto;
  qsmf::bench::run_blocks(st, [&] {
    for (std::size_t i = 0; i < samples_per_iteration; ++i) out[i] = f.step(in[i]);
    benchmark::DoNotOptimize(out.data());
  });
}

// Many channels stepped in turn each sample period: independent chains, so the CPU overlaps them
// (throughput). Bank::step(c, u) filters channel c.
template <class S, class Bank> void multi(benchmark::State& st, const Bank& proto) {
  const std::vector<S> in = input<S>(true);
  std::vector<S> out(samples_per_iteration);
  Bank bank = proto;
  qsmf::bench::run_blocks(st, [&] {
    for (std::size_t t = 0; t < steps_per_channel; ++t) {
      const std::size_t base = t * channels;
      for (std::size_t c = 0; c < channels; ++c) out[base + c] = bank.step(c, in[base + c]);
    }
    benchmark::DoNotOptimize(out.data());
  });
}

// 64 qsmf channels sharing one Coeffs (the free step(coeffs, state, u)).
template <class R> struct SharedQsmf {
  qsmf::Coeffs<R> k;
  qsmf::State<R> s[channels]{};
  R step(std::size_t c, R u) { return qsmf::step(k, s[c], u); }
};
template <class Qt> struct SharedFixedQsmf {
  qsmf::FixedCoeffs<Qt> k;
  qsmf::FixedState s[channels]{};
  Qt step(std::size_t c, Qt u) { return qsmf::step(k, s[c], u); }
};
// Filters without a shared-coefficient form: one object per channel.
template <class Flt> struct Each {
  std::vector<Flt> f;
  explicit Each(const Flt& proto) : f(channels, proto) {}
  auto step(std::size_t c, auto u) { return f[c].step(u); }
};

template <class S, class Flt> void add(const std::string& name, const Flt& f) {
  benchmark::RegisterBenchmark((name + "/1ch").c_str(),
                               [f](benchmark::State& st) { single<S>(st, f); });
  benchmark::RegisterBenchmark((name + "/64ch").c_str(),
                               [f](benchmark::State& st) { multi<S>(st, Each<Flt>{f}); });
}

template <class R> void add_qsmf(const std::string& type) {
  const qsmf::Params<R> p{R(200), R(4), R(0.001)};
  benchmark::RegisterBenchmark(("qsmf/" + type + "/1ch").c_str(),
                               [p](benchmark::State& st) { single<R>(st, qsmf::Filter<R>{p}); });
  benchmark::RegisterBenchmark(("qsmf/" + type + "/64ch").c_str(), [p](benchmark::State& st) {
    multi<R>(st, SharedQsmf<R>{qsmf::Coeffs<R>{p}});
  });
}

template <class Qt> void add_fixed_qsmf(const std::string& type) {
  const qsmf::Params<double> p{200.0, 4.0, 0.001};
  benchmark::RegisterBenchmark(("qsmf/" + type + "/1ch").c_str(),
                               [p](benchmark::State& st) { single<Qt>(st, qsmf::Filter<Qt>{p}); });
  benchmark::RegisterBenchmark(("qsmf/" + type + "/64ch").c_str(), [p](benchmark::State& st) {
    multi<Qt>(st, SharedFixedQsmf<Qt>{qsmf::FixedCoeffs<Qt>{p}});
  });
}

void register_all() {
  add_qsmf<float>("float");
  add_qsmf<double>("double");
  add_fixed_qsmf<qsmf::q16_16>("q16_16");
  add<float>("esds_be/float", qsmf::Filter<float>{qsmf::esds_be_params(200.0f, 0.001f)});
  add<double>("esds_be/double", qsmf::Filter<double>{qsmf::esds_be_params(200.0, 0.001)});
  add<float>("esds_euler/float", qsmf::EsdsEuler<float>{{200.0f, 1.0f, 0.001f}});
  add<float>("esds_rk4/float", qsmf::EsdsRk4<float>{{200.0f, 1.0f, 0.001f}});
  add<float>("butterworth/float", qsmf::Butterworth<float>{{10.0f, 0.001f}});
  add<double>("butterworth/double", qsmf::Butterworth<double>{{10.0, 0.001}});
  add<qsmf::q16_16>("butterworth/q16_16", qsmf::Butterworth<qsmf::q16_16>{{10.0, 0.001}});
  add<float>("median5/float", qsmf::Median<float, 5>{{5, 0.001}});
  add<float>("median9/float", qsmf::Median<float, 9>{{9, 0.001}});
  add<float>("median21/float", qsmf::Median<float, 21>{{21, 0.001}});
  add<float>("one_euro/float", qsmf::OneEuro<float>{{1.0f, 0.05f, 1.0f, 0.001f}});
  add<double>("one_euro/double", qsmf::OneEuro<double>{{1.0, 0.05, 1.0, 0.001}});
  qsmf::bench::register_bank_rows();
}

// The TSC rate, so that tsc/sample can be read as time: ticks over 50 ms of wall clock.
double tsc_ghz() {
  const auto w0 = std::chrono::steady_clock::now();
  const uint64_t t0 = ticks();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const uint64_t t1 = ticks();
  const auto w1 = std::chrono::steady_clock::now();
  return double(t1 - t0) /
         double(std::chrono::duration_cast<std::chrono::nanoseconds>(w1 - w0).count());
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
#ifdef QSMF_BENCH_NATIVE
  const char* const program = "qsmf-bench-native";
#else
  const char* const program = "qsmf-bench";
#endif
  // Google Benchmark takes its --benchmark_* options (and --help) out of argv; what is left is
  // --version or a mistake, answered as every qsmf program answers them.
  benchmark::Initialize(&argc, argv);
  if (argc > 1) {
    if (std::string(argv[1]) == "--version") return qsmf::program::print_version(program);
    std::fprintf(stderr, "%s: %s\n", program, qsmf::program::unknown_option(argv[1]).c_str());
    return 2;
  }
  benchmark::AddCustomContext("tsc_ghz", std::to_string(tsc_ghz()));
  benchmark::AddCustomContext("qsmf_version", qsmf::program::version_summary());
#ifdef NDEBUG
  benchmark::AddCustomContext("qsmf_build", "optimized (NDEBUG)");
#else
  benchmark::AddCustomContext("qsmf_build",
                              "NOT optimized: figures are meaningless, use a Release build");
#endif
  benchmark::AddCustomContext("compiler", __VERSION__);
  benchmark::AddCustomContext("qsmf_flags", qsmf::bench::build_flags);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
