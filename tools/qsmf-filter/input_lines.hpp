#pragma once
// qsmf-filter's input, line by line: which text of a line is the sample (the whole line, or one
// CSV column), the header line of --csv, and the messages for a line that is refused. The rules
// of the text itself are the shared recording reader's (qsmf/sim/recording.hpp); main() and the
// fuzz target both read through this class.
#include <cstddef>
#include <string>
#include <string_view>

#include "options.hpp"

namespace qsmf::cli {

class InputLines {
 public:
  // Throws UsageError for --column 0.
  explicit InputLines(const Options& o);

  enum class Kind { blank, header, sample };
  struct Line {
    Kind kind = Kind::blank;
    std::string_view sample{};  // for Kind::sample: the text to parse (a view into the line)
    std::string_view time{};    // with --time-column: the time stamp's text
  };

  // One input line without its '\n'. Throws UsageError naming the line (and column) if the line
  // holds a control byte, or --csv cannot find the column in it.
  Line read(std::string_view line);

  // The message for a sample the filter cannot parse, naming its line (and column).
  std::string not_a_number(std::string_view sample) const;

  // With --time-column: the line's time in seconds (read_time; a clock time that goes back by
  // more than 12 hours has passed midnight). Throws UsageError naming the line and column if it
  // is not a time or not after the previous line's.
  double time_of(const Line& l);

  // At the end of the input: the --column NAME header never came (the input was blank).
  bool header_missing() const { return expect_header_; }
  // What to say then (qsmf-filter, qsmf-tune and the playground say the same).
  std::string header_missing_message() const;

 private:
  std::string where() const;  // "line 4" or, with --csv, "line 4, column 2"

  const Options& o_;
  std::size_t column_ = 0;  // 0-based
  bool column_by_name_ = false;
  std::size_t time_column_ = 0;  // 0-based
  bool time_by_name_ = false;
  bool have_time_ = false;
  double last_time_ = 0, day_ = 0;  // day_: 86400 per midnight passed (clock times)
  unsigned long long last_time_line_ = 0;
  bool expect_header_ = false;
  unsigned long long line_no_ = 0;
};

// Text from the input as a message shows it: escaped (qsmf/hal/host/text_escape.hpp) and, if
// long, cut after 40 bytes with "...".
std::string shown_text(std::string_view text);

}  // namespace qsmf::cli
