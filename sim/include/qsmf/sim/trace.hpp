#pragma once
// A trace: what a filter is fed (u) beside what it should produce (truth, and the truth's
// derivative for scoring the filter's derivative output), sampled every T.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace qsmf::sim {

// What the sensor sent, per sample, so the HIL driver can put the very same frames on the bus.
enum class RawKind : uint8_t { none, ultrasonic_echo_us, encoder_count };

struct Trace {
  double T = 0;
  std::vector<double> t;         // sample times, s
  std::vector<double> u;         // filter input (may hold NaN: a sample the filter must refuse)
  std::vector<double> truth;     // empty when unknown (a user CSV without a truth column)
  std::vector<double> truth_d;   // d truth / dt; empty when unknown
  std::vector<double> truth_dd;  // d^2 truth / dt^2 (for the F rule); empty when unknown
  RawKind raw_kind = RawKind::none;
  std::vector<uint32_t> raw;  // echo time in us (0xFFFF = no echo) or encoder count (wraps)
  size_t raw_lead = 0;        // frames in raw before the one of sample 0 (1 for the encoder
                              // in velocity mode: its first frame only primes the difference)
  size_t size() const { return u.size(); }
  bool has_truth() const { return truth.size() == u.size() && !u.empty(); }
  bool has_truth_d() const { return truth_d.size() == u.size() && !u.empty(); }
};

// Reads a CSV with a header line. `column` names the input column (default: the first numeric
// column that is not time/truth), `truth_column` the truth (optional, "" = none), and time comes
// from a column named t or time (else sample index * T). The text follows the shared recording
// rules (recording.hpp): a control byte anywhere, or a cell that is not a number, throws
// std::runtime_error naming the file, line and column.
Trace read_csv_trace(const std::string& path, double T, const std::string& column,
                     const std::string& truth_column);
// The same from a stream; `name` is the file name the messages give.
Trace read_csv_trace(std::istream& in, const std::string& name, double T, const std::string& column,
                     const std::string& truth_column);

}  // namespace qsmf::sim
