#include "tune_input.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>

#include "channel_samples.hpp"
#include "config.hpp"
#include "dbc_range_note.hpp"
#include "input_lines.hpp"
#include "qsmf/hal/frame_id_text.hpp"
#include "qsmf/hal/host/candump_log.hpp"
#include "qsmf/hal/host/dbc.hpp"
#include "qsmf/hal/host/dbc_log.hpp"
#include "qsmf/hal/host/text_escape.hpp"
#include "qsmf/sim/recording.hpp"
#include "qsmf/tune/format.hpp"
#include "tune_options.hpp"

namespace qsmf::cli {
namespace {

// The periods lost just before a sample at t (an alive- or rolling-counter gap): the node steps
// once over them; here the filter holds (NaN) at each, one period apart, ending a period before t.
void hold_lost_periods(Recording& r, double t, uint32_t lost) {
  for (uint32_t j = lost; j >= 1; --j) {
    r.t.push_back(t - double(j) * r.T);
    r.u.push_back(std::numeric_limits<double>::quiet_NaN());
  }
}

}  // namespace

Recording read_recording(const TuneOptions& o, std::istream& in) {
  if (o.node_input()) return read_node_channel(o);
  if (o.dbc_input()) return read_dbc_signal(o);
  return read_numbers(in, o);
}

Recording read_node_channel(const TuneOptions& o) {
  qsmf::node::NodeConfig cfg;
  std::string error;
  if (!qsmf::node::load_config(o.config, cfg, error)) throw UsageError(error);
  const qsmf::node::ChannelConfig* ch = nullptr;
  std::string names;
  for (const auto& c : cfg.channels) {
    if (c.name == o.channel) ch = &c;
    names += (names.empty() ? "" : ", ") + qsmf::hal::escape_text(c.name);
  }
  if (!ch)
    throw UsageError("--channel " + qsmf::hal::escape_text(o.channel) + ": " + o.config +
                     " has no [channel " + qsmf::hal::escape_text(o.channel) +
                     "] (it has: " + names + ")");
  const auto src = qsmf::node::ChannelSamples::create(*ch, error);
  if (!src) throw UsageError(o.config + ":" + std::to_string(ch->line) + ": " + error);
  std::ifstream in(o.replay, std::ios::binary);
  if (!in) throw UsageError("--replay " + o.replay + ": cannot open: " + std::strerror(errno));

  Recording r;
  r.T = ch->T;  // nominal (with T = from-timestamps, nominal_T)
  r.objective = ch->tune_for == qsmf::node::TuneFor::derivative ? qsmf::tune::Objective::derivative
                                                                : qsmf::tune::Objective::value;
  r.filter_readable = false;
  r.stage_allowed = ch->policy != qsmf::node::Policy::fixed;  // the node's stage is float/double
  r.gated_allowed = r.stage_allowed && !ch->from_timestamps;
  r.channel_F_auto = ch->F_auto;
  if (ch->sensor == qsmf::node::Sensor::ultrasonic) {
    if (ch->ultrasonic.codec.no_echo == qsmf::hal::NoEcho::zero) r.sentinels.push_back(0.0);
    if (ch->ultrasonic.codec.no_echo == qsmf::hal::NoEcho::max_range)
      r.sentinels.push_back(ch->ultrasonic.codec.max_range_cm);
  }
  const qsmf::hal::FrameId id = src->input_id();
  // Routed as the node routes: this channel's identifier in its format, or the same number in
  // the other format when no channel has that one (the decoder then says wrong_format).
  bool other_format_taken = false;
  for (const auto& c : cfg.channels)
    if (c.input.id == id.id && c.input.extended != id.extended) other_format_taken = true;
  size_t frames = 0, for_channel = 0, primed = 0, held = 0, lost = 0, rejected = 0, bus_errors = 0;
  size_t rejected_by[qsmf::hal::reject_reason_count] = {};
  qsmf::hal::LogReader reader(in);
  qsmf::hal::LogRecord rec;
  while (reader.next(rec)) {
    ++frames;
    const qsmf::hal::CanFrame& f = rec.frame;
    if (f.error) {
      ++bus_errors;
      continue;
    }
    if (f.id != id.id || (f.extended != id.extended && other_format_taken)) continue;
    ++for_channel;
    const uint64_t rx_us = rec.seconds * 1000000u + rec.micros;
    const qsmf::node::DecodedSample s = src->on_frame(f, rx_us);
    if (s.reject != qsmf::hal::Reject::none) {
      ++rejected;
      ++rejected_by[int(s.reject)];
      continue;
    }
    lost += s.lost;
    const double t = double(rec.seconds) + 1e-6 * double(rec.micros);
    switch (s.kind) {
      case qsmf::hal::SampleKind::none: ++primed; break;
      case qsmf::hal::SampleKind::hold:
        ++held;
        r.t.push_back(t);
        r.u.push_back(std::numeric_limits<double>::quiet_NaN());
        break;
      case qsmf::hal::SampleKind::sample:
        hold_lost_periods(r, t, s.periods > 1 ? s.periods - 1 : 0);
        r.t.push_back(t);
        r.u.push_back(s.value);
        break;
    }
  }
  if (!reader.error().ok()) throw UsageError(o.replay + ": " + reader.describe_error());
  if (for_channel == 0)
    throw UsageError("--replay " + o.replay + ": no frame for [channel " + ch->name + "] (" +
                     qsmf::hal::frame_id_text(id).c_str() + ") among its " +
                     std::to_string(frames) + " frames");
  std::string why;
  for (int k = 1; k < qsmf::hal::reject_reason_count; ++k)
    if (rejected_by[k])
      why += std::string(why.empty() ? "" : ", ") + qsmf::hal::to_string(qsmf::hal::Reject(k)) +
             " " + std::to_string(rejected_by[k]);
  r.notes.push_back(std::to_string(frames) + " frames in " + o.replay + ", " +
                    std::to_string(for_channel) + " for [channel " + ch->name + "] (" +
                    qsmf::hal::frame_id_text(id).c_str() + "): " + std::to_string(r.u.size()) +
                    " samples, " + std::to_string(primed) + " priming, " + std::to_string(held) +
                    " held (no sample), " + std::to_string(rejected) + " rejected" +
                    (why.empty() ? "" : " (" + why + ")") + ", " + std::to_string(lost) + " lost" +
                    (bus_errors ? ", " + std::to_string(bus_errors) + " error frames" : ""));
  if (ch->from_timestamps)
    r.notes.push_back(
        "[channel " + ch->name +
        "] takes dt from timestamps: tuned at its nominal T = " + std::to_string(r.T) + " s");
  return r;
}

Recording read_dbc_signal(const TuneOptions& o) {
  std::vector<qsmf::hal::DbcLogSample> samples;
  qsmf::hal::DbcLogCounts counts;
  std::string error;
  if (!qsmf::hal::load_dbc_samples(o.candump, o.dbc, o.signal, o.counter, o.dbc_range, samples,
                                   counts, error))
    throw UsageError(error);
  Recording r;
  r.filter_reads_stdin = false;
  r.filter_input = "--candump " + o.candump + " --dbc " + o.dbc + " --signal " + o.signal +
                   (o.counter.empty() ? std::string() : " --counter " + o.counter) +
                   (o.range_text.empty() ? std::string() : " --range " + o.range_text);
  if (o.T) {
    r.T = *o.T;
  } else {
    r.T = qsmf::hal::median_interval(samples);
    if (!(r.T > 0))
      throw UsageError("--candump " + o.candump + ": fewer than two frames of " +
                       qsmf::hal::escape_text(o.signal) + " with increasing time stamps (" +
                       qsmf::hal::describe(counts) + "); give --T");
    r.notes.push_back("T = " + qsmf::tune::shortest(r.T) +
                      " s, the median interval between the signal's frames (--T sets it)");
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  size_t lost = 0;
  for (const qsmf::hal::DbcLogSample& s : samples) {
    hold_lost_periods(r, s.t(), s.lost);
    lost += s.lost;
    r.t.push_back(s.t());
    r.u.push_back(s.refused ? nan : s.value);
  }
  r.notes.push_back(o.candump + ": " + qsmf::hal::describe(counts) +
                    (counts.refused ? "; refused values held" : "") +
                    (lost ? "; lost periods held" : ""));
  if (counts.refused_range != 0)
    r.dropped.push_back(
        o.candump + ": " + std::to_string(counts.refused_range) +
        " values refused for range (outside " +
        (o.dbc_range.kind == qsmf::hal::DbcRange::Kind::dbc ? "the DBC's " : "") +
        qsmf::hal::range_text(counts.checked) + "): held" +
        (o.dbc_range.kind == qsmf::hal::DbcRange::Kind::dbc ? qsmf::cli::dbc_range_advice : ""));
  return r;
}

Recording read_numbers(std::istream& in, const TuneOptions& o) {
  Recording r;
  r.timed = o.time_column.has_value();
  if (o.T) r.T_given = *o.T;
  r.T = o.T.value_or(0.0);
  r.filter_input = o.csv ? "--csv" + (o.column ? " --column " + *o.column : std::string()) +
                               (o.header ? " --header" : "")
                         : std::string();
  if (o.time_column)
    r.filter_input += " --time-column " + *o.time_column +
                      (o.time_unit == qsmf::sim::TimeUnit::ms ? " --time-unit ms" : "");
  // qsmf-filter's own reader of its input lines (tools/qsmf-filter/input_lines.hpp, over the
  // shared recording reader): the same text is taken, and refused with the same messages.
  Options fo;
  fo.csv = o.csv;
  fo.header = o.header;
  fo.column = o.column;
  fo.time_column = o.time_column;
  fo.time_unit = o.time_unit;
  InputLines lines(fo);
  std::string line;
  while (std::getline(in, line)) {
    const InputLines::Line l = lines.read(line);
    if (l.kind != InputLines::Kind::sample) continue;
    const std::optional<double> x = qsmf::sim::read_double(l.sample);
    if (!x) throw UsageError(lines.not_a_number(l.sample));
    r.t.push_back(r.timed ? lines.time_of(l) : double(r.u.size()) * r.T);
    r.u.push_back(*x);
  }
  if (in.bad()) throw std::runtime_error("error reading standard input");
  if (lines.header_missing()) throw UsageError(lines.header_missing_message());
  return r;
}

}  // namespace qsmf::cli
