#pragma once
// What Python passes as samples becomes a 1-D, C-contiguous array of the filter's element type
// (float64, or float32 for dtype float32). Converted: lists and tuples, integer and float arrays
// of any width, strided views (copied). Refused with a TypeError naming the argument: complex,
// bool, object and string data, and anything that is not 1-D.
#include <pybind11/numpy.h>

namespace qsmf::python {

pybind11::array samples(pybind11::handle obj, bool f32, const char* what);

}  // namespace qsmf::python
