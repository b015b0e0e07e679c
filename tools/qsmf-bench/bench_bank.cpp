// The channel bank's rows (issue 11). Throughput, per channel-sample, at N = 8, 64, 1024:
//   bank/<R>/<N>ch         qsmf::Bank<R, N>::step, one call per sample period
//   filters/<R>/<N>ch      N scalar qsmf::Filter<R> stepped one after the other each period
//   biquad_bank/<R>/<N>ch  an N-lane direct-form-II-transposed biquad in structure-of-arrays
//                          form (CMSIS-DSP's arm_biquad_cascade_df2T stage, per-lane
//                          coefficients), vectorised with the same vector types as the bank
//   floor/<R>/<N>ch        the throughput floor: per channel-sample one square root and one
//                          state update (x1 += c - s sqrt(|x1 - u| + h)), vectorised the same
//                          way: the physical limit of a step with one square root per sample
// Single channel, on each input class of bench_signal.hpp (quiet, gaussian, impulsive,
// saturating):
//   qsmf/<R>/1ch/<class>           Filter<R>::step
//   biquad/<R>/1ch/<class>         the plain DF2T biquad
//   latency_floor/<R>/1ch/<class>  a loop whose only loop-carried chain is sub, abs, add, sqrt,
//                                  multiply, subtract, add: what any step whose chain holds a
//                                  square root of the last output must pay
// Every row moves samples_per_iteration samples per iteration (N channels x 16384/N periods),
// so its counters read as ns and TSC ticks per (channel-)sample. ratios.py divides them.
#include "bench_bank.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "bench_signal.hpp"
#include "bench_timing.hpp"
#include "qsmf/bank.hpp"
#include "qsmf/detail/simd.hpp"
#include "qsmf/qsmf.hpp"

