// tests/interp/tri_builder.hpp — SetupTriangle records built directly from integer
// internal-unit vertices, independently of setup_triangle(), for the interpolator and depth
// tests; and the seed helper of the random tests.
//
// Edges follow the setup contract (fxr/setup/setup.hpp): edge[i] is opposite vertex i, from
// vertex j = i+1 to k = i+2, a = yj - yk, b = xk - xj, c = -(a*xj + b*yj), so that
// E_i(v_i) = area2 > 0 for counter-clockwise vertices.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include "common/seed.hpp"
#include "fxr/setup/setup.hpp"

namespace fxr::test {

inline std::int64_t floor_div(std::int64_t a, std::int64_t b) {  // b > 0
  std::int64_t q = a / b;
  if ((a % b) != 0 && a < 0) --q;
  return q;
}

struct TriInput {
  std::array<std::int64_t, 3> x{}, y{};    // internal units (2^-(S+1) pixel)
  std::array<std::int64_t, 3> q{1, 1, 1};  // per-vertex 1/w as u0.QF
  std::array<std::int64_t, 3> zv{};        // per-vertex depth as u0.ZF (for make_depth_plane)
  int num_attributes = 0;
  std::array<std::array<std::int32_t, kMaxAttributes>, 3> attr{};
};

// Twice the signed area of (x, y) in internal units^2, computed in 128 bits.
inline __int128 signed_area2(const std::array<std::int64_t, 3>& x,
                             const std::array<std::int64_t, 3>& y) {
  return __int128(x[1] - x[0]) * (y[2] - y[0]) - __int128(x[2] - x[0]) * (y[1] - y[0]);
}

// Builds the record with the vertices reordered to counter-clockwise (vertices 1 and 2 swap,
// with their q, zv and attributes). Returns nullopt for a zero-area triangle. The depth plane is
// left default; tests that need it call make_depth_plane on the returned vertices.
inline std::optional<SetupTriangle> build_triangle(TriInput in, int subpixel_bits) {
  const __int128 a2 = signed_area2(in.x, in.y);
  if (a2 == 0) return std::nullopt;
  if (a2 < 0) {
    std::swap(in.x[1], in.x[2]);
    std::swap(in.y[1], in.y[2]);
    std::swap(in.q[1], in.q[2]);
    std::swap(in.zv[1], in.zv[2]);
    std::swap(in.attr[1], in.attr[2]);
  }
  SetupTriangle t;
  t.x = in.x;
  t.y = in.y;
  t.area2 = std::int64_t(a2 < 0 ? -a2 : a2);
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    EdgeEq& e = t.edge[i];
    e.a = in.y[j] - in.y[k];
    e.b = in.x[k] - in.x[j];
    e.c = -(e.a * in.x[j] + e.b * in.y[j]);
    e.bias = 0;
  }
  t.q = in.q;
  t.num_attributes = in.num_attributes;
  t.attr = in.attr;
  // Pixels whose centre 2^(S+1) p + 2^S lies within the vertices' bounding box.
  const std::int64_t step = std::int64_t(1) << (subpixel_bits + 1);
  const std::int64_t half = std::int64_t(1) << subpixel_bits;
  auto lo = [&](std::int64_t v) { return floor_div(v - half + step - 1, step); };
  auto hi = [&](std::int64_t v) { return floor_div(v - half, step) + 1; };
  const auto [xmin, xmax] = std::minmax({in.x[0], in.x[1], in.x[2]});
  const auto [ymin, ymax] = std::minmax({in.y[0], in.y[1], in.y[2]});
  t.bbox = Rect{int(lo(xmin)), int(lo(ymin)), int(hi(xmax)), int(hi(ymax))};
  return t;
}

// Vertex depths of the (possibly reordered) triangle: the same swap as build_triangle.
inline std::array<std::int64_t, 3> ccw_depths(const TriInput& in) {
  std::array<std::int64_t, 3> z = in.zv;
  if (signed_area2(in.x, in.y) < 0) std::swap(z[1], z[2]);
  return z;
}

}  // namespace fxr::test
