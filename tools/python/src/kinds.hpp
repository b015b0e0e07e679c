#pragma once
// The filters and number types of the registry (qsmf/registry/kinds.hpp) with the names Python
// uses for them: identifiers (esds_be) and numpy dtypes (float64).
#include <string>
#include <string_view>

#include "qsmf/registry/kinds.hpp"

namespace qsmf::python {

using Kind = registry::Kind;
using Dtype = registry::NumberType;

inline std::string py_name(Kind k) { return registry::identifier(k); }  // "qsmf", "esds_be", ...
inline const char* py_name(Dtype d) { return registry::dtype(d); }      // "float64", "q16_16"

// "float64"/"double", "float32"/"float", or a fixed-point name. Throws ValueError naming the
// choices for anything else.
Dtype parse_dtype(std::string_view text);

constexpr bool is_fixed(Dtype d) { return registry::is_fixed(d); }

using registry::shortest;  // 200, 0.001, 1e+05, nan: for messages

}  // namespace qsmf::python