namespace qsmf::bench {

#ifdef QSMF_BENCH_NATIVE
const char* const build_flags = "native";
#else
const char* const build_flags = "default";
#endif

namespace {

constexpr uint64_t seed = 0xB4'4C'5EEDull;
constexpr double F = 200.0, alpha = 4.0, T = 0.001;

// Channel i of N plays its own stretch of the impulsive signal; in[t * N + i].
template <class R> std::vector<R> interleaved(std::size_t n_channels) {
  const std::vector<double> u = noisy_impulsive(samples_per_iteration, seed);
  const std::size_t steps = samples_per_iteration / n_channels;
  std::vector<R> in(samples_per_iteration);
  for (std::size_t t = 0; t < steps; ++t)
    for (std::size_t i = 0; i < n_channels; ++i) in[t * n_channels + i] = R(u[i * steps + t]);
  return in;
}

// A 2nd-order Butterworth low-pass (10 Hz at T = 1 ms, bilinear), as CMSIS-DSP stores a DF2T
// stage: b0, b1, b2 and the feedback coefficients negated (y = b0 x + d1, d1 = b1 x + a1 y + d2,
// d2 = b2 x + a2 y).
struct BiquadDesign {
  double b0, b1, b2, a1, a2;
};
BiquadDesign biquad_design() {
  const double k = std::tan(3.141592653589793 * 10.0 * T);
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  const double b0 = k * k * norm;
  return {b0, 2.0 * b0, b0, -2.0 * (k * k - 1.0) * norm,
          -(1.0 - std::sqrt(2.0) * k + k * k) * norm};
}

template <class R> struct Biquad {
  R b0, b1, b2, a1, a2, d1 = 0, d2 = 0;
  explicit Biquad(const BiquadDesign& c)
      : b0(R(c.b0)), b1(R(c.b1)), b2(R(c.b2)), a1(R(c.a1)), a2(R(c.a2)) {}
  R step(R x) {
    const R y = b0 * x + d1;
    d1 = b1 * x + a1 * y + d2;
    d2 = b2 * x + a2 * y;
    return y;
  }
};

// The widest vector (as the bank would use it) whose lanes divide N; these rows need a packed
// square root on the target (x86-64 and AArch64 have one).
static_assert(qsmf::detail::simd_max_bytes >= 16, "the vector rows need SSE2, AVX or NEON");
template <class R, std::size_t N> constexpr int width_for() {
  int b = qsmf::detail::simd_max_bytes;
  while (b > 16 && N % (std::size_t(b) / sizeof(R)) != 0) b /= 2;
  return b;
}

// The SoA biquad bank: per-lane coefficients and states, one vector of lanes at a time.
template <class R, std::size_t N> struct BiquadBank {
  static constexpr int bytes = width_for<R, N>();
  using V = qsmf::detail::vec<R, bytes>;
  static constexpr std::size_t lanes = std::size_t(bytes) / sizeof(R);
  static_assert(N % lanes == 0, "the bench's N are multiples of every vector width");
  alignas(64) R b0[N], b1[N], b2[N], a1[N], a2[N], d1[N]{}, d2[N]{};
  explicit BiquadBank(const BiquadDesign& c) {
    for (std::size_t i = 0; i < N; ++i) {
      b0[i] = R(c.b0);
      b1[i] = R(c.b1);
      b2[i] = R(c.b2);
      a1[i] = R(c.a1);
      a2[i] = R(c.a2);
    }
  }
  void step(const R* u, R* y) {
    using qsmf::detail::vload;
    using qsmf::detail::vstore;
    for (std::size_t i = 0; i < N; i += lanes) {
      const V x = vload<bytes>(u + i);
      const V s1 = vload<bytes>(d1 + i), s2 = vload<bytes>(d2 + i);
      const V out = vload<bytes>(b0 + i) * x + s1;
      vstore(d1 + i, vload<bytes>(b1 + i) * x + vload<bytes>(a1 + i) * out + s2);
      vstore(d2 + i, vload<bytes>(b2 + i) * x + vload<bytes>(a2 + i) * out);
      vstore(y + i, out);
    }
  }
};

// The throughput floor: one packed square root and one state update per channel-sample.
template <class R, std::size_t N> struct FloorBank {
  static constexpr int bytes = width_for<R, N>();
  using V = qsmf::detail::vec<R, bytes>;
  static constexpr std::size_t lanes = std::size_t(bytes) / sizeof(R);
  static_assert(N % lanes == 0, "the bench's N are multiples of every vector width");
  alignas(64) R x1[N]{};
  R c, h, s;
  FloorBank() : c(R(F * T * T)), h(R(0.5) * c), s(R(std::sqrt(2.0 * double(c)))) {}
  void step(const R* u, R* y) {
    using qsmf::detail::vload;
    using qsmf::detail::vstore;
    for (std::size_t i = 0; i < N; i += lanes) {
      const V x = vload<bytes>(x1 + i);
      const V a = qsmf::detail::vabs<R, bytes>(x - vload<bytes>(u + i));
      const V n = x + (c - s * qsmf::detail::vsqrt(a + h));
      vstore(x1 + i, n);
      vstore(y + i, n);
    }
  }
};

// N scalar Filters, one after the other.
template <class R, std::size_t N> struct Filters {
  std::vector<qsmf::Filter<R>> f;
  Filters() : f(N, qsmf::Filter<R>{{R(F), R(alpha), R(T)}}) {}
  void step(const R* u, R* y) {
    for (std::size_t i = 0; i < N; ++i) y[i] = f[i].step(u[i]);
  }
};

template <class R, std::size_t N> struct QsmfBank {
  qsmf::Bank<R, N> b{{R(F), R(alpha), R(T)}};
  void step(const R* u, R* y) { b.step(u, y); }
};

// One call of bank.step(u, y) per sample period, 16384 / N periods per iteration.
template <class R, std::size_t N, class Bank> void throughput(benchmark::State& st) {
  const std::vector<R> in = interleaved<R>(N);
  std::vector<R> out(samples_per_iteration);
  auto bank = std::make_unique<Bank>();
  run_blocks(st, [&] {
    for (std::size_t t = 0; t < samples_per_iteration; t += N)
      bank->step(in.data() + t, out.data() + t);
    benchmark::DoNotOptimize(out.data());
  });
}

template <class R> struct BiquadBankOf {
  template <std::size_t N> struct type : BiquadBank<R, N> {
    type() : BiquadBank<R, N>(biquad_design()) {}
  };
};

template <class R, std::size_t N> void add_throughput(const std::string& ty) {
  const std::string n = std::to_string(N) + "ch";
  benchmark::RegisterBenchmark(("bank/" + ty + "/" + n).c_str(), throughput<R, N, QsmfBank<R, N>>);
  benchmark::RegisterBenchmark(("filters/" + ty + "/" + n).c_str(),
                               throughput<R, N, Filters<R, N>>);
  benchmark::RegisterBenchmark(("biquad_bank/" + ty + "/" + n).c_str(),
                               throughput<R, N, typename BiquadBankOf<R>::template type<N>>);
  benchmark::RegisterBenchmark(("floor/" + ty + "/" + n).c_str(),
                               throughput<R, N, FloorBank<R, N>>);
}

// Single channel: one filter stepping through the samples in time order. It is copied into a
// local for each block, as a processing loop would hold it, so that the compiler keeps its state
// in registers: left in memory behind a pointer, the state would be reloaded after every store
// to out[] (a float store may alias it), which puts a store-to-load forwarding into the chain.
template <class R, class Flt> void latency(benchmark::State& st, InputClass c, const Flt& proto) {
  std::vector<R> in(samples_per_iteration);
  const std::vector<double> u = input_signal(c, samples_per_iteration, seed);
  for (std::size_t i = 0; i < samples_per_iteration; ++i) in[i] = R(u[i]);
  std::vector<R> out(samples_per_iteration);
  Flt f = proto;
  run_blocks(st, [&] {
    Flt local = f;
    for (std::size_t i = 0; i < samples_per_iteration; ++i) out[i] = local.step(in[i]);
    f = local;
    benchmark::DoNotOptimize(out.data());
  });
}

// The latency floor's one loop-carried chain: x1 -> sub -> abs -> add -> sqrt -> mul -> sub ->
// add -> x1 (the scalar sqrt of the core: one instruction, no errno path).
template <class R> struct LatencyFloor {
  R x1 = 0, c = R(F * T * T), h = R(0.5) * c, s = R(std::sqrt(2.0 * double(c)));
  R step(R u) {
    const R a = qsmf::detail::abs(x1 - u);
    x1 = x1 + (c - s * qsmf::detail::sqrt(a + h));
    return x1;
  }
};

template <class R> void add_latency(const std::string& ty) {
  for (const InputClass c : input_classes) {
    const std::string cls = name_of(c);
    benchmark::RegisterBenchmark(("qsmf/" + ty + "/1ch/" + cls).c_str(), [c](benchmark::State& st) {
      latency<R>(st, c, qsmf::Filter<R>{{R(F), R(alpha), R(T)}});
    });
    benchmark::RegisterBenchmark(
        ("biquad/" + ty + "/1ch/" + cls).c_str(),
        [c](benchmark::State& st) { latency<R>(st, c, Biquad<R>{biquad_design()}); });
    benchmark::RegisterBenchmark(
        ("latency_floor/" + ty + "/1ch/" + cls).c_str(),
        [c](benchmark::State& st) { latency<R>(st, c, LatencyFloor<R>{}); });
  }
}

}  // namespace

void register_bank_rows() {
  add_throughput<float, 8>("float");
  add_throughput<float, 64>("float");
  add_throughput<float, 1024>("float");
  add_throughput<double, 8>("double");
  add_throughput<double, 64>("double");
  add_throughput<double, 1024>("double");
  add_latency<float>("float");
  add_latency<double>("double");
}

}  // namespace qsmf::bench
