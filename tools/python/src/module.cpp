// _qsmf: the compiled half of the qsmf Python package (tools/python/qsmf/__init__.py is the
// other). Every filter is the C++ core's own, compiled with the core's flags, so its results
// are the same bits qsmf-filter and the firmware compute.
#include <pybind11/pybind11.h>

#include "bindings.hpp"

PYBIND11_MODULE(_qsmf, m) {
  m.doc() = "qsmf's C++ core for numpy arrays (see the qsmf package for the documented API)";
  qsmf::python::bind_filters(m);
  qsmf::python::bind_candump(m);
  qsmf::python::bind_decode(m);
  qsmf::python::bind_tune(m);
  qsmf::python::bind_bench(m);
}
