// fxr/pipeline/framebuffer.hpp — the render targets: RGBA8 colour, the depth buffer, and the
// per-pixel fragment count (coverage before the depth test). Row 0 is the bottom row, as in GL
// window coordinates; image writers flip to row 0 = top.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "fxr/common/limits.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/depth/depth.hpp"

namespace fxr {

struct Framebuffer {
  int width = 0, height = 0;
  DepthFormat depth_format = DepthFormat::D24;
  std::vector<std::array<std::uint8_t, 4>> color;  // width*height, row-major, row 0 = bottom
  DepthBuffer depth;
  std::vector<std::uint32_t> coverage;  // fragments generated per pixel, before the depth test

  Framebuffer() = default;
  Framebuffer(int w, int h, DepthFormat fmt, std::array<std::uint8_t, 4> clear_rgba,
              std::uint32_t clear_depth)
      : width(w),
        height(h),
        depth_format(fmt),
        color(std::size_t(w) * h, clear_rgba),
        depth(w, h, clear_depth),
        coverage(std::size_t(w) * h, 0) {}
  std::size_t index(int x, int y) const { return std::size_t(y) * width + x; }
  // Every pixel back to the clear values, coverage to 0 (the buffers keep their memory).
  void clear(std::array<std::uint8_t, 4> clear_rgba, std::uint32_t clear_depth) {
    std::fill(color.begin(), color.end(), clear_rgba);
    std::fill(depth.data_ptr(), depth.data_ptr() + depth.data().size(), clear_depth);
    std::fill(coverage.begin(), coverage.end(), 0u);
  }
};

// The figure the configuration checks count a pixel with (fxr/common/limits.hpp).
static_assert(sizeof(decltype(Framebuffer::color)::value_type) + sizeof(std::uint32_t) +
                  sizeof(decltype(Framebuffer::coverage)::value_type) ==
              kFramebufferBytesPerPixel);

}  // namespace fxr
