#pragma once
// The filters the module offers and the number types they run in, with the names Python uses
// for them (qsmf-filter's --filter and --type, spelled as Python identifiers and numpy dtypes).
#include <string>
#include <string_view>

namespace qsmf::python {

enum class Kind { qsmf, esds_be, esds_euler, esds_rk4, butterworth, median, one_euro };
enum class Dtype { f64, f32, q16_16, q8_24, q24_8, q1_15 };

const char* name(Kind k);   // "qsmf", "esds_be", ...
const char* name(Dtype d);  // "float64", "float32", "q16_16", ...

// "float64"/"double", "float32"/"float", or a fixed-point name. Throws ValueError naming the
// choices for anything else.
Dtype parse_dtype(std::string_view text);

constexpr bool is_fixed(Dtype d) { return d != Dtype::f64 && d != Dtype::f32; }

// The shortest text that reads back as x (std::to_chars: 200, 0.001, 1e+05, nan), for messages.
std::string shortest(double x);

}  // namespace qsmf::python
