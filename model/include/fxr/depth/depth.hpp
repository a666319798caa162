// fxr/depth/depth.hpp — depth plane evaluation, depth format conversion, depth test and write.
// Integer only (D32F values are produced as IEEE bits by integer rounding).
//
// Follows the Vulkan spec, `fundamentals` ("Fixed-Point Data Conversions": UNORM d = round(f *
// (2^n - 1))) and `fragops` (depth test, depth comparison functions). The stored value is the
// correctly rounded depth of the plane through the snapped vertices (vertex depth quantized to
// u0.ZF) at the pixel centre, or at most 1 LSB from it; the proof is in docs/formats.md.
#pragma once

#include <cstdint>
#include <vector>

#include "fxr/common/precision.hpp"
#include "fxr/setup/setup.hpp"

namespace fxr {

struct DepthConfig {
  DepthFormat format = DepthFormat::D24;
  fxp::Quant rounding = fxp::Quant::RndConv;
  DepthFunc func = DepthFunc::Less;
  bool write = true;        // depth write mask
  double clear = 1.0;       // clear depth in [0, 1]
  int vertex_frac_bits = 32;// ZF
};

struct DepthStats {
  std::uint64_t tested = 0, passed = 0, failed = 0, written = 0;
  DepthStats& operator+=(const DepthStats& o);
};

// The largest stored value of an UNORM format (2^n - 1); for D32F the bits of 1.0f.
std::uint32_t depth_max_value(DepthFormat f);
// Stored value of a window depth d in [0, 1] (clamped), e.g. for the clear value:
// UNORM: round(d * (2^n - 1)) by `rounding`, from d's exact binary value; D32F: float bits.
std::uint32_t depth_from_double(DepthFormat f, fxp::Quant rounding, double d);
// Window depth in [0, 1] that a stored value represents (exact for UNORM up to double rounding).
double depth_to_double(DepthFormat f, std::uint32_t stored);

// Stored depth at the centre of pixel (px, py), evaluated from the triangle's depth plane.
std::uint32_t depth_at(const DepthConfig& cfg, const DepthPlane& plane, int px, int py,
                       int subpixel_bits);

// Setup's part: the plane through the snapped vertices in output units (called by setup).
// zv are the vertex depths as u0.ZF; x, y the snapped vertices in internal units (ccw).
DepthPlane make_depth_plane(const Budgets& budgets, const PrecisionConfig& p,
                            const std::array<std::int64_t, 3>& x,
                            const std::array<std::int64_t, 3>& y,
                            const std::array<std::int64_t, 3>& zv, std::int64_t area2);

// Vertex depth quantization: clamp to [0, 1], then u0.ZF with round-to-nearest-even.
std::int64_t quantize_vertex_depth(float z, int vertex_frac_bits);

// Does `incoming` pass against `stored` under func? (Both in the same stored encoding; D32F
// values are compared as floats, which for non-negative floats equals unsigned bit order.)
bool depth_test(DepthFunc func, std::uint32_t incoming, std::uint32_t stored);

class DepthBuffer {
 public:
  DepthBuffer() = default;
  DepthBuffer(int width, int height, std::uint32_t clear_value)
      : width_(width), height_(height), data_(std::size_t(width) * height, clear_value) {}
  int width() const { return width_; }
  int height() const { return height_; }
  // Row 0 is the bottom row (GL window convention).
  std::uint32_t& at(int x, int y) { return data_[std::size_t(y) * width_ + x]; }
  std::uint32_t at(int x, int y) const { return data_[std::size_t(y) * width_ + x]; }
  const std::vector<std::uint32_t>& data() const { return data_; }

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::uint32_t> data_;
};

}  // namespace fxr
