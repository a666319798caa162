// fxr/pipeline/pipeline.hpp — the raster unit composed from its blocks, in pipeline order:
// vertex -> clip -> setup -> rasterizer -> interpolators -> depth/ROP.
//
// The drivers: render_scene() runs the front end (vertex stage, clipping) into a RasterCore
// (fxr/pipeline/raster_core.hpp); render_clip_triangles() and render_window_triangles() start
// from raw triangle lists. Every driver takes an optional work recorder (fxr/timing/trace.hpp)
// for the timing model: null records nothing; set, the output stays bit-identical.
#pragma once

#include <cstdint>
#include <vector>

#include "fxr/clip/clip.hpp"
#include "fxr/pipeline/raster_core.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/timing/trace.hpp"

namespace fxr {

// The configuration of the back end that a scene implies.
RasterCoreConfig raster_config_for(const Scene& scene);
ClipConfig clip_config_for(const Scene& scene);

// Host time of one pass over a raw triangle list (seconds, steady clock; reported, never used by
// the model): the back end (setup + raster and fragments, as stats.host) and the whole pass.
struct PassTime {
  double back_end_s = 0, total_s = 0;
};

struct RenderResult {
  Framebuffer fb;
  PipelineStats stats;
  Budgets budgets;
  std::vector<PassTime> passes;  // the raw-list drivers: one per pass, in order
};

// Render a whole scene: vertex stage, clipping, then the raster core, in submission order. The
// fixed colour path only: triangles of objects that call for fragment programs get their colour
// attributes or white. fxr/shade/render.hpp composes the full pipeline (render_effects()).
RenderResult render_scene(const Scene& scene, timing::WorkRecorder* rec = nullptr);
// The same with a fragment program per object (shaders[i] for scene.objects[i], nullptr for
// none; shaders.size() == scene.objects.size()).
RenderResult render_scene(const Scene& scene, const std::vector<FragmentShader*>& shaders,
                          timing::WorkRecorder* rec = nullptr);

// Clip-space triangles (raw lists) through clip and the raster core. `passes` >= 1: the list is
// drawn that many times, the framebuffer and the statistics cleared before each pass (RasterCore::
// clear()); the result is the last pass's (bit-identical to one pass) with every pass's host time
// in `passes`. A work recorder records the last pass only.
RenderResult render_clip_triangles(const std::vector<ClipTriangle>& tris,
                                   const RasterCoreConfig& cfg, const ClipConfig& clip,
                                   timing::WorkRecorder* rec = nullptr, int passes = 1);
// The same through the FP64 front end (precision.vertex_arithmetic = fp64).
RenderResult render_clip_triangles(const std::vector<ClipTriangle64>& tris,
                                   const RasterCoreConfig& cfg, const ClipConfig& clip,
                                   timing::WorkRecorder* rec = nullptr, int passes = 1);
// Window-space triangles straight into the raster core (no clipping: window coordinates must
// lie inside the guard band; those outside are dropped and counted by setup). `passes` as above.
RenderResult render_window_triangles(const std::vector<WindowTriangle>& tris,
                                     const RasterCoreConfig& cfg,
                                     timing::WorkRecorder* rec = nullptr, int passes = 1);
RenderResult render_window_triangles(const std::vector<WindowTriangle64>& tris,
                                     const RasterCoreConfig& cfg,
                                     timing::WorkRecorder* rec = nullptr, int passes = 1);

// The vertex stage's work for the recorder: per object its vertices and triangles, and the
// pass's lighting evaluations (run_vertex_stage runs all objects at once).
void record_front_end(timing::WorkRecorder& rec, const Scene& scene, const VertexStats& stats);

}  // namespace fxr
