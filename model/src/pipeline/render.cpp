// The drivers of the raster unit (fxr/pipeline/pipeline.hpp): a scene through the vertex stage,
// clipping and the raster core; raw clip-space or window-space triangle lists into the same core.
#include <algorithm>
#include <chrono>
#include <optional>
#include <span>
#include <stdexcept>
#include <type_traits>

#include "fxr/pipeline/pipeline.hpp"

namespace fxr {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The clear colour (each channel in [0, 1], the loader checked) as RGBA8: round(c * 255), half
// to even, from the double c * 255.
std::array<std::uint8_t, 4> to_rgba8(const std::array<double, 4>& c) {
  std::array<std::uint8_t, 4> out{};
  for (int i = 0; i < 4; ++i) {
    const double v = c[i] < 0 ? 0 : (c[i] > 1 ? 1 : c[i]);
    out[i] = static_cast<std::uint8_t>(Unorm8::from_double(v * 255.0).raw());
  }
  return out;
}

RenderResult finish(RasterCore& core, Clock::time_point t0) {
  core.settle_host_times();
  RenderResult r;
  r.stats = core.stats();
  r.stats.host.total = seconds_since(t0);
  r.budgets = core.budgets();
  r.fb = std::move(core.framebuffer());
  return r;
}

// The fragment programs of a scene's objects: shaders[i] for the triangles of object i (ids are
// consecutive per object, in submission order; first_id[i] is object i's first).
struct ObjectPrograms {
  const std::vector<FragmentShader*>& shaders;
  std::vector<std::uint32_t> first_id;
};

// Clip each clip-space triangle and draw what it becomes, binding the program of its object.
// Real: the front end's arithmetic (float, or double for precision.vertex_arithmetic = fp64).
template <class Real>
void clip_and_draw(const std::vector<ClipTriangleT<Real>>& tris, const ClipConfig& clip,
                   RasterCore& core, const ObjectPrograms* programs = nullptr) {
  timing::WorkRecorder* const rec = core.recorder();
  std::vector<WindowTriangleT<Real>> win;
  std::size_t obj = 0;
  if (programs && !programs->shaders.empty()) core.bind(programs->shaders[0]);
  auto advance = [&](const ClipTriangleT<Real>& t) {  // obj becomes t's object
    if (!programs) return;
    while (obj + 1 < programs->first_id.size() && t.id >= programs->first_id[obj + 1])
      ++obj;
  };
  // One clock reading per step, shared by the step that ends and the one that begins (the lap
  // form of RasterCore::draw): the clip time of a triangle runs from the end of the last draw.
  auto lap = RasterCore::ticks();
  if (!rec) {
    // Without a recorder, a batch of triangles is clipped and then drawn (the same triangles in
    // the same order, each under its object's program), so that the clip code and the raster
    // core's do not take turns triangle by triangle (likely in the instruction caches:
    // performance.md, "Fourteenth round"). With one, triangle by triangle: its events keep that
    // order.
    constexpr std::size_t kBatch = 64;
    std::vector<std::pair<std::size_t, std::size_t>> runs;  // per object: first of win, object
    std::size_t bound = obj;
    for (std::size_t b = 0; b < tris.size(); b += kBatch) {
      const std::size_t e = std::min(tris.size(), b + kBatch);
      win.clear();
      runs.clear();
      for (std::size_t k = b; k < e; ++k) {
        advance(tris[k]);
        if (runs.empty() || runs.back().second != obj) runs.emplace_back(win.size(), obj);
        clip_triangle(clip, tris[k], win, core.stats().clip);
      }
      const RasterCore::Ticks clipped = RasterCore::ticks();
      core.add_clip(lap, clipped);
      lap = clipped;
      // Each run of one object's triangles drawn as one list (set up a batch at a time).
      for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto [w0, o] = runs[i];
        const std::size_t w1 = i + 1 < runs.size() ? runs[i + 1].first : win.size();
        if (programs && o != bound) {
          core.bind(programs->shaders[o]);
          bound = o;
        }
        lap = core.draw(std::span<const WindowTriangleT<Real>>(win.data() + w0, w1 - w0), lap);
      }
    }
    return;
  }
  for (const ClipTriangleT<Real>& t : tris) {
    const std::size_t before = obj;
    advance(t);
    if (obj != before) core.bind(programs->shaders[obj]);
    win.clear();
    const ClipOutcome outcome = clip_triangle(clip, t, win, core.stats().clip);
    const RasterCore::Ticks clipped = RasterCore::ticks();
    core.add_clip(lap, clipped);
    lap = clipped;
    rec->clip(outcome, int(win.size()));
    for (const WindowTriangleT<Real>& w : win)
      lap = core.draw(w, lap);
  }
}

// The scene's triangles from the vertex stage of the front end's arithmetic, clipped and drawn.
template <class Real>
void front_end_and_draw(const Scene& scene, RasterCore& core, timing::WorkRecorder* rec,
                        const ObjectPrograms* programs) {
  const auto tv = Clock::now();
  std::vector<ClipTriangleT<Real>> tris;
  if constexpr (std::is_same_v<Real, float>)
    tris = run_vertex_stage(scene, core.stats().vertex);
  else
    tris = run_vertex_stage64(scene, core.stats().vertex);
  core.stats().host.vertex = seconds_since(tv);
  if (rec) record_front_end(*rec, scene, core.stats().vertex);
  clip_and_draw(tris, clip_config_for(scene), core, programs);
}

