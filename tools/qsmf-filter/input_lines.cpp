#include "input_lines.hpp"

#include "qsmf/hal/host/text_escape.hpp"
#include "qsmf/sim/recording.hpp"

namespace qsmf::cli {

namespace rec = qsmf::sim;

std::string shown_text(std::string_view text) {
  if (text.size() > 40) return hal::escape_text(text.substr(0, 40)) + "...";
  return hal::escape_text(text);
}

InputLines::InputLines(const Options& o) : o_(o) {
  // With --csv the column is a number (from 1) or, if it is not all digits, a header name
  // looked up in the first non-blank line.
  if (o.csv && o.column) {
    column_by_name_ = !rec::is_column_number(*o.column);
    if (!column_by_name_) {
      column_ = rec::column_number(*o.column);
      if (column_ == 0) throw UsageError("--column: columns are counted from 1");
      --column_;
    }
  }
  if (o.csv && o.time_column) {
    time_by_name_ = !rec::is_column_number(*o.time_column);
    if (!time_by_name_) {
      time_column_ = rec::column_number(*o.time_column);
      if (time_column_ == 0) throw UsageError("--time-column: columns are counted from 1");
      --time_column_;
    }
  }
  expect_header_ = o.csv && (column_by_name_ || time_by_name_ || o.header);
}

std::string InputLines::where() const {
  std::string w = "line " + std::to_string(line_no_);
  if (o_.csv) w += ", column " + std::to_string(column_ + 1);
  return w;
}

InputLines::Line InputLines::read(std::string_view line) {
  ++line_no_;
  const std::string_view body = rec::line_body(line);
  if (const std::size_t at = hal::find_control_byte(body); at != std::string_view::npos) {
    // Name the byte, where it is, and the value that holds it: the line, or its CSV field.
    std::string msg = "line " + std::to_string(line_no_);
    std::string_view value = rec::trim_blanks(body);
    if (o_.csv) {
      const std::size_t field = rec::csv_field_index_at(body, at);
      msg += ", column " + std::to_string(field + 1);
      value = rec::csv_field(body, field).value_or(value);
    }
    msg += ", character " + std::to_string(at + 1) + ": control character " +
           hal::escape_byte(static_cast<unsigned char>(body[at])) + " in '" + shown_text(value) +
           "'";
    throw UsageError(msg);
  }
  const std::string_view text = rec::trim_blanks(body);
  if (text.empty()) return {};
  if (!o_.csv) return {Kind::sample, text};
  if (expect_header_) {
    expect_header_ = false;
    auto look_up = [&](const std::string& name) {
      const auto at = rec::find_column(text, name);
      if (!at) {
        std::string names;
        for (std::string_view f : rec::csv_fields(text)) {
          if (!names.empty()) names += ", ";
          names += hal::escape_text(f);
        }
        throw UsageError("line " + std::to_string(line_no_) + ": the header has no column '" +
                         hal::escape_text(name) + "' (it has: " + names + ")");
      }
      return *at;
    };
    if (column_by_name_) column_ = look_up(*o_.column);
    if (time_by_name_) time_column_ = look_up(*o_.time_column);
    return {Kind::header, {}, {}};
  }
  const auto field = rec::csv_field(text, column_);
  if (!field)
    throw UsageError("line " + std::to_string(line_no_) + ": has " +
                     std::to_string(rec::csv_fields(text).size()) +
                     " columns, --column asks for column " + std::to_string(column_ + 1));
  if (!o_.time_column) return {Kind::sample, *field, {}};
  const auto time = rec::csv_field(text, time_column_);
  if (!time)
    throw UsageError("line " + std::to_string(line_no_) + ": has " +
                     std::to_string(rec::csv_fields(text).size()) +
                     " columns, --time-column asks for column " + std::to_string(time_column_ + 1));
  return {Kind::sample, *field, *time};
}

double InputLines::time_of(const Line& l) {
  const std::string at =
      "line " + std::to_string(line_no_) + ", column " + std::to_string(time_column_ + 1);
  const std::optional<double> t = rec::read_time(l.time, o_.time_unit);
  if (!t)
    throw UsageError(at + ": '" + shown_text(l.time) +
                     "' is not a time (seconds, milliseconds with --time-unit ms, or a clock time "
                     "hh:mm:ss.fff)" +
                     (line_no_ == 1 && !o_.header && !column_by_name_ && !time_by_name_
                          ? " (a header line? use --header, or --time-column NAME)"
                          : ""));
  double now = *t + day_;
  if (have_time_ && rec::is_clock_time(l.time) && now < last_time_ - 43200) {
    day_ += 86400;  // past midnight
    now += 86400;
  }
  if (have_time_ && !(now > last_time_))
    throw UsageError(at + ": time '" + shown_text(l.time) +
                     "' is not after the previous sample's (line " +
                     std::to_string(last_time_line_) + "): the times must increase");
  have_time_ = true;
  last_time_ = now;
  last_time_line_ = line_no_;
  return now;
}

std::string InputLines::header_missing_message() const {
  return "the input is empty: no header line" +
         (o_.column ? " with the column '" + qsmf::hal::escape_text(*o_.column) + "'"
                    : std::string());
}

std::string InputLines::not_a_number(std::string_view sample) const {
  std::string msg = where() + ": '" + shown_text(sample) + "' is not a number";
  if (o_.csv && line_no_ == 1 && !o_.header && !column_by_name_)
    msg += " (a header line? use --header, or --column NAME)";
  return msg;
}

}  // namespace qsmf::cli
