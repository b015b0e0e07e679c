// _qsmf._bench_core_loop: the baseline tools/python/bench.py compares qsmf.filter against: the
// loop a C++ user writes over an array (Filter<double>, started at the first sample as
// qsmf.filter starts), compiled here with the same flags, timed with steady_clock, no Python
// in between. Not part of the API.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <chrono>
#include <cstddef>

#include "bindings.hpp"
#include "qsmf/qsmf.hpp"

namespace qsmf::python {
namespace {

namespace py = pybind11;

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// One pass; the outputs go to memory the caller reads afterwards, so nothing can be elided.
void pass(const qsmf::Params<double>& p, const double* u, double* x1, double* x2, size_t n) {
  qsmf::Filter<double> f{p};
  if (n != 0) f.reset(u[0]);
  for (size_t i = 0; i < n; ++i) {
    x1[i] = f.step(u[i]);
    x2[i] = f.derivative();
  }
}

py::tuple bench_core_loop(const Array& u, double F, double alpha, double T, int repeats) {
  const qsmf::Params<double> p{F, alpha, T};
  if (qsmf::validate(p) != qsmf::Status::ok)
    throw py::value_error(qsmf::to_string(qsmf::validate(p)));
  if (u.ndim() != 1) throw py::type_error("u: expected a 1-D array");
  const size_t n = size_t(u.size());
  Array x1{py::ssize_t(n)}, x2{py::ssize_t(n)};
  const double* up = u.data();
  double* x1p = x1.mutable_data();
  double* x2p = x2.mutable_data();
  double best = 0;
  {
    py::gil_scoped_release nogil;
    for (int r = 0; r < (repeats < 1 ? 1 : repeats); ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      pass(p, up, x1p, x2p, n);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (r == 0 || s < best) best = s;
    }
  }
  return py::make_tuple(best, x1, x2);
}

}  // namespace

void bind_bench(py::module_& m) {
  m.def("_bench_core_loop", &bench_core_loop, py::arg("u"), py::arg("F"), py::arg("alpha"),
        py::arg("T"), py::arg("repeats") = 5,
        "(best seconds of `repeats` passes, x1, x2) of the plain C++ loop over u (for bench.py)");
}

}  // namespace qsmf::python
