// fxr/clip/clip.hpp — homogeneous clipping and the viewport transform (FP32).
//
// Near and far planes (-w <= z <= w, or 0 <= z <= w for ClipDepth::ZeroToOne) and w >= 2^-20
// are always clipped. x and y are clipped only against the guard band: a triangle whose window
// coordinates stay within +-(2^g - 1) pixels passes unclipped, so setup's fixed-point coordinates
// never overflow; one that leaves it is clipped to it. Triangles wholly outside the view volume
// are culled; non-finite coordinates are rejected and counted. Every window vertex produced has
// |x|, |y| <= 2^g - 1, z inside the depth range and a finite inv_w > 0 (w >= 2^-20 up to FP32
// rounding; docs/vertex-clip.md).
// Follows the Vulkan spec `vertexpostproc` (primitive clipping, coordinate transformations).
#pragma once

#include <cstdint>
#include <vector>

#include "fxr/common/fields.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/common/records.hpp"

namespace fxr {

struct ClipConfig {
  Rect viewport{0, 0, 640, 480};
  double depth_near = 0.0, depth_far = 1.0;
  ViewportConvention convention = ViewportConvention::GL;
  ClipDepth clip_depth = ClipDepth::NegOneToOne;
  int guard_band_bits = 13;
};

struct ClipStats {
  std::uint64_t triangles_in = 0, trivially_accepted = 0, clipped = 0, culled = 0;
  std::uint64_t rejected_nonfinite = 0, triangles_out = 0;
  ClipStats& operator+=(const ClipStats& o) { return add_counters(*this, o); }
};
inline constexpr CounterField<ClipStats> kClipStatsFields[] = {
    {"triangles_in", &ClipStats::triangles_in, "triangles", "clip-space triangles received"},
    {"trivially_accepted", &ClipStats::trivially_accepted, "triangles",
     "passed unclipped: no plane crossed"},
    {"clipped", &ClipStats::clipped, "triangles",
     "crossed the near, far or w plane or the guard band"},
    {"culled", &ClipStats::culled, "triangles",
     "wholly outside the view volume, or nothing left inside"},
    {"rejected_nonfinite", &ClipStats::rejected_nonfinite, "triangles",
     "a position with NaN or infinity"},
    {"triangles_out", &ClipStats::triangles_out, "triangles",
     "window triangles produced (a clipped polygon is a fan)"},
};
constexpr std::span<const CounterField<ClipStats>> stat_fields(const ClipStats*) {
  return kClipStatsFields;
}
static_assert(table_complete(kClipStatsFields),
              "ClipStats: a member is missing from its field table");

// What clipping did with a triangle (the one counter of ClipStats besides the totals that moved;
// the timing trace records it): passed unclipped, clipped, culled (wholly outside, or nothing
// left inside), rejected (a non-finite position).
enum class ClipOutcome : std::uint8_t { Accepted, Clipped, Culled, Rejected };
const char* name(ClipOutcome);

// Clip one triangle and transform the result to window coordinates; appends to `out`
// (a clipped polygon becomes a fan from its first vertex, in order). The FP32 front end, and the
// same operations in double for precision.vertex_arithmetic = fp64 (docs/vertex-clip.md).
ClipOutcome clip_triangle(const ClipConfig& cfg, const ClipTriangle& tri,
                          std::vector<WindowTriangle>& out, ClipStats& stats);
ClipOutcome clip_triangle(const ClipConfig& cfg, const ClipTriangle64& tri,
                          std::vector<WindowTriangle64>& out, ClipStats& stats);

// Perspective divide and viewport transform of one vertex (no clipping).
WindowVertex to_window(const ClipConfig& cfg, const ClipVertex& v, int num_attributes);
WindowVertex64 to_window(const ClipConfig& cfg, const ClipVertex64& v, int num_attributes);

}  // namespace fxr
