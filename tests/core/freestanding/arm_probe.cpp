// Compiled by check_arm_objects.sh for Cortex-M4F (float and fixed) and Cortex-M3 (fixed only,
// QSMF_PROBE_FIXED_ONLY): each step is a separate non-inlined extern "C" function so that its
// code, and every symbol it needs, appears in the object for nm/objdump to inspect.
#include "qsmf/qsmf.hpp"

// Firmware builds the fixed coefficients at compile time: no double arithmetic in the binary.
constexpr qsmf::FixedCoeffs<qsmf::q16_16> kFixed{{200.0, 4.0, 0.001}};
static_assert(kFixed.status() == qsmf::Status::ok, "probe coefficients must be valid");

extern "C" {

__attribute__((noinline)) int32_t qsmf_probe_fixed_step(qsmf::Filter<qsmf::q16_16>* f, int32_t u) {
  return f->step(qsmf::q16_16::from_raw(u)).raw;
}
__attribute__((noinline)) int32_t qsmf_probe_fixed_shared_step(qsmf::FixedState* s, int32_t u) {
  return qsmf::step(kFixed, *s, qsmf::q16_16::from_raw(u)).raw;
}
__attribute__((noinline)) int32_t qsmf_probe_fixed_derivative(const qsmf::Filter<qsmf::q16_16>* f) {
  return f->derivative().raw;
}
__attribute__((noinline)) void qsmf_probe_fixed_reset(qsmf::Filter<qsmf::q16_16>* f, int32_t x1,
                                                      int32_t x2) {
  f->reset(qsmf::q16_16::from_raw(x1), qsmf::q16_16::from_raw(x2));
}
__attribute__((noinline)) uint32_t qsmf_probe_isqrt(uint64_t a) { return qsmf::isqrt(a); }

#ifndef QSMF_PROBE_FIXED_ONLY
__attribute__((noinline)) float qsmf_probe_float_step(qsmf::Filter<float>* f, float u) {
  return f->step(u);
}
__attribute__((noinline)) float qsmf_probe_float_step_dt(qsmf::Filter<float>* f, float u,
                                                         float dt) {
  return f->step(u, dt);
}
__attribute__((noinline)) uint32_t qsmf_probe_float_validate(float F, float alpha, float T) {
  return uint32_t(qsmf::check(qsmf::Params<float>{F, alpha, T}));
}
#endif
}
