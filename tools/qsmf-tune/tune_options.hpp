#pragma once
// qsmf-tune's command line, checked for form: every option known, values present and numbers
// where numbers are due, no option twice, every missing required option named in one message.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "qsmf/tune/tune.hpp"

namespace qsmf_tune_cli {

// Every problem with the command line or the input: main() prints it and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Format { text, json, ini };

struct Options {
  bool help = false;
  // Input: one number per line (or a CSV column) on standard input, or a qsmf-node channel
  // decoded from a candump log.
  std::optional<double> T;
  std::string T_text;
  bool csv = false, header = false;
  std::optional<std::string> column;
  std::string config, channel, replay, write_config;
  // Tuning.
  std::vector<double> sentinels;
  std::optional<qsmf::tune::Range> range;
  qsmf::tune::Score score = qsmf::tune::Score::sure;
  Format format = Format::text;
  bool node_input() const { return !config.empty(); }
};

// Throws UsageError naming the option and the reason.
Options parse_options(int argc, const char* const* argv);

extern const char* const help_text;

}  // namespace qsmf_tune_cli
