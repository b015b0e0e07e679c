#include "number_text.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>

namespace qsmf::cli {
namespace {

// strtod skips leading whitespace and reads the longest prefix that is a number; both would let
// a malformed line pass, so the token must start with a sign, digit or '.' / letter of nan/inf
// and the parse must consume it completely.
template <class R, class Parse> std::optional<R> parse_whole(std::string_view token, Parse parse) {
  if (token.empty()) return std::nullopt;
  const unsigned char first = static_cast<unsigned char>(token.front());
  if (first == ' ' || first == '\t' || first == '\n' || first == '\r' || first == '\f' ||
      first == '\v')
    return std::nullopt;
  const std::string text(token);  // strtod needs a terminated string
  char* end = nullptr;
  errno = 0;
  const R value = parse(text.c_str(), &end);
  // ERANGE is not an error here: an overflow gives +-Inf (which the filter then refuses, as it
  // would refuse "inf"), an underflow gives the nearest subnormal or zero.
  if (end != text.c_str() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

std::optional<double> parse_double(std::string_view token) {
  return parse_whole<double>(token, [](const char* s, char** e) { return std::strtod(s, e); });
}

std::optional<float> parse_float(std::string_view token) {
  // strtof rounds the decimal once, straight to float; strtod then a cast would round twice.
  return parse_whole<float>(token, [](const char* s, char** e) { return std::strtof(s, e); });
}

void append_number(std::string& out, double x) {
  char buf[40];
  const int n = std::snprintf(buf, sizeof buf, "%.17g", x);
  out.append(buf, static_cast<std::size_t>(n));
}

void append_number(std::string& out, float x) {
  char buf[40];
  const int n = std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(x));
  out.append(buf, static_cast<std::size_t>(n));
}

void append_fixed(std::string& out, int64_t raw, int frac) {
  const bool negative = raw < 0;
  // |raw| of an int64 beyond int32 range never occurs (raw comes from a <= 32-bit sample), but
  // the unsigned negation is defined for every value anyway.
  const uint64_t magnitude =
      negative ? 0u - static_cast<uint64_t>(raw) : static_cast<uint64_t>(raw);
  const uint64_t mask = (uint64_t{1} << frac) - 1u;
  uint64_t fraction = magnitude & mask;
  if (negative) out.push_back('-');
  out += std::to_string(magnitude >> frac);
  if (fraction == 0) return;
  out.push_back('.');
  // Each digit: multiply the fraction by 10 and take what crosses the binary point. fraction <
  // 2^31, so fraction * 10 < 2^35 cannot overflow; the expansion ends after at most frac digits.
  while (fraction != 0) {
    fraction *= 10u;
    out.push_back(static_cast<char>('0' + (fraction >> frac)));
    fraction &= mask;
  }
}

}  // namespace qsmf::cli
