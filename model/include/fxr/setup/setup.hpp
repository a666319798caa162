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
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "fxr/common/fields.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/common/records.hpp"
#include "fxr/depth/depth.hpp"  // DepthPlane

namespace fxr {

// Setup's configuration: built once by make_setup_config(), which checks it, and immutable
// afterwards (setup_triangle() trusts it).
class SetupConfig {
 public:
  const PrecisionConfig precision;
  const Budgets budgets;  // derive_budgets(precision)
  const CullMode cull;
  const bool front_ccw;  // GL default: counter-clockwise in window space is front-facing
  const Rect viewport;   // in window pixels
  const Rect scissor;    // clamped to the viewport; equal to it when scissor is off
  // The attributes' conversion to s15.AF in AVX-512 lanes, a vertex's channels at once (the same
  // integers: docs/setup.md, "Attributes in vector lanes"): where the CPU has them and
  // FXR_SCALAR is unset (fxr/common/host_cpu.hpp), read when the configuration is made.
  const bool lanes;

 private:
  SetupConfig(const PrecisionConfig& p, const Budgets& b, CullMode c, bool ccw, const Rect& v,
              const Rect& s, bool l)
      : precision(p), budgets(b), cull(c), front_ccw(ccw), viewport(v), scissor(s), lanes(l) {}
  friend SetupConfig make_setup_config(const PrecisionConfig&, const Budgets&, const Rect&,
                                       const std::optional<Rect>&, CullMode, bool);
};

// `budgets` must be derive_budgets(precision) (InternalError otherwise: a caller's bug); the
// viewport must be non-empty and inside [0, 2^max_viewport_bits)^2 (ConfigError "viewport").
// The scissor, when given, is clamped to the viewport.
SetupConfig make_setup_config(const PrecisionConfig& precision, const Budgets& budgets,
                              const Rect& viewport, const std::optional<Rect>& scissor = {},
                              CullMode cull = CullMode::None, bool front_ccw = true);

struct SetupStats {
  std::uint64_t triangles_in = 0, zero_area = 0, culled = 0, outside = 0, rejected_range = 0;
  std::uint64_t triangles_out = 0;
  SetupStats& operator+=(const SetupStats& o) { return add_counters(*this, o); }
};
inline constexpr CounterField<SetupStats> kSetupStatsFields[] = {
    {"triangles_in", &SetupStats::triangles_in, "triangles", "window triangles received"},
    {"zero_area", &SetupStats::zero_area, "triangles", "dropped: the snapped area is zero"},
    {"culled", &SetupStats::culled, "triangles", "dropped by the cull mode"},
    {"outside", &SetupStats::outside, "triangles",
     "dropped: the bounding box misses viewport and scissor"},
    {"rejected_range", &SetupStats::rejected_range, "triangles",
     "dropped: a coordinate outside the guard band (clipping failed)"},
    {"triangles_out", &SetupStats::triangles_out, "triangles",
     "set up and handed to the rasterizer"},
};
constexpr std::span<const CounterField<SetupStats>> stat_fields(const SetupStats*) {
  return kSetupStatsFields;
}
static_assert(table_complete(kSetupStatsFields),
              "SetupStats: a member is missing from its field table");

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
  // Attributes: per-vertex values as s15.AF (the first num_attributes channels), and per-vertex 1/w
  // as block-normalized u0.QF in [1, 2^QF - 1] (all equal to 2^(QF-1) in affine mode; always
  // set).
  int num_attributes = 0;
  std::array<std::array<std::int32_t, kMaxAttributes>, 3> attr{};
  std::array<std::int64_t, 3> q{};
  std::array<std::uint8_t, 4> flat_rgba{255, 255, 255, 255};
};

// What setup did with a triangle: accepted, or the reason it was dropped (the one counter of
// SetupStats that moved; the timing trace records it).
enum class SetupOutcome : std::uint8_t { Accepted, ZeroArea, Culled, Outside, RejectedRange };
const char* name(SetupOutcome);

// setup_triangle()'s result: the outcome and, when accepted, the set-up triangle. Reads like an
// optional: `if (r) use(*r)`.
struct SetupResult {
  SetupOutcome outcome = SetupOutcome::RejectedRange;
  SetupTriangle tri;  // meaningful only when accepted
  bool accepted() const { return outcome == SetupOutcome::Accepted; }
  explicit operator bool() const { return accepted(); }
  const SetupTriangle& operator*() const { return tri; }
  SetupTriangle& operator*() { return tri; }
  const SetupTriangle* operator->() const { return &tri; }
  SetupTriangle* operator->() { return &tri; }
};

SetupResult setup_triangle(const SetupConfig& cfg, const WindowTriangle& tri, SetupStats& stats);
// The same from an FP64 front end's window triangle (precision.vertex_arithmetic = fp64): the
// coordinates are snapped from their double values, exactly as FP32 ones are.
SetupResult setup_triangle(const SetupConfig& cfg, const WindowTriangle64& tri, SetupStats& stats);

// Snap one window coordinate (pixels, FP32) to internal units: 2 * round(v * 2^S) with the given
// rounding. Throws fxp::OverflowError beyond 62 bits, std::domain_error for NaN/Inf.
std::int64_t snap_coordinate(float v, int subpixel_bits, fxp::Quant rounding);

}  // namespace fxr
