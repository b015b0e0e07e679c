// Fuzz target: qsmf-filter's input path, through its own functions (qsmf::filter_cli, all of
// tools/qsmf-filter but main.cpp, whose loop is mirrored below): the option parser, the sample
// parser (parse_double / parse_float, csv_field) and every filter x number type behind Runner.
//
// Input: byte 0 < 0x80: an option set from the table below, then the rest is standard input;
//        byte 0 >= 0x80: the rest is argv, NUL-separated, and a fixed sample set is filtered.
// Invariants:
//   - parse_options and make_runner throw only UsageError, with a non-empty message;
//   - Runner::step accepts a token exactly when the CLI's number parser does (for the float type
//     parse_float, otherwise parse_double), appends nothing when it refuses, and otherwise
//     appends two fields that parse back as numbers;
//   - an accepted finite double round-trips bit for bit through append_number (%.17g).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "csv_line.hpp"
#include "filter_runner.hpp"
#include "fuzz_check.hpp"
#include "number_text.hpp"
#include "options.hpp"

namespace {

using namespace qsmf::cli;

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

bool parses_as_number(std::string_view field) { return parse_double(trim(field)).has_value(); }

// The two fields step() appended, separated by sep.
void check_output(std::string_view appended, char sep) {
  const size_t k = appended.find(sep);
  FUZZ_CHECK(k != std::string_view::npos, "no separator in \"%.*s\"", int(appended.size()),
             appended.data());
  FUZZ_CHECK(parses_as_number(appended.substr(0, k)) && parses_as_number(appended.substr(k + 1)),
             "output \"%.*s\" is not two numbers", int(appended.size()), appended.data());
}

void run_input(const Options& o, std::string_view text) {
  const auto runner = make_runner(o);
  const char sep = o.csv ? ',' : ' ';
  size_t column = 0;
  bool expect_header = false;
  if (o.csv && o.column) {
    if (is_column_number(*o.column)) {
      column = column_number(*o.column);
      if (column == 0) return;
      --column;
    } else {
      expect_header = true;
    }
  }
  std::string out;
  unsigned long long line_no = 0;
  while (!text.empty()) {
    const size_t nl = text.find('\n');
    const std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    ++line_no;
    const std::string_view t = trim(line);
    if (t.empty()) continue;
    std::string_view token = t;
    if (o.csv) {
      try {
        if (expect_header) {
          expect_header = false;
          column = find_column(t, *o.column, line_no);
          continue;
        }
        token = csv_field(t, column, line_no);
      } catch (const UsageError& e) {
        FUZZ_CHECK(e.what()[0] != '\0', "empty UsageError");
        return;  // the CLI stops here with exit 2
      }
    }
    const bool numeric = type_of(o) == SampleType::f32 ? parse_float(token).has_value()
                                                       : parse_double(token).has_value();
    const size_t before = out.size();
    const bool ok = runner->step(token, sep, out);
    FUZZ_CHECK(ok == numeric, "step() %s token \"%.*s\" that the parser %s",
               ok ? "accepted" : "refused", int(token.size()), token.data(),
               numeric ? "accepts" : "refuses");
    if (!ok) {
      FUZZ_CHECK(out.size() == before, "a refused token appended output");
      return;  // the CLI stops with exit 2 naming the line
    }
    check_output(std::string_view(out).substr(before), sep);
    out.push_back('\n');
    if (const auto x = parse_double(token); x && std::isfinite(*x)) {
      std::string s;
      append_number(s, *x);
      const auto y = parse_double(s);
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
  } catch (const UsageError& e) {
    FUZZ_CHECK(e.what()[0] != '\0', "empty UsageError");
  } catch (const std::exception& e) { FUZZ_CHECK(false, "unexpected exception: %s", e.what()); }
  return 0;
}
