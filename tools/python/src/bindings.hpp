#pragma once
// The parts of the _qsmf extension module, each defined in its own file.
#include <pybind11/pybind11.h>

namespace qsmf::python {

void bind_filters(pybind11::module_& m);  // bind_filters.cpp: the filter classes and Status
void bind_candump(pybind11::module_& m);  // candump.cpp: read_candump
void bind_decode(pybind11::module_& m);   // decode.cpp: decode (one qsmf-node channel)
void bind_tune(pybind11::module_& m);     // tune.cpp: tune (qsmf::tune)
void bind_bench(pybind11::module_& m);    // bench_loop.cpp: the plain C++ loop bench.py times

}  // namespace qsmf::python