// A scene through the front end into a raster core; `shaders` null: the fixed colour path.
RenderResult render(const Scene& scene, const std::vector<FragmentShader*>* shaders,
                    timing::WorkRecorder* rec) {
  const auto t0 = Clock::now();
  RasterCore core(raster_config_for(scene));
  core.record(rec);
  std::optional<ObjectPrograms> programs;
  if (shaders) {
    programs.emplace(ObjectPrograms{*shaders, {}});
    std::uint32_t id = 0;
    for (const Object& o : scene.objects) {
      programs->first_id.push_back(id);
      id += std::uint32_t(o.mesh.triangles.size());
    }
  }
  const ObjectPrograms* const p = programs ? &*programs : nullptr;
  if (scene.precision.vertex_arithmetic == VertexArithmetic::FP64)
    front_end_and_draw<double>(scene, core, rec, p);
  else
    front_end_and_draw<float>(scene, core, rec, p);
  return finish(core, t0);
}

}  // namespace

RasterCoreConfig raster_config_for(const Scene& s) {
  RasterCoreConfig c;
  c.width = s.width;
  c.height = s.height;
  c.viewport = s.viewport;
  c.scissor = s.scissor;
  c.precision = s.precision;
  c.cull = s.cull;
  c.front_ccw = s.front_ccw;
  c.depth_func = s.depth_func;
  c.depth_write = s.depth_write;
  c.clear_depth = s.clear_depth;
  c.clear_rgba = to_rgba8(s.clear_color);
  c.depth_bias = depth_bias_factors(s.depth_bias.constant, s.depth_bias.slope, s.depth_bias.clamp);
  return c;
}

ClipConfig clip_config_for(const Scene& s) {
  ClipConfig c;
  c.viewport = s.viewport;
  c.depth_near = s.depth_near;
  c.depth_far = s.depth_far;
  c.convention = s.viewport_convention;
  c.clip_depth = s.clip_depth;
  c.guard_band_bits = s.precision.guard_band_bits;
  return c;
}

RenderResult render_scene(const Scene& scene, timing::WorkRecorder* rec) {
  return render(scene, nullptr, rec);
}

RenderResult render_scene(const Scene& scene, const std::vector<FragmentShader*>& shaders,
                          timing::WorkRecorder* rec) {
  if (shaders.size() != scene.objects.size())
    throw InternalError("render_scene: one fragment program slot per object");
  return render(scene, &shaders, rec);
}

namespace {

// `passes` passes of `draw_list` into one core, each after a clear; the last one is the result.
template <class DrawList>
RenderResult draw_passes(const RasterCoreConfig& cfg, timing::WorkRecorder* rec, int passes,
                         DrawList&& draw_list) {
  if (passes < 1) throw InternalError("render: the number of passes must be at least 1");
  RasterCore core(cfg);
  std::vector<PassTime> times;
  Clock::time_point t0;
  for (int pass = 0; pass < passes; ++pass) {
    if (pass > 0) core.clear();
    if (pass == passes - 1) core.record(rec);
    t0 = Clock::now();
    draw_list(core);
    core.settle_host_times();
    const HostTimes& h = core.stats().host;
    times.push_back({h.setup + h.raster, seconds_since(t0)});
  }
  RenderResult r = finish(core, t0);
  r.passes = std::move(times);
  return r;
}

}  // namespace

RenderResult render_clip_triangles(const std::vector<ClipTriangle>& tris,
                                   const RasterCoreConfig& cfg, const ClipConfig& clip,
                                   timing::WorkRecorder* rec, int passes) {
  return draw_passes(cfg, rec, passes, [&](RasterCore& core) { clip_and_draw(tris, clip, core); });
}

RenderResult render_clip_triangles(const std::vector<ClipTriangle64>& tris,
                                   const RasterCoreConfig& cfg, const ClipConfig& clip,
                                   timing::WorkRecorder* rec, int passes) {
  return draw_passes(cfg, rec, passes, [&](RasterCore& core) { clip_and_draw(tris, clip, core); });
}

namespace {

template <class Tri>
RenderResult draw_window_list(const std::vector<Tri>& tris, const RasterCoreConfig& cfg,
                              timing::WorkRecorder* rec, int passes) {
  return draw_passes(cfg, rec, passes, [&](RasterCore& core) {
    core.draw(std::span<const Tri>(tris), RasterCore::ticks());
  });
}

}  // namespace

RenderResult render_window_triangles(const std::vector<WindowTriangle>& tris,
                                     const RasterCoreConfig& cfg, timing::WorkRecorder* rec,
                                     int passes) {
  return draw_window_list(tris, cfg, rec, passes);
}

RenderResult render_window_triangles(const std::vector<WindowTriangle64>& tris,
                                     const RasterCoreConfig& cfg, timing::WorkRecorder* rec,
                                     int passes) {
  return draw_window_list(tris, cfg, rec, passes);
}

}  // namespace fxr
