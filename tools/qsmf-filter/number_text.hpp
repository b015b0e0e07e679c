#pragma once
// Text <-> number for qsmf-filter: strict parsing (the whole token must be a number) and output
// with enough digits that reading the text back gives the same bits.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace qsmf::cli {

// Parses a whole token as a double / float. Leading and trailing whitespace must already be
// trimmed; anything left after the number ("1.2.3", "5abc") makes it fail. "nan", "inf",
// "infinity" (any case, optional sign) parse as NaN / Inf, so that the filter can refuse them.
// The program never calls setlocale, so strtod runs in the "C" locale: the decimal point is '.'.
std::optional<double> parse_double(std::string_view token);
std::optional<float> parse_float(std::string_view token);

// Round-trip formatting: %.17g for double, %.9g for float (enough for any value of the type).
void append_number(std::string& out, double x);
void append_number(std::string& out, float x);

// The exact decimal value of raw / 2^frac (every such value has a finite decimal expansion of at
// most frac digits), e.g. raw 1, frac 16 -> "0.0000152587890625". frac must be in [0, 31].
void append_fixed(std::string& out, int64_t raw, int frac);

}  // namespace qsmf::cli
