// tests/hard_cases/hard_util.hpp — helpers of the hard-case stability suite: configurations, a
// window-triangle builder, and the suite's own coverage oracle (exact integer edge functions
// with the D3D11 top-left rule, spec 3.4.2, written from the spec and not from the model code).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "fxr/pipeline/pipeline.hpp"

namespace fxr::hard {

using i128 = __int128;

inline WindowTriangle wtri(double x0, double y0, double x1, double y1, double x2, double y2,
                           float z0 = 0.5f, float z1 = 0.5f, float z2 = 0.5f) {
  WindowTriangle t;
  const double xs[3] = {x0, x1, x2}, ys[3] = {y0, y1, y2};
  const float zs[3] = {z0, z1, z2};
  for (int i = 0; i < 3; ++i) {
    t.v[i].x = float(xs[i]);
    t.v[i].y = float(ys[i]);
    t.v[i].z = zs[i];
  }
  return t;
}

inline SetupConfig setup_config(const PrecisionConfig& p, Rect viewport) {
  return make_setup_config(p, derive_budgets(p), viewport);
}

inline RasterConfig raster_config(const PrecisionConfig& p) {
  return make_raster_config(p, derive_budgets(p));
}

inline RasterCoreConfig core_config(int w, int h) {
  RasterCoreConfig c;
  c.width = w;
  c.height = h;
  c.viewport = {0, 0, w, h};
  c.depth_func = DepthFunc::Always;
  return c;
}

// Oracle snap: 2 * round-half-even(v * 2^S), in double (exact for the floats used here).
inline std::int64_t oracle_snap(float v, int S) {
  return 2 * std::int64_t(std::nearbyint(std::ldexp(double(v), S)));
}

// The set of pixels (x, y) in `region` whose centre the triangle covers under the top-left rule
// in y-up window coordinates (a ccw triangle's left edges go down, dy < 0, and its bottom edges
// go right, dy == 0 && dx > 0; those are inclusive, the others exclusive).
inline std::set<std::pair<int, int>> oracle_coverage(const WindowTriangle& t, int S, Rect region) {
  std::array<std::int64_t, 3> x{}, y{};
  for (int i = 0; i < 3; ++i) {
    x[i] = oracle_snap(t.v[i].x, S);
    y[i] = oracle_snap(t.v[i].y, S);
  }
  const i128 area = i128(x[1] - x[0]) * (y[2] - y[0]) - i128(x[2] - x[0]) * (y[1] - y[0]);
  std::set<std::pair<int, int>> out;
  if (area == 0) return out;
  if (area < 0) {
    std::swap(x[1], x[2]);
    std::swap(y[1], y[2]);
  }
  // Only the pixels whose centres can lie within the vertices' bounds are visited.
  const auto [xlo, xhi] = std::minmax({x[0], x[1], x[2]});
  const auto [ylo, yhi] = std::minmax({y[0], y[1], y[2]});
  const std::int64_t step = std::int64_t(1) << (S + 1);
  const int px0 = int(std::max<std::int64_t>(region.x0, xlo / step - 1));
  const int px1 = int(std::min<std::int64_t>(region.x1, xhi / step + 2));
  const int py0 = int(std::max<std::int64_t>(region.y0, ylo / step - 1));
  const int py1 = int(std::min<std::int64_t>(region.y1, yhi / step + 2));
  for (int py = py0; py < py1; ++py) {
    for (int px = px0; px < px1; ++px) {
      const i128 sx = (i128(px) << (S + 1)) + (i128(1) << S);
      const i128 sy = (i128(py) << (S + 1)) + (i128(1) << S);
      bool in = true;
      for (int j = 0; j < 3 && in; ++j) {
        const int k = (j + 1) % 3;
        const i128 dx = x[k] - x[j], dy = y[k] - y[j];
        const i128 cross = dx * (sy - y[j]) - dy * (sx - x[j]);
        const bool inclusive = dy < 0 || (dy == 0 && dx > 0);
        in = cross > 0 || (cross == 0 && inclusive);
      }
      if (in) out.insert({px, py});
    }
  }
  return out;
}

// The pixels the model's quads cover; fails the test if a pixel is emitted twice.
inline std::set<std::pair<int, int>> quad_pixels(const std::vector<Quad>& quads) {
  std::set<std::pair<int, int>> out;
  for (const Quad& q : quads) {
    for (int bit = 0; bit < 4; ++bit) {
      if (!(q.mask & (1u << bit))) continue;
      const bool fresh = out.insert({q.x + (bit & 1), q.y + (bit >> 1)}).second;
      EXPECT_TRUE(fresh) << "pixel emitted twice: " << q.x + (bit & 1) << "," << q.y + (bit >> 1);
    }
  }
  return out;
}

}  // namespace fxr::hard
