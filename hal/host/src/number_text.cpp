#include "qsmf/hal/host/number_text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace qsmf::hal {

#if defined(__EMSCRIPTEN__)

namespace {
bool lower_is(char c, char l) { return c == l || c == char(l - 'a' + 'A'); }
}  // namespace

std::from_chars_result read_double_text(const char* b, const char* e, double& v) {
  const char* p = b;
  if (p != e && *p == '-') ++p;
  // strtod would also take blanks, '+' and hexadecimal: from_chars takes none of them.
  const bool starts =
      p != e && ((*p >= '0' && *p <= '9') || *p == '.' || lower_is(*p, 'i') || lower_is(*p, 'n'));
  if (!starts) return {b, std::errc::invalid_argument};
  if (*p == '0' && p + 1 != e && lower_is(p[1], 'x')) {  // from_chars reads the "0" alone
    v = *b == '-' ? -0.0 : 0.0;
    return {p + 1, std::errc()};
  }
  const std::string s(b, e);
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s.c_str(), &end);
  const char* ptr = b + (end - s.c_str());
  if (ptr == b) return {b, std::errc::invalid_argument};
  if (errno == ERANGE) return {ptr, std::errc::result_out_of_range};
  v = x;
  return {ptr, std::errc()};
}

std::string shortest_double_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  char buf[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

#else

std::from_chars_result read_double_text(const char* b, const char* e, double& v) {
  return std::from_chars(b, e, v);
}

std::string shortest_double_text(double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

#endif

}  // namespace qsmf::hal
