// fxr/shadow/shadow.hpp — shadow maps in two passes, as the seed describes (docs/shadows.md).
//
// Pass 1 (ShadowMap::render): the scene's triangles (object meshes as given: displace them
// first for displaced shadows) are rendered depth-only from the light, with
// the model's own vertex stage (FP32), clipper and RasterCore, into a size x size depth map with
// the map's own depth format and precision block. A directional light gets an orthographic
// frustum fitted to the scene's vertices (square, padded; docs/shadows.md "Light frustum"), a
// spot light a perspective one (position, direction, cone angle; near/far fitted to the scene
// unless given).
//
// Pass 2 (ShadowMap::visibility / lookup): a fragment's world position is transformed into the
// light's clip and window space with the same FP32 matrix (P*V rounded once to float) and the
// same viewport transform as pass 1; the receiver depth minus the depth bias (FP32, as a shader
// computes the reference value) is quantized with the depth unit's integer encoding (u0.ZF, then
// the map's format) and compared against the stored texel(s) with LEqual: lit when
// ref <= stored. Texel addressing and the optional 2x2 percentage-closer filter are fixed point
// (pcf_subtexel_bits fraction bits, bilinear weights in u0.(2F), the result rounded to u1.8).
// A point outside the light frustum (clip-space x, y or z outside [-w, w], or w <= 0) is lit.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include <glm/glm.hpp>

#include "fxr/common/fields.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/depth/depth.hpp"
#include "fxr/pipeline/pipeline.hpp"
#include "fxr/scene/scene.hpp"

namespace fxr {

// Visibility is u1.8 fixed point: 0 = fully shadowed, kShadowVisibilityOne = 1.0 = fully lit.
inline constexpr std::uint16_t kShadowVisibilityOne = 256;

struct ShadowLight {
  enum class Kind : std::uint8_t { Directional, Spot } kind = Kind::Directional;
  glm::dvec3 direction{0, -1, 0};  // direction the light travels, world space (both kinds)
  glm::dvec3 position{0, 5, 0};    // spot only
  double cone_deg = 60;            // spot only: full cone angle = the frustum's fovy (aspect 1)
  // Spot only: near/far of the perspective frustum; when near <= 0 both are fitted to the
  // scene's vertices in front of the light (docs/shadows.md).
  double near = 0, far = 0;
  // Spot only: the frustum's up vector; zero: +y (or -z when the direction is nearly vertical).
  // A point light's cube faces set it (fxr/shadow/cube_pass.hpp).
  glm::dvec3 up{0, 0, 0};
};

struct ShadowConfig {
  int size = 1024;                        // square map: size x size texels, viewport = all
  DepthFormat format = DepthFormat::D24;  // overrides precision.depth_format
  PrecisionConfig precision;              // the map's own precision block
  // Depth bias, two forms (docs/shadows.md "Bias"), with the same three parameters:
  //  PolygonOffset (default): the Vulkan depth bias of the depth unit (fxr/depth/depth_bias.hpp,
  //    `primsrast` "Depth Bias") applied in pass 1 to every caster's depth plane:
  //    o = bias_slope * m + bias_constant * r, clamped by bias_clamp, with m the caster's depth
  //    slope per map texel and r per precision.depth_bias_r / depth_bias_slope; pass 2 then
  //    compares without a bias (the normal is not needed).
  //  Receiver: the plain constant + slope form at the comparison (pass 2, FP32):
  //    bias = bias_constant * r + bias_slope * m, clamped to [0, bias_clamp] when bias_clamp > 0,
  //    with r the format's step (1 / (2^n - 1) for UNORM; 2^(e - 23) for D32F, e the exponent of
  //    the receiver depth) and m = max(|dz/dx|, |dz/dy|), the receiver plane's window-depth
  //    slope per map texel in light space (from the world normal; 0 without one), subtracted
  //    from the receiver's window depth.
  enum class Bias : std::uint8_t { PolygonOffset, Receiver } bias_mode = Bias::PolygonOffset;
  double bias_constant = 2.0;
  double bias_slope = 1.5;
  double bias_clamp = 0.0;         // 0: no clamp
  double max_slope = 64.0;         // m is clamped to this (a receiver edge-on to the light)
  bool pcf = false;                // 2x2 percentage-closer filtering
  int pcf_subtexel_bits = 8;       // F, 1..12: texel coordinates quantized to 2^-F texel
  CullMode cull = CullMode::None;  // culling in pass 1 (Front: render back faces only)
};

struct ShadowStats {
  std::uint64_t texels_written = 0, lookups = 0, outside = 0, lit = 0, shadowed = 0;
  std::uint64_t partial = 0, texel_compares = 0;
  ShadowStats& operator+=(const ShadowStats& o) { return add_counters(*this, o); }
};
inline constexpr CounterField<ShadowStats> kShadowStatsFields[] = {
    {"texels_written", &ShadowStats::texels_written, "texels", "pass 1: depth writes into the map"},
    {"lookups", &ShadowStats::lookups, "queries", "pass 2: visibility queries"},
    {"outside", &ShadowStats::outside, "queries", "queries outside the light frustum (lit)"},
    {"lit", &ShadowStats::lit, "queries", "visibility 1"},
    {"shadowed", &ShadowStats::shadowed, "queries", "visibility 0"},
    {"partial", &ShadowStats::partial, "queries", "0 < visibility < 1 (PCF only)"},
    {"texel_compares", &ShadowStats::texel_compares, "texels",
     "map texels compared (1, or 4 with PCF, per query inside)"},
};
constexpr std::span<const CounterField<ShadowStats>> stat_fields(const ShadowStats*) {
  return kShadowStatsFields;
}
static_assert(table_complete(kShadowStatsFields),
              "ShadowStats: a member is missing from its field table");

// One pass-2 query in detail (for tests, the study and debugging).
struct ShadowLookup {
  bool inside = false;          // inside the light frustum
  glm::vec4 clip{0};            // light clip space (FP32)
  glm::vec3 window{0};          // light window x, y (texels), z (depth in [0, 1])
  float slope = 0;              // m (window depth per texel, clamped)
  float bias = 0;               // window-depth units
  std::uint32_t ref = 0;        // reference depth in the map's stored encoding
  std::int64_t tx = 0, ty = 0;  // texel of the nearest sample / first texel of the PCF quad
  std::uint16_t visibility = kShadowVisibilityOne;  // u1.8
};

class ShadowMap;

// Where a lookup reports the map texels it compares, for the timing model's memory trace (only
// when it is recording): one call per compare, in order (PCF: (i0, j0), (i0 + 1, j0), (i0, j0 +
// 1), (i0 + 1, j0 + 1)), with the texel after clamping to the map's edge. Exactly as many calls
// as ShadowStats::texel_compares counts.
class ShadowTexelSink {
 public:
  virtual void texel(const ShadowMap& map, int x, int y) = 0;

