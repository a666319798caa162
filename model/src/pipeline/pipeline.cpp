// The raster unit composed from its blocks (fxr/pipeline/pipeline.hpp).
#include "fxr/pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace fxr {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::array<std::uint8_t, 4> to_rgba8(const std::array<double, 4>& c) {
  std::array<std::uint8_t, 4> out{};
  for (int i = 0; i < 4; ++i) {
    const double v = c[i] < 0 ? 0 : (c[i] > 1 ? 1 : c[i]);
    out[i] = static_cast<std::uint8_t>(fxp::from_double(v * 255.0, 0, fxp::Quant::RndConv));
  }
  return out;
}

void check_viewport(const RasterCoreConfig& c) {
  const int vmax = 1 << c.precision.max_viewport_bits;
  if (c.width < 1 || c.height < 1 || c.width > vmax || c.height > vmax) {
    throw ConfigError("framebuffer", "size " + std::to_string(c.width) + "x" +
                                         std::to_string(c.height) + " must be within [1, " +
                                         std::to_string(vmax) + "] (precision.max_viewport_bits)");
  }
  const Rect& v = c.viewport;
  if (v.empty() || v.x0 < 0 || v.y0 < 0 || v.x1 > c.width || v.y1 > c.height) {
    throw ConfigError("viewport", "must be non-empty and inside the framebuffer");
  }
}

}  // namespace

RasterCore::RasterCore(const RasterCoreConfig& cfg)
    : cfg_(cfg), interp_(InterpConfig{cfg.precision}) {
  check_viewport(cfg_);
  setup_cfg_.precision = cfg_.precision;
  setup_cfg_.budgets = derive_budgets(cfg_.precision);
  setup_cfg_.cull = cfg_.cull;
  setup_cfg_.front_ccw = cfg_.front_ccw;
  setup_cfg_.viewport = cfg_.viewport;
  Rect s = cfg_.scissor.value_or(cfg_.viewport);
  s.x0 = std::max(s.x0, cfg_.viewport.x0);
  s.y0 = std::max(s.y0, cfg_.viewport.y0);
  s.x1 = std::min(s.x1, cfg_.viewport.x1);
  s.y1 = std::min(s.y1, cfg_.viewport.y1);
  setup_cfg_.scissor = s;

  raster_cfg_.subpixel_bits = cfg_.precision.subpixel_bits;
  raster_cfg_.tile_levels = cfg_.precision.tile_levels;
  stats_.raster.levels.resize(raster_cfg_.tile_levels.size());
  for (std::size_t i = 0; i < raster_cfg_.tile_levels.size(); ++i)
    stats_.raster.levels[i].tile_size = raster_cfg_.tile_levels[i];

  depth_cfg_.format = cfg_.precision.depth_format;
  depth_cfg_.rounding = cfg_.precision.depth_rounding;
  depth_cfg_.func = cfg_.depth_func;
  depth_cfg_.write = cfg_.depth_write;
  depth_cfg_.clear = cfg_.clear_depth;
  depth_cfg_.vertex_frac_bits = cfg_.precision.depth_vertex_frac_bits;
  bias_ = make_depth_bias(cfg_.depth_bias, cfg_.precision, setup_cfg_.budgets);

  fb_ = Framebuffer(cfg_.width, cfg_.height, depth_cfg_.format, cfg_.clear_rgba,
                    depth_from_double(depth_cfg_.format, depth_cfg_.rounding, cfg_.clear_depth));
}

void RasterCore::record(timing::WorkRecorder* rec) {
  rec_ = rec;
  if (rec_) {
    rec_->raster_config(raster_cfg_.tile_levels,
                        cfg_.precision.interpolation == InterpMode::Perspective,
                        cfg_.precision.recip_iterations);
  }
}

namespace {

timing::SetupOutcome setup_outcome(const SetupStats& before, const SetupStats& after) {
  using timing::SetupOutcome;
  if (after.triangles_out > before.triangles_out) return SetupOutcome::Accepted;
  if (after.zero_area > before.zero_area) return SetupOutcome::ZeroArea;
  if (after.culled > before.culled) return SetupOutcome::Culled;
  if (after.outside > before.outside) return SetupOutcome::Outside;
  return SetupOutcome::RejectedRange;
}

}  // namespace

