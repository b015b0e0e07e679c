// qsmf-count-steps: runs one filter over N samples of the benchmark signal inside a function of
// its own (count_<filter>), so that callgrind_counts.sh can count the instructions of exactly
// those steps (valgrind --tool=callgrind --toggle-collect=count_*): a deterministic cost per step
// that does not depend on machine load, unlike qsmf-bench's timings.
//   qsmf-count-steps FILTER N      FILTER: one of the names printed by qsmf-count-steps --list
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "bench_signal.hpp"
#include "qsmf/comparators.hpp"
#include "qsmf/qsmf.hpp"

namespace {

template <class S> std::vector<S> input(std::size_t n) {
  const std::vector<double> u = qsmf::bench::noisy_impulsive(n, 0x5EED0F05F117E5ull);
  std::vector<S> in(n);
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (qsmf::is_q<S>)
      in[i] = S::from_double(u[i]);
    else
      in[i] = static_cast<S>(u[i]);
  }
  return in;
}

template <class S, class Flt> void loop(Flt& f, const S* in, S* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = f.step(in[i]);
}

}  // namespace

// One extern "C", never-inlined function per filter: callgrind's --toggle-collect matches it by
// name, and the count covers the loop (load, step, store) and nothing else.
#define QSMF_COUNT(NAME, S, ...)                                                               \
  extern "C" __attribute__((noinline)) void count_##NAME(const S* in, S* out, std::size_t n) { \
    auto f = __VA_ARGS__;                                                                      \
    loop<S>(f, in, out, n);                                                                    \
    __asm__ volatile("" ::"r"(out) : "memory");                                                \
  }

QSMF_COUNT(qsmf_float, float, qsmf::Filter<float>{{200.0f, 4.0f, 0.001f}})
QSMF_COUNT(qsmf_double, double, qsmf::Filter<double>{{200.0, 4.0, 0.001}})
QSMF_COUNT(qsmf_q16_16, qsmf::q16_16, qsmf::Filter<qsmf::q16_16>{{200.0, 4.0, 0.001}})
QSMF_COUNT(butterworth_float, float, qsmf::Butterworth<float>{{10.0f, 0.001f}})
QSMF_COUNT(butterworth_double, double, qsmf::Butterworth<double>{{10.0, 0.001}})
QSMF_COUNT(butterworth_q16_16, qsmf::q16_16, qsmf::Butterworth<qsmf::q16_16>{{10.0, 0.001}})
QSMF_COUNT(median9_float, float, qsmf::Median<float, 9>{{9, 0.001}})
QSMF_COUNT(one_euro_float, float, qsmf::OneEuro<float>{{1.0f, 0.05f, 1.0f, 0.001f}})

namespace {

template <class S> int run(void (*fn)(const S*, S*, std::size_t), std::size_t n) {
  const std::vector<S> in = input<S>(n);
  std::vector<S> out(n);
  fn(in.data(), out.data(), n);
  return 0;
}

struct Entry {
  const char* name;
  int (*run)(std::size_t);
};

const Entry entries[] = {
    {"qsmf_float", [](std::size_t n) { return run<float>(count_qsmf_float, n); }},
    {"qsmf_double", [](std::size_t n) { return run<double>(count_qsmf_double, n); }},
    {"qsmf_q16_16", [](std::size_t n) { return run<qsmf::q16_16>(count_qsmf_q16_16, n); }},
    {"butterworth_float", [](std::size_t n) { return run<float>(count_butterworth_float, n); }},
    {"butterworth_double", [](std::size_t n) { return run<double>(count_butterworth_double, n); }},
    {"butterworth_q16_16",
     [](std::size_t n) { return run<qsmf::q16_16>(count_butterworth_q16_16, n); }},
    {"median9_float", [](std::size_t n) { return run<float>(count_median9_float, n); }},
    {"one_euro_float", [](std::size_t n) { return run<float>(count_one_euro_float, n); }},
};

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--list") == 0) {
    for (const Entry& e : entries) std::printf("%s\n", e.name);
    return 0;
  }
  if (argc != 3) {
    std::fprintf(stderr, "usage: qsmf-count-steps FILTER N | --list\n");
    return 2;
  }
  char* end = nullptr;
  const unsigned long long n = std::strtoull(argv[2], &end, 10);
  if (*argv[2] == '\0' || *end != '\0' || n == 0 || n > 100000000ull) {
    std::fprintf(stderr, "qsmf-count-steps: N must be a whole number from 1 to 1e8\n");
    return 2;
  }
  for (const Entry& e : entries)
    if (std::strcmp(argv[1], e.name) == 0) return e.run(std::size_t(n));
  std::fprintf(stderr, "qsmf-count-steps: unknown filter '%s' (see --list)\n", argv[1]);
  return 2;
}
