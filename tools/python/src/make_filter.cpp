#include "make_filter.hpp"

#include <pybind11/pybind11.h>

#include "qsmf/registry/make_filter.hpp"
#include "qsmf/registry/params.hpp"

namespace qsmf::python {
namespace {

registry::Spec to_registry(const Spec& s) { return registry::Spec{s.kind, s.dtype, s.params, {}}; }

}  // namespace

std::vector<const char*> param_names(Kind k) {
  std::vector<const char*> n;
  for (const registry::ParamInfo& p : registry::params(k)) n.push_back(p.name);
  return n;
}

qsmf::Status check(const Spec& s) {
  try {
    return registry::check(to_registry(s));
  } catch (const registry::NoVersion& e) { throw pybind11::value_error(e.what()); }
}

std::unique_ptr<AnyFilter> make_filter(const Spec& s) {
  const registry::Spec r = to_registry(s);
  qsmf::Status refused = qsmf::Status::ok;
  std::unique_ptr<AnyFilter> f;
  try {
    f = registry::make_filter(r, &refused);
  } catch (const registry::NoVersion& e) { throw pybind11::value_error(e.what()); }
  if (!f) throw pybind11::value_error(registry::describe(r, refused, registry::python_style));
  return f;
}

}  // namespace qsmf::python
