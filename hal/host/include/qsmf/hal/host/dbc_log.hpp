#pragma once
// Host only: the samples of one DBC signal in a candump -l log, in log order, as the tools that
// filter or tune from a recorded bus read them (qsmf-filter --candump --dbc --signal; qsmf-tune).
// Each frame goes through DbcDecoder (dbc_source.hpp), so the checks are the node's: frames of
// other identifiers are skipped, frames of the message in the wrong format or length, and
// repeated rolling counters, are counted as rejected, a frame whose multiplexor selects another
// signal is counted apart, and a decoded value that is NaN, infinite or outside the signal's
// [min|max] is handed over marked refused (its value as decoded), so that the caller refuses it
// and counts it, as the filter refuses NaN.
#include <stddef.h>
#include <stdint.h>

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "qsmf/hal/dbc_source.hpp"
#include "qsmf/hal/decode.hpp"

namespace qsmf::hal {

struct DbcLogSample {
  uint64_t seconds = 0;  // the log's time stamp
  uint32_t micros = 0;
  double value = 0.0;    // the physical value as decoded
  bool refused = false;  // NaN, infinite or outside [min|max]: not a sample for a filter
  uint32_t lost = 0;     // frames missing just before this one (rolling-counter gap)
  size_t line = 0;       // the log line
  double t() const { return double(seconds) + double(micros) * 1e-6; }
  // Microseconds since another sample (exact, from the integer time stamps); negative if earlier.
  int64_t micros_since(const DbcLogSample& earlier) const {
    return (int64_t(seconds) - int64_t(earlier.seconds)) * 1000000 + int64_t(micros) -
           int64_t(earlier.micros);
  }
};

struct DbcLogCounts {
  uint64_t frames = 0;                          // frames read from the log
  uint64_t other_id = 0;                        // frames of other identifiers (skipped)
  uint64_t not_selected = 0;                    // the message's multiplexor selected another signal
  uint64_t rejected[reject_reason_count] = {};  // by Reject (format, length, repeated)
  uint64_t lost = 0;                            // rolling-counter gaps
  uint64_t samples = 0;                         // handed to the callback, refused ones included
  uint64_t refused = 0;                         // of samples: NaN, infinite or out of range
  uint64_t refused_range = 0;  // of refused: finite but outside the range (the rest: NaN, Inf)
  DbcSignal checked{};         // the signal as decoded: min and max are the range checked
};

// "frames 1200: samples 600 (refused 2), other identifiers 590, not selected 0, rejected 8
// (length 3, repeated 5), lost 4" for a tool's summary on standard error; when values were
// refused, "; refused for range 2 (outside [-20|20]), NaN or infinite 0" follows.
std::string describe(const DbcLogCounts& c);

// Reads the log to its end and calls on_sample for every frame that carries the signal. false on
// the first line that does not parse: error is "LOG:LINE: column C: what" (the samples before it
// were delivered, and the counts are the counts so far).
bool read_dbc_samples(std::istream& log, const std::string& log_name, const DbcSource& source,
                      const std::function<void(const DbcLogSample&)>& on_sample,
                      DbcLogCounts& counts, std::string& error);

// The median of the positive intervals between the samples' time stamps, in seconds (0 when
// there are fewer than two): the nominal period of a signal whose sender's rate is not known.
double median_interval(const std::vector<DbcLogSample>& samples);

// All of it in one call, from file names: loads the DBC, resolves MESSAGE.SIGNAL (and the
// optional counter signal, "" for none), reads the log. false with an error naming the file and
// line (or the signal) on any problem.
bool load_dbc_samples(const std::string& log_path, const std::string& dbc_path,
                      const std::string& signal, const std::string& counter,
                      std::vector<DbcLogSample>& samples, DbcLogCounts& counts, std::string& error);
// The same with the signal's [min|max] replaced by range (resolve_signal in dbc.hpp).
bool load_dbc_samples(const std::string& log_path, const std::string& dbc_path,
                      const std::string& signal, const std::string& counter, const DbcRange& range,
                      std::vector<DbcLogSample>& samples, DbcLogCounts& counts, std::string& error);

}  // namespace qsmf::hal
