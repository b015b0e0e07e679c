#pragma once
// Where qsmf-tune's samples come from. Every source yields (t, u) samples and the period T;
// read_recording() picks the source the options name, so a new source (a candump log decoded
// through a DBC file, say) is one more function here and one more branch there.
#include <istream>
#include <string>
#include <vector>

#include "tune_options.hpp"

namespace qsmf::cli {

struct Recording {
  std::vector<double> t, u;  // u: NaN where the source has no sample (held by the filter)
  double T = 0;
  // "No reading" values the source itself knows of (a channel's no-echo value), besides the
  // user's --sentinel values.
  std::vector<double> sentinels;
  // How qsmf-filter would read the same input (for the command line in the text output).
  std::string filter_input;
  std::vector<std::string> notes;  // what the source counted (frames rejected, lost, ...)
};

Recording read_recording(const TuneOptions& o, std::istream& in);

// One number per line, or one column of a CSV; t = k T.
Recording read_numbers(std::istream& in, const TuneOptions& o);

}  // namespace qsmf::cli
