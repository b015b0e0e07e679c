// qsmf::sim from the installed package: the recording reader reads a CSV line.
#include <stdio.h>

#include <qsmf/sim/recording.hpp>

int main() {
  const auto fields = qsmf::sim::csv_fields("0.001, 2.5 ,x");
  const auto value = fields.size() == 3 ? qsmf::sim::read_double(fields[1]) : std::nullopt;
  const bool ok = value && *value == 2.5 && !qsmf::sim::read_double(fields[2]);
  printf("recording reader %s: %zu fields, the second %g\n", ok ? "ok" : "FAILED", fields.size(),
         value ? *value : -1.0);
  return ok ? 0 : 1;
}
