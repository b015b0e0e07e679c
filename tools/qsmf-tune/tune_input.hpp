#pragma once
// Where qsmf-tune's samples come from. Every source yields (t, u) samples and the period T;
// read_recording() picks the source the options name, so a new source (a candump log decoded
// through a DBC file, say) is one more function here and one more branch there.
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "tune_options.hpp"

namespace qsmf::cli {

struct Recording {
  std::vector<double> t, u;  // u: NaN where the source has no sample (held by the filter)
  double T = 0;
  // --time-column: t is the input's own time stamps, to be put onto one period
  // (qsmf/tune/timestamps.hpp) at T_given or else their median interval.
  bool timed = false;
  std::optional<double> T_given;
  // "No reading" values the source itself knows of (a channel's no-echo value), besides the
  // user's --sentinel values.
  std::vector<double> sentinels;
  // How qsmf-filter would read the same input (for the command line in the text output).
  std::string filter_input;
  std::vector<std::string> notes;  // what the source counted (frames rejected, lost, ...)
  // What the source dropped that the user may want to undo, for standard error whatever the
  // format (values refused for the DBC's range).
  std::vector<std::string> dropped;
  // The objective the source asks for (a node channel's tune_for), where --objective is not given.
  qsmf::tune::Objective objective = qsmf::tune::Objective::value;
  bool stage_allowed = true;  // the velocity stage may be chosen (not a fixed-point channel)
  // The gated stage may be chosen: not on a fixed-point channel (the node's gated stage is float and
  // double) nor on one with T = from-timestamps (the tuner's gated search scores at one period).
  bool gated_allowed = true;
  bool filter_readable = true;     // qsmf-filter could read the same input (not a CAN log)
  bool filter_reads_stdin = true;  // false: filter_input names the files (--candump ...)
  bool channel_F_auto = false;     // a node channel with F = auto (--write-config fixes its F)
};

Recording read_recording(const TuneOptions& o, std::istream& in);

// One number per line, or one column of a CSV; t = k T.
Recording read_numbers(std::istream& in, const TuneOptions& o);

// A qsmf-node channel's frames in a candump log (--config, --channel, --replay), decoded by the
// channel's own decoder and codec (boards/linux/src/channel_samples.hpp); t = the log's time.
// A "hold" (no echo configured as no-sample) is NaN, as are the periods lost in alive-counter
// gaps; a no-echo value read as 0 or the maximum range is one of `sentinels`.
Recording read_node_channel(const TuneOptions& o);

// One DBC signal of a candump log (--candump, --dbc, --signal, --counter), decoded by
// qsmf/hal/host/dbc_log.hpp as qsmf-node's sensor = dbc channel decodes it; t = the log's time.
// Refused values (NaN, infinite, outside [min|max]) and the periods lost in rolling-counter gaps
// are NaN (held). T is --T, or else the median interval between the signal's frames.
Recording read_dbc_signal(const TuneOptions& o);

}  // namespace qsmf::cli
