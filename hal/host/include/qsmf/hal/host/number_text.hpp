#pragma once
// Doubles as text, one way for every host program: read as std::from_chars reads them (a decimal
// or "inf"/"nan", an optional '-', nothing before it) and written as the shortest text that reads
// back as the same double. Where the standard library has from_chars/to_chars for double (GCC 12,
// clang 14 with libstdc++) they are used as they are; emscripten 3.1's libc++ has neither, so the
// browser playground (tools/web) gets the same reading from strtod, after the checks that make
// strtod accept no more than from_chars does, and the shortest of %.1g ... %.17g that reads back.
// (The latter may pick the other notation where to_chars would: 0.0001 for 1e-04. Messages only.)
#include <charconv>
#include <string>

namespace qsmf::hal {

// As std::from_chars(b, e, v) for double, general format.
std::from_chars_result read_double_text(const char* b, const char* e, double& v);

// The shortest text that reads back as v ("200", "0.001", "1e+05", "nan", "-inf").
std::string shortest_double_text(double v);

}  // namespace qsmf::hal
