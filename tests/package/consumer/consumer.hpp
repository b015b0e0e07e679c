#pragma once
// The consumer's one function, compiled unchanged for the host and for a Cortex-M4F.
#include <stdint.h>

struct ConsumerResult {
  uint32_t fnv = 0;           // FNV-1a over the bits of every output (value and frame bytes)
  uint32_t frames = 0;        // output frames the HAL channel published
  bool step_settled = false;  // the paper's property: a step ends exactly at (u, 0)
};

ConsumerResult consumer_run();
