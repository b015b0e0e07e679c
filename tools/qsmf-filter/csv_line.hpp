#pragma once
// Splitting input lines: whitespace trimming and plain comma-separated fields (no quoted commas;
// a field's surrounding spaces and one pair of surrounding double quotes are removed).
#include <cstddef>
#include <string>
#include <string_view>

namespace qsmf::cli {

std::string_view trim(std::string_view s);

// True if the --column value is all digits (a column number rather than a header name).
bool is_column_number(std::string_view s);
std::size_t column_number(std::string_view s);  // is_column_number(s) must hold

// The 0-based index of the header field equal to name; throws UsageError if there is none.
std::size_t find_column(std::string_view header, std::string_view name, unsigned long long line_no);

// Field `column` (0-based) of a data line, trimmed; throws UsageError if the line is too short.
std::string_view csv_field(std::string_view line, std::size_t column, unsigned long long line_no);

}  // namespace qsmf::cli
