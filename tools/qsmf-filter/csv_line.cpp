#include "csv_line.hpp"

#include "options.hpp"

namespace qsmf::cli {

std::string_view trim(std::string_view s) {
  constexpr std::string_view space = " \t\r\n\f\v";
  const std::size_t b = s.find_first_not_of(space);
  if (b == std::string_view::npos) return {};
  const std::size_t e = s.find_last_not_of(space);
  return s.substr(b, e - b + 1);
}

bool is_column_number(std::string_view s) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

std::size_t column_number(std::string_view s) {
  std::size_t n = 0;
  for (char c : s) n = n * 10 + static_cast<std::size_t>(c - '0');
  return n;
}

namespace {

std::string_view unquote(std::string_view f) {
  f = trim(f);
  if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = trim(f.substr(1, f.size() - 2));
  return f;
}

// Calls fn(index, field) for each field; stops early when fn returns true.
template <class Fn> std::size_t for_each_field(std::string_view line, Fn fn) {
  std::size_t index = 0;
  for (;;) {
    const std::size_t comma = line.find(',');
    if (fn(index, unquote(line.substr(0, comma)))) return index;
    ++index;
    if (comma == std::string_view::npos) return index;
    line.remove_prefix(comma + 1);
  }
}

}  // namespace

std::size_t find_column(std::string_view header, std::string_view name,
                        unsigned long long line_no) {
  bool found = false;
  std::size_t at = 0;
  std::string names;
  for_each_field(header, [&](std::size_t i, std::string_view f) {
    if (f == name) {
      found = true;
      at = i;
      return true;
    }
    if (!names.empty()) names += ", ";
    names += f;
    return false;
  });
  if (!found)
    throw UsageError("line " + std::to_string(line_no) + ": the header has no column '" +
                     std::string(name) + "' (it has: " + names + ")");
  return at;
}

std::string_view csv_field(std::string_view line, std::size_t column, unsigned long long line_no) {
  std::string_view field;
  bool found = false;
  const std::size_t count = for_each_field(line, [&](std::size_t i, std::string_view f) {
    if (i != column) return false;
    field = f;
    found = true;
    return true;
  });
  if (!found)
    throw UsageError("line " + std::to_string(line_no) + ": has " + std::to_string(count) +
                     " columns, --column asks for column " + std::to_string(column + 1));
  return field;
}

}  // namespace qsmf::cli
