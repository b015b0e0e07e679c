#include "qsmf/sim/budget.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "qsmf/comparators/butterworth.hpp"
#include "qsmf/comparators/butterworth_fixed.hpp"
#include "qsmf/comparators/esds_euler.hpp"
#include "qsmf/comparators/median.hpp"
#include "qsmf/comparators/one_euro.hpp"
#include "qsmf/qsmf.hpp"
#include "qsmf/sim/noise.hpp"
#include "qsmf/sim/rng.hpp"
#include "qsmf/sim/text.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

namespace qsmf::sim {

std::vector<double> stress_input(size_t n, bool finite_only) {
  std::vector<double> x(n);
  for (size_t k = 0; k < n; ++k)
    x[k] = 40.0 + 30.0 * std::sin(6.283185307179586 * double(k) * 1e-3);
  std::vector<uint8_t> missing(n, 0);
  NoiseCounts c;
  const char* models[] = {
      "gaussian sigma=0.5",
      "impulse p=0.02 len=1 amp=uniform:20:200 pol=+-",
      "impulse p=0.005 len=geometric:8 amp=60 pol=+-",
      "dropout p=0.01 len=geometric:4 value=0",
      "dropout p=0.01 len=geometric:4 value=max",
      "clip lo=0 hi=80",
      "nan p=0.01",
  };
  uint64_t i = 0;
  for (const char* m : models) {
    Rng r(substream_seed(0x5EED, i++));
    apply_noise(NoiseModel::parse(m, "stress"), r, 80.0, 1e-3, x, missing, c);
  }
  // Out-of-range and infinite samples: the refused path must not be a slow path either.
  Rng r(substream_seed(0x5EED, 99));
  for (size_t k = 0; k < n; ++k) {
    const double p = r.uniform();
    if (p < 0.002)
      x[k] = std::numeric_limits<double>::infinity();
    else if (p < 0.004)
      x[k] = -1e300;
  }
  if (finite_only) {  // for fixed point: what raw garbage looks like after the HAL's saturation
    for (double& v : x) {
      if (std::isnan(v))
        v = 32767.0;
      else if (v > 32767.0)
        v = 32767.0;
      else if (v < -32768.0)
        v = -32768.0;
    }
  }
  return x;
}

std::vector<std::string> input_classes() {
  return {"stress", "clean", "impulse", "extreme", "invalid"};
}

std::vector<double> class_input(const std::string& kind, size_t n, bool finite_only) {
  if (kind == "stress") return stress_input(n, finite_only);
  std::vector<double> x(n);
  Rng r(substream_seed(0xC1A55, 0));
  for (size_t k = 0; k < n; ++k)
    x[k] = 40.0 + 30.0 * std::sin(6.283185307179586 * double(k) * 1e-3) + 0.5 * r.normal();
  if (kind == "clean") return x;
  if (kind == "impulse") {
    for (size_t k = 1; k < n; k += 2) x[k] += (k % 4 == 1) ? 100.0 : -100.0;
    return x;
  }
  if (kind == "extreme") {
    const double big = finite_only ? 32767.0 : 1e300;
    for (size_t k = 0; k < n; ++k) x[k] = (k % 2 == 0) ? big : -big;
    return x;
  }
  if (kind == "invalid") {
    const double inf = std::numeric_limits<double>::infinity();
    const double v[4] = {std::nan(""), inf, -inf, 1e308};
    for (size_t k = 0; k < n; ++k)
      x[k] = finite_only ? ((k % 2 == 0) ? 32767.99 : -32768.0) : v[k % 4];
    return x;
  }
  throw std::invalid_argument("unknown input class '" + kind +
                              "' (stress, clean, impulse, extreme, invalid)");
}

CycleStats summarise(std::vector<uint64_t> s) {
  CycleStats st;
  st.n = s.size();
  if (s.empty()) return st;
  std::sort(s.begin(), s.end());
  auto q = [&](double p) {
    return double(s[std::min(s.size() - 1, size_t(p * double(s.size())))]);
  };
  st.p50 = q(0.5);
  st.p99 = q(0.99);
  st.p999 = q(0.999);
  st.max = double(s.back());
  return st;
}

std::vector<Target> budget_targets() {
  return {{"qsmf", "double"},     {"qsmf", "float"},        {"qsmf", "q16"},
          {"ESDS-BE", "double"},  {"ESDS-Euler", "double"}, {"ESDS-Euler", "float"},
          {"BWF", "double"},      {"BWF", "float"},         {"BWF", "q16"},
          {"median-5", "double"}, {"median-5", "q16"},      {"1euro", "double"},
          {"1euro", "float"}};
}

// The measured function: one step, never inlined, so callgrind can collect exactly it.
template <class F, class S> __attribute__((noinline)) S measured_step(F& f, S u) {
  return f.step(u);
}

namespace {

constexpr double T = 1e-3;

template <class Fn> auto with_target(const Target& t, Fn&& fn) {
  const Params<double> pd{200.0, 4.0, T};
  const Params<float> pf{200.0f, 4.0f, float(T)};
  if (t.filter == "qsmf" && t.policy == "double") {
    Filter<double> f{pd};
    return fn(f, 0.0);
  }
  if (t.filter == "qsmf" && t.policy == "float") {
    Filter<float> f{pf};
    return fn(f, 0.0f);
  }
  if (t.filter == "qsmf" && t.policy == "q16") {
    Filter<q16_16> f{pd};
    return fn(f, q16_16{});
  }
  if (t.filter == "ESDS-BE" && t.policy == "double") {
    Filter<double> f{esds_be_params(200.0, T)};
    return fn(f, 0.0);
  }
  if (t.filter == "ESDS-Euler" && t.policy == "double") {
    EsdsEuler<double> f{pd};
    return fn(f, 0.0);
  }
  if (t.filter == "ESDS-Euler" && t.policy == "float") {
    EsdsEuler<float> f{pf};
    return fn(f, 0.0f);
  }
  if (t.filter == "BWF" && t.policy == "double") {
    Butterworth<double> f{{20.0, T}};
    return fn(f, 0.0);
  }
  if (t.filter == "BWF" && t.policy == "float") {
    Butterworth<float> f{{20.0f, float(T)}};
    return fn(f, 0.0f);
  }
  if (t.filter == "BWF" && t.policy == "q16") {
    Butterworth<q16_16> f{ButterworthParams<double>{20.0, T}};
    return fn(f, q16_16{});
  }
  if (t.filter == "median-5" && t.policy == "double") {
    Median<double, 5> f{{5, T}};
    return fn(f, 0.0);
  }
  if (t.filter == "median-5" && t.policy == "q16") {
    Median<q16_16, 5> f{{5, T}};
    return fn(f, q16_16{});
  }
  if (t.filter == "1euro" && t.policy == "double") {
    OneEuro<double> f{{1.0, 0.01, 1.0, T}};
    return fn(f, 0.0);
  }
  if (t.filter == "1euro" && t.policy == "float") {
    OneEuro<float> f{{1.0f, 0.01f, 1.0f, float(T)}};
    return fn(f, 0.0f);
  }
  throw std::invalid_argument("no budget target '" + t.filter + " " + t.policy +
                              "' (see budget_targets() for the list)");
}

template <class S> std::vector<S> convert(const std::vector<double>& x) {
  std::vector<S> out(x.size());
  for (size_t k = 0; k < x.size(); ++k) {
    if constexpr (is_q<S>)
      out[k] = S::from_double(x[k]);
    else
      out[k] = S(x[k]);
  }
  return out;
}

template <class S> double to_d(S y) {
  if constexpr (is_q<S>)
    return y.to_double();
  else
    return double(y);
}

#if defined(__x86_64__) || defined(__i386__)
inline uint64_t t_begin() {
  _mm_lfence();
  const uint64_t t = __rdtsc();
  _mm_lfence();
  return t;
}
inline uint64_t t_end() {
  unsigned aux;
  const uint64_t t = __rdtscp(&aux);
  _mm_lfence();
  return t;
}
constexpr const char* timer_name = "rdtsc (TSC reference cycles, lfence-serialised)";
#else
inline uint64_t t_begin() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return uint64_t(ts.tv_sec) * 1000000000u + uint64_t(ts.tv_nsec);
}
inline uint64_t t_end() { return t_begin(); }
constexpr const char* timer_name = "clock_gettime (ns; no cycle counter on this architecture)";
#endif

}  // namespace