// The tile counters since the last recorded group, as one tile group of `quads` quads.
void RasterCore::record_tiles(std::size_t quads) {
  const std::vector<RasterLevelStats>& now = stats_.raster.levels;
  timing::TileGroupWork g;
  bool any = quads > 0;
  const std::size_t levels = std::min<std::size_t>(now.size(), timing::kMaxTileLevels);
  for (std::size_t l = 0; l < levels; ++l) {
    g.tested[l] = std::uint32_t(now[l].tested - rec_levels_[l].tested);
    g.accepted[l] = std::uint32_t(now[l].accepted - rec_levels_[l].accepted);
    any |= g.tested[l] > 0;
  }
  if (levels > 0)
    g.partial_last = std::uint32_t(now[levels - 1].partial - rec_levels_[levels - 1].partial);
  g.quads = std::uint32_t(quads);
  rec_levels_ = now;
  if (any) rec_->tile_group(g);
}

// The depth unit's counters after a batch of quads: every covered sample so far was tested.
void RasterCore::count_depth(std::uint64_t passed, std::uint64_t written) {
  DepthStats& ds = stats_.depth;
  const std::uint64_t tested = std::uint64_t(stats_.raster.fragments) - ds.tested;
  ds.tested += tested;
  ds.passed += passed;
  ds.failed += tested - passed;
  ds.written += written;
  stats_.pixels_written += passed;
}

void RasterCore::draw(const WindowTriangle& tri) {
  auto t0 = Clock::now();
  setup_cfg_.need_attributes = tri.num_attributes > 0;
  SetupStats setup_before;
  if (rec_) setup_before = stats_.setup;
  std::optional<SetupTriangle> st = setup_triangle(setup_cfg_, tri, stats_.setup);
  auto t1 = Clock::now();
  stats_.host.setup += std::chrono::duration<double>(t1 - t0).count();
  if (rec_) rec_->setup(setup_outcome(setup_before, stats_.setup), tri.num_attributes);
  if (!st) return;
  apply_depth_bias(bias_, st->depth);  // polygon offset (no-op when off)
  // The walk streams each top-level tile's quads into the fragment back end; host time is
  // reported for setup and for raster + fragments together.
  depth_eval_ = depth_quad_setup(st->depth, st->bbox, cfg_.precision.subpixel_bits);
  if (rec_) {
    rec_->walk_begin();
    rec_levels_ = stats_.raster.levels;
  }
  if (shader_) {
    rasterize_streamed(raster_cfg_, *st, quads_, stats_.raster,
                       [&](const std::vector<Quad>& quads) {
                         if (rec_) record_tiles(quads.size());
                         program_quads(*st, quads);
                       });
  } else {
    rasterize_streamed(raster_cfg_, *st, quads_, stats_.raster,
                       [&](const std::vector<Quad>& quads) {
                         if (rec_) record_tiles(quads.size());
                         shade_quads(*st, quads);
                       });
  }
  if (rec_) record_tiles(0);  // the tests after the last tile with quads
  stats_.host.raster += seconds_since(t1);
}

