// Prints the registry (qsmf/registry) as JSON, for tests/tools/python/test_frontends.py: the
// set every front end must offer, from the one table, not from any front end.
#include <cstdio>
#include <string>

#include "qsmf/registry/kinds.hpp"
#include "qsmf/registry/params.hpp"

// A choice's names as a JSON list, or null for a number.
std::string choices_json(const qsmf::registry::ParamInfo& p) {
  const size_t n = qsmf::registry::choice_count(p);
  if (n == 0) return "null";
  std::string s = "[";
  for (size_t i = 0; i < n; ++i) s += std::string(i ? "," : "") + "\"" + p.choice[i] + "\"";
  return s + "]";
}

int main() {
  using namespace qsmf::registry;
  std::string out = "[";
  for (Kind k : all_kinds) {
    if (out.size() > 1) out += ",";
    out += "{\"name\":\"" + std::string(name(k)) + "\",\"identifier\":\"" + identifier(k) +
           "\",\"params\":[";
    bool first = true;
    for (const ParamInfo& p : params(k)) {
      out += std::string(first ? "" : ",") + "{\"name\":\"" + p.name + "\",\"option\":\"" +
             option_name(p) +
             "\",\"default\":" + (p.has_default ? shortest(p.default_value) : "null") +
             ",\"integer\":" + (p.integer ? "true" : "false") + ",\"choice\":" + choices_json(p) +
             "}";
      first = false;
    }
    out += "],\"types\":[";
    first = true;
    for (NumberType t : all_types) {
      out += std::string(first ? "" : ",") + "{\"name\":\"" + name(t) + "\",\"dtype\":\"" +
             dtype(t) + "\",\"has_version\":" + (has_version(k, t) ? "true" : "false") + "}";
      first = false;
    }
    out += "]}";
  }
  out += "]\n";
  std::fputs(out.c_str(), stdout);
  return 0;
}
