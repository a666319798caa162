// fxr/pipeline/pipeline.hpp — the raster unit composed from its blocks, in pipeline order:
// vertex -> clip -> setup -> rasterizer -> interpolators -> depth/ROP.
//
// RasterCore owns the back end (setup onwards) and the framebuffer; render_scene() drives the
// front end (vertex stage, clipping) into it. Only what a triangle uses is run: a triangle with
// no attribute channels skips attribute setup and interpolation altogether (flat colour).
//
// Every entry point takes an optional work recorder (fxr/timing/trace.hpp) for the timing model:
// null records nothing; set, it copies out each block's work and the output stays bit-identical.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "fxr/clip/clip.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/common/records.hpp"
#include "fxr/depth/depth.hpp"
#include "fxr/depth/depth_bias.hpp"
#include "fxr/interp/interp.hpp"
#include "fxr/pipeline/framebuffer.hpp"
#include "fxr/raster/raster.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/setup/setup.hpp"
#include "fxr/timing/trace.hpp"
#include "fxr/vertex/vertex.hpp"

namespace fxr {

// Host time spent per block (seconds, steady clock). Reported, never used by the model.
struct HostTimes {
  double vertex = 0, clip = 0, setup = 0;
  double raster = 0;  // tile walk and the fragment back end it streams into
  double total = 0;
};

struct PipelineStats {
  VertexStats vertex;
  ClipStats clip;
  SetupStats setup;
  RasterStats raster;
  InterpStats interp;
  DepthStats depth;
  std::uint64_t pixels_written = 0;  // colour writes
  HostTimes host;
};

// The attribute channels (s15.AF) of the four pixels of a 2x2 quad, in Quad mask order.
using QuadAttributes = std::array<std::array<std::int32_t, kMaxAttributes>, 4>;
using QuadColors = std::array<std::array<std::uint8_t, 4>, 4>;

// A fragment program bound to the triangles of one object (fxr/shade/ composes them from what
// the object's material calls for). RasterCore hands it each quad with at least one live pixel
// (covered and passing the depth test); it returns an RGBA8 colour per live pixel.
class FragmentShader {
 public:
  virtual ~FragmentShader() = default;
  // true: all four pixels' attributes are interpolated, helper pixels (outside the triangle or
  // failing the depth test) included, for derivatives; false: the live pixels' only.
  virtual bool needs_quad() const = 0;
  virtual void shade_quad(const QuadAttributes& attr, std::uint8_t live, QuadColors& out) = 0;
};

struct RasterCoreConfig {
  int width = 640, height = 480;  // framebuffer
  Rect viewport{0, 0, 640, 480};
  std::optional<Rect> scissor;
  PrecisionConfig precision;
  CullMode cull = CullMode::None;
  bool front_ccw = true;
  DepthFunc depth_func = DepthFunc::Less;
  bool depth_write = true;
  double clear_depth = 1.0;
  std::array<std::uint8_t, 4> clear_rgba{0, 0, 0, 255};
  DepthBiasFactors depth_bias;  // polygon offset, applied to each triangle's depth plane
};

class RasterCore {
 public:
  // Throws ConfigError when the precision block has no fitting width or the viewport does not
  // fit the framebuffer or the precision's max viewport.
  explicit RasterCore(const RasterCoreConfig& cfg);
  void draw(const WindowTriangle& tri);
  // The fragment program for the triangles drawn next (nullptr: the fixed colour path).
  void bind(FragmentShader* shader) { shader_ = shader; }
  // Record the work of what is drawn next into `rec` (nullptr: stop recording).
  void record(timing::WorkRecorder* rec);
  timing::WorkRecorder* recorder() const { return rec_; }
  const Framebuffer& framebuffer() const { return fb_; }
  Framebuffer& framebuffer() { return fb_; }
  PipelineStats& stats() { return stats_; }
  const Budgets& budgets() const { return setup_cfg_.budgets; }
  const SetupConfig& setup_config() const { return setup_cfg_; }
  const DepthConfig& depth_config() const { return depth_cfg_; }
  const DepthBiasSetup& depth_bias() const { return bias_; }

 private:
  void shade_quads(const SetupTriangle& tri, const std::vector<Quad>& quads);
  void program_quads(const SetupTriangle& tri, const std::vector<Quad>& quads);
  void record_tiles(std::size_t quads);
  void count_depth(std::uint64_t passed, std::uint64_t written);

  RasterCoreConfig cfg_;
  SetupConfig setup_cfg_;
  RasterConfig raster_cfg_;
  DepthConfig depth_cfg_;
  DepthBiasSetup bias_;
  Interpolator interp_;
  Framebuffer fb_;
  PipelineStats stats_;
  std::vector<Quad> quads_;   // scratch: one top-level tile's quads
  DepthQuadEval depth_eval_;  // the current triangle's depth stepping
  FragmentShader* shader_ = nullptr;
  timing::WorkRecorder* rec_ = nullptr;
  std::vector<RasterLevelStats> rec_levels_;  // tile counters at the last recorded tile group
};

// The configuration of the back end that a scene implies.
RasterCoreConfig raster_config_for(const Scene& scene);
ClipConfig clip_config_for(const Scene& scene);

struct RenderResult {
  Framebuffer fb;
  PipelineStats stats;
  Budgets budgets;
};

// Render a whole scene: vertex stage, clipping, then the raster core, in submission order. The
// fixed colour path only: triangles of objects that call for fragment programs get their colour
// attributes or white. fxr/shade/render.hpp composes the full pipeline (render_effects()).
RenderResult render_scene(const Scene& scene, timing::WorkRecorder* rec = nullptr);
// The same with a fragment program per object (shaders[i] for scene.objects[i], nullptr for
// none; shaders.size() == scene.objects.size()).
RenderResult render_scene(const Scene& scene, const std::vector<FragmentShader*>& shaders,
                          timing::WorkRecorder* rec = nullptr);

// Clip-space triangles (raw lists) through clip and the raster core.
RenderResult render_clip_triangles(const std::vector<ClipTriangle>& tris,
                                   const RasterCoreConfig& cfg, const ClipConfig& clip,
                                   timing::WorkRecorder* rec = nullptr);
// Window-space triangles straight into the raster core (no clipping: window coordinates must
// lie inside the guard band; those outside are dropped and counted by setup).
RenderResult render_window_triangles(const std::vector<WindowTriangle>& tris,
                                     const RasterCoreConfig& cfg,
                                     timing::WorkRecorder* rec = nullptr);

// The vertex stage's work for the recorder: per object its vertices and triangles, and the
// pass's lighting evaluations (run_vertex_stage runs all objects at once).
void record_front_end(timing::WorkRecorder& rec, const Scene& scene, const VertexStats& stats);

}  // namespace fxr
