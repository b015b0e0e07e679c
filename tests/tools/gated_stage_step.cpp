// Steps qsmf::GatedStage<double> directly, for tests/tools/test_qsmf_filter.py: the reference
// qsmf-filter --gated-stage must equal bit for bit. Usage: qsmf-gated-stage-step F ALPHA T RATIO
// GATE < samples > "x1 x2" lines (%.17g). Finite samples only; it starts as qsmf-filter documents
// its start: at the first sample, at rest (reset), which the first step then leaves in place.
#include <cstdio>
#include <cstdlib>

#include "qsmf/gated_stage.hpp"

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: qsmf-gated-stage-step F ALPHA T RATIO GATE < samples\n");
    return 2;
  }
  double p[5];
  for (int i = 0; i < 5; ++i) p[i] = std::strtod(argv[i + 1], nullptr);
  qsmf::GatedStage<double> g{{{p[0], p[1], p[2]}, p[3], p[4]}};
  if (g.status() != qsmf::Status::ok) {
    std::fprintf(stderr, "qsmf-gated-stage-step: refused: %s\n", qsmf::to_string(g.status()));
    return 2;
  }
  bool started = false;
  double u = 0;
  while (std::scanf("%lf", &u) == 1) {
    if (!started) g.reset(u);
    started = true;
    g.step(u);
    std::printf("%.17g %.17g\n", g.value(), g.derivative());
  }
  return 0;
}
