// qsmf.read_candump(path): a candump -l log through the HAL's own reader (qsmf::hal_host), so a
// line the node's --replay refuses is refused here with the same reason.
#include <Python.h>
#include <pybind11/pybind11.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "frames.hpp"
#include "qsmf/hal/host/candump_log.hpp"

namespace qsmf::python {
namespace {

namespace py = pybind11;

py::array read_candump(const py::object& path_like) {
  // str, bytes or os.PathLike, as the file system spells it (os.fsencode).
  const std::string path =
      py::module_::import("os").attr("fsencode")(path_like).cast<py::bytes>().cast<std::string>();
  std::vector<FrameRow> rows;
  std::string error;
  bool opened = false;
  int os_errno = 0;
  {
    py::gil_scoped_release nogil;
    std::error_code ec;
    errno = 0;
    std::ifstream in;
    if (std::filesystem::is_directory(path, ec)) {
      os_errno = EISDIR;  // an ifstream opens a directory and then fails to read it
    } else {
      in.open(path, std::ios::binary);
      opened = bool(in);
      os_errno = errno;
    }
    if (opened) {
      hal::LogReader reader(in);
      hal::LogRecord rec;
      while (reader.next(rec)) rows.push_back(to_row(rec));
      if (!reader.error().ok())  // as qsmf-node --replay says it: "path: line 4, column 9: ..."
        error = path + ": " + reader.describe_error();
      else if (in.bad()) {
        opened = false;
        os_errno = EIO;
      }
    }
  }
  if (!opened) {
    errno = os_errno != 0 ? os_errno : EIO;
    PyErr_SetFromErrnoWithFilename(PyExc_OSError, path.c_str());
    throw py::error_already_set();
  }
  if (!error.empty()) throw py::value_error(error);
  return to_array(rows);
}

}  // namespace

void bind_candump(py::module_& m) {
  m.def("read_candump", &read_candump, py::arg("path"),
        "read_candump(path) -> numpy structured array, one row per frame of a candump -l log "
        "(fields t, seconds, micros, interface, id, extended, rtr, error, fd, fd_flags, len, "
        "data, direction). Empty lines and '#' comments are skipped; any other line that does "
        "not parse raises ValueError('path: line N, column M: reason').");
  m.attr("frame_dtype") = frame_dtype();
}

}  // namespace qsmf::python