void RasterCore::shade_quads(const SetupTriangle& tri, const std::vector<Quad>& quads) {
  const bool interpolate = tri.num_attributes > 0;
  const bool color_attrs = tri.num_attributes >= 4;
  const DepthFunc func = depth_cfg_.func;
  const bool zwrite = depth_cfg_.write;
  std::uint32_t* const cov = fb_.coverage.data();
  std::uint32_t* const zbuf = fb_.depth.data_ptr();
  std::array<std::uint8_t, 4>* const col = fb_.color.data();
  const std::size_t w = std::size_t(fb_.width);
  const std::size_t offset[4] = {0, 1, w, w + 1};  // mask bit -> pixel offset in the quad
  std::uint64_t passed = 0, written = 0;
  std::array<std::int32_t, kMaxAttributes> attr{};
  std::array<std::uint32_t, 4> zq{};
  const DepthQuadEval& dq = depth_eval_;
  for (const Quad& q : quads) {
    depth_quad(depth_cfg_, dq, q.x, q.y, zq);
    const std::size_t base = std::size_t(q.y) * w + std::size_t(q.x);
    unsigned live = 0;
    for (int bit = 0; bit < 4; ++bit) {
      if (!(q.mask & (1u << bit))) continue;
      const std::size_t idx = base + offset[bit];
      ++cov[idx];
      if (!depth_test(func, zq[bit], zbuf[idx])) continue;
      ++passed;
      live |= 1u << bit;
      if (zwrite) {
        zbuf[idx] = zq[bit];
        ++written;
      }
      if (interpolate) {
        const int px = q.x + (bit & 1), py = q.y + (bit >> 1);
        const auto bary = interp_.barycentrics(tri, px, py, stats_.interp);
        interp_.attributes(tri, bary, attr);
        col[idx] = color_attrs ? pack_rgba8(attr, cfg_.precision.attr_frac_bits) : tri.flat_rgba;
      } else {
        col[idx] = tri.flat_rgba;
      }
    }
    if (rec_) {
      const int n = interpolate ? __builtin_popcount(live) : 0;
      rec_->quad(q.mask, std::uint8_t(live), n, tri.num_attributes);
    }
  }
  count_depth(passed, written);
}

// The fragment-program path: the depth test first (early z: a program never changes depth),
// then the attributes of the live pixels, or of all four when the program needs derivatives,
// then the program, then the colour writes of the live pixels.
void RasterCore::program_quads(const SetupTriangle& tri, const std::vector<Quad>& quads) {
  const DepthFunc func = depth_cfg_.func;
  const bool zwrite = depth_cfg_.write;
  const bool all4 = shader_->needs_quad();
  std::uint32_t* const cov = fb_.coverage.data();
  std::uint32_t* const zbuf = fb_.depth.data_ptr();
  std::array<std::uint8_t, 4>* const col = fb_.color.data();
  const std::size_t w = std::size_t(fb_.width);
  const std::size_t offset[4] = {0, 1, w, w + 1};
  std::uint64_t passed = 0, written = 0;
  QuadAttributes attr{};
  QuadColors out{};
  std::array<std::uint32_t, 4> zq{};
  const DepthQuadEval& dq = depth_eval_;
  for (const Quad& q : quads) {
    depth_quad(depth_cfg_, dq, q.x, q.y, zq);
    const std::size_t base = std::size_t(q.y) * w + std::size_t(q.x);
    std::uint8_t live = 0;
    for (int bit = 0; bit < 4; ++bit) {
      if (!(q.mask & (1u << bit))) continue;
      const std::size_t idx = base + offset[bit];
      ++cov[idx];
      if (!depth_test(func, zq[bit], zbuf[idx])) continue;
      ++passed;
      live = std::uint8_t(live | (1u << bit));
      if (zwrite) {
        zbuf[idx] = zq[bit];
        ++written;
      }
    }
    if (!live) {
      if (rec_) rec_->quad(q.mask, 0, 0, tri.num_attributes);
      continue;
    }
    for (int bit = 0; bit < 4; ++bit) {
      if (!all4 && !(live & (1u << bit))) continue;
      const int px = q.x + (bit & 1), py = q.y + (bit >> 1);
      const auto bary = interp_.barycentrics(tri, px, py, stats_.interp);
      interp_.attributes(tri, bary, attr[std::size_t(bit)]);
    }
    shader_->shade_quad(attr, live, out);  // records its FragmentWork when recording
    if (rec_) rec_->quad(q.mask, live, all4 ? 4 : __builtin_popcount(live), tri.num_attributes);
    for (int bit = 0; bit < 4; ++bit)
      if (live & (1u << bit)) col[base + offset[bit]] = out[std::size_t(bit)];
  }
  count_depth(passed, written);
}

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

