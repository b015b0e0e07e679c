#pragma once
// The one place that turns a Spec into a core filter, checked by the core's own check()
// functions, and the message every front end gives when one is refused.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "qsmf/registry/any_filter.hpp"
#include "qsmf/registry/params.hpp"
#include "qsmf/status.hpp"

namespace qsmf::registry {

// The kind has no version in the number type (has_version() is false).
class NoVersion : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// What the core's check() says of the spec (bad_window for a median window beyond
// median_capacity). Throws NoVersion where the kind has no version in the type.
qsmf::Status check(const Spec& s);

// The filter the spec describes, or nullptr with the status when check() is not ok (describe()
// words it). Throws NoVersion as check() does.
std::unique_ptr<AnyFilter> make_filter(const Spec& s, qsmf::Status* refused = nullptr);

// How a front end spells a parameter in a message.
struct Style {
  bool options;              // qsmf-filter: "--F 200 --T 0.001"; Python: "F=200, T=0.001"
  const char* float_suffix;  // " (as float)" / " (as float32)"
  const char* type_label;    // "--type q16_16 with " / "dtype=q16_16 with "
};
inline constexpr Style cli_style{true, " (as float)", "--type "};
inline constexpr Style python_style{false, " (as float32)", "dtype="};

// "invalid parameter: <the parameter(s) at fault>: <the core's reason>", each value as the user
// typed it where the spec has texts (one not given is left out of a list, and shown with
// "(default)" alone).
std::string describe(const Spec& s, qsmf::Status st, const Style& style);

// "the kind has no fixed-point version" in the front end's words.
std::string no_version_message(const Spec& s, const Style& style);

}  // namespace qsmf::registry
