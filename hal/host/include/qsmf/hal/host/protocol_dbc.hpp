#pragma once
// Host only: qsmf's own frames (hal/PROTOCOL.md) as DBC messages (dbc.hpp), so that a tool can
// write the DBC of what a node publishes (qsmf-node --emit-dbc) with its identifiers and scales.
// The layouts are the ones hal/qsmf.dbc describes; tests/hal/dbc checks them against that file.
#include <string>

#include "qsmf/hal/host/dbc.hpp"
#include "qsmf/hal/protocol.hpp"

namespace qsmf::hal {

struct OutputMessageNames {
  std::string message;          // e.g. "EncoderAngleOut"
  std::string value = "Value";  // e.g. "Angle"
  std::string derivative = "Derivative";
  std::string value_unit;       // e.g. "deg"
  std::string derivative_unit;  // e.g. "deg/s"
};

// An output frame: int24 value at value_lsb, int24 derivative at derivative_lsb (physical units
// per LSB), the four status bits, the 4-bit alive counter, the CRC-8.
DbcMessage output_message(const OutputMessageNames& names, FrameId id, double value_lsb,
                          double derivative_lsb, const std::string& transmitter,
                          const std::string& receiver);

// The node-status frame, multiplexed by its counter id (StatusCounter), as hal/qsmf.dbc has it.
DbcMessage status_message(FrameId id, const std::string& transmitter, const std::string& receiver);

}  // namespace qsmf::hal
