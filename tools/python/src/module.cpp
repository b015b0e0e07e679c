// _qsmf: the compiled half of the qsmf Python package (tools/python/qsmf/__init__.py is the
// other). Every filter is the C++ core's own, compiled with the core's flags, so its results
// are the same bits qsmf-filter and the firmware compute.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "program.hpp"
#include "qsmf/version.hpp"

PYBIND11_MODULE(_qsmf, m) {
  m.doc() = "qsmf's C++ core for numpy arrays (see the qsmf package for the documented API)";
  // The numbers the programs' --version prints: the project's version, and the git revision
  // of the tree the module was built from (None outside a git checkout).
  m.attr("__version__") = qsmf::version_string;
  const char* const rev = qsmf::program::git_revision();
  m.attr("__git_revision__") =
      *rev != '\0' ? pybind11::object(pybind11::str(rev)) : pybind11::none();
  qsmf::python::bind_filters(m);
  qsmf::python::bind_candump(m);
  qsmf::python::bind_decode(m);
  qsmf::python::bind_tune(m);
  qsmf::python::bind_bench(m);
}
