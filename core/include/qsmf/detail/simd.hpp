#pragma once
// Vector types for the channel bank (bank.hpp), in the vector extension that GCC and clang share:
// the compiler maps their arithmetic, compares and selects to the target's packed instructions
// (SSE2, AVX2, AVX-512, AArch64 NEON) at every optimisation level, without -ffast-math or
// -fno-math-errno. The one operation the extension lacks is the packed square root, so that is
// the only target-specific code here.
//
// Why not a plain loop left to the auto-vectoriser: at -O2/-O3 without -fno-math-errno, GCC 12
// and clang 14 both keep sqrtf's errno path (a call to sqrtf for a negative argument), even for
// sqrt(fabs(x)), and a loop with a call in it is not vectorised. The packed roots below are IEEE
// correctly rounded square roots, so a lane gives the same bits as the scalar sqrt of
// float_ops.hpp.
//
// vec<R, Bytes> holds Bytes / sizeof(R) lanes of R. simd_max_bytes is the widest vector with a
// packed square root on this target: 64 with AVX-512F, 32 with AVX, 16 with SSE2 or on AArch64,
// and 0 elsewhere (32-bit Arm, Cortex-M, other targets), where the bank steps its lanes one by one.
#include <stdint.h>

namespace qsmf::detail {

#if defined(__AVX512F__)
inline constexpr int simd_max_bytes = 64;
#elif defined(__AVX__)
inline constexpr int simd_max_bytes = 32;
#elif defined(__SSE2__) || defined(__aarch64__)
inline constexpr int simd_max_bytes = 16;
#else
inline constexpr int simd_max_bytes = 0;
#endif

// The unsigned integer of the same size as R: a compare of two vectors of R gives a vector of it
// (all ones or all zeros per lane), and the bank's per-lane counters use it too.
template <class R> struct same_size_uint;
template <> struct same_size_uint<float> { using type = uint32_t; };
template <> struct same_size_uint<double> { using type = uint64_t; };

// Vectors of Bytes / sizeof(R) R, and of as many unsigned integers of R's size. aligned(R): the
// bank loads and stores them at any lane index of its arrays and of the caller's.
template <class R, int Bytes> struct simd_types {
  typedef R vec __attribute__((vector_size(Bytes), aligned(sizeof(R))));
  typedef typename same_size_uint<R>::type uvec
      __attribute__((vector_size(Bytes), aligned(sizeof(R))));
};
template <class R, int Bytes> using vec = typename simd_types<R, Bytes>::vec;
template <class R, int Bytes> using uvec = typename simd_types<R, Bytes>::uvec;

// Packed square root of every lane (the bank's arguments are >= 0 or NaN: no errno case). A
// target without one gets only this declaration, which the bank never instantiates there.
template <class V> V vsqrt(V) = delete;
#if defined(__SSE2__)
inline vec<float, 16> vsqrt(vec<float, 16> x) { return __builtin_ia32_sqrtps(x); }
inline vec<double, 16> vsqrt(vec<double, 16> x) { return __builtin_ia32_sqrtpd(x); }
#elif defined(__aarch64__)  // the builtins' names differ between GCC and clang; the instruction not
inline vec<float, 16> vsqrt(vec<float, 16> x) {
  vec<float, 16> r;
  asm("fsqrt %0.4s, %1.4s" : "=w"(r) : "w"(x));
  return r;
}
inline vec<double, 16> vsqrt(vec<double, 16> x) {
  vec<double, 16> r;
  asm("fsqrt %0.2d, %1.2d" : "=w"(r) : "w"(x));
  return r;
}
#endif
#if defined(__AVX__)
inline vec<float, 32> vsqrt(vec<float, 32> x) { return __builtin_ia32_sqrtps256(x); }
inline vec<double, 32> vsqrt(vec<double, 32> x) { return __builtin_ia32_sqrtpd256(x); }
#endif
#if defined(__AVX512F__) && defined(__clang__)
inline vec<float, 64> vsqrt(vec<float, 64> x) { return __builtin_ia32_sqrtps512(x, 4); }
inline vec<double, 64> vsqrt(vec<double, 64> x) { return __builtin_ia32_sqrtpd512(x, 4); }
#elif defined(__AVX512F__)  // 4: the current rounding mode; -1: every lane
inline vec<float, 64> vsqrt(vec<float, 64> x) { return __builtin_ia32_sqrtps512_mask(x, x, -1, 4); }
inline vec<double, 64> vsqrt(vec<double, 64> x) {
  return __builtin_ia32_sqrtpd512_mask(x, x, -1, 4);
}
#endif

// |x| per lane: the sign bit cleared, as fabs does (abs(-0) = +0, NaN stays NaN).
template <class R, int Bytes> inline vec<R, Bytes> vabs(vec<R, Bytes> x) {
  using U = typename same_size_uint<R>::type;
  constexpr U magnitude = ~U(0) >> 1;
  return vec<R, Bytes>(uvec<R, Bytes>(x) & magnitude);
}

// Every lane = x.
template <class R, int Bytes> inline vec<R, Bytes> vsplat(R x) {
  vec<R, Bytes> v;
  for (int j = 0; j < Bytes / int(sizeof(R)); ++j) v[j] = x;
  return v;
}

// Loads and stores at any alignment (each compiles to one vector move): vload<Bytes>(p) reads
// lanes of R, uload<Bytes, R>(p) lanes of R's unsigned counterpart.
template <int Bytes, class R> inline vec<R, Bytes> vload(const R* p) {
  vec<R, Bytes> v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <int Bytes, class R>
inline uvec<R, Bytes> uload(const typename same_size_uint<R>::type* p) {
  uvec<R, Bytes> v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <class T, class V> inline void vstore(T* p, V v) { __builtin_memcpy(p, &v, sizeof v); }

}  // namespace qsmf::detail
