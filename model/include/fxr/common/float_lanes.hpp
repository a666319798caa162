// fxr/common/float_lanes.hpp — four FP32 lanes (GCC vector extensions: SSE on x86-64) for the
// blocks that evaluate a quad's four pixels at once with each lane's result the scalar one's
// bit for bit: adding, multiplying, dividing and the square root of a vector are the same
// correctly rounded operations as on one float (no fused multiply-add: the supported build
// targets baseline x86-64), comparisons give -1 (true) or 0 per lane.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace fxr::lanes {

using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));

inline F4 splat(float v) {
  return F4{v, v, v, v};
}
inline F4 select(I4 m, F4 a, F4 b) {
  return m ? a : b;  // per lane (GCC vector conditional)
}
inline F4 sqrt4(F4 v) {
#if defined(__SSE__)
  return __builtin_ia32_sqrtps(v);
#else
  return F4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
#endif
}
// |x| on each lane (the sign bit cleared); finite4: -1 on each lane whose x is finite.
inline F4 abs4(F4 x) {
  return std::bit_cast<F4>(std::bit_cast<I4>(x) & 0x7fffffff);
}
inline I4 finite4(F4 x) {
  return (std::bit_cast<I4>(x) & 0x7fffffff) < 0x7f800000;
}

}  // namespace fxr::lanes
