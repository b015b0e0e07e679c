// qsmf-sim-steps FILTER POLICY STEPS [INPUT]: runs STEPS steps of one filter on a budget input
// (stress, clean, impulse, extreme, invalid; default stress),
// for callgrind: valgrind --tool=callgrind --toggle-collect='*measured_step*' qsmf-sim-steps ...
// then instructions per step = collected Ir / STEPS. `--list` prints the targets.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "qsmf/sim/budget.hpp"

int main(int argc, char** argv) {
  using namespace qsmf::sim;
  if (argc == 2 && std::string(argv[1]) == "--list") {
    for (const Target& t : budget_targets())
      std::printf("%s %s\n", t.filter.c_str(), t.policy.c_str());
    return 0;
  }
  if (argc == 2 && std::string(argv[1]) == "--inputs") {
    for (const std::string& c : input_classes()) std::printf("%s\n", c.c_str());
    return 0;
  }
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: qsmf-sim-steps FILTER POLICY STEPS [INPUT] | --list | --inputs\n");
    return 2;
  }
  try {
    const long long n = std::atoll(argv[3]);
    if (n <= 0) {
      std::fprintf(stderr, "qsmf-sim-steps: STEPS must be a positive integer\n");
      return 2;
    }
    const std::string input = argc == 5 ? argv[4] : "stress";
    const double s = run_steps({argv[1], argv[2]}, size_t(n), input);
    std::printf("%s %s %s steps=%lld sum=%.17g\n", argv[1], argv[2], input.c_str(), n, s);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qsmf-sim-steps: %s\n", e.what());
    return 2;
  }
}
