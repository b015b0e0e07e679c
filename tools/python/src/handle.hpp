#pragma once
// Handle: what a Python filter object holds: the spec it was built from (for repr, params and
// pickling) and the filter. One C++ type per kind (Py<K>), so that each kind is its own Python
// class (qsmf.Filter, qsmf.Butterworth, ...) while every method is written once, on the base.
//
// Threads: array calls run with the GIL released, so two Python threads may reach one object
// at once. Each object has a mutex: calls on the same object take turns, calls on different
// objects run in parallel. A call that holds the GIL and finds the mutex taken releases the GIL
// while it waits (Lock), so a long array call elsewhere never stalls the interpreter.
#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>

#include "make_filter.hpp"
#include "qsmf/registry/any_filter.hpp"

namespace qsmf::python {

class Handle {
 public:
  explicit Handle(Spec s) : spec_(std::move(s)), impl_(make_filter(spec_)) {}
  virtual ~Handle() = default;
  Handle& operator=(const Handle&) = delete;

  virtual std::unique_ptr<Handle> clone() const = 0;

  const Spec& spec() const { return spec_; }
  AnyFilter& impl() { return *impl_; }
  std::mutex& mutex() { return m_; }

 protected:
  Handle(const Handle& o) : spec_(o.spec_), impl_(o.impl_->clone()) {}

 private:
  Spec spec_;
  std::unique_ptr<AnyFilter> impl_;
  std::mutex m_;
};

template <Kind K> class Py final : public Handle {
 public:
  using Handle::Handle;
  Py(const Py& o) : Handle(o) {}
  std::unique_ptr<Handle> clone() const override { return std::make_unique<Py>(*this); }
};

// Holds h's mutex; waits for it without the GIL if another thread has it.
class Lock {
 public:
  explicit Lock(Handle& h) : m_(h.mutex()) {
    if (!m_.try_lock()) {
      pybind11::gil_scoped_release nogil;
      m_.lock();
    }
  }
  ~Lock() { m_.unlock(); }
  Lock(const Lock&) = delete;
  Lock& operator=(const Lock&) = delete;

 private:
  std::mutex& m_;
};

}  // namespace qsmf::python
