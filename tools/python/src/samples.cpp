#include "samples.hpp"

#include <string>

namespace qsmf::python {

namespace py = pybind11;

namespace {

std::string shape_of(const py::array& a) {
  std::string s = "(";  // as numpy prints it: (), (5,), (2, 3)
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

template <class T> py::array as(const py::array& a) {
  return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
}

}  // namespace

py::array samples(py::handle obj, bool f32, const char* what) {
  const py::array a = py::array::ensure(obj);
  if (!a)
    throw py::type_error(std::string(what) + ": expected a 1-D array of real numbers, got " +
                         std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(std::string(what) + ": expected real numbers, got an array of dtype " +
                         std::string(py::str(a.dtype())));
  if (a.ndim() != 1)
    throw py::type_error(std::string(what) + ": expected a 1-D array, got shape " + shape_of(a) +
                         (a.ndim() == 0 ? " (a single number: use step())" : ""));
  const py::array c = f32 ? as<float>(a) : as<double>(a);
  if (!c) throw py::error_already_set();
  return c;
}

}  // namespace qsmf::python
