#pragma once
// --F auto's two additions to a run: the range of F taken from the input when the user gives
// none, and the --trace-params file of the tunings the filter chose.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "filter_runner.hpp"
#include "options.hpp"

namespace qsmf::cli {

// --F auto without --F-min and --F-max: sets them to the range qsmf-tune would search on these
// samples at o's T (qsmf::tune::searched_F_range), and returns the line that says so on
// standard error. A UsageError when the tuner cannot read a range from them.
std::string set_F_range_from(Options& o, const std::vector<double>& samples);

// --trace-params FILE: "t F alpha" for the start, then a line whenever the switch count moves.
class ParamTrace {
 public:
  // Opens the file; throws UsageError naming it if it cannot be written.
  explicit ParamTrace(const std::string& path);
  ~ParamTrace();
  ParamTrace(const ParamTrace&) = delete;
  ParamTrace& operator=(const ParamTrace&) = delete;
  // After each sample the filter was given, at time t (s).
  void after(const Runner& runner, double t);
  // Flushes and closes; false if writing failed.
  bool close();

 private:
  std::FILE* f_ = nullptr;
  bool started_ = false;
  uint32_t switches_ = 0;
  std::string path_;
};

}  // namespace qsmf::cli
