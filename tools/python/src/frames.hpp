#pragma once
// CAN frames as a numpy structured array, one row per frame: what read_candump returns and what
// decode takes. Fields (numpy dtype):
//   t          float64  seconds + micros / 1e6 (rounded: for plots)
//   seconds    uint64   the log's timestamp, exactly
//   micros     uint32
//   interface  <U16     e.g. 'vcan0'
//   id         uint32   11- or 29-bit identifier, no flag bits (qsmf::hal::CanFrame::id)
//   extended, rtr, error, fd   bool
//   fd_flags   uint8    BRS = 1, ESI = 2
//   len        uint8    payload length
//   data       uint8[64]  payload (bytes beyond len are 0)
//   direction  <U1      'R', 'T', or '' when the log line has no direction field
#include <pybind11/numpy.h>
#include <stdint.h>

#include <vector>

#include "qsmf/hal/host/candump_log.hpp"

namespace qsmf::python {

struct FrameRow {
  double t = 0;
  uint64_t seconds = 0;
  uint32_t micros = 0;
  uint32_t interface[16] = {};  // UCS-4, as numpy stores 'U' (log interface names are ASCII)
  uint32_t id = 0;
  bool extended = false, rtr = false, error = false, fd = false;
  uint8_t fd_flags = 0;
  uint8_t len = 0;
  uint8_t data[64] = {};
  uint32_t direction = 0;
};

pybind11::dtype frame_dtype();
FrameRow to_row(const hal::LogRecord& r);
pybind11::array to_array(const std::vector<FrameRow>& rows);

}  // namespace qsmf::python
