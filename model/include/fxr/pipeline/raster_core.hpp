// fxr/pipeline/raster_core.hpp — the raster unit's back end: setup -> rasterizer ->
// interpolators -> depth/ROP, with the framebuffer it draws into.
//
// RasterCore builds each block's configuration once (from the precision block, its budgets and
// the viewport), then draws window triangles (one at a time, or a list in batches: draw(span)):
// setup returns its outcome, the tile walk streams each top-level tile's quads and tile counts
// into the fragment back end (one depth stage, then the fixed colour path or the bound fragment
// program; model/src/pipeline/fragment_back_end.hpp). Only what a triangle uses is run: a triangle
// with no attribute channels skips attribute setup and interpolation altogether (flat colour).
//
// A work recorder (fxr/timing/trace.hpp) may be attached: null records nothing; set, it copies
// out each block's returned outcome and counts and the output stays bit-identical.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "fxr/clip/clip.hpp"  // ClipStats
#include "fxr/common/fields.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/common/records.hpp"
#include "fxr/depth/depth.hpp"
#include "fxr/depth/depth_bias.hpp"
#include "fxr/interp/interp.hpp"
#include "fxr/pipeline/framebuffer.hpp"
#include "fxr/raster/raster.hpp"
#include "fxr/setup/setup.hpp"
#include "fxr/timing/trace.hpp"
#include "fxr/vertex/vertex.hpp"  // VertexStats

namespace fxr {

namespace back_end {
struct Targets;  // model/src/pipeline/fragment_back_end.hpp
}

// Host time spent per block (seconds, steady clock). Reported, never used by the model.
struct HostTimes {
  double vertex = 0, clip = 0, setup = 0;
  double raster = 0;  // tile walk and the fragment back end it streams into
  double total = 0;
};

// The colour side of the ROP.
struct RopStats {
  std::uint64_t pixels_written = 0;
  RopStats& operator+=(const RopStats& o) { return add_counters(*this, o); }
};
inline constexpr CounterField<RopStats> kRopStatsFields[] = {
    {"pixels_written", &RopStats::pixels_written, "pixels", "colour writes (live pixels)"},
};
constexpr std::span<const CounterField<RopStats>> stat_fields(const RopStats*) {
  return kRopStatsFields;
}
static_assert(table_complete(kRopStatsFields), "RopStats: a member is missing from its table");

// Every block's statistics of a run (stats.json's "stats", fxr/pipeline/stats_json.hpp).
struct PipelineStats {
  VertexStats vertex;
  ClipStats clip;
  SetupStats setup;
  RasterStats raster;
  InterpStats interp;
  DepthStats depth;
  RopStats rop;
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

// A fragment program's quad whose shading waits for the end of its batch (RasterCore::draw(span)
// without a recorder): its attributes as the program reads them, which pixels are live, where
// the quad lies in the framebuffer, and the program.
struct alignas(64) DeferredQuad {
  QuadAttributes attr;
  FragmentShader* shader = nullptr;
  std::size_t base = 0;
  std::uint8_t live = 0;
};
// The quads waiting, in draw order: q[0, n), at most q.size() (set by RasterCore::draw(span)).
struct DeferredQuads {
  std::vector<DeferredQuad> q;
  std::size_t n = 0;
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

// True where this host runs the fixed colour path's chunks with colour attributes through the
// fragment back end's fused AVX-512 kernel (the CPU has the lanes and FXR_SCALAR is not set;
// docs/performance.md, "Eighth round"): the same outputs and counts either way, for tests and
// reports.
bool fused_back_end_lanes();

class RasterCore {
 public:
  // Builds each block's configuration once (make_setup_config, make_raster_config,
  // make_depth_config, make_interp_config). Throws ConfigError when the precision block has no
  // fitting width or the viewport does not fit the framebuffer or the precision's max viewport.
  explicit RasterCore(const RasterCoreConfig& cfg);
  // The clock of the per-step host timers: a tick count, read once per step — the CPU's
  // time-stamp counter on x86-64 (rdtsc: 10 ns a reading on this VM against 25 ns for
  // steady_clock::now(), which a triangle of two fragments paid three times), elsewhere
  // steady_clock's count. The core turns its ticks into seconds when it settles them
  // (settle_host_times()), by the steady_clock seconds and the ticks since it was built: only
  // the counter's rate being constant over that time is assumed.
  using Ticks = std::uint64_t;
  static Ticks ticks();
  // Draws one triangle. The lap form: `start` is when its setup began (the end of the caller's
  // previous step, so that consecutive steps share one clock reading); returns when its walk
  // ended. Host times only: the model's results never depend on them.
  Ticks draw(const WindowTriangle& tri, Ticks start);
  void draw(const WindowTriangle& tri) { draw(tri, ticks()); }
  // The same from the FP64 front end (precision.vertex_arithmetic = fp64).
  Ticks draw(const WindowTriangle64& tri, Ticks start);
  void draw(const WindowTriangle64& tri) { draw(tri, ticks()); }
  // Draws tris in order, with the same outputs and statistics as draw() of each in turn. Without
  // a recorder the triangles are set up a batch at a time (kSetupBatch), then walked, and the
  // fragment program's quads of the batch shaded at its end, so that each block's code runs
  // over a batch, not once per triangle (docs/performance.md, "Fourteenth round"); with one,
  // one by one (the recorder's events keep the per-triangle order). The lap form as draw():
  // returns when the last walk ended.
  static constexpr std::size_t kSetupBatch = 32;
  static constexpr std::int64_t kDeferArea = 64;  // the boxes (pixels) whose program quads wait
  Ticks draw(std::span<const WindowTriangle> tris, Ticks start);
  Ticks draw(std::span<const WindowTriangle64> tris, Ticks start);
  // The ticks from `start` to `end` as a clip step's time (the front end's clip_and_draw).
  void add_clip(Ticks start, Ticks end) { clip_ticks_ += lap(start, end); }
  // Adds the setup, raster and clip ticks counted since the last call to stats().host, in
  // seconds, and clears them: call before reading those times.
  void settle_host_times();
  // The framebuffer back to its clear values and every statistic to zero, as a newly built core
  // (for drawing the same list again: `fxraster raster --repeat`, the benchmarks).
  void clear();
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
  const RasterConfig& raster_config() const { return raster_cfg_; }
  const DepthConfig& depth_config() const { return depth_cfg_; }
  const DepthBiasSetup& depth_bias() const { return bias_; }

