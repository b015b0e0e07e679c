#include "kinds.hpp"

#include <pybind11/pybind11.h>

#include <charconv>

namespace qsmf::python {

const char* name(Kind k) {
  switch (k) {
    case Kind::qsmf: return "qsmf";
    case Kind::esds_be: return "esds_be";
    case Kind::esds_euler: return "esds_euler";
    case Kind::esds_rk4: return "esds_rk4";
    case Kind::butterworth: return "butterworth";
    case Kind::median: return "median";
    case Kind::one_euro: return "one_euro";
  }
  return "?";
}

const char* name(Dtype d) {
  switch (d) {
    case Dtype::f64: return "float64";
    case Dtype::f32: return "float32";
    case Dtype::q16_16: return "q16_16";
    case Dtype::q8_24: return "q8_24";
    case Dtype::q24_8: return "q24_8";
    case Dtype::q1_15: return "q1_15";
  }
  return "?";
}

Dtype parse_dtype(std::string_view text) {
  if (text == "double") return Dtype::f64;
  if (text == "float") return Dtype::f32;
  for (Dtype d : {Dtype::f64, Dtype::f32, Dtype::q16_16, Dtype::q8_24, Dtype::q24_8, Dtype::q1_15})
    if (text == name(d)) return d;
  throw pybind11::value_error("dtype: unknown number type '" + std::string(text) +
                              "' (choose float64, float32, q16_16, q8_24, q24_8 or q1_15)");
}

std::string shortest(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

}  // namespace qsmf::python
