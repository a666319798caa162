// fxr/common/records.hpp — the records that travel between the blocks of the pipeline.
//
// vertex --ClipTriangle--> clip --WindowTriangle--> setup --SetupTriangle--> raster --Quad-->
// interp/depth/ROP. Each block reads only the record it is handed and its own Config; the
// records are plain data so that vector files and the RTL harness can carry them unchanged.
#pragma once

#include <array>
#include <cstdint>

#include "fixedpoint/fixed.hpp"

namespace fxr {

// One RGBA8 channel as the ROP stores it: u8.0, round half to even, saturating — a width fixed at
// compile time, so the compile-time fixed-point type (fixedpoint/fixed.hpp).
using Unorm8 = fxp::Fixed<8, 0, false, fxp::Quant::RndConv, fxp::Overflow::Sat>;

// Attribute channels carried per vertex (colour RGBA is channels 0..3 when present).
inline constexpr int kMaxAttributes = 16;

// Post-vertex-shader vertex in homogeneous clip space (FP32, as a shader core produces it). The
// position's arithmetic type is the front end's (precision.vertex_arithmetic, docs/vertex-clip.md):
// float, or double for the exact-as-double front end of a precision study (ClipVertex64); the
// attributes are FP32 in both.
template <class Real>
struct ClipVertexT {
  std::array<Real, 4> pos{};  // x, y, z, w
  std::array<float, kMaxAttributes> attr{};
};

template <class Real>
struct ClipTriangleT {
  std::array<ClipVertexT<Real>, 3> v{};
  int num_attributes = 0;
  std::uint32_t id = 0;  // primitive id, in submission order
  // Flat colour (RGBA8) used when the triangle carries no colour attributes.
  std::array<std::uint8_t, 4> flat_rgba{255, 255, 255, 255};
};

// Vertex after perspective divide and viewport transform (FP32, or FP64 as above): window
// coordinates in pixels (GL convention: origin bottom-left, pixel centres at half-integers),
// window depth in the depth range, 1/w of the clip-space vertex for perspective-correct
// interpolation.
template <class Real>
struct WindowVertexT {
  Real x = 0, y = 0, z = 0;
  Real inv_w = 1;
  std::array<float, kMaxAttributes> attr{};
};

template <class Real>
struct WindowTriangleT {
  std::array<WindowVertexT<Real>, 3> v{};
  int num_attributes = 0;
  std::uint32_t id = 0;
  // Flat colour (RGBA8) used when the triangle carries no colour attributes.
  std::array<std::uint8_t, 4> flat_rgba{255, 255, 255, 255};
};

using ClipVertex = ClipVertexT<float>;
using ClipTriangle = ClipTriangleT<float>;
using WindowVertex = WindowVertexT<float>;
using WindowTriangle = WindowTriangleT<float>;
using ClipVertex64 = ClipVertexT<double>;
using ClipTriangle64 = ClipTriangleT<double>;
using WindowVertex64 = WindowVertexT<double>;
using WindowTriangle64 = WindowTriangleT<double>;

// Axis-aligned pixel rectangle [x0, x1) x [y0, y1) in window pixels.
struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

// Internal-unit coordinate of the centre of pixel p. Setup, the rasterizer, depth and the
// interpolators work in internal units of 2^-(S+1) pixel (fxr/setup/setup.hpp), where the centre
// of pixel p is 2^(S+1) * p + 2^S.
inline std::int64_t sample_coord(int p, int subpixel_bits) {
  return (std::int64_t(p) << (subpixel_bits + 1)) + (std::int64_t(1) << subpixel_bits);
}

// One tile test of the hierarchical walk, as the walk reports it for the timing trace
// (rasterize_streamed's `tests`, fxr/timing/trace.hpp): its level, its outcome and, for a tile
// handed to quad coverage, the quads it emitted.
enum class WalkOutcome : std::uint8_t {
  Reject,   // trivially rejected
  Accept,   // trivially accepted inside the bounding box: handed to quad coverage
  Descend,  // partial above the last level: its children are tested next
  Partial,  // partial at the last level: handed to quad coverage (quads tested per pixel)
};
struct WalkTest {
  std::uint32_t quads = 0;  // Accept, Partial: the quads the tile emitted; else 0
  std::uint8_t level = 0;
  WalkOutcome outcome = WalkOutcome::Reject;
};

}  // namespace fxr
