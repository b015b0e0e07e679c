// Prints the registry (qsmf/registry) as JSON, for tests/tools/python/test_frontends.py: the
// set every front end must offer, from the one table, not from any front end.
#include <cstdio>
#include <string>

#include "qsmf/registry/kinds.hpp"
#include "qsmf/registry/params.hpp"

int main() {
  using namespace qsmf::registry;
  std::string out = "[";
  for (Kind k : all_kinds) {
    if (out.size() > 1) out += ",";
    out += "{\"name\":\"" + std::string(name(k)) + "\",\"identifier\":\"" + identifier(k) +
           "\",\"params\":[";
    bool first = true;
    for (const ParamInfo& p : params(k)) {
      out +=
          std::string(first ? "" : ",") + "{\"name\":\"" + p.name + "\",\"option\":\"" +
          option_name(p) +
          "\",\"default\":" + (p.has_default ? shortest(p.default_value) : "null") +
          ",\"integer\":" + (p.integer ? "true" : "false") + ",\"choice\":" +
          (p.choice[0] != nullptr ? std::string("[\"") + p.choice[0] + "\",\"" + p.choice[1] + "\"]"
                                  : std::string("null")) +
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
