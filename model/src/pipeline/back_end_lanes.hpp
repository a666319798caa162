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

#include <cstddef>
#include <cstdint>

#include "fxr/interp/bary_simd.hpp"
#include "fxr/interp/interp.hpp"
#include "fxr/raster/raster.hpp"

namespace fxr::back_end {

// The depth stage's 64-bit form (depth_quad's first branch): Z = z_org + step_x (px - x0) +
// step_y (py - y0), clamped to [lo, hi], rounded at `frac` (half to even or truncated), at most
// `max`; the test as depth_test_table(test, incoming, stored).
struct LaneDepth {
  std::int64_t z_org = 0, step_x = 0, step_y = 0, lo = 0, hi = 0;
  int x0 = 0, y0 = 0, frac = 1;
  bool rne = false, write = false;
  std::uint32_t max = 0;
  unsigned test = 0;
};

// BaryPlanes' narrow form: n_i = n_org_i + dx_i (px - x0) + dy_i (py - y0).
struct LanePlanes {
  std::int64_t n_org[3]{}, dx[3]{}, dy[3]{};
  int x0 = 0, y0 = 0;
};

// The framebuffer's buffers, pixel (x, y) at index y * width + x.
struct LaneTargets {
  std::uint32_t* coverage = nullptr;
  std::uint32_t* depth = nullptr;
  std::uint32_t* color = nullptr;  // RGBA8, R in the low byte
  std::size_t width = 0;
};

struct LaneCounts {
  std::uint64_t tested = 0;  // covered samples
  std::uint64_t passed = 0;  // depth test passed (live)
  std::uint64_t lanes = 0;   // live samples whose barycentrics the lanes formed (sum > 0)
};

// True where this CPU runs the kernel: the interpolators' lanes (simd_bary_cpu) and AVX-512 VL.
bool fixed_colour_lanes_cpu();

// The depth stage alone (DepthStage::run of each quad) for quads qs[0..n) of one triangle
// (distinct pixels), any n: live[k] is quad k's live mask; the counts' tested and passed grow.
// Where fixed_colour_lanes_cpu().
void depth_lanes(const LaneDepth& depth, const LaneTargets& t, const Quad* qs, int n,
                 std::uint8_t* live, LaneCounts& counts);

// Quads qs[0..n), n <= Interpolator::kBatchQuads, of one triangle (distinct pixels); live[k] is
// quad k's live mask. Returns the live samples whose perspective sum is not positive (bit
// 4k + pixel for quad k): their depth stage has run, their barycentrics and colours are the
// caller's (the per-sample path, as quads_lambda_lanes hands them to it). `blend`'s channels
// 0..3 are the colour.
std::uint64_t fixed_colour_lanes(const interp_detail::SimdBary& widths,
                                 const std::uint64_t* seed_table, const LaneDepth& depth,
                                 const LanePlanes& planes, const AttrBlend& blend,
                                 int attr_frac_bits, const LaneTargets& t, const Quad* qs, int n,
                                 std::uint8_t* live, LaneCounts& counts);

}  // namespace fxr::back_end