 protected:
  ~ShadowTexelSink() = default;
};

class ShadowMap {
 public:
  ShadowMap() = default;
  // Pass 1. Throws ConfigError for a bad configuration (size outside [1, 2^max_viewport_bits],
  // a zero direction, a cone outside (0, 180), an empty scene for fitting). `rec` (optional)
  // records the pass's work for the timing model into its current pass.
  static ShadowMap render(const Scene& scene, const ShadowLight& light, const ShadowConfig& cfg,
                          timing::WorkRecorder* rec = nullptr);

  // Pass 2: visibility (u1.8) of a world-space point; the normal (world space, need not be
  // unit length) gives the slope-scaled bias term, without it only the constant term applies.
  // `sink` (optional) is told every map texel compared.
  std::uint16_t visibility(const glm::vec3& world_pos, ShadowStats& stats) const;
  std::uint16_t visibility(const glm::vec3& world_pos, const glm::vec3& world_normal,
                           ShadowStats& stats, ShadowTexelSink* sink = nullptr) const;
  ShadowLookup lookup(const glm::vec3& world_pos, const glm::vec3* world_normal, ShadowStats& stats,
                      ShadowTexelSink* sink = nullptr) const;
  // A quad's four points at once, in two steps that give visibility()'s results, counters and
  // sink calls: light_window_quad, without side effects, computes each point's light clip and
  // window coordinates (ShadowLookup's clip, inside, window; pixel p in lane p of four FP32
  // lanes, each lane the scalar arithmetic), then visibility_of, for each point in the order
  // visibility() would have been called, completes it (the bias, the reference, the compares).
  void light_window_quad(const std::array<glm::vec3, 4>& world_pos,
                         std::array<ShadowLookup, 4>& out) const;
  std::uint16_t visibility_of(ShadowLookup& l, const glm::vec3& world_normal, ShadowStats& stats,
                              ShadowTexelSink* sink = nullptr) const;

  // The map: the depth buffer pass 1's raster core drew into, moved here (not copied), so its
  // storage, depth().data().data(), is the key under which pass 1 registered its depth surface
  // with the work recorder (timing::WorkRecorder::surface).
  const DepthBuffer& depth() const { return depth_; }
  const ShadowConfig& config() const { return cfg_; }
  const ShadowLight& light() const { return light_; }
  const DepthConfig& depth_config() const { return *depth_cfg_; }
  const glm::dmat4& view() const { return view_; }               // light view (double)
  const glm::dmat4& projection() const { return proj_; }         // light projection (double)
  const glm::mat4& view_projection() const { return vp_f_; }     // P*V rounded once to FP32
  const Projection& light_projection() const { return lproj_; }  // the fitted frustum
  const Camera& light_camera() const { return lcam_; }
  const PipelineStats& pass1_stats() const { return pass1_; }        // pass 1's pipeline stats
  const ShadowStats& render_stats() const { return render_stats_; }  // texels_written

 private:
  // lookup(); without `detail` (visibility()) the slope is left 0 where the bias does not use it.
  ShadowLookup lookup_impl(const glm::vec3& world_pos, const glm::vec3* world_normal,
                           ShadowStats& stats, ShadowTexelSink* sink, bool detail) const;
  // A lookup's light clip and window coordinates (out.clip, inside, window).
  void light_window(const glm::vec3& world_pos, ShadowLookup& out) const;
  // The lookup after its light window coordinates (out.clip, inside, window): counters, slope,
  // bias, reference, compares, visibility.
  void finish(ShadowLookup& out, const glm::vec3* world_normal, ShadowStats& stats,
              ShadowTexelSink* sink, bool detail) const;

  ShadowConfig cfg_;
  ShadowLight light_;
  std::optional<DepthConfig> depth_cfg_;  // set by render()
  ClipConfig clip_cfg_;
  Camera lcam_;
  Projection lproj_;
  glm::dmat4 view_{1.0}, proj_{1.0};
  glm::mat4 vp_f_{1.0f};
  DepthBuffer depth_;
  PipelineStats pass1_;
  ShadowStats render_stats_;
};

// The light's camera and fitted projection for a scene (what ShadowMap::render uses).
void shadow_light_frustum(const Scene& scene, const ShadowLight& light, Camera& cam,
                          Projection& proj);

}  // namespace fxr