double run_steps(const Target& t, size_t steps, const std::string& input_class) {
  return with_target(t, [&](auto& f, auto zero) {
    using S = decltype(zero);
    const auto in = convert<S>(class_input(input_class, 4096, is_q<S>));
    double sum = 0;
    for (size_t k = 0; k < steps; ++k) sum += to_d(measured_step(f, in[k & 4095u]));
    return sum;
  });
}

std::vector<CycleRow> measure_cycles(size_t samples, double& overhead, const char*& timer) {
  timer = timer_name;
  {
    std::vector<uint64_t> e(samples);
    for (size_t k = 0; k < samples; ++k) {
      const uint64_t a = t_begin();
      e[k] = t_end() - a;
    }
    overhead = summarise(e).p50;
  }
  std::vector<CycleRow> rows;
  for (const Target& t : budget_targets()) {
    CycleRow row{t, {}, 0};
    row.stats = with_target(t, [&](auto& f, auto zero) {
      using S = decltype(zero);
      const auto in = convert<S>(stress_input(samples, is_q<S>));
      std::vector<uint64_t> c(samples);
      volatile double sink = 0;
      for (size_t k = 0; k < samples; ++k) {
        const uint64_t a = t_begin();
        const S y = measured_step(f, in[k]);
        const uint64_t b = t_end();
        sink = sink + to_d(y);
        const uint64_t d = b - a;
        c[k] = d > uint64_t(overhead) ? d - uint64_t(overhead) : 0;
      }
      return summarise(c);
    });
    rows.push_back(row);
  }
  for (CycleRow& r : rows) {
    for (const CycleRow& b : rows)
      if (b.target.filter == "BWF" && b.target.policy == r.target.policy && b.stats.p50 > 0)
        r.ratio_p50 = r.stats.p50 / b.stats.p50;
  }
  return rows;
}

std::vector<Budget> load_budgets(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open budget file");
  std::vector<Budget> out;
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    const size_t h = line.find('#');
    if (h != std::string::npos) line.erase(h);
    const auto w = words(line);
    if (w.empty()) continue;
    const std::string where = path + ":" + std::to_string(n);
    if (w.size() != 5)
      throw std::runtime_error(where +
                               ": expected 'filter policy instr_max cycles_p99_max ratio_p50_max'");
    Budget b{{w[0], w[1]},
             parse_double(w[2], where + ": instr_max"),
             parse_double(w[3], where + ": cycles_p99_max"),
             parse_double(w[4], where + ": ratio_p50_max"),
             n};
    bool known = false;
    for (const Target& t : budget_targets())
      known = known || (t.filter == b.target.filter && t.policy == b.target.policy);
    if (!known)
      throw std::runtime_error(where + ": unknown filter/policy '" + w[0] + " " + w[1] + "'");
    out.push_back(b);
  }
  return out;
}

const Budget* find_budget(const std::vector<Budget>& b, const Target& t) {
  for (const Budget& x : b)
    if (x.target.filter == t.filter && x.target.policy == t.policy) return &x;
  return nullptr;
}

}  // namespace qsmf::sim
