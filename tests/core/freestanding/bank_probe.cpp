// Compiled by check_bank_vectorised.sh for x86-64 (SSE2, AVX2, AVX-512) and AArch64 with GCC and
// clang, once per QSMF_PROBE value, so that everything in the object is one bank step (the
// compiler may keep Bank::step out of line): the script inspects all of its code. N = 64 is a
// multiple of every vector width, so no lane takes the scalar step.
#include "qsmf/bank.hpp"

extern "C" {
#if QSMF_PROBE == 1
void qsmf_probe_bank(qsmf::Bank<float, 64>* b, const float* u, float* y) { b->step(u, y); }
#elif QSMF_PROBE == 2
void qsmf_probe_bank(qsmf::Bank<double, 64>* b, const double* u, double* y) { b->step(u, y); }
#elif QSMF_PROBE == 3
void qsmf_probe_bank(qsmf::Bank<float, 64>* b, float u, float* y) { b->step_broadcast(u, y); }
#else
#error "QSMF_PROBE must be 1 (float step), 2 (double step) or 3 (float step_broadcast)"
#endif
}
