// qsmf-tune: reads a recording, chooses qsmf's F and alpha from it alone (qsmf::tune), prints
// the choice as text, JSON or ini. See --help (options.cpp) and docs/tuning.md.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "config.hpp"
#include "program.hpp"
#include "qsmf/tune/format.hpp"
#include "qsmf/tune/timestamps.hpp"
#include "qsmf/tune/tune.hpp"
#include "tune_config.hpp"
#include "tune_input.hpp"
#include "tune_options.hpp"

namespace {

using qsmf::cli::UsageError;

int fail(const std::string& message) {
  std::fprintf(stderr, "qsmf-tune: %s\n", message.c_str());
  return 2;
}

// --write-config: the configuration with the channel's keys replaced (qsmf::tune::node_keys),
// checked by the node's own parser before it is written.
void write_config(const qsmf::cli::TuneOptions& o, const qsmf::tune::Result& r, bool was_auto) {
  std::ifstream in(o.config, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) throw UsageError("--config " + o.config + ": cannot read: " + std::strerror(errno));
  qsmf::tune::NodeKeys k = qsmf::tune::node_keys(r);
  std::vector<qsmf::tune::NodeKey>& set = k.set;
  std::vector<std::string>& drop = k.drop;
  // A channel with F = auto gets the tuned F: its range and objective keys, which only F = auto
  // takes, go.
  if (was_auto) {
    drop.push_back("F_min");
    drop.push_back("F_max");
    drop.push_back("objective");
    std::fprintf(stderr,
                 "qsmf-tune: --write-config: [channel %s] had F = auto; it now has the tuned F "
                 "(its F_min and F_max dropped, and its objective if set)\n",
                 o.channel.c_str());
  }
  const std::string text = qsmf::cli::with_channel_keys(ss.str(), o.channel, set, drop, o.config);
  qsmf::node::NodeConfig check;
  std::string error;
  if (!qsmf::node::parse_config(text, o.write_config, check, error))
    throw std::runtime_error("the rewritten configuration does not parse: " + error);
  std::ofstream out(o.write_config, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out)
    throw std::runtime_error("--write-config " + o.write_config +
                             ": cannot write: " + std::strerror(errno));
}

int run(const qsmf::cli::TuneOptions& o) {
  std::ios::sync_with_stdio(false);
  const qsmf::cli::Recording rec = qsmf::cli::read_recording(o, std::cin);
  // Before tuning, so that it is said also when too little is left to tune.
  for (const std::string& d : rec.dropped) std::fprintf(stderr, "qsmf-tune: %s\n", d.c_str());
  qsmf::tune::Options to;
  to.sentinels = o.sentinels;
  for (double s : rec.sentinels)
    if (std::find(to.sentinels.begin(), to.sentinels.end(), s) == to.sentinels.end())
      to.sentinels.push_back(s);
  // With a DBC signal the range was the decoder's: what it held is NaN here already, and the
  // mask's own bounds (without the decoder's half-step slack) would judge the edge differently.
  if (!o.dbc_input()) to.range = o.range;
  if (!o.alphas.empty()) to.alphas = o.alphas;
  to.score = o.score;
  to.find_steps = o.find_steps;
  to.objective = o.objective.value_or(rec.objective);
  to.velocity_stage = rec.stage_allowed;
  // A node channel runs the gated stage (velocity = gated) but in fixed point or over time stamps.
  to.gated_stage = rec.gated_allowed;
  qsmf::tune::Result r;
  try {
    r = rec.timed ? qsmf::tune::tune(rec.t, rec.u, rec.T_given, to)
                  : qsmf::tune::tune(rec.u, rec.T, to);
  } catch (const qsmf::tune::Error& e) { return fail(e.what()); }
  if (!o.write_config.empty()) write_config(o, r, rec.channel_F_auto);
  std::string out;
  switch (o.format) {
    case qsmf::cli::Format::json: out = qsmf::tune::to_json(r); break;
    case qsmf::cli::Format::ini: out = qsmf::tune::to_ini(r); break;
    case qsmf::cli::Format::text:
      out = qsmf::tune::to_text(
          r, {to.sentinels, rec.filter_input, rec.filter_readable, rec.filter_reads_stdin});
      for (const std::string& n : rec.notes) out += "input      " + n + "\n";
      if (o.node_input()) {
        const qsmf::tune::NodeKeys k = qsmf::tune::node_keys(r);
        std::string keys;  // the velocity's keys, where it was chosen
        for (size_t i = 2; i < k.set.size(); ++i)
          keys += ", " + k.set[i].key + " = " + k.set[i].value;
        out += "config     [channel " + o.channel + "]: F = " + k.set[0].value +
               ", alpha = " + k.set[1].value + keys + " for the " +
               qsmf::tune::to_string(r.objective) +
               (o.objective ? " (--objective)" : " (the channel's tune_for)") +
               (o.write_config.empty() ? " (--write-config OUT writes them)"
                                       : " written to " + o.write_config) +
               "\n";
        if (r.sentinels_given && r.hold_sentinels)
          out += "config     hold the missing echoes: no_echo = no-sample in [channel " +
                 o.channel + "]\n";
      }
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
    if (o.version) return qsmf::program::print_version("qsmf-tune");
    return run(o);
  } catch (const UsageError& e) { return fail(e.what()); } catch (const std::exception& e) {
    std::fprintf(stderr, "qsmf-tune: %s\n", e.what());
    return 1;
  }
}
