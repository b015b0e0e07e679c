// _qsmf._bench_core_loop: the baseline tools/python/bench.py compares qsmf.filter against: the
// loop a C++ user writes over an array (Filter<double>, started at the first sample as
// qsmf.filter starts), compiled here with the same flags, timed with steady_clock, no Python
// in between. Timed twice: writing into new output buffers each pass (what qsmf.filter does,
// since it returns new arrays: the first touch of fresh pages costs page faults) and into the
// same buffers every pass (warm pages: the loop alone). Not part of the API.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <chrono>
#include <cstddef>
#include <cstring>
#include <memory>

#include "bindings.hpp"
#include "qsmf/qsmf.hpp"

namespace qsmf::python {
namespace {

namespace py = pybind11;

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// One pass; the outputs go to memory the caller reads afterwards, so nothing can be elided.
// Not inlined, so that callgrind counts it on its own (tests/tools/python/test_instructions.py).
[[gnu::noinline]] void pass(const qsmf::Params<double>& p, const double* u, double* x1, double* x2,
                            size_t n) {
  qsmf::Filter<double> f{p};
  if (n != 0) f.reset(u[0]);
  for (size_t i = 0; i < n; ++i) {
    x1[i] = f.step(u[i]);
    x2[i] = f.derivative();
  }
}

double seconds_of(auto&& fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

py::tuple bench_core_loop(const Array& u, double F, double alpha, double T, int repeats) {
  const qsmf::Params<double> p{F, alpha, T};
  if (qsmf::check(p) != qsmf::Status::ok) throw py::value_error(qsmf::to_string(qsmf::check(p)));
  if (u.ndim() != 1) throw py::type_error("u: expected a 1-D array");
  const size_t n = size_t(u.size());
  Array x1{py::ssize_t(n)}, x2{py::ssize_t(n)};
  const double* up = u.data();
  double* x1p = x1.mutable_data();
  double* x2p = x2.mutable_data();
  double fresh = 0, warm = 0;
  {
    py::gil_scoped_release nogil;
    for (int r = 0; r < (repeats < 1 ? 1 : repeats); ++r) {
      std::unique_ptr<double[]> a, b;
      const double s_fresh = seconds_of([&] {
        a.reset(new double[n]);  // uninitialized, as numpy.empty
        b.reset(new double[n]);
        pass(p, up, a.get(), b.get(), n);
      });
      const double s_warm = seconds_of([&] { pass(p, up, x1p, x2p, n); });
      if (r == 0 || s_fresh < fresh) fresh = s_fresh;
      if (r == 0 || s_warm < warm) warm = s_warm;
      if (n != 0 && (std::memcmp(a.get(), x1p, n * sizeof(double)) != 0 ||
                     std::memcmp(b.get(), x2p, n * sizeof(double)) != 0))
        std::abort();  // both passes compute the same: cannot happen
    }
  }
  return py::make_tuple(fresh, warm, x1, x2);
}

}  // namespace

void bind_bench(py::module_& m) {
  m.def("_bench_core_loop", &bench_core_loop, py::arg("u"), py::arg("F"), py::arg("alpha"),
        py::arg("T"), py::arg("repeats") = 5,
        "(best seconds into new buffers, best seconds into reused buffers, x1, x2) of the plain "
        "C++ loop over u, `repeats` passes each (for tools/python/bench.py)");
}

}  // namespace qsmf::python
