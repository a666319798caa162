// The raster core (fxr/pipeline/raster_core.hpp): each block's configuration built once, then per
// window triangle: setup (its outcome returned), the depth plane's bias and stepping, the tile
// walk streaming each top-level tile's quads and tile counts into the fragment back end
// (fragment_back_end.hpp: the depth stage, then the fixed colour path or the bound fragment
// program). The work trace, when recording, is copied from the same returned facts
// (work_trace.hpp).
#include "fxr/pipeline/raster_core.hpp"

#include <algorithm>
#include <chrono>

#include "fragment_back_end.hpp"
#include "fxr/common/host_cpu.hpp"
#include "work_trace.hpp"

namespace fxr {
namespace {

// The framebuffer must fit the precision's max viewport and hold the viewport.
const RasterCoreConfig& checked(const RasterCoreConfig& c) {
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
  return c;
}

}  // namespace

RasterCore::RasterCore(const RasterCoreConfig& cfg)
    : cfg_(checked(cfg)),
      setup_cfg_(make_setup_config(cfg.precision, derive_budgets(cfg.precision), cfg.viewport,
                                   cfg.scissor, cfg.cull, cfg.front_ccw)),
      raster_cfg_(make_raster_config(cfg.precision, setup_cfg_.budgets)),
      depth_cfg_(
          make_depth_config(cfg.precision, cfg.depth_func, cfg.depth_write, cfg.clear_depth)),
      bias_(make_depth_bias(cfg.depth_bias, cfg.precision, setup_cfg_.budgets)),
      interp_(make_interp_config(cfg.precision, setup_cfg_.budgets)),
      clear_depth_(depth_from_double(depth_cfg_.format, depth_cfg_.rounding, cfg.clear_depth)),
      fb_(cfg.width, cfg.height, depth_cfg_.format, cfg.clear_rgba, clear_depth_),
      lanes_(fused_back_end_lanes()),
      built_(std::chrono::steady_clock::now()),
      built_ticks_(ticks()) {
  reset_stats();
}

void RasterCore::settle_host_times() {
  const auto now = std::chrono::steady_clock::now();
  const Ticks t = ticks();
  const double since = std::chrono::duration<double>(now - built_).count();
  const double per_tick = t > built_ticks_ ? since / double(t - built_ticks_) : 0;
  stats_.host.setup += double(setup_ticks_) * per_tick;
  stats_.host.raster += double(raster_ticks_) * per_tick;
  stats_.host.clip += double(clip_ticks_) * per_tick;
  setup_ticks_ = raster_ticks_ = clip_ticks_ = 0;
}

void RasterCore::reset_stats() {
  stats_ = PipelineStats{};
  setup_ticks_ = raster_ticks_ = clip_ticks_ = 0;
  stats_.raster.levels.resize(raster_cfg_.tile_levels.size());
  for (std::size_t i = 0; i < raster_cfg_.tile_levels.size(); ++i)
    stats_.raster.levels[i].tile_size = raster_cfg_.tile_levels[i];
}

void RasterCore::clear() {
  fb_.clear(cfg_.clear_rgba, clear_depth_);
  reset_stats();
}

void RasterCore::record(timing::WorkRecorder* rec) {
  rec_ = rec;
  if (rec_) {
    rec_->raster_config(cfg_.precision);  // its tile_levels are raster_cfg_'s
    // The framebuffer's surfaces for the memory system: depth in its stored width (D24 in a
    // 32-bit word), colour RGBA8; a shadow depth pass writes no colour. New surfaces: this
    // core's buffers may sit where an earlier pass's freed ones were (trace.hpp, surface()).
    const timing::PassTrace& pass = rec_->current_pass();
    using timing::Surface;
    using timing::SurfaceKind;
    const int depth_bytes = fb_.depth_format == DepthFormat::D16 ? 2 : 4;
    const std::uint32_t depth = rec_->new_surface(
        fb_.depth.data_ptr(),
        Surface{pass.name + " depth", SurfaceKind::Depth, depth_bytes, {{fb_.width, fb_.height}}});
    std::int32_t color = -1;
    if (!pass.depth_only) {
      color = std::int32_t(rec_->new_surface(
          fb_.color.data(),
          Surface{pass.name + " color", SurfaceKind::Color, 4, {{fb_.width, fb_.height}}}));
    }
    rec_->framebuffer(fb_.width, fb_.height, depth, cfg_.depth_write, color);
  }
}

bool fused_back_end_lanes() {
  return back_end::fixed_colour_lanes_cpu() && !scalar_only();
}

// The walk of one set-up triangle through the depth stage and `colour`.
template <class ColourStage>
void RasterCore::walk(const SetupTriangle& tri, const back_end::Targets& targets,
                      ColourStage& colour) {
  back_end::DepthStage depth(depth_cfg_, depth_eval_, targets, lanes_);
  const std::size_t levels = raster_cfg_.tile_levels.size();
  // What the sink needs, behind one pointer (the std::function keeps it without allocating).
  struct Sink {
    const back_end::Targets& targets;
    back_end::DepthStage& depth;
    ColourStage& colour;
    timing::WorkRecorder* rec;
    std::size_t levels;
    int channels;
    const std::vector<std::uint32_t>& emits;
  } sink{targets, depth, colour, rec_, levels, tri.num_attributes, emits_};
  const TileCounts tail = rasterize_streamed(
      raster_cfg_, tri, quads_, stats_.raster,
      [s = &sink](const std::vector<Quad>& quads, const TileCounts& tiles) {
        if (s->rec) s->rec->tile_group(tile_group_work(tiles, s->levels, quads.size()), s->emits);
        back_end::run_quads(quads, s->targets, s->depth, s->colour, s->rec, s->channels);
      },
      rec_ ? &emits_ : nullptr, rec_ ? &tests_ : nullptr);
  if (rec_ && tail.any()) rec_->tile_group(tile_group_work(tail, levels, 0), emits_);
  if (rec_) rec_->tile_tests(tests_);
  stats_.depth.tested += depth.tested;
  stats_.depth.passed += depth.passed;
  stats_.depth.failed += depth.tested - depth.passed;
  stats_.depth.written += depth_cfg_.write ? depth.passed : 0;
  stats_.rop.pixels_written += colour.written;
}

RasterCore::Ticks RasterCore::draw(const WindowTriangle& tri, Ticks start) {
  return draw_t(tri, start);
}

RasterCore::Ticks RasterCore::draw(const WindowTriangle64& tri, Ticks start) {
  return draw_t(tri, start);
}

template <class Tri>
RasterCore::Ticks RasterCore::draw_t(const Tri& tri, Ticks start) {
  SetupResult st = setup_triangle(setup_cfg_, tri, stats_.setup);
  const Ticks t1 = ticks();
  setup_ticks_ += lap(start, t1);
  if (rec_) rec_->setup(st.outcome, tri.num_attributes);
  if (!st) return t1;
  draw_set_up(*st);
  // Host time is reported for setup and for raster + fragments together.
  const Ticks t2 = ticks();
  raster_ticks_ += lap(t1, t2);
  return t2;
}

RasterCore::Ticks RasterCore::draw(std::span<const WindowTriangle> tris, Ticks start) {
  return draw_batch_t(tris, start);
}

RasterCore::Ticks RasterCore::draw(std::span<const WindowTriangle64> tris, Ticks start) {
  return draw_batch_t(tris, start);
}

template <class Tri>
RasterCore::Ticks RasterCore::draw_batch_t(std::span<const Tri> tris, Ticks start) {
  if (rec_) {
    for (const Tri& t : tris)
      start = draw_t(t, start);
    return start;
  }
  // Setup has no state but its statistics, which are sums, so setting up triangles ahead of
  // the walks before them changes nothing the model produces; nor does running the programs of
  // the batch's quads at its end (back_end::shade_deferred: the colour writes keep their order,
  // and nothing reads the colour buffer).
  if (batch_.size() < kSetupBatch) batch_.resize(kSetupBatch);
  if (deferred_.q.size() < back_end::kMaxDeferred) deferred_.q.resize(back_end::kMaxDeferred);
  deferred_.n = 0;  // (empty unless a batch before ended in an exception)
  for (std::size_t b = 0; b < tris.size(); b += kSetupBatch) {
    const std::size_t n = std::min(kSetupBatch, tris.size() - b);
    for (std::size_t k = 0; k < n; ++k)
      batch_[k] = setup_triangle(setup_cfg_, tris[b + k], stats_.setup);
    const Ticks t1 = ticks();
    setup_ticks_ += lap(start, t1);
    for (std::size_t k = 0; k < n; ++k) {
      if (!batch_[k]) continue;
      // Small triangles' program quads wait (their code would otherwise take turns with the
      // walk's and setup's every quad or two); a larger one's are shaded as its walk hands them
      // over, after those waiting (its quads in the buffer would only cost memory traffic).
      const Rect& bb = batch_[k]->bbox;
      const bool small = std::int64_t(bb.x1 - bb.x0) * (bb.y1 - bb.y0) <= kDeferArea;
      if (!small && deferred_.n)
        back_end::shade_deferred(deferred_, back_end::Targets(fb_), program_out_);
      draw_set_up(*batch_[k], small);
    }
    if (deferred_.n) back_end::shade_deferred(deferred_, back_end::Targets(fb_), program_out_);
    const Ticks t2 = ticks();
    raster_ticks_ += lap(t1, t2);
    start = t2;
  }
  return start;
}

void RasterCore::draw_set_up(SetupTriangle& tri, bool defer) {
  apply_depth_bias(bias_, tri.depth);  // polygon offset (no-op when off)
  depth_eval_ = depth_quad_setup(tri.depth, tri.bbox, cfg_.precision.subpixel_bits);
  if (rec_) rec_->walk_begin();
  const back_end::Targets targets(fb_);
  const back_end::InterpSetup is{planes_, blend_};
  const bool interpolates = tri.num_attributes > 0 || shader_;  // set up only then
  if (interpolates) {
    interp_.planes_into(tri, planes_);
    interp_.attr_blend_into(tri, blend_);
  }
  if (shader_) {
    back_end::ProgramColourStage colour(tri, interp_, is, stats_.interp, *shader_, targets,
                                        program_attr_, program_out_, defer ? &deferred_ : nullptr);
    walk(tri, targets, colour);
  } else {
    back_end::FixedColourStage colour(tri, interp_, interpolates ? &is : nullptr, stats_.interp,
                                      cfg_.precision.attr_frac_bits, targets);
    walk(tri, targets, colour);
  }
}

}  // namespace fxr
