// fxr/common/unorm8.hpp — an FP32 colour channel c to 8 bits, round half to even of
// clamp(c, 0, 1) * 255 (NaN gives 0): the vertex stage's flat colours and the fragment programs'
// output (docs/effects.md, docs/vertex-clip.md). The scalar form and the same on four channels
// in float lanes (GCC vector extensions: SSE on x86-64), the same operations per lane.
#pragma once

#include <array>
#include <cstdint>

#include "fxr/common/float_lanes.hpp"

namespace fxr {

inline std::uint8_t unorm8(float c) {
  if (!(c > 0)) return 0;
  if (c >= 1) return 255;
  const float x = c * 255.0f;  // in (0, 255]: its integer part is exact in an int
  const int fl = int(x);       // = floor(x), x > 0
  const float rem = x - float(fl);
  // Round half to even; `|` and `&`, not `||` and `&&`: the fraction is data (no branch).
  const int up = int(rem > 0.5f) | (int(rem == 0.5f) & fl);
  return std::uint8_t(fl + (up & 1));
}

// unorm8() of each channel (unorm8_f4: of each lane). The clamp comes first (c <= 0 or NaN: 0; c >=
// 1: 1, whose 255.0 has no fraction), so every lane converts a value in [0, 255] and the rest is
// unorm8()'s.
inline std::array<std::uint8_t, 4> unorm8_f4(lanes::F4 v) {
  using lanes::F4;
  using lanes::I4;
  const F4 zero{0, 0, 0, 0}, one{1, 1, 1, 1}, half{0.5f, 0.5f, 0.5f, 0.5f};
  const F4 cc = v > zero ? (v < one ? v : one) : zero;
  const F4 x = cc * F4{255.0f, 255.0f, 255.0f, 255.0f};
  const I4 fl = __builtin_convertvector(x, I4);  // truncation: floor of x >= 0
  const F4 rem = x - __builtin_convertvector(fl, F4);
  const I4 up = (rem > half) | ((rem == half) & ((fl & 1) != 0));  // -1 where rounding up
  const I4 r = fl - up;
  return {std::uint8_t(r[0]), std::uint8_t(r[1]), std::uint8_t(r[2]), std::uint8_t(r[3])};
}
inline std::array<std::uint8_t, 4> unorm8_x4(const std::array<float, 4>& c) {
  return unorm8_f4(lanes::F4{c[0], c[1], c[2], c[3]});
}

}  // namespace fxr
