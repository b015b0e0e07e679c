// The browser playground's module (embind): the library's own readers, filters and tuner on
// arrays, so that what the page plots is what qsmf-filter and qsmf-tune give for the same input.
//   readSamples(args, text)  qsmf-filter's option parser and line reader (--csv, --column, ...)
//                            on a recording's text: {values, error}
//   filter(args, u)          the filter qsmf-filter builds from the same command line, stepped
//                            over the array with the registry's start rule: {x1, x2, rejected,
//                            error}; args is a qsmf-filter command line without the program name
//   tune(u, T, sentinels, range)  qsmf::tune, its result as qsmf-tune --format json prints it
//   kinds()                  the registry's kinds and their parameters, as JSON, for the controls
// Errors are the tools' own messages, returned (never thrown into JavaScript).
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "filter_runner.hpp"
#include "input_lines.hpp"
#include "options.hpp"
#include "program.hpp"
#include "qsmf/registry/kinds.hpp"
#include "qsmf/registry/params.hpp"
#include "qsmf/sim/recording.hpp"
#include "qsmf/tune/format.hpp"
#include "qsmf/tune/tune.hpp"

namespace {

using emscripten::val;

std::vector<std::string> strings_of(const val& a) {
  return emscripten::vecFromJSArray<std::string>(a);
}

qsmf::cli::Options options_of(const std::vector<std::string>& args) {
  std::vector<const char*> argv{"qsmf-filter"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  return qsmf::cli::parse_options(int(argv.size()), argv.data());
}

val float64_array(const std::vector<double>& v) {
  return val::global("Float64Array")
      .new_(emscripten::typed_memory_view(v.size(), v.data()))
      .call<val>("slice");  // a copy: the view would die with v
}

val result_error(const std::string& message) {
  val r = val::object();
  r.set("error", message);
  return r;
}

// The samples qsmf-filter reads from this text with these options, as doubles.
val read_samples(const val& args_in, const std::string& text) {
  std::vector<double> values;
  try {
    const qsmf::cli::Options o = options_of(strings_of(args_in));
    qsmf::cli::InputLines input(o);
    size_t b = 0;
    while (b < text.size()) {
      size_t e = text.find('\n', b);
      if (e == std::string::npos) e = text.size();
      std::string_view line(text.data() + b, e - b);
      b = e + 1;
      const qsmf::cli::InputLines::Line l = input.read(line);
      if (l.kind != qsmf::cli::InputLines::Kind::sample) continue;
      const std::optional<double> x = qsmf::sim::read_double(l.sample);
      if (!x) return result_error("qsmf-filter: " + input.not_a_number(l.sample));
      values.push_back(*x);
    }
    if (input.header_missing())
      return result_error("qsmf-filter: " + input.header_missing_message());
  } catch (const qsmf::cli::UsageError& e) {
    return result_error(std::string("qsmf-filter: ") + e.what());
  }
  val r = val::object();
  r.set("values", float64_array(values));
  r.set("error", std::string());
  return r;
}

val filter(const val& args_in, const val& u_in) {
  const std::vector<double> u = emscripten::convertJSArrayToNumberVector<double>(u_in);
  std::vector<double> x1(u.size()), x2(u.size());
  uint64_t rejected = 0;
  try {
    const qsmf::cli::Options o = options_of(strings_of(args_in));
    if (o.type != qsmf::cli::SampleType::f64)
      return result_error("qsmf-filter: the playground filters in double (--type double)");
    const auto f = qsmf::cli::make_filter(o);
    f->run(u.data(), nullptr, x1.data(), x2.data(), u.size());
    rejected = f->counts().rejected;
  } catch (const qsmf::cli::UsageError& e) {
    return result_error(std::string("qsmf-filter: ") + e.what());
  }
  val r = val::object();
  r.set("x1", float64_array(x1));
  r.set("x2", float64_array(x2));
  r.set("rejected", double(rejected));
  r.set("error", std::string());
  return r;
}

val tune(const val& u_in, double T, const val& sentinels, const val& range) {
  const std::vector<double> u = emscripten::convertJSArrayToNumberVector<double>(u_in);
  qsmf::tune::Options o;
  o.sentinels = emscripten::convertJSArrayToNumberVector<double>(sentinels);
  if (!range.isNull() && !range.isUndefined()) {
    const std::vector<double> lh = emscripten::convertJSArrayToNumberVector<double>(range);
    if (lh.size() == 2) o.range = qsmf::tune::Range{lh[0], lh[1]};
  }
  val r = val::object();
  try {
    r.set("json", qsmf::tune::to_json(qsmf::tune::tune(std::span<const double>(u), T, o)));
    r.set("error", std::string());
  } catch (const qsmf::tune::Error& e) { r.set("error", std::string("qsmf-tune: ") + e.what()); }
  return r;
}

// {"kinds": [{"name": "qsmf", "params": [{"name": "F", "what": ..., "default": ...}, ...]}, ...]}
std::string kinds() {
  std::string s = "{\"kinds\": [";
  for (size_t i = 0; i < qsmf::registry::all_kinds.size(); ++i) {
    const qsmf::registry::Kind k = qsmf::registry::all_kinds[i];
    s += std::string(i ? ", " : "") + "{\"name\": \"" + qsmf::registry::name(k) +
         "\", \"params\": [";
    const auto ps = qsmf::registry::params(k);
    for (size_t j = 0; j < ps.size(); ++j) {
      s += std::string(j ? ", " : "") + "{\"name\": \"" + ps[j].name + "\", \"option\": \"" +
           qsmf::registry::option_name(ps[j]) +
           "\", \"has_default\": " + (ps[j].has_default ? "true" : "false") +
           ", \"default\": " + qsmf::registry::shortest(ps[j].default_value) + "}";
    }
    s += "]}";
  }
  return s + "]}";
}

std::string version() { return qsmf::program::version_summary(); }

}  // namespace

EMSCRIPTEN_BINDINGS(qsmf_playground) {
  emscripten::function("readSamples", &read_samples);
  emscripten::function("filter", &filter);
  emscripten::function("tune", &tune);
  emscripten::function("kinds", &kinds);
  emscripten::function("version", &version);
}
