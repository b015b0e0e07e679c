// Fuzz target: qsmf-filter's input path, through its own functions (qsmf::filter_cli, all of
// tools/qsmf-filter but main.cpp, whose loop is mirrored below): the option parser, the input
// lines (InputLines over the shared recording reader: control bytes, CSV columns, the header),
// the sample parser (read_double / read_float) and every filter x number type behind Runner.
//
// Input: byte 0 < 0x80: an option set from the table below, then the rest is standard input;
//        byte 0 >= 0x80: the rest is argv, NUL-separated, and a fixed sample set is filtered.
// Invariants:
//   - parse_options, make_runner and InputLines throw only UsageError, with a non-empty message
//     that holds no raw control byte (the input's text is escaped);
//   - a line InputLines accepts holds no control byte;
//   - Runner::step accepts a token exactly when the CLI's number parser does (for the float type
//     read_float, otherwise read_double), appends nothing when it refuses, and otherwise
//     appends two fields that parse back as numbers;
//   - an accepted finite double round-trips bit for bit through append_number (%.17g).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "filter_runner.hpp"
#include "fuzz_check.hpp"
#include "input_lines.hpp"
#include "options.hpp"
#include "qsmf/hal/host/text_escape.hpp"
#include "qsmf/sim/recording.hpp"

namespace {

using namespace qsmf::cli;
using qsmf::hal::find_control_byte;
using qsmf::sim::append_number;
using qsmf::sim::line_body;
using qsmf::sim::read_double;
using qsmf::sim::read_float;
using qsmf::sim::trim_blanks;

const std::vector<std::vector<const char*>> option_sets = {
    {"--F", "200", "--alpha", "4", "--T", "0.001"},
    {"--F", "200", "--alpha", "4", "--T", "0.001", "--type", "float"},
    {"--F", "200", "--alpha", "4", "--T", "0.001", "--type", "q16_16"},
    {"--F", "200", "--alpha", "4", "--T", "0.001", "--type", "q8_24"},
    {"--F", "200", "--alpha", "4", "--T", "0.001", "--type", "q24_8"},
    {"--F", "200", "--alpha", "4", "--T", "0.001", "--x0", "0", "--v0", "0"},
    {"--filter", "esds-be", "--F", "200", "--T", "0.001"},
    {"--filter", "esds-euler", "--F", "200", "--T", "0.001", "--type", "float"},
    {"--filter", "butterworth", "--cutoff", "20", "--T", "0.001"},
    {"--filter", "butterworth", "--cutoff", "20", "--T", "0.001", "--type", "q16_16"},
    {"--filter", "median", "--window", "5", "--T", "0.001"},
    {"--filter", "one-euro", "--min-cutoff", "1", "--beta", "0.01", "--T", "0.001"},
    {"--F", "200", "--alpha", "4", "--T", "0.001", "--csv", "--column", "2"},
    {"--F", "200", "--alpha", "4", "--T", "0.001", "--csv", "--column", "pos", "--type", "q16_16"},
};

SampleType type_of(const Options& o) { return o.type; }

bool parses_as_number(std::string_view field) {
  return read_double(trim_blanks(field)).has_value();
}

// The two fields step() appended, separated by sep.
void check_output(std::string_view appended, char sep) {
  const size_t k = appended.find(sep);
  FUZZ_CHECK(k != std::string_view::npos, "no separator in \"%.*s\"", int(appended.size()),
             appended.data());
  FUZZ_CHECK(parses_as_number(appended.substr(0, k)) && parses_as_number(appended.substr(k + 1)),
             "output \"%.*s\" is not two numbers", int(appended.size()), appended.data());
}

// The message of a UsageError: non-empty, and every byte of input text it quotes escaped.
void check_message(const char* what) {
  FUZZ_CHECK(what[0] != '\0', "empty UsageError");
  FUZZ_CHECK(qsmf::hal::find_control_byte(what) == std::string_view::npos,
             "a message holds a raw control byte: %s", what);
}

// main()'s loop, through the same InputLines.
void run_input(const Options& o, std::string_view text) {
  const auto runner = make_runner(o);
  const char sep = o.csv ? ',' : ' ';
  InputLines input(o);
  std::string out;
  while (!text.empty()) {
    const size_t nl = text.find('\n');
    const std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    InputLines::Line l;
    try {
      l = input.read(line);
    } catch (const UsageError& e) {
      check_message(e.what());
      return;  // the CLI stops here with exit 2
    }
    // A line that passed holds no control byte, except the '\r' of a CRLF line end.
    FUZZ_CHECK(find_control_byte(line_body(line)) == std::string_view::npos,
               "a line with a control byte was accepted");
    if (l.kind != InputLines::Kind::sample) continue;
    const std::string_view token = l.sample;
    const bool numeric = type_of(o) == SampleType::f32 ? read_float(token).has_value()
                                                       : read_double(token).has_value();
    const size_t before = out.size();
    const bool ok = runner->step(token, sep, out);
    FUZZ_CHECK(ok == numeric, "step() %s token \"%.*s\" that the parser %s",
               ok ? "accepted" : "refused", int(token.size()), token.data(),
               numeric ? "accepts" : "refuses");
    if (!ok) {
      FUZZ_CHECK(out.size() == before, "a refused token appended output");
      const std::string msg = input.not_a_number(token);
      check_message(msg.c_str());
      return;  // the CLI stops with exit 2 naming the line
    }
    check_output(std::string_view(out).substr(before), sep);
    out.push_back('\n');
    if (const auto x = read_double(token); x && std::isfinite(*x)) {
      std::string s;
      append_number(s, *x);
      const auto y = read_double(s);
      FUZZ_CHECK(y && std::memcmp(&*x, &*y, sizeof(double)) == 0, "%%.17g does not round-trip %s",
                 s.c_str());
    }
    if (out.size() > (1u << 16)) out.clear();
  }
  (void)runner->summary();  // what the CLI prints at the end must not fail either
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
  std::vector<std::string> args_store;
  std::vector<const char*> argv{"qsmf-filter"};
  std::string_view text;
  if (data[0] < 0x80) {
    for (const char* a : option_sets[data[0] % option_sets.size()]) argv.push_back(a);
    text = rest;
  } else {
    std::string_view r = rest;
    while (!r.empty() && argv.size() < 40) {
      const size_t z = r.find('\0');
      args_store.emplace_back(r.substr(0, z));
      r = z == std::string_view::npos ? std::string_view{} : r.substr(z + 1);
    }
    for (const auto& a : args_store) argv.push_back(a.c_str());
    text = "0\n1\n1\n-5\n1e300\nnan\n0.5\n";
  }
  try {
    const Options o = parse_options(int(argv.size()), argv.data());
    if (o.help) return 0;
    run_input(o, text);
  } catch (const UsageError& e) { check_message(e.what()); } catch (const std::exception& e) {
    FUZZ_CHECK(false, "unexpected exception: %s", e.what());
  }
  return 0;
}
