// tests/vectors/vector_oracle.hpp — independent oracles for the golden vector units, written from
// the definitions in vectors/README.md, docs/setup.md, docs/depth.md and docs/interp.md (the
// D3D11 top-left rule, Vulkan sample coverage at pixel centres, UNORM conversion round(f * (2^n -
// 1)), binary32 round to nearest even, the reciprocal's error bound), with exact integer
// arithmetic in __int128. Nothing here calls the model.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace fxr::test::oracle {

using i128 = __int128;

// floor(n / d) for d > 0 and any sign of n.
inline i128 floor_div(i128 n, i128 d) {
  i128 q = n / d;
  if ((n % d != 0) && (n < 0)) --q;
  return q;
}
inline i128 ceil_div(i128 n, i128 d) {
  return -floor_div(-n, d);
}

// Centre of pixel p in units of 2^-(S+1) pixel: (p + 1/2) * 2^(S+1).
inline i128 centre(i128 p, int S) {
  return p * (i128(2) << S) + (i128(1) << S);
}

struct Edge {
  i128 a = 0, b = 0, c = 0, bias = 0;
  i128 at(i128 x, i128 y) const { return a * x + b * y + c; }
  bool inside(i128 x, i128 y) const { return at(x, y) >= bias; }
};

// Tie rules by the inward normal (a, b) of an edge of a counter-clockwise triangle, y up:
// an edge is "left" when the interior lies to its right (a > 0), "right" when a < 0; a
// horizontal edge (a == 0) is "bottom" when the interior lies above it (b > 0), "top" when b < 0.
// D3D11's top-left rule counts rows from the top of memory, i.e. from y = 0 upward here, so its
// "top" edge is our bottom edge.
enum class Tie { TopLeft, TopLeftYUp, BottomRight, AllInclusive, AllExclusive };
inline bool inclusive(Tie t, i128 a, i128 b) {
  switch (t) {
    case Tie::TopLeft:
      return a > 0 || (a == 0 && b > 0);
    case Tie::TopLeftYUp:
      return a > 0 || (a == 0 && b < 0);
    case Tie::BottomRight:
      return a < 0 || (a == 0 && b < 0);
    case Tie::AllInclusive:
      return true;
    case Tie::AllExclusive:
      return false;
  }
  return true;
}
inline Tie tie_from_name(const std::string& n) {
  if (n == "top_left_yup") return Tie::TopLeftYUp;
  if (n == "bottom_right") return Tie::BottomRight;
  if (n == "all_inclusive") return Tie::AllInclusive;
  if (n == "all_exclusive") return Tie::AllExclusive;
  if (n != "top_left") throw std::invalid_argument("unknown tie rule " + n);
  return Tie::TopLeft;
}

// Round v / 2^s half to even (s >= 1), or floor (trn).
inline i128 round_shift_even(i128 v, int s, bool to_even) {
  const i128 q = floor_div(v, i128(1) << s);
  if (!to_even) return q;
  const i128 r = v - (q << s);  // in [0, 2^s)
  const i128 half = i128(1) << (s - 1);
  if (r > half || (r == half && (q & 1))) return q + 1;
  return q;
}

// Round the exact rational n / d (d > 0, n >= 0) half to even.
inline i128 round_rational_even(i128 n, i128 d) {
  const i128 q = n / d, r = n % d;
  if (2 * r > d || (2 * r == d && (q & 1))) return q + 1;
  return q;
}

// Bits of the binary32 nearest to v * 2^-s (v >= 0, v < 2^64): through x87 long double, whose
// 64-bit significand holds v exactly, and one IEEE rounding to float (ties to even).
inline std::uint32_t f32_bits(i128 v, int s) {
  static_assert(sizeof(long double) >= 10, "needs x87 extended precision");
  long double x = static_cast<long double>(static_cast<unsigned long long>(v));
  for (int i = 0; i < s; ++i)
    x *= 0.5L;  // exact (no underflow at these scales)
  return std::bit_cast<std::uint32_t>(static_cast<float>(x));
}

inline bool depth_compare(int func, std::uint32_t in, std::uint32_t stored) {
  switch (func) {  // Vulkan VkCompareOp order
    case 0:
      return false;
    case 1:
      return in < stored;
    case 2:
      return in == stored;
    case 3:
      return in <= stored;
    case 4:
      return in > stored;
    case 5:
      return in != stored;
    case 6:
      return in >= stored;
    default:
      return true;
  }
}

}  // namespace fxr::test::oracle
