#include "auto_tuning.hpp"

#include <cmath>

#include "qsmf/sim/recording.hpp"
#include "qsmf/tune/tune.hpp"

namespace qsmf::cli {

std::string set_F_range_from(Options& o, const std::vector<double>& samples) {
  qsmf::tune::FRange r;
  try {
    r = qsmf::tune::searched_F_range(samples, o.param("T").value);
  } catch (const qsmf::tune::Error& e) {
    throw UsageError(std::string("--F auto: no range of F from this input (") + e.what() +
                     "); give --F-min and --F-max");
  }
  for (const auto& [name, x] : {std::pair{"F_min", r.F_min}, std::pair{"F_max", r.F_max}}) {
    Number& n = o.params[name];
    n.given = true;
    n.value = x;
    n.text.clear();
    qsmf::sim::append_number(n.text, x);
  }
  return "--F auto: F in [" + o.param("F_min").text + ", " + o.param("F_max").text +
         "] (the range qsmf-tune searches on this input)";
}

ParamTrace::ParamTrace(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) throw UsageError("--trace-params " + path + ": cannot write the file");
}

ParamTrace::~ParamTrace() {
  if (f_ != nullptr) std::fclose(f_);
}

void ParamTrace::after(const Runner& runner, double t) {
  const std::optional<registry::Tuning> k = runner.tuning();
  if (!k || (started_ && k->switches == switches_)) return;
  started_ = true;
  switches_ = k->switches;
  std::string line;
  qsmf::sim::append_number(line, t);
  line.push_back(' ');
  qsmf::sim::append_number(line, k->F);
  line.push_back(' ');
  qsmf::sim::append_number(line, k->alpha);
  line.push_back('\n');
  std::fputs(line.c_str(), f_);
}

bool ParamTrace::close() {
  const bool ok = std::fflush(f_) == 0 && !std::ferror(f_);
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  return ok && closed;
}

}  // namespace qsmf::cli
