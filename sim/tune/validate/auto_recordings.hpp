#pragma once
// Recordings whose noise changes at known samples, for validating qsmf::AutoFilter (issue 21):
// each class is a sim scenario (or two that share the signal and the seed, spliced at the
// change), so a (class, seed) pair gives the same samples on every machine. Between two changes
// the recording is one regime: AutoFilter is judged in each against the best fixed (F, alpha)
// for that regime alone.
#include <cstdint>
#include <string>
#include <vector>

#include "qsmf/sim/trace.hpp"

namespace qsmf::tune::validate {

struct ChangingRecording {
  std::string cls;
  uint64_t seed = 0;
  std::vector<double> sentinels;  // held (refused) by every filter, as qsmf-filter --sentinel
  std::vector<size_t> changes;    // the first sample of each regime after the first
  qsmf::sim::Trace trace;
};

struct ChangingClass {
  std::string name;
  std::string description;
  ChangingRecording (*make)(uint64_t seed) = nullptr;
};

const std::vector<ChangingClass>& changing_classes();

}  // namespace qsmf::tune::validate
