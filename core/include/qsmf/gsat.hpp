#pragma once
// gsat(a, z, b): the generalized saturation (19) of the paper, a <= b: z clamped to [a, b].
namespace qsmf {

template <class T> constexpr T gsat(T a, T z, T b) { return z > b ? b : (z < a ? a : z); }

}  // namespace qsmf
