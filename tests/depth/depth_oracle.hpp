// tests/depth/depth_oracle.hpp — the independent oracle of the depth tests: the exact depth of
// the plane through the snapped vertices at a sample, as a rational number, and its correct
// rounding to UNORM and to binary32, written here with plain integer arithmetic (no fxp
// rounding helpers, no model code).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>

#include "fxr/setup/setup.hpp"

namespace fxr::test {

using i128 = __int128;

// A rational depth num / den in [0, 1], den > 0.
struct ExactDepth {
  i128 num = 0, den = 1;
};

// Exact depth sum_i E_i * zv_i / (area2 * 2^ZF) at the internal-unit sample (xs, ys), E_i the
// unbiased edge functions recomputed from the vertices, clamped to the vertices' depth range.
inline ExactDepth exact_depth(const std::array<std::int64_t, 3>& x,
                              const std::array<std::int64_t, 3>& y,
                              const std::array<std::int64_t, 3>& zv, std::int64_t xs,
                              std::int64_t ys, int zf) {
  i128 area2 = i128(x[1] - x[0]) * (y[2] - y[0]) - i128(x[2] - x[0]) * (y[1] - y[0]);
  if (area2 <= 0) throw std::logic_error("oracle needs a ccw triangle");
  i128 num = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    // E_i(s) = twice the signed area of (s, v_j, v_k): 1 at v_i, 0 on the opposite edge.
    const i128 e = i128(x[j] - xs) * (y[k] - ys) - i128(x[k] - xs) * (y[j] - ys);
    num += e * zv[i];
  }
  const auto [zlo, zhi] = std::minmax({zv[0], zv[1], zv[2]});
  num = std::clamp(num, area2 * zlo, area2 * zhi);
  return {num, area2 * (i128(1) << zf)};
}

// Is the sample inside or on the (ccw) triangle: all three edge functions >= 0?
inline bool oracle_inside(const std::array<std::int64_t, 3>& x,
                          const std::array<std::int64_t, 3>& y, std::int64_t xs, std::int64_t ys) {
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    if (i128(x[j] - xs) * (y[k] - ys) - i128(x[k] - xs) * (y[j] - ys) < 0) return false;
  }
  return true;
}

// Nearest integer to num / den (ties to even) or its floor; num >= 0, den > 0.
inline i128 oracle_div(i128 num, i128 den, bool nearest_even) {
  i128 q = num / den, r = num % den;
  if (!nearest_even) return q;
  if (2 * r > den || (2 * r == den && (q % 2) == 1)) ++q;
  return q;
}

// UNORM n-bit value of depth d: round(d * (2^n - 1)).
inline std::int64_t oracle_unorm(const ExactDepth& d, int n, bool nearest_even) {
  return std::int64_t(oracle_div(d.num * ((i128(1) << n) - 1), d.den, nearest_even));
}

// Bits of the binary32 nearest to num / den in [0, 1] (ties to even), by long division one
// bit at a time: find the leading 1, take 24 bits, then a guard bit and a sticky remainder.
inline std::uint32_t oracle_f32(i128 num, i128 den) {
  if (num <= 0) return 0;
  if (num >= den) return 0x3f800000u;
  i128 r = num;
  int first = 0;  // position of the leading 1 after the binary point
  std::uint32_t mant = 0;
  int taken = 0;
  bool guard = false;
  for (int pos = 1; taken < 25; ++pos) {
    if (pos > 400) throw std::logic_error("oracle_f32: value too small");
    r *= 2;
    const bool bit = r >= den;
    if (bit) r -= den;
    if (first == 0 && bit) first = pos;
    if (first != 0) {
      if (taken < 24) {
        mant = (mant << 1) | (bit ? 1u : 0u);
      } else {
        guard = bit;
      }
      ++taken;
    }
  }
  if (first > 126) throw std::logic_error("oracle_f32: subnormal result not expected here");
  const bool sticky = r != 0;
  int exp = -first;
  if (guard && (sticky || (mant & 1))) ++mant;
  if (mant == (1u << 24)) {
    mant >>= 1;
    ++exp;
  }
  return (std::uint32_t(exp + 127) << 23) | (mant - (1u << 23));
}

}  // namespace fxr::test
