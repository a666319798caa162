// The fragment back end's fused chunk kernel (private to fxr_pipeline): for the fixed colour path
// with colour attributes, a chunk of one triangle's quads through the depth stage, the
// perspective barycentrics and the RGBA8 colours in AVX-512 lanes (coverage count, depth
// evaluation, test and write, the plane sums, the lambda kernel, the blend, the colour write),
// without the per-quad scalar loops and arrays between the stages. The same integers and the same
// counts as DepthStage::run, Interpolator::quads_lambda_lanes and colours_rgba8 of each pixel
// (docs/performance.md, "Eighth round"); only where the CPU runs the interpolators' lanes
// (Interpolator::vector_barycentrics) and AVX-512 VL, and where every stage's 64-bit form applies
// (fragment_back_end.hpp decides, per triangle and per chunk).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "fxr/depth/depth.hpp"
#include "fxr/interp/bary_simd.hpp"
#include "fxr/interp/interp.hpp"
#include "fxr/pipeline/framebuffer.hpp"
#include "fxr/raster/raster.hpp"

namespace fxr::back_end {

// The framebuffer as the stages and the kernels address it: a quad's first pixel index and the
// offsets of its four pixels (mask bit order of fxr/raster/raster.hpp).
struct Targets {
  explicit Targets(Framebuffer& fb)
      : coverage(fb.coverage.data()),
        depth(fb.depth.data_ptr()),
        color(fb.color.data()),
        width(std::size_t(fb.width)),
        offset{0, 1, width, width + 1} {}
  std::size_t base(const Quad& q) const { return std::size_t(q.y) * width + std::size_t(q.x); }
  std::uint32_t* coverage;
  std::uint32_t* depth;
  std::array<std::uint8_t, 4>* color;
  std::size_t width;
  std::size_t offset[4];
};

struct LaneCounts {
  std::uint64_t tested = 0;  // covered samples
  std::uint64_t passed = 0;  // depth test passed (live)
  std::uint64_t lanes = 0;   // live samples whose barycentrics the lanes formed (sum > 0)
};

// True where this CPU runs the kernels: the interpolators' lanes (simd_bary_cpu), AVX-512 VL
// and POPCNT.
bool fixed_colour_lanes_cpu();

// Where the depth stage's lanes apply: depth_quad's 64-bit form (a narrow plane, UNORM, a
// truncating or half-even rounding).
inline bool depth_lanes_apply(const DepthConfig& cfg, const DepthQuadEval& ev) {
  return ev.narrow && cfg.format != DepthFormat::D32F && unorm64_ok(cfg.rounding, ev.frac);
}

// The depth stage alone (DepthStage::run of each quad) for quads qs[0..n) of one triangle
// (distinct pixels), any n, where depth_lanes_apply(cfg, ev) and fixed_colour_lanes_cpu():
// live[k] is quad k's live mask; the counts' tested and passed grow.
void depth_lanes(const DepthConfig& cfg, const DepthQuadEval& ev, const Targets& t, const Quad* qs,
                 int n, std::uint8_t* live, LaneCounts& counts);

// Quads qs[0..n), n <= Interpolator::kBatchQuads, of one triangle (distinct pixels), as
// depth_lanes, then their perspective barycentrics from the planes' narrow form (`planes`:
// every quad within its range) and RGBA8 colours from `blend`'s channels 0..3; live[k] is quad
// k's live mask. Returns the live samples whose perspective sum is not positive (bit 4k + pixel
// for quad k): their depth stage has run, their barycentrics and colours are the caller's (the
// per-sample path, as quads_lambda_lanes hands them to it).
std::uint64_t fixed_colour_lanes(const interp_detail::SimdBary& widths,
                                 const std::uint64_t* seed_table, const DepthConfig& cfg,
                                 const DepthQuadEval& ev, const BaryPlanes& planes,
                                 const AttrBlend& blend, int attr_frac_bits, const Targets& t,
                                 const Quad* qs, int n, std::uint8_t* live, LaneCounts& counts);

}  // namespace fxr::back_end
