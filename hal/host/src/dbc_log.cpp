// The samples of a DBC signal in a candump log: see dbc_log.hpp.
#include "qsmf/hal/host/dbc_log.hpp"

#include <errno.h>
#include <string.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "qsmf/hal/host/candump_log.hpp"
#include "qsmf/hal/host/dbc.hpp"
#include "qsmf/hal/host/text_escape.hpp"

namespace qsmf::hal {

namespace {
const char* reject_name(int r) {
  switch (Reject(r)) {
    case Reject::wrong_format: return "format";
    case Reject::wrong_length: return "length";
    case Reject::repeated: return "repeated";
    case Reject::out_of_range: return "range";
    case Reject::bad_crc: return "crc";
    case Reject::wrong_id: return "id";
    case Reject::none: break;
  }
  return "none";
}
}  // namespace

std::string describe(const DbcLogCounts& c) {
  uint64_t rejected = 0;
  std::string by;
  for (int r = 1; r < reject_reason_count; ++r) {
    if (c.rejected[r] == 0) continue;
    rejected += c.rejected[r];
    by +=
        std::string(by.empty() ? "" : ", ") + reject_name(r) + " " + std::to_string(c.rejected[r]);
  }
  std::string s = "frames " + std::to_string(c.frames) + ": samples " + std::to_string(c.samples) +
                  " (refused " + std::to_string(c.refused) + "), other identifiers " +
                  std::to_string(c.other_id) + ", not selected by the multiplexor " +
                  std::to_string(c.not_selected) + ", rejected " + std::to_string(rejected);
  if (!by.empty()) s += " (" + by + ")";
  s += ", lost " + std::to_string(c.lost);
  // Apart, because the two need different fixes: a range override for the first, the sender
  // for the second.
  if (c.refused != 0)
    s += "; refused for range " + std::to_string(c.refused_range) + " (" +
         (has_range(c.checked) ? "outside " : "") + range_text(c.checked) + "), NaN or infinite " +
         std::to_string(c.refused - c.refused_range);
  return s;
}

bool read_dbc_samples(std::istream& log, const std::string& log_name, const DbcSource& source,
                      const std::function<void(const DbcLogSample&)>& on_sample,
                      DbcLogCounts& counts, std::string& error) {
  DbcDecoder dec(source);
  if (const char* e = dec.setup_error()) {
    error = log_name + ": " + e;
    return false;
  }
  counts.checked = source.value;
  LogReader reader(log);
  LogRecord rec;
  while (reader.next(rec)) {
    ++counts.frames;
    const DbcReading r = dec.decode(rec.frame);
    counts.lost += r.lost;
    if (r.reject == Reject::wrong_id) {
      ++counts.other_id;
      continue;
    }
    if (!r.ok() && r.reject != Reject::out_of_range) {
      ++counts.rejected[int(r.reject)];
      continue;
    }
    if (r.ok() && !r.selected) {
      ++counts.not_selected;
      continue;
    }
    DbcLogSample s;
    s.seconds = rec.seconds;
    s.micros = rec.micros;
    s.value = r.value;
    s.refused = !r.ok();
    s.lost = r.lost;
    s.line = reader.line_number();
    ++counts.samples;
    if (s.refused) {
      ++counts.refused;
      if (std::isfinite(r.value)) ++counts.refused_range;
    }
    on_sample(s);
  }
  if (!reader.error().ok()) {
    error = log_name + ":" + std::to_string(reader.line_number()) + ": column " +
            std::to_string(reader.error().column + 1) + ": " + to_string(reader.error().error);
    return false;
  }
  return true;
}

double median_interval(const std::vector<DbcLogSample>& s) {
  std::vector<int64_t> dt;
  for (size_t i = 1; i < s.size(); ++i)
    if (const int64_t d = s[i].micros_since(s[i - 1]); d > 0) dt.push_back(d);
  if (dt.empty()) return 0.0;
  const auto mid = dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2);
  std::nth_element(dt.begin(), mid, dt.end());
  return double(*mid) / 1e6;
}

bool load_dbc_samples(const std::string& log_path, const std::string& dbc_path,
                      const std::string& signal, const std::string& counter,
                      std::vector<DbcLogSample>& samples, DbcLogCounts& counts,
                      std::string& error) {
  return load_dbc_samples(log_path, dbc_path, signal, counter, DbcRange{}, samples, counts, error);
}

bool load_dbc_samples(const std::string& log_path, const std::string& dbc_path,
                      const std::string& signal, const std::string& counter, const DbcRange& range,
                      std::vector<DbcLogSample>& samples, DbcLogCounts& counts,
                      std::string& error) {
  Dbc dbc;
  if (!load_dbc(dbc_path, dbc, error)) return false;
  DbcSource src;
  std::string why;
  if (!resolve_signal(dbc, signal, counter, range, src, why)) {
    error = "signal " + escape_text(signal) + ": " + why;
    return false;
  }
  std::ifstream in(log_path, std::ios::binary);
  if (!in) {
    error = log_path + ": cannot open the candump log: " + strerror(errno);
    return false;
  }
  return read_dbc_samples(
      in, log_path, src, [&](const DbcLogSample& s) { samples.push_back(s); }, counts, error);
}

}  // namespace qsmf::hal
