#pragma once
// qsmf-filter --candump LOG --dbc FILE --signal MESSAGE.SIGNAL: the samples of one DBC signal
// in a candump log (qsmf/hal/host/dbc_log.hpp, the node's decoder and checks), filtered, one
// line "t u x1 x2" per frame that carries the signal.
#include "options.hpp"

namespace qsmf::cli {

// Writes the output to standard output and the counts of the log's frames (and the filter's
// summary) to standard error, one "qsmf-filter: ..." line each. Returns the exit status; throws
// UsageError for a DBC, signal or log problem (naming FILE:LINE) after writing the lines of the
// samples before it, which are valid output.
int run_dbc(const Options& options);

}  // namespace qsmf::cli
