#include "filter_runner.hpp"

#include <cmath>
#include <cstdint>
#include <optional>

#include "qsmf/registry/make_filter.hpp"
#include "qsmf/registry/params.hpp"
#include "qsmf/sim/recording.hpp"

namespace qsmf::cli {
namespace {

using qsmf::sim::append_fixed;
using qsmf::sim::append_number;
using qsmf::sim::read_double;
using qsmf::sim::read_float;
using std::string;
using std::string_view;

// A start state as the filter's type takes it: for float the text is read as float (one
// rounding, as a float literal in firmware gets) and passed on as that float's exact double.
double as_type(const Number& n, SampleType t) {
  if (t == SampleType::f32)
    if (const std::optional<float> f = read_float(n.text)) return double(*f);
  return n.value;
}

// One registry filter, text in, text out; the registry's Box does the stepping, the start at
// the first accepted sample and the counting, as for every other front end.
class FilterRunner final : public Runner {
 public:
  FilterRunner(std::unique_ptr<registry::AnyFilter> f, SampleType t)
      : f_(std::move(f)), type_(t), frac_(registry::frac_bits(t)) {}

  bool step(string_view token, char sep, string& out, double dt, bool* accepted) override {
    const uint64_t before = f_->counts().rejected;
    const bool with_dt = dt != 0 && f_->takes_dt();
    if (type_ == SampleType::f32) {
      const std::optional<float> x = read_float(token);
      if (!x) return false;
      const float d = float(dt);
      run_float(*x, with_dt ? &d : nullptr);
    } else {
      const std::optional<double> x = read_double(token);
      if (!x) return false;
      run_double(*x, with_dt ? &dt : nullptr);
    }
    write(sep, out);
    if (accepted) *accepted = f_->counts().rejected == before;
    return true;
  }

  bool step_value(double u, double dt, char sep, string& out) override {
    const uint64_t before = f_->counts().rejected;
    const bool with_dt = dt != 0 && f_->takes_dt();
    if (type_ == SampleType::f32) {
      const float d = float(dt);
      run_float(float(u), with_dt ? &d : nullptr);
    } else {
      run_double(u, with_dt ? &dt : nullptr);
    }
    write(sep, out);
    return f_->counts().rejected == before;
  }

  std::optional<registry::Tuning> tuning() const override { return f_->tuning(); }

  string summary() const override {
    const registry::Counts c = f_->counts();
    string s;
    if (c.rejected != 0)
      s += std::to_string(c.rejected) +
           " samples rejected (NaN, Inf or out of the filter's range): the output held its last "
           "value\n";
    if (c.clamped != 0)
      s += std::to_string(c.clamped) + " samples clamped to the range of the fixed-point type\n";
    if (c.saturated != 0)
      s += std::to_string(c.saturated) + " steps saturated the fixed-point state\n";
    return s;
  }

 private:
  void run_float(float u, const float* dt) { f_->run(&u, dt, &x1f_, &x2f_, 1); }
  void run_double(double u, const double* dt) { f_->run(&u, dt, &x1_, &x2_, 1); }

  void write(char sep, string& out) const {
    if (type_ == SampleType::f32) {
      append_number(out, x1f_);
      out.push_back(sep);
      append_number(out, x2f_);
    } else if (frac_ != 0) {  // the raw value, exactly: a Q value is exact in a double
      append_fixed(out, int64_t(std::ldexp(x1_, frac_)), frac_);
      out.push_back(sep);
      append_fixed(out, int64_t(std::ldexp(x2_, frac_)), frac_);
    } else {
      append_number(out, x1_);
      out.push_back(sep);
      append_number(out, x2_);
    }
  }

  std::unique_ptr<registry::AnyFilter> f_;
  SampleType type_;
  int frac_;
  double x1_ = 0, x2_ = 0;
  float x1f_ = 0, x2f_ = 0;
};

}  // namespace

std::unique_ptr<registry::AnyFilter> make_filter(const Options& o) {
  registry::Spec spec{o.filter, o.type, {}, {}};
  for (const registry::ParamInfo& p : registry::params(o.filter)) {
    const Number& n = o.param(p.name);
    spec.values.push_back(n.given ? n.value : p.default_value);
    spec.texts.push_back(n.given ? n.text : string());
  }
  if (!registry::has_version(o.filter, o.type))
    throw UsageError(registry::no_version_message(spec, registry::cli_style));
  qsmf::Status refused = qsmf::Status::ok;
  std::unique_ptr<registry::AnyFilter> f = registry::make_filter(spec, &refused);
  if (!f) {
    std::string why = registry::describe(spec, refused, registry::cli_style);
    if (o.velocity_stage.given)  // the user gave the ratio as --velocity-stage
      if (const size_t at = why.find("--ratio "); at != string::npos)
        why.replace(at, 8, "--velocity-stage ");
    if (o.gated_stage.given)  // the user gave the ratio as --gated-stage
      if (const size_t at = why.find("--ratio "); at != string::npos)
        why.replace(at, 8, "--gated-stage ");
    if (o.param("adapt_alpha").text == "yes" && o.param("adapt_alpha").given)
      if (const size_t at = why.find("--adapt-alpha yes"); at != string::npos)
        why.replace(at, 17, "--alpha auto");  // as the user wrote it (--alpha auto)
    throw UsageError(why);
  }
  if (o.x0.given) f->reset(as_type(o.x0, o.type), o.v0.given ? as_type(o.v0, o.type) : 0.0);
  return f;
}

std::unique_ptr<Runner> make_runner(const Options& o) {
  return std::make_unique<FilterRunner>(make_filter(o), o.type);
}

}  // namespace qsmf::cli
