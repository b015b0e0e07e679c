#pragma once
// AnyFilter: one view of every filter of the registry (kind x number type). Samples go in and
// (x1, x2) come out as float for the float type and as double otherwise (the fixed-point types
// take and give doubles: a sample is saturated to the format as Q::from_double does, the output
// is exact). One virtual call per block of samples; the loop over them is the concrete filter's
// own (box.hpp), so the per-sample cost is the core's step and nothing else.
//
// The conventions every front end shares:
//   - without a start state the filter starts at the first sample it accepts, at rest there
//     (reset(u0) and that sample's step, tried on a copy of the filter as constructed, so a
//     refused first sample leaves nothing behind);
//   - a sample the filter refuses (NaN, Inf, beyond its range, a bad dt) holds the output and is
//     counted; for fixed point a non-finite value is refused before conversion, and a value
//     outside the format's range is saturated to it and counted as clamped.
#include <stddef.h>
#include <stdint.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace qsmf::registry {

struct Counts {
  uint64_t rejected = 0;   // samples refused (NaN, Inf, out of range, a bad dt): output held
  uint64_t clamped = 0;    // fixed point: samples outside the format's range, saturated to it
  uint64_t saturated = 0;  // steps in which the filter's own state saturated (core counter)
};

// One named field of a filter's state or coefficients, in its own type: an integer (raw
// fixed-point values, counters), a real number or a flag.
struct Field {
  enum Type : uint8_t { integer, real, boolean };
  const char* name;
  Type type;
  int64_t i;  // integer, boolean
  double d;   // real
};

// Kind auto's live tuning (qsmf::AutoFilter::params() and switches()); the other kinds have
// none.
struct Tuning {
  double F = 0, alpha = 0;
  uint32_t switches = 0;
};

class AnyFilter {
 public:
  virtual ~AnyFilter() = default;

  // Filters n samples: x1[i], x2[i] are the value and the derivative after sample i. u, dt, x1
  // and x2 point to float for the float type and to double otherwise; dt is null (the fixed
  // period T) or n periods (only where takes_dt()).
  virtual void run(const void* u, const void* dt, void* x1, void* x2, size_t n) = 0;
  virtual bool takes_dt() const = 0;

  virtual double value() const = 0;
  virtual double derivative() const = 0;
  // True once a sample was accepted or the state was set.
  virtual bool started() const = 0;
  virtual Counts counts() const = 0;
  // The live F and alpha and the switches so far, for kind auto; nullopt for the others.
  virtual std::optional<Tuning> tuning() const = 0;

  virtual void reset(double x1, double x2) = 0;  // the core's reset(x1, x2); finite values only
  // The paper's start instead of the first accepted sample: the filter as constructed (at rest
  // at zero) takes every sample from the first on (qsmf-sim's convention, the paper's figures).
  virtual void start_as_constructed() = 0;
  virtual void restart() = 0;  // back to the filter as constructed

  virtual std::unique_ptr<AnyFilter> clone() const = 0;
  // The whole state as bytes (the core's filter objects are trivially copyable), and back. load
  // returns false if the bytes are not what save() of this very kind and number type writes.
  virtual std::string save() const = 0;
  virtual bool load(std::string_view bytes) = 0;

  // The core's state and coefficients by their C++ names.
  virtual std::vector<Field> state() const = 0;
  virtual std::vector<Field> coeffs() const = 0;
};

}  // namespace qsmf::registry
