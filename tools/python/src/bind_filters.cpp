// The filter classes: qsmf.Filter (algorithm (21)) and the comparators, every one with the same
// methods (step, __call__, value, derivative, rejected, reset, state, coeffs, copy, pickle).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "bindings.hpp"
#include "handle.hpp"
#include "make_filter.hpp"
#include "qsmf/registry/params.hpp"
#include "samples.hpp"

namespace qsmf::python {
namespace {

namespace py = pybind11;
using namespace pybind11::literals;

// Pickles carry this number; a change of what save() writes changes it.
constexpr int pickle_version = 1;

// ---- arguments ------------------------------------------------------------------------------

// dtype= takes a name ("float64", "q16_16", ...) or what numpy.dtype() accepts (np.float32).
Dtype dtype_of(py::object d) {
  if (py::isinstance<py::str>(d)) return parse_dtype(d.cast<std::string>());
  py::object np_dtype;
  try {
    np_dtype = py::module_::import("numpy").attr("dtype")(d);
  } catch (const py::error_already_set&) {
    throw py::type_error(
        "dtype: expected a name such as 'float64' or 'q16_16', or a numpy "
        "float dtype, got " +
        std::string(py::str(py::repr(d))));
  }
  return parse_dtype(np_dtype.attr("name").cast<std::string>());
}

void require_finite(double x, const char* what) {
  if (!std::isfinite(x))
    throw py::value_error(std::string(what) + "=" + shortest(x) +
                          ": the state must be a finite number");
}

// x0/v0 as qsmf-filter's --x0/--v0: the start state; without them the first accepted sample.
void start_at(Handle& h, const std::optional<double>& x0, const std::optional<double>& v0) {
  if (v0 && !x0) throw py::value_error("v0 needs x0 (the state is set as a whole)");
  if (!x0) return;
  require_finite(*x0, "x0");
  require_finite(v0.value_or(0.0), "v0");
  h.impl().reset(*x0, v0.value_or(0.0));
}

template <Kind K> std::unique_ptr<Py<K>> build(std::vector<double> params, const py::object& dtype,
                                               const std::optional<double>& x0,
                                               const std::optional<double>& v0) {
  auto h = std::make_unique<Py<K>>(Spec{K, dtype_of(dtype), std::move(params)});
  start_at(*h, x0, v0);
  return h;
}

qsmf::Status validate(Kind k, std::vector<double> params, const py::object& dtype) {
  return check(Spec{k, dtype_of(dtype), std::move(params)});
}

// ---- the methods every filter class has ------------------------------------------------------

void refuse_dt(Handle& h) {
  if (!h.impl().takes_dt())
    throw py::value_error(std::string("dt: ") + py_name(h.spec().kind) + " with dtype " +
                          py_name(h.spec().dtype) +
                          " has a fixed period T (a variable period is for qsmf and esds_be in "
                          "float64 or float32)");
}

double step(Handle& h, double u, std::optional<double> dt) {
  if (dt) refuse_dt(h);
  Lock lock(h);
  if (h.spec().dtype == Dtype::f32) {
    const float uf = float(u), df = float(dt.value_or(0.0));
    float x1 = 0, x2 = 0;
    h.impl().run(&uf, dt ? &df : nullptr, &x1, &x2, 1);
    return double(x1);
  }
  const double d = dt.value_or(0.0);
  double x1 = 0, x2 = 0;
  h.impl().run(&u, dt ? &d : nullptr, &x1, &x2, 1);
  return x1;
}

template <class T> py::array empty(size_t n) { return py::array_t<T>(py::ssize_t(n)); }

py::tuple call(Handle& h, py::handle u, py::handle dt) {
  const bool f32 = h.spec().dtype == Dtype::f32;
  const py::array uu = samples(u, f32, "u");
  const size_t n = size_t(uu.size());
  py::array dd;
  if (!dt.is_none()) {
    refuse_dt(h);
    dd = samples(dt, f32, "dt");
    if (size_t(dd.size()) != n)
      throw py::value_error("dt: " + std::to_string(dd.size()) + " periods for " +
                            std::to_string(n) + " samples (one period per sample)");
  }
  py::array x1 = f32 ? empty<float>(n) : empty<double>(n);
  py::array x2 = f32 ? empty<float>(n) : empty<double>(n);
  const void* up = uu.data();
  const void* dp = dt.is_none() ? nullptr : dd.data();
  void* x1p = x1.mutable_data();
  void* x2p = x2.mutable_data();
  {
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> lock(h.mutex());
    h.impl().run(up, dp, x1p, x2p, n);
  }
  return py::make_tuple(x1, x2);
}

void reset(Handle& h, std::optional<double> x1, double x2) {
  if (!x1) {
    Lock lock(h);
    h.impl().restart();
    return;
  }
  require_finite(*x1, "x1");
  require_finite(x2, "x2");
  Lock lock(h);
  h.impl().reset(*x1, x2);
}

// The core's state or coefficients as a dict, each field in its own Python type.
py::dict fields(const std::vector<registry::Field>& fs) {
  py::dict d;
  for (const registry::Field& f : fs) {
    switch (f.type) {
      case registry::Field::integer: d[f.name] = f.i; break;
      case registry::Field::real: d[f.name] = f.d; break;
      case registry::Field::boolean: d[f.name] = f.i != 0; break;
    }
  }
  return d;
}

// A choice's name (kind auto's objective), or nullptr for a number.
const char* choice_name(const Spec& s, size_t i) {
  const registry::ParamInfo& p = registry::params(s.kind)[i];
  return registry::choice_name(p, s.params[i]);
}

// A choice as Python takes it: objective='value', adapt_alpha=False.
py::object choice_value(const Spec& s, size_t i) {
  if (std::string_view(registry::params(s.kind)[i].name) == "adapt_alpha")
    return py::bool_(s.params[i] == 1);
  return py::str(choice_name(s, i));
}

py::dict params_of(const Spec& s) {
  py::dict d;
  const std::vector<const char*> names = param_names(s.kind);
  for (size_t i = 0; i < names.size(); ++i) {
    if (s.kind == Kind::median && i == 0)
      d[names[i]] = int64_t(s.params[i]);
    else if (choice_name(s, i) != nullptr)
      d[names[i]] = choice_value(s, i);
    else
      d[names[i]] = s.params[i];
  }
  return d;
}

std::string repr(const Handle& h, const std::string& cls) {
  const Spec& s = h.spec();
  std::string r = "qsmf." + cls + "(";
  const std::vector<const char*> names = param_names(s.kind);
  for (size_t i = 0; i < names.size(); ++i) {
    r += std::string(i ? ", " : "") + names[i] + "=";
    if (choice_name(s, i) != nullptr)
      r += std::string(py::str(py::repr(choice_value(s, i))));
    else
      r += s.kind == Kind::median && i == 0 ? std::to_string(int64_t(s.params[i]))
                                            : shortest(s.params[i]);
  }
  return r + ", dtype='" + py_name(s.dtype) + "')";
}

// Pickle: (version, kind, dtype, params, the filter's bytes), rebuilt by restore() through
// qsmf._restore (a Python function: pickle refers to functions by module and name, which a
// pybind11 function does not carry in a form pickle reads).
py::tuple reduce(Handle& h) {
  std::string bytes;
  {
    Lock lock(h);
    bytes = h.impl().save();
  }
  const Spec& s = h.spec();
  return py::make_tuple(py::module_::import("qsmf").attr("_restore"),
                        py::make_tuple(pickle_version, py_name(s.kind), py_name(s.dtype), s.params,
                                       py::bytes(bytes)));
}

std::unique_ptr<Handle> make_kind(Kind k, Spec s) {
  switch (k) {
    case Kind::qsmf: return std::make_unique<Py<Kind::qsmf>>(std::move(s));
    case Kind::esds_be: return std::make_unique<Py<Kind::esds_be>>(std::move(s));
    case Kind::esds_euler: return std::make_unique<Py<Kind::esds_euler>>(std::move(s));
    case Kind::esds_rk4: return std::make_unique<Py<Kind::esds_rk4>>(std::move(s));
    case Kind::butterworth: return std::make_unique<Py<Kind::butterworth>>(std::move(s));
    case Kind::median: return std::make_unique<Py<Kind::median>>(std::move(s));
    case Kind::one_euro: return std::make_unique<Py<Kind::one_euro>>(std::move(s));
    case Kind::kalman: return std::make_unique<Py<Kind::kalman>>(std::move(s));
    case Kind::velocity_stage: return std::make_unique<Py<Kind::velocity_stage>>(std::move(s));
    case Kind::gated_stage: return std::make_unique<Py<Kind::gated_stage>>(std::move(s));
    case Kind::auto_: return std::make_unique<Py<Kind::auto_>>(std::move(s));
  }
  return nullptr;
}

std::unique_ptr<Handle> restore(int version, const std::string& kind, const std::string& dtype,
                                std::vector<double> params, const py::bytes& bytes) {
  if (version != pickle_version)
    throw py::value_error("qsmf pickle: format " + std::to_string(version) +
                          ", this module reads " + std::to_string(pickle_version));
  for (Kind k : registry::all_kinds) {
    if (kind != py_name(k)) continue;
    if (params.size() != param_names(k).size())
      throw py::value_error("qsmf pickle: " + std::to_string(params.size()) + " parameters for " +
                            kind + ", which takes " + std::to_string(param_names(k).size()));
    std::unique_ptr<Handle> h = make_kind(k, Spec{k, parse_dtype(dtype), std::move(params)});
    if (!h->impl().load(std::string(bytes)))
      throw py::value_error("qsmf pickle: the state of this " + kind + "/" + dtype +
                            " filter was written by another build of qsmf");
    return h;
  }
  throw py::value_error("qsmf pickle: unknown filter kind '" + kind + "'");
}

// objective='value' | 'derivative', search='ladder' | 'hill' | 'auto' as the registry's choice
// 0 | 1 | 2.
double choice_of(size_t param, const std::string& o) {
  const registry::ParamInfo& p = registry::params(Kind::auto_)[param];
  const double v = registry::choice_value(p, o);
  if (v < 0)
    throw py::value_error(std::string(p.name) + ": expected " + registry::choice_list(p, "'") +
                          ", got '" + o + "'");
  return v;
}

// The live tuning of an AutoFilter (kind auto always has one).
registry::Tuning tuning_of(Handle& h) {
  Lock l(h);
  return h.impl().tuning().value_or(registry::Tuning{});
}

// AutoFilter: the registry's kind auto; its keyword defaults are the registry's.
void bind_auto(py::module_& m, const py::arg_v& dtype, const py::arg_v& x0, const py::arg_v& v0) {
  namespace ap = registry::auto_param;
  const auto def = [](size_t i) { return registry::params(Kind::auto_)[i].default_value; };
  auto params = [](double T, double F_min, double F_max, double F_start, double alpha,
                   double ladder, double memory_s, double margin, const std::string& objective,
                   bool adapt_alpha, const std::string& search) {
    return std::vector<double>{F_start,
                               alpha,
                               T,
                               F_min,
                               F_max,
                               ladder,
                               memory_s,
                               margin,
                               choice_of(ap::objective, objective),
                               adapt_alpha ? 1.0 : 0.0,
                               choice_of(ap::search, search)};
  };
  py::class_<Py<Kind::auto_>, Handle>(
      m, "AutoFilter",
      "AutoFilter(T, F_min, F_max, *, F_start=0, alpha=4, ladder=4, memory_s=10, margin=0.05, "
      "objective='value', adapt_alpha=False, search='auto', dtype='float64', x0=None, v0=None): "
      "qsmf choosing and re-choosing its own F in [F_min, F_max] while it runs (qsmf::AutoFilter: "
      "search='hill' two lanes that climb, 'ladder' 8 candidates on a ladder of step `ladder`, "
      "'auto' hill for the value at a fixed alpha, else the ladder; scored over `memory_s` "
      "seconds); F_start 0 is 7/8 "
      "of the way up the range (log scale). .F, .alpha: the live tuning; .switches: how often it "
      "changed. float64, float32; dt= in both.")
      .def(py::init([params](double T, double F_min, double F_max, double F_start, double alpha,
                             double ladder, double memory_s, double margin,
                             const std::string& objective, bool adapt_alpha,
                             const std::string& search, py::object d, std::optional<double> a,
                             std::optional<double> b) {
             return build<Kind::auto_>(params(T, F_min, F_max, F_start, alpha, ladder, memory_s,
                                              margin, objective, adapt_alpha, search),
                                       d, a, b);
           }),
           "T"_a, "F_min"_a, "F_max"_a, py::kw_only(), "F_start"_a = def(ap::F_start),
           "alpha"_a = def(ap::alpha), "ladder"_a = def(ap::ladder),
           "memory_s"_a = def(ap::memory_s), "margin"_a = def(ap::margin), "objective"_a = "value",
           "adapt_alpha"_a = false, "search"_a = "auto", dtype, x0, v0)
      .def_static(
          "validate",
          [params](double T, double F_min, double F_max, double F_start, double alpha,
                   double ladder, double memory_s, double margin, const std::string& objective,
                   bool adapt_alpha, const std::string& search, py::object d) {
            return validate(Kind::auto_,
                            params(T, F_min, F_max, F_start, alpha, ladder, memory_s, margin,
                                   objective, adapt_alpha, search),
                            d);
          },
          "T"_a, "F_min"_a, "F_max"_a, py::kw_only(), "F_start"_a = def(ap::F_start),
          "alpha"_a = def(ap::alpha), "ladder"_a = def(ap::ladder),
          "memory_s"_a = def(ap::memory_s), "margin"_a = def(ap::margin), "objective"_a = "value",
          "adapt_alpha"_a = false, "search"_a = "auto", dtype)
      .def_property_readonly(
          "F", [](Handle& h) { return tuning_of(h).F; }, "the live F, as chosen now")
      .def_property_readonly(
          "alpha", [](Handle& h) { return tuning_of(h).alpha; }, "the live alpha")
      .def_property_readonly(
          "switches", [](Handle& h) { return tuning_of(h).switches; },
          "how many times the live F changed")
      .def("__repr__", [](const Handle& h) { return repr(h, "AutoFilter"); });
}

const char* const call_doc =
    "f(u, dt=None) -> (x1, x2): filter the 1-D array u, continuing from the current state "
    "(f(u[:n]); f(u[n:]) gives what f(u) gives). Runs in one C++ loop without the GIL.";

}  // namespace

void bind_filters(py::module_& m) {
  py::enum_<qsmf::Status>(m, "Status", "What setup returns: qsmf::Status (qsmf/status.hpp).")
      .value("ok", qsmf::Status::ok)
      .value("bad_F", qsmf::Status::bad_F)
      .value("bad_alpha", qsmf::Status::bad_alpha)
      .value("bad_T", qsmf::Status::bad_T)
      .value("bad_range", qsmf::Status::bad_range)
      .value("fixed_overflow", qsmf::Status::fixed_overflow)
      .value("fixed_resolution", qsmf::Status::fixed_resolution)
      .value("bad_cutoff", qsmf::Status::bad_cutoff)
      .value("bad_window", qsmf::Status::bad_window)
      .value("bad_param", qsmf::Status::bad_param)
      .value("unstable_coeffs", qsmf::Status::unstable_coeffs)
      .value("bad_lane", qsmf::Status::bad_lane)
      .def_property_readonly(
          "reason", [](qsmf::Status s) { return qsmf::to_string(s); },
          "qsmf::to_string(status): why setup refused the parameters ('ok' if it did not)");

  py::class_<Handle> base(m, "_FilterBase", "The methods every qsmf filter class has.");
  base.def("step", &step, "u"_a, "dt"_a = py::none(),
           "step(u, dt=None) -> x1: one sample; dt: its period (qsmf, esds_be, kalman and "
           "velocity_stage in float types). A refused sample (NaN, Inf, out of range) holds the "
           "output and is "
           "counted.")
      .def("__call__", &call, "u"_a, "dt"_a = py::none(), call_doc)
      .def("reset", &reset, "x1"_a = py::none(), "x2"_a = 0.0,
           "reset(x1, x2=0): set the state (the core's reset); reset(): back to the filter "
           "as constructed (not started, counters zero).")
      .def_property_readonly(
          "value",
          [](Handle& h) {
            Lock l(h);
            return h.impl().value();
          },
          "x1: the filtered value")
      .def_property_readonly(
          "derivative",
          [](Handle& h) {
            Lock l(h);
            return h.impl().derivative();
          },
          "x2: the filtered derivative, per second")
      .def_property_readonly(
          "rejected",
          [](Handle& h) {
            Lock l(h);
            return h.impl().counts().rejected;
          },
          "samples refused (NaN, Inf, beyond the filter's range, a bad dt): the output held")
      .def_property_readonly(
          "clamped",
          [](Handle& h) {
            Lock l(h);
            return h.impl().counts().clamped;
          },
          "fixed point: samples outside the format's range, saturated to it")
      .def_property_readonly(
          "saturated",
          [](Handle& h) {
            Lock l(h);
            return h.impl().counts().saturated;
          },
          "steps in which the filter's state saturated (the core's saturated())")
      .def_property_readonly(
          "started",
          [](Handle& h) {
            Lock l(h);
            return h.impl().started();
          },
          "False until the first accepted sample (or x0, or reset(x1, ...)) set the state")
      .def_property_readonly(
          "state",
          [](Handle& h) {
            Lock l(h);
            return fields(h.impl().state());
          },
          "the core's state, by its C++ field names")
      .def_property_readonly(
          "coeffs",
          [](Handle& h) {
            Lock l(h);
            return fields(h.impl().coeffs());
          },
          "the core's coefficients, by their C++ field names")
      .def_property_readonly(
          "dtype", [](const Handle& h) { return py_name(h.spec().dtype); }, "the number type")
      .def_property_readonly(
          "params", [](const Handle& h) { return params_of(h.spec()); },
          "the parameters the filter was built from")
      .def("__copy__",
           [](Handle& h) {
             Lock l(h);
             return h.clone();
           })
      .def(
          "__deepcopy__",
          [](Handle& h, py::handle) {
            Lock l(h);
            return h.clone();
          },
          "memo"_a)
      .def("__reduce__", &reduce);

  m.def("_restore", &restore, "Rebuilds a pickled filter (see __reduce__).");

  const py::arg_v dtype = "dtype"_a = "float64";
  const py::arg_v x0 = "x0"_a = py::none();
  const py::arg_v v0 = "v0"_a = py::none();

  py::class_<Py<Kind::qsmf>, Handle>(m, "Filter",
                                     "Filter(F, alpha, T, *, dtype='float64', x0=None, v0=None):"
                                     " the quadratic sliding mode filter, algorithm (21).")
      .def(py::init([](double F, double alpha, double T, py::object d, std::optional<double> a,
                       std::optional<double> b) {
             return build<Kind::qsmf>({F, alpha, T}, d, a, b);
           }),
           "F"_a, "alpha"_a, "T"_a, py::kw_only(), dtype, x0, v0)
      .def_static(
          "validate",
          [](double F, double alpha, double T, py::object d) {
            return validate(Kind::qsmf, {F, alpha, T}, d);
          },
          "F"_a, "alpha"_a, "T"_a, py::kw_only(), dtype,
          "validate(F, alpha, T, *, dtype) -> Status: the core's validate() for this number type")
      .def("__repr__", [](const Handle& h) { return repr(h, "Filter"); });

  // The kinds with two real parameters, the second T: (F, T), (cutoff, T), (ratio, T).
  auto two_params = [&](auto tag, const char* cls, const char* first, const char* doc) {
    constexpr Kind K = decltype(tag)::value;
    py::class_<Py<K>, Handle>(m, cls, doc)
        .def(py::init([](double p, double T, py::object d, std::optional<double> a,
                         std::optional<double> b) {
               return build<K>({p, T}, d, a, b);
             }),
             py::arg(first), "T"_a, py::kw_only(), dtype, x0, v0)
        .def_static(
            "validate",
            [](double p, double T, py::object d) {
              return validate(K, {p, T}, d);
            },
            py::arg(first), "T"_a, py::kw_only(), dtype)
        .def("__repr__", [cls](const Handle& h) { return repr(h, cls); });
  };
  two_params(std::integral_constant<Kind, Kind::esds_be>{}, "EsdsBe", "F",
             "EsdsBe(F, T, *, dtype='float64', x0=None, v0=None): ESDS with backward Euler, "
             "algorithm (22): Filter with alpha = 1.");
  two_params(std::integral_constant<Kind, Kind::esds_euler>{}, "EsdsEuler", "F",
             "EsdsEuler(F, T, *, dtype='float64', x0=None, v0=None): ESDS (1) with forward "
             "Euler, the chattering baseline (float64, float32).");
  two_params(std::integral_constant<Kind, Kind::esds_rk4>{}, "EsdsRk4", "F",
             "EsdsRk4(F, T, *, dtype='float64', x0=None, v0=None): ESDS (1) with classical RK4 "
             "(float64, float32).");
  two_params(std::integral_constant<Kind, Kind::butterworth>{}, "Butterworth", "cutoff",
             "Butterworth(cutoff, T, *, dtype='float64', x0=None, v0=None): 2nd-order "
             "Butterworth low-pass, bilinear with pre-warping; x2 is (x1(k) - x1(k-1)) / T.");
  two_params(std::integral_constant<Kind, Kind::kalman>{}, "Kalman", "ratio",
             "Kalman(ratio, T, *, dtype='float64', x0=None, v0=None): the constant-velocity "
             "Kalman filter in steady state (alpha-beta with Kalata's gains; ratio = sigma_a / "
             "sigma_n in 1/s^2); x2 is its velocity state; dt= in float types.");

  py::class_<Py<Kind::median>, Handle>(
      m, "Median",
      "Median(window, T, *, dtype='float64', x0=None, v0=None): causal running median of the "
      "last `window` samples (odd, at most 4095); x2 is (x1(k) - x1(k-1)) / T.")
      .def(py::init([](long long window, double T, py::object d, std::optional<double> a,
                       std::optional<double> b) {
             return build<Kind::median>({double(window), T}, d, a, b);
           }),
           "window"_a, "T"_a, py::kw_only(), dtype, x0, v0)
      .def_static(
          "validate",
          [](long long window, double T, py::object d) {
            return validate(Kind::median, {double(window), T}, d);
          },
          "window"_a, "T"_a, py::kw_only(), dtype)
      .def("__repr__", [](const Handle& h) { return repr(h, "Median"); });

  py::class_<Py<Kind::one_euro>, Handle>(
      m, "OneEuro",
      "OneEuro(T, min_cutoff=1.0, beta=0.0, d_cutoff=1.0, *, dtype='float64', x0=None, "
      "v0=None): the 1-euro filter (Casiez et al. 2012); x2 is (x1(k) - x1(k-1)) / T.")
      .def(py::init([](double T, double min_cutoff, double beta, double d_cutoff, py::object d,
                       std::optional<double> a, std::optional<double> b) {
             return build<Kind::one_euro>({T, min_cutoff, beta, d_cutoff}, d, a, b);
           }),
           "T"_a, "min_cutoff"_a = 1.0, "beta"_a = 0.0, "d_cutoff"_a = 1.0, py::kw_only(), dtype,
           x0, v0)
      .def_static(
          "validate",
          [](double T, double min_cutoff, double beta, double d_cutoff, py::object d) {
            return validate(Kind::one_euro, {T, min_cutoff, beta, d_cutoff}, d);
          },
          "T"_a, "min_cutoff"_a = 1.0, "beta"_a = 0.0, "d_cutoff"_a = 1.0, py::kw_only(), dtype)
      .def("__repr__", [](const Handle& h) { return repr(h, "OneEuro"); });

  py::class_<Py<Kind::velocity_stage>, Handle>(
      m, "VelocityStage",
      "VelocityStage(F, alpha, T, ratio, *, dtype='float64', x0=None, v0=None): qsmf's filter "
      "(21), then the constant-velocity Kalman filter with this ratio on its x1; x1 is qsmf's, "
      "x2 the Kalman filter's velocity; dt= in float types.")
      .def(py::init([](double F, double alpha, double T, double ratio, py::object d,
                       std::optional<double> a, std::optional<double> b) {
             return build<Kind::velocity_stage>({F, alpha, ratio, T}, d, a, b);
           }),
           "F"_a, "alpha"_a, "T"_a, "ratio"_a, py::kw_only(), dtype, x0, v0)
      .def_static(
          "validate",
          [](double F, double alpha, double T, double ratio, py::object d) {
            return validate(Kind::velocity_stage, {F, alpha, ratio, T}, d);
          },
          "F"_a, "alpha"_a, "T"_a, "ratio"_a, py::kw_only(), dtype)
      .def("__repr__", [](const Handle& h) { return repr(h, "VelocityStage"); });

  py::class_<Py<Kind::gated_stage>, Handle>(
      m, "GatedStage",
      "GatedStage(F, alpha, T, ratio, gate, *, dtype='float64', x0=None, v0=None): qsmf's filter "
      "(21), and the constant-velocity Kalman filter with this ratio on the samples within gate "
      "of qsmf's x1, coasting through the others; x1 is qsmf's, x2 the Kalman filter's velocity.")
      .def(py::init([](double F, double alpha, double T, double ratio, double gate, py::object d,
                       std::optional<double> a, std::optional<double> b) {
             return build<Kind::gated_stage>({F, alpha, ratio, gate, T}, d, a, b);
           }),
           "F"_a, "alpha"_a, "T"_a, "ratio"_a, "gate"_a, py::kw_only(), dtype, x0, v0)
      .def_static(
          "validate",
          [](double F, double alpha, double T, double ratio, double gate, py::object d) {
            return validate(Kind::gated_stage, {F, alpha, ratio, gate, T}, d);
          },
          "F"_a, "alpha"_a, "T"_a, "ratio"_a, "gate"_a, py::kw_only(), dtype)
      .def("__repr__", [](const Handle& h) { return repr(h, "GatedStage"); });

  bind_auto(m, dtype, x0, v0);
}

}  // namespace qsmf::python