namespace {

RenderResult finish(RasterCore& core, Clock::time_point t0) {
  RenderResult r;
  r.stats = core.stats();
  r.stats.host.total = seconds_since(t0);
  r.budgets = core.budgets();
  r.fb = std::move(core.framebuffer());
  return r;
}

timing::ClipOutcome clip_outcome(const ClipStats& before, const ClipStats& after) {
  using timing::ClipOutcome;
  if (after.trivially_accepted > before.trivially_accepted) return ClipOutcome::Accepted;
  if (after.clipped > before.clipped) return ClipOutcome::Clipped;
  if (after.culled > before.culled) return ClipOutcome::Culled;
  return ClipOutcome::Rejected;
}

// first_id[i]: the id of object i's first triangle (ids are consecutive per object).
void clip_and_draw(const std::vector<ClipTriangle>& tris, const ClipConfig& clip, RasterCore& core,
                   const std::vector<FragmentShader*>* shaders = nullptr,
                   const std::vector<std::uint32_t>* first_id = nullptr) {
  timing::WorkRecorder* const rec = core.recorder();
  std::vector<WindowTriangle> win;
  std::size_t obj = 0;
  if (shaders && !shaders->empty()) core.bind((*shaders)[0]);
  for (const ClipTriangle& t : tris) {
    if (shaders) {
      const std::size_t before = obj;
      while (obj + 1 < first_id->size() && t.id >= (*first_id)[obj + 1])
        ++obj;
      if (obj != before) core.bind((*shaders)[obj]);
    }
    win.clear();
    ClipStats clip_before;
    if (rec) clip_before = core.stats().clip;
    auto t0 = Clock::now();
    clip_triangle(clip, t, win, core.stats().clip);
    core.stats().host.clip += seconds_since(t0);
    if (rec) rec->clip(clip_outcome(clip_before, core.stats().clip), int(win.size()));
    for (const WindowTriangle& w : win)
      core.draw(w);
  }
}

}  // namespace

void record_front_end(timing::WorkRecorder& rec, const Scene& scene, const VertexStats& stats) {
  std::vector<timing::ObjectWork> objects;
  objects.reserve(scene.objects.size());
  for (const Object& o : scene.objects)
    objects.push_back({o.mesh.positions.size(), o.mesh.triangles.size()});
  rec.front_end(std::move(objects), stats.lit_vertices);
}

RenderResult render_scene(const Scene& scene, timing::WorkRecorder* rec) {
  const auto t0 = Clock::now();
  RasterCore core(raster_config_for(scene));
  core.record(rec);
  const auto tv = Clock::now();
  const std::vector<ClipTriangle> tris = run_vertex_stage(scene, core.stats().vertex);
  core.stats().host.vertex = seconds_since(tv);
  if (rec) record_front_end(*rec, scene, core.stats().vertex);
  clip_and_draw(tris, clip_config_for(scene), core);
  return finish(core, t0);
}

RenderResult render_scene(const Scene& scene, const std::vector<FragmentShader*>& shaders,
                          timing::WorkRecorder* rec) {
  if (shaders.size() != scene.objects.size())
    throw std::invalid_argument("render_scene: one fragment program slot per object");
  const auto t0 = Clock::now();
  RasterCore core(raster_config_for(scene));
  core.record(rec);
  const auto tv = Clock::now();
  const std::vector<ClipTriangle> tris = run_vertex_stage(scene, core.stats().vertex);
  core.stats().host.vertex = seconds_since(tv);
  if (rec) record_front_end(*rec, scene, core.stats().vertex);
  std::vector<std::uint32_t> first_id;
  std::uint32_t id = 0;
  for (const Object& o : scene.objects) {
    first_id.push_back(id);
    id += std::uint32_t(o.mesh.triangles.size());
  }
  clip_and_draw(tris, clip_config_for(scene), core, &shaders, &first_id);
  return finish(core, t0);
}

RenderResult render_clip_triangles(const std::vector<ClipTriangle>& tris,
                                   const RasterCoreConfig& cfg, const ClipConfig& clip,
                                   timing::WorkRecorder* rec) {
  const auto t0 = Clock::now();
  RasterCore core(cfg);
  core.record(rec);
  clip_and_draw(tris, clip, core);
  return finish(core, t0);
}

RenderResult render_window_triangles(const std::vector<WindowTriangle>& tris,
                                     const RasterCoreConfig& cfg, timing::WorkRecorder* rec) {
  const auto t0 = Clock::now();
  RasterCore core(cfg);
  core.record(rec);
  for (const WindowTriangle& w : tris)
    core.draw(w);
  return finish(core, t0);
}

}  // namespace fxr
