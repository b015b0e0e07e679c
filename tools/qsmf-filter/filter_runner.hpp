#pragma once
// One filter of the user's choice (kind x number type) behind one interface: text in, text out.
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "options.hpp"
#include "qsmf/registry/any_filter.hpp"

namespace qsmf::cli {

class Runner {
 public:
  virtual ~Runner() = default;
  // Filters the sample written in `token` (trimmed) and appends "x1<sep>x2" to out. Returns false,
  // appending nothing and leaving the filter as it was, if the token is not a number. dt != 0
  // steps over dt seconds (as step_value); *accepted (if given) says whether the filter took it.
  virtual bool step(std::string_view token, char sep, std::string& out, double dt = 0,
                    bool* accepted = nullptr) = 0;
  // Filters u (a decoded physical value, rounded once to the filter's type; NaN for a sample to
  // refuse) and appends "x1<sep>x2". dt 0 is a step of T; any other dt is a step over dt seconds
  // (only the options check_dbc_input() lets through: the float sliding mode filters), which the
  // filter refuses where dt <= 0 (step_clock.hpp). Returns whether the filter took the sample
  // (false: refused, the output held).
  virtual bool step_value(double u, double dt, char sep, std::string& out) = 0;
  // What standard error should hear at the end (rejected, clamped, saturated samples); may be empty.
  virtual std::string summary() const = 0;
  // Kind auto's live tuning (F, alpha, switches); nullopt for the other kinds.
  virtual std::optional<registry::Tuning> tuning() const = 0;
};

// Builds the filter the options describe. Throws UsageError naming the option and the reason
// (the core's check() status) when the parameters do not make a valid filter.
std::unique_ptr<Runner> make_runner(const Options& options);

// The registry filter itself, as make_runner builds it (start state from --x0/--v0 included),
// for a front end that steps arrays (the browser playground, tools/web).
std::unique_ptr<registry::AnyFilter> make_filter(const Options& options);

}  // namespace qsmf::cli
