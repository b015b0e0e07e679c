#pragma once
// AnyFilter: the module's one view of every filter (kind x number type). Samples go in and
// (x1, x2) come out in the module's array types: float64, or float32 for dtype float32 (the
// fixed-point types take and give float64 values, converted as qsmf-filter converts its text).
// One virtual call per array; the loop over the samples is the concrete filter's own
// (filter_box.hpp), so the per-sample cost is the core's step and nothing else.
#include <pybind11/pybind11.h>
#include <stddef.h>
#include <stdint.h>

#include <memory>
#include <string>
#include <string_view>

namespace qsmf::python {

// What the filter refused or changed, as qsmf-filter summarizes it on standard error.
struct Counts {
  uint64_t rejected = 0;   // samples refused (NaN, Inf, out of range, a bad dt): output held
  uint64_t clamped = 0;    // fixed point: samples outside the format's range, saturated to it
  uint64_t saturated = 0;  // steps in which the filter's own state saturated (core counter)
};

class AnyFilter {
 public:
  virtual ~AnyFilter() = default;

  // Filters n samples: x1[i], x2[i] are the value and the derivative after sample i. u, dt, x1
  // and x2 point to float for dtype float32 and to double otherwise; dt is null (the fixed
  // period T) or n periods (only where takes_dt()). Touches no Python object: the caller
  // releases the GIL around it.
  virtual void run(const void* u, const void* dt, void* x1, void* x2, size_t n) = 0;
  virtual bool takes_dt() const = 0;

  virtual double value() const = 0;
  virtual double derivative() const = 0;
  // True once a sample was accepted or the state was set: before that, the first accepted
  // sample starts the filter at rest there (reset(u0)), as qsmf-filter does without --x0.
  virtual bool started() const = 0;
  virtual Counts counts() const = 0;

  virtual void reset(double x1, double x2) = 0;  // the core's reset(x1, x2); finite values only
  virtual void restart() = 0;                    // back to the filter as constructed

  virtual std::unique_ptr<AnyFilter> clone() const = 0;
  // The whole state as bytes (the core's filter objects are trivially copyable), and back. load
  // returns false if the bytes are not what save() of this very kind and number type writes.
  virtual std::string save() const = 0;
  virtual bool load(std::string_view bytes) = 0;

  // The core's state and coefficients by their C++ names (needs the GIL).
  virtual pybind11::dict state() const = 0;
  virtual pybind11::dict coeffs() const = 0;
};

}  // namespace qsmf::python
