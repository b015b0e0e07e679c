#pragma once
// qsmf-tune's command line, checked for form: every option known, values present and numbers
// where numbers are due, no option twice, every missing required option named in one message.
#include <optional>
#include <string>
#include <vector>

#include "options.hpp"  // qsmf-filter's: qsmf::cli::UsageError, which both tools exit 2 on
#include "qsmf/tune/tune.hpp"

namespace qsmf::cli {

enum class Format { text, json, ini };

struct TuneOptions {
  bool help = false;
  bool version = false;
  // Input: one number per line (or a CSV column) on standard input, a qsmf-node channel
  // decoded from a candump log, or one DBC signal of a candump log.
  std::optional<double> T;
  std::string T_text;
  bool csv = false, header = false;
  std::optional<std::string> column;
  std::optional<std::string> time_column;  // --csv --time-column N|NAME
  qsmf::sim::TimeUnit time_unit = qsmf::sim::TimeUnit::s;
  bool time_unit_given = false;
  std::string config, channel, replay, write_config;
  std::string candump, dbc, signal, counter;  // --candump LOG --dbc FILE --signal M.S [--counter C]
  // Tuning.
  std::vector<double> sentinels;
  // --range LO:HI or off. With --candump it replaces the DBC signal's [min|max] in the decoder
  // (values outside are held, as the printed qsmf-filter --range command holds them), and the
  // tuner's mask is not applied on top; otherwise LO:HI is the tuner's mask (range).
  std::optional<qsmf::tune::Range> range;
  std::string range_text;           // as given, for the printed command
  qsmf::hal::DbcRange dbc_range{};  // Kind::dbc: not given
  std::vector<double> alphas;       // empty: the tuner's default list
  qsmf::tune::Score score = qsmf::tune::Score::sure;
  bool find_steps = true;                          // --steps on|off (Options::find_steps)
  std::optional<qsmf::tune::Objective> objective;  // not given: value (or the channel's tune_for)
  Format format = Format::text;
  bool node_input() const { return !config.empty(); }
  bool dbc_input() const { return !candump.empty() || !dbc.empty() || !signal.empty(); }
};

// Throws UsageError naming the option and the reason.
TuneOptions parse_tune_options(int argc, const char* const* argv);

extern const char* const tune_help_text;

}  // namespace qsmf::cli
