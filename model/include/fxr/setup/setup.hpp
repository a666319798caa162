// fxr/setup/setup.hpp — triangle setup: snapping, integer edge equations, tie bias, bounding
// box, culling, depth-plane and attribute setup. Integer only.
//
// Follows D3D11 functional spec 3.4.2 (top-left rule), 15.16 (fixed-point snapping) and the
// Vulkan spec's `primsrast` chapter (sample coverage at pixel centres, polygon area sign).
//
// Coordinates inside setup and the rasterizer are "internal units" of 2^-(S+1) pixel: a vertex
// snapped to the 2^-S grid is X = 2 * round(x_w * 2^S), and the centre of pixel p is sampled at
// 2^(S+1) * p + 2^S. With this doubling, pixel centres lie on the grid for every S, S = 0
// included, and edge functions are exact integers (docs/setup.md: formats, bit budget, tie rules).
// setup_triangle() throws ConfigError if `budgets` was not filled by derive_budgets().
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "fxr/common/precision.hpp"
#include "fxr/common/records.hpp"
#include "fxr/depth/depth.hpp"  // DepthPlane

namespace fxr {

struct SetupConfig {
  PrecisionConfig precision;
  Budgets budgets;  // from derive_budgets(precision)
  CullMode cull = CullMode::None;
  bool front_ccw = true;        // GL default: counter-clockwise in window space is front-facing
  Rect viewport;                // in window pixels
  Rect scissor;                 // clamped to the viewport; equal to it when scissor is off
  bool need_attributes = true;  // false: skip attribute setup (flat colour, "only what is used")
};

struct SetupStats {
  std::uint64_t triangles_in = 0;
  std::uint64_t zero_area = 0;       // dropped: snapped area is zero
  std::uint64_t culled = 0;          // dropped by the cull mode
  std::uint64_t outside = 0;         // dropped: bounding box misses viewport/scissor
  std::uint64_t rejected_range = 0;  // dropped: a coordinate outside the guard band (clip failed)
  std::uint64_t triangles_out = 0;
  SetupStats& operator+=(const SetupStats& o);
};

// One edge: E(x, y) = a*x + b*y + c over internal units. A sample is inside the edge when
// E >= bias; bias is 0 on an inclusive edge and 1 on an exclusive one (E is an integer).
struct EdgeEq {
  std::int64_t a = 0, b = 0, c = 0;
  std::int64_t bias = 0;
  std::int64_t eval(std::int64_t x, std::int64_t y) const { return a * x + b * y + c; }
};

struct SetupTriangle {
  std::uint32_t id = 0;
  bool front_facing = true;
  // Snapped vertices in internal units, reordered to counter-clockwise (positive area).
  std::array<std::int64_t, 3> x{}, y{};
  // edge[i] is the edge opposite vertex i (from vertex i+1 to i+2): E_i(v_i) = area2.
  std::array<EdgeEq, 3> edge{};
  std::int64_t area2 = 0;  // twice the signed area in internal units^2, > 0
  Rect bbox;  // pixels to visit: triangle bounds ∩ viewport ∩ scissor ∩ [0, 2^v)^2
  DepthPlane depth;
  // Attributes: per-vertex values as s15.AF (zero without need_attributes), and per-vertex 1/w
  // as block-normalized u0.QF in [1, 2^QF - 1] (all equal to 2^(QF-1) in affine mode; always
  // set).
  int num_attributes = 0;
  std::array<std::array<std::int32_t, kMaxAttributes>, 3> attr{};
  std::array<std::int64_t, 3> q{};
  std::array<std::uint8_t, 4> flat_rgba{255, 255, 255, 255};
};

std::optional<SetupTriangle> setup_triangle(const SetupConfig& cfg, const WindowTriangle& tri,
                                            SetupStats& stats);

// Snap one window coordinate (pixels, FP32) to internal units: 2 * round(v * 2^S) with the given
// rounding. Throws fxp::OverflowError beyond 62 bits, std::domain_error for NaN/Inf.
std::int64_t snap_coordinate(float v, int subpixel_bits, fxp::Quant rounding);

}  // namespace fxr
