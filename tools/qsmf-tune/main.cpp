// qsmf-tune: reads a recording, chooses qsmf's F and alpha from it alone (qsmf::tune), prints
// the choice as text, JSON or ini. See --help (options.cpp) and docs/tuning.md.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>

#include "qsmf/tune/format.hpp"
#include "qsmf/tune/tune.hpp"
#include "tune_input.hpp"
#include "tune_options.hpp"

namespace {

using qsmf::cli::UsageError;

int fail(const std::string& message) {
  std::fprintf(stderr, "qsmf-tune: %s\n", message.c_str());
  return 2;
}

int run(const qsmf::cli::TuneOptions& o) {
  std::ios::sync_with_stdio(false);
  const qsmf::cli::Recording rec = qsmf::cli::read_recording(o, std::cin);
  qsmf::tune::Options to;
  to.sentinels = o.sentinels;
  for (double s : rec.sentinels)
    if (std::find(to.sentinels.begin(), to.sentinels.end(), s) == to.sentinels.end())
      to.sentinels.push_back(s);
  to.range = o.range;
  to.score = o.score;
  qsmf::tune::Result r;
  try {
    r = qsmf::tune::tune(rec.u, rec.T, to);
  } catch (const qsmf::tune::Error& e) { return fail(e.what()); }
  std::string out;
  switch (o.format) {
    case qsmf::cli::Format::json: out = qsmf::tune::to_json(r); break;
    case qsmf::cli::Format::ini: out = qsmf::tune::to_ini(r); break;
    case qsmf::cli::Format::text:
      out = qsmf::tune::to_text(r, {to.sentinels, rec.filter_input});
      for (const std::string& n : rec.notes) out += "input      " + n + "\n";
      break;
  }
  if (std::fwrite(out.data(), 1, out.size(), stdout) != out.size() || std::fflush(stdout) != 0) {
    std::fprintf(stderr, "qsmf-tune: error writing standard output\n");
    return 1;
  }
  if (r.diag.nonfinite != 0)
    std::fprintf(
        stderr, "qsmf-tune: %zu samples not finite (nan, inf): skipped (the filter refuses them)\n",
        r.diag.nonfinite);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const qsmf::cli::TuneOptions o = qsmf::cli::parse_tune_options(argc, argv);
    if (o.help) {
      std::fputs(qsmf::cli::tune_help_text, stdout);
      return std::fflush(stdout) == 0 ? 0 : 1;
    }
    return run(o);
  } catch (const UsageError& e) { return fail(e.what()); } catch (const std::exception& e) {
    std::fprintf(stderr, "qsmf-tune: %s\n", e.what());
    return 1;
  }
}
