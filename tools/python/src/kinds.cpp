#include "kinds.hpp"

#include <pybind11/pybind11.h>

namespace qsmf::python {

Dtype parse_dtype(std::string_view text) {
  if (const std::optional<Dtype> d = registry::type_named(text)) return *d;
  throw pybind11::value_error("dtype: unknown number type '" + std::string(text) +
                              "' (choose float64, float32, q16_16, q8_24, q24_8 or q1_15)");
}

}  // namespace qsmf::python
