#include "frames.hpp"

#include <cstddef>
#include <cstring>

namespace qsmf::python {

namespace py = pybind11;

py::dtype frame_dtype() {
  py::list names, formats, offsets;
  auto field = [&](const char* n, const char* f, size_t off) {
    names.append(n);
    formats.append(f);
    offsets.append(off);
  };
  field("t", "<f8", offsetof(FrameRow, t));
  field("seconds", "<u8", offsetof(FrameRow, seconds));
  field("micros", "<u4", offsetof(FrameRow, micros));
  field("interface", "<U16", offsetof(FrameRow, interface));
  field("id", "<u4", offsetof(FrameRow, id));
  field("extended", "?", offsetof(FrameRow, extended));
  field("rtr", "?", offsetof(FrameRow, rtr));
  field("error", "?", offsetof(FrameRow, error));
  field("fd", "?", offsetof(FrameRow, fd));
  field("fd_flags", "u1", offsetof(FrameRow, fd_flags));
  field("len", "u1", offsetof(FrameRow, len));
  field("data", "(64,)u1", offsetof(FrameRow, data));
  field("direction", "<U1", offsetof(FrameRow, direction));
  return py::dtype(names, formats, offsets, py::ssize_t(sizeof(FrameRow)));
}

FrameRow to_row(const hal::LogRecord& r) {
  FrameRow row;
  row.t = double(r.seconds) + double(r.micros) * 1e-6;
  row.seconds = r.seconds;
  row.micros = r.micros;
  for (size_t i = 0; i < r.interface.size() && i < 16; ++i)
    row.interface[i] = uint32_t(uint8_t(r.interface[i]));
  row.id = r.frame.id;
  row.extended = r.frame.extended;
  row.rtr = r.frame.rtr;
  row.error = r.frame.error;
  row.fd = r.frame.fd;
  row.fd_flags = r.frame.fd_flags;
  row.len = r.frame.len;
  std::memcpy(row.data, r.frame.data, sizeof row.data);
  row.direction = uint32_t(uint8_t(r.direction));
  return row;
}

py::array to_array(const std::vector<FrameRow>& rows) {
  py::array a(frame_dtype(), std::vector<py::ssize_t>{py::ssize_t(rows.size())});
  if (!rows.empty()) std::memcpy(a.mutable_data(), rows.data(), rows.size() * sizeof(FrameRow));
  return a;
}

}  // namespace qsmf::python