 private:
  void reset_stats();
  template <class Tri>
  Ticks draw_t(const Tri& tri, Ticks start);
  template <class Tri>
  Ticks draw_batch_t(std::span<const Tri> tris, Ticks start);
  // What draw_t does after setup, for an accepted triangle (its depth plane biased in place).
  // `defer`: a program's quads go to deferred_, shaded at the end of the batch (draw(span)).
  void draw_set_up(SetupTriangle& tri, bool defer = false);
  // end - start, 0 where a thread moved to a core whose counter reads behind.
  static Ticks lap(Ticks start, Ticks end) { return end > start ? end - start : 0; }
  template <class ColourStage>
  void walk(const SetupTriangle& tri, const back_end::Targets& targets, ColourStage& colour);

  const RasterCoreConfig cfg_;
  const SetupConfig setup_cfg_;
  const RasterConfig raster_cfg_;
  const DepthConfig depth_cfg_;
  const DepthBiasSetup bias_;
  const Interpolator interp_;
  const std::uint32_t clear_depth_;  // the stored clear depth
  Framebuffer fb_;
  PipelineStats stats_;
  std::vector<Quad> quads_;           // scratch: one top-level tile's quads
  std::vector<std::uint32_t> emits_;  // scratch: where the walk found them (with a recorder)
  std::vector<WalkTest> tests_;       // scratch: the triangle's tile tests (with a recorder)
  std::vector<SetupResult> batch_;    // scratch: a batch's set-up triangles (draw(span))
  DeferredQuads deferred_;            // a batch's program quads not yet shaded (draw(span))
  DepthQuadEval depth_eval_;          // the current triangle's depth stepping
  BaryPlanes planes_;                 // the current triangle's barycentric planes and
  AttrBlend blend_;                   // attribute blend, where it interpolates
  FragmentShader* shader_ = nullptr;
  timing::WorkRecorder* rec_ = nullptr;
  const bool lanes_;                                           // fused_back_end_lanes(), read once
  Ticks setup_ticks_ = 0, raster_ticks_ = 0, clip_ticks_ = 0;  // not yet settled
  std::chrono::steady_clock::time_point built_;                // the ticks' calibration
  Ticks built_ticks_ = 0;
  // Scratch: a fragment program's quad, its attributes and colours (ProgramColourStage: only
  // what the program reads is assigned).
  alignas(64) QuadAttributes program_attr_{};
  alignas(64) QuadColors program_out_{};
};

inline RasterCore::Ticks RasterCore::ticks() {
#if defined(__x86_64__) && defined(__GNUC__)
  return __builtin_ia32_rdtsc();
#else
  return Ticks(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

}  // namespace fxr
