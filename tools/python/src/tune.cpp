// qsmf.tune(u, T, ...): the tuner (qsmf::tune, sim/tune) on an array, its result as the JSON text
// qsmf-tune --format json prints (qsmf::tune::to_json); the package's tune() parses it, so the
// dict has the command's keys and numbers exactly.
#include "qsmf/tune/tune.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "qsmf/tune/format.hpp"
#include "qsmf/tune/timestamps.hpp"
#include "samples.hpp"

namespace qsmf::python {
namespace {

namespace py = pybind11;

std::string tune(const py::object& u_in, std::optional<double> T, const py::object& t_in,
                 const std::vector<double>& sentinels,
                 const std::optional<std::pair<double, double>>& range,
                 const std::optional<std::vector<double>>& alphas, const std::string& score,
                 const std::string& objective) {
  qsmf::tune::Options o;
  o.sentinels = sentinels;
  if (range) o.range = qsmf::tune::Range{range->first, range->second};
  if (alphas) o.alphas = *alphas;
  if (score == "sure")
    o.score = qsmf::tune::Score::sure;
  else if (score == "prediction")
    o.score = qsmf::tune::Score::prediction;
  else
    throw py::value_error("score: expected 'sure' or 'prediction', got '" + score + "'");
  if (objective == "value")
    o.objective = qsmf::tune::Objective::value;
  else if (objective == "derivative")
    o.objective = qsmf::tune::Objective::derivative;
  else if (objective == "both")
    o.objective = qsmf::tune::Objective::both;
  else
    throw py::value_error("objective: expected 'value', 'derivative' or 'both', got '" + objective +
                          "'");
  const py::array u = samples(u_in, false, "u");
  const std::span<const double> s(static_cast<const double*>(u.data()), size_t(u.size()));
  py::array t;
  std::span<const double> ts;
  if (!t_in.is_none()) {
    t = samples(t_in, false, "t");
    ts = {static_cast<const double*>(t.data()), size_t(t.size())};
  } else if (!T) {
    throw py::value_error("T: give the sampling period, or the time stamps t=");
  }
  std::string json, error;
  {
    py::gil_scoped_release nogil;  // the search runs thousands of filter passes
    try {
      json = qsmf::tune::to_json(t_in.is_none() ? qsmf::tune::tune(s, *T, o)
                                                : qsmf::tune::tune(ts, s, T, o));
    } catch (const qsmf::tune::Error& e) { error = e.what(); }
  }
  if (!error.empty()) throw py::value_error(error);
  return json;
}

// qsmf.auto's range without F_min and F_max: the one qsmf-tune searches on u (what qsmf-filter
// --F auto takes from its input).
std::pair<double, double> searched_F_range(const py::object& u_in, double T) {
  const py::array u = samples(u_in, false, "u");
  const std::span<const double> s(static_cast<const double*>(u.data()), size_t(u.size()));
  try {
    const qsmf::tune::FRange r = qsmf::tune::searched_F_range(s, T);
    return {r.F_min, r.F_max};
  } catch (const qsmf::tune::Error& e) {
    throw py::value_error(std::string("F_min, F_max: no range of F from u (") + e.what() +
                          "); give F_min and F_max");
  }
}

}  // namespace

void bind_tune(py::module_& m) {
  m.def("_searched_F_range", &searched_F_range, py::arg("u"), py::arg("T"));
  m.def("_tune", &tune, py::arg("u"), py::arg("T"), py::arg("t"), py::arg("sentinels"),
        py::arg("range"), py::arg("alphas"), py::arg("score"), py::arg("objective"));
}

}  // namespace qsmf::python
