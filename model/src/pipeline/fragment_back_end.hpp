// The raster core's fragment back end (private to fxr_pipeline): per quad, one depth stage that
// returns the quad's live mask, then one colour stage. A new per-sample step (stencil, a sample
// mask, depth bounds, a memory access for the timing trace) goes into DepthStage::run once and
// holds for every colour stage; DepthStage::lanes() must then decline the configurations that
// turn it on (or back_end_lanes.cpp's DepthLanes gain it), since the vector lanes (run_lanes, the
// fused kernel) run only where lanes() accepts.
//
//   DepthStage         coverage count, depth evaluation, depth test, depth write -> live mask
//   FixedColourStage   the fixed colour path: the triangle's flat colour, or its interpolated
//                      colour attributes (channels 0..3), written for each live pixel
//   ProgramColourStage a fragment program (fxr/shade/): the attributes of the live pixels (or of
//                      all four, for derivatives), the program, the colour writes of the live
//                      pixels
//
// run_quads() drives a batch of quads through the two; its template parameter is the colour
// stage, so each combination is compiled as one loop.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "back_end_lanes.hpp"
#include "fxr/depth/depth.hpp"
#include "fxr/interp/interp.hpp"
#include "fxr/pipeline/framebuffer.hpp"
#include "fxr/pipeline/raster_core.hpp"
#include "fxr/raster/raster.hpp"
#include "fxr/timing/trace.hpp"

namespace fxr::back_end {

// Set bits of a 4-bit quad mask (a table: no popcount instruction is assumed of the host).
inline constexpr std::array<std::uint8_t, 16> kBits{0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
inline int bits(unsigned mask4) {
  return kBits[mask4 & 0xF];
}

// Targets, the framebuffer as the stages address it: back_end_lanes.hpp.

// The stages keep copies of what their loops read (not references), and run_quads() works on
// local copies of them: no store into the framebuffer can then alias a configuration field, so
// the compiler keeps them in registers (except where a fragment program runs: run_quads()).

// The depth / ROP stage of one quad: each covered sample is counted in the coverage buffer and
// tested against the stored depth; those that pass are live and, with depth writes on, stored.
class DepthStage {
 public:
  // `lanes`: the host runs the vector lanes (fused_back_end_lanes(): the CPU, FXR_SCALAR).
  DepthStage(const DepthConfig& cfg, const DepthQuadEval& eval, const Targets& t, bool lanes)
      : cfg_(cfg),
        eval_(eval),
        t_(t),
        test_(depth_test_mask(cfg.func)),
        write_(cfg.write),
        lanes_(lanes) {}

  std::uint8_t run(const Quad& q, std::size_t base) {
    std::array<std::uint32_t, 4> z{};
    depth_quad(cfg_, eval_, q.x, q.y, z);
    unsigned live = 0;
    if (q.mask == 0xF) {  // a full quad (every accepted tile's): no per-sample branch
      for (int bit = 0; bit < 4; ++bit) {
        const std::size_t idx = base + t_.offset[bit];
        ++t_.coverage[idx];
        const std::uint32_t stored = t_.depth[idx];
        const bool pass = depth_test_table(test_, z[std::size_t(bit)], stored);
        live |= unsigned(pass) << bit;
        if (write_) t_.depth[idx] = pass ? z[std::size_t(bit)] : stored;
      }
      tested += 4;
    } else {  // a partial quad: its uncovered pixels may lie outside the framebuffer
      for (int bit = 0; bit < 4; ++bit) {
        if (!(q.mask & (1u << bit))) continue;
        const std::size_t idx = base + t_.offset[bit];
        ++t_.coverage[idx];
        if (!depth_test_table(test_, z[std::size_t(bit)], t_.depth[idx])) continue;
        live |= 1u << bit;
        if (write_) t_.depth[idx] = z[std::size_t(bit)];
      }
      tested += unsigned(bits(q.mask));
    }
    passed += unsigned(bits(live));
    return std::uint8_t(live);
  }

  // Whether run_lanes() applies: the host runs the lanes and depth_quad's 64-bit form applies
  // (depth_lanes_apply).
  bool lanes() const { return lanes_ && depth_lanes_apply(cfg_, eval_); }

  // run() of quads qs[0..n) of one triangle in vector lanes (depth_lanes), where lanes():
  // live[k] for quad k.
  void run_lanes(const Quad* qs, int n, std::uint8_t* live) {
    LaneCounts c;
    depth_lanes(cfg_, eval_, t_, qs, n, live, c);
    add(c);
  }
  // What the fused kernel (fixed_colour_lanes) takes of the stage, and gives back.
  const DepthConfig& config() const { return cfg_; }
  const DepthQuadEval& eval() const { return eval_; }
  void add(const LaneCounts& c) {
    tested += c.tested;
    passed += c.passed;
  }

  std::uint64_t tested = 0, passed = 0;  // samples (written: passed when cfg.write)

 private:
  DepthConfig cfg_;
  DepthQuadEval eval_;
  Targets t_;
  unsigned test_;  // depth_test_mask(cfg.func)
  bool write_;
  bool lanes_;
};

// A triangle's interpolation set-up, formed once per triangle by draw() and read by the colour
// stages through a pointer (run_quads may copy the stages per batch of quads; this stays put).
// (The planes and the blend live in the raster core, one pair for all its triangles, each
// assigned in place per triangle: Interpolator::planes_into, attr_blend_into.)
struct InterpSetup {
  const BaryPlanes& planes;
  const AttrBlend& blend;
};

// What run_quads() keeps of a chunk of quads for the colour stage (chunked()): their
// barycentrics, or, from the fixed colour path with colour attributes, their colours.
struct QuadChunk {
  Interpolator::QuadBary bary[Interpolator::kBatchQuads];
  alignas(64) std::uint32_t rgba[4 * Interpolator::kBatchQuads];  // pixel bit of quad k: 4k + bit
};

// The fixed colour path. Returns the pixels whose attributes were interpolated. The
// barycentrics and the blend are the interpolators' stepped forms (BaryPlanes, AttrBlend: per
// triangle once), bit-identical to the per-sample ones.
class FixedColourStage {
 public:
  // `setup`: the triangle's, when it has attribute channels (else null: never read).
  FixedColourStage(const SetupTriangle& tri, const Interpolator& interp, const InterpSetup* setup,
                   InterpStats& stats, int attr_frac_bits, const Targets& t)
      : tri_(&tri),
        interp_(&interp),
        setup_(setup),
        stats_(&stats),
        af_(attr_frac_bits),
        interpolate_(tri.num_attributes > 0),
        colour_attrs_(tri.num_attributes >= 4),
        flat_(tri.flat_rgba),
        t_(t) {}

  // Whether run_quads() runs this stage in chunks (prepare(), then run(q, base, live, k)): where
  // the barycentrics are formed in vector lanes. Otherwise quad by quad (run(q, base, live)).
  bool chunked() const { return interpolate_ && interp_->vector_barycentrics(); }

  // The barycentrics of a chunk of quads whose depth stage has run (`live`: its masks), for
  // run(q, base, live, k) of each: formed together (Interpolator::quads_barycentrics) into
  // `chunk` (kept until the chunk's last run()), or, with colour attributes, formed as lanes
  // (Interpolator::quads_lambda_lanes) for the colours, which `chunk` keeps instead.
  void prepare(const Quad* qs, const std::uint8_t* live, int n, QuadChunk& chunk) {
    chunk_ = &chunk;
    if (!colour_attrs_) {
      interp_->quads_barycentrics(*tri_, setup_->planes, qs, live, n, chunk.bary, *stats_);
      return;
    }
    // Pixel `bit` of quad k in lane 4k + bit (the pixels not live: lambdas 0, colour unused);
    // run() reads only the colours.
    alignas(64) std::int64_t l1[4 * Interpolator::kBatchQuads], l2[4 * Interpolator::kBatchQuads];
    interp_->quads_lambda_lanes(*tri_, setup_->planes, qs, live, n, l1, l2, *stats_);
    interp_->colours_rgba8(setup_->blend, af_, l1, l2, 4 * n, chunk.rgba);
  }

  // Quad by quad.
  int run(const Quad& q, std::size_t base, std::uint8_t live) {
    if (!interpolate_) {
      if (live == 0xF) {
        for (int bit = 0; bit < 4; ++bit)
          t_.color[base + t_.offset[bit]] = flat_;
      } else {
        for (int bit = 0; bit < 4; ++bit)
          if (live & (1u << bit)) t_.color[base + t_.offset[bit]] = flat_;
      }
      written += unsigned(bits(live));
      return 0;
    }
    Interpolator::QuadBary bary;
    interp_->quad_barycentrics(*tri_, setup_->planes, q.x, q.y, live, bary, *stats_);
    return colour(base, live, bary);
  }
  // Quad k of the chunk prepare() saw.
  int run(const Quad&, std::size_t base, std::uint8_t live, int k) {
    if (!colour_attrs_) return colour(base, live, chunk_->bary[k]);
    const std::uint32_t* px = chunk_->rgba + 4 * k;
    if (live == 0xF) {
      for (int bit = 0; bit < 4; ++bit)
        std::memcpy(t_.color[base + t_.offset[bit]].data(), &px[bit], 4);
    } else {
      for (int bit = 0; bit < 4; ++bit)
        if (live & (1u << bit)) std::memcpy(t_.color[base + t_.offset[bit]].data(), &px[bit], 4);
    }
    const int n = bits(live);
    written += unsigned(n);
    return n;
  }

  // Whether this triangle's chunks may take the fused kernel (back_end_lanes.hpp): colour
  // attributes, the interpolators' lanes, the planes' narrow form (the caller checks the CPU).
  bool fused() const {
    return colour_attrs_ && interp_->vector_barycentrics() && setup_->planes.narrow;
  }
  // A chunk of n <= kBatchQuads quads through the fused kernel, with the depth stage's part and
  // counts (where depth.lanes()); false (nothing done) where a quad lies outside the planes'
  // narrow range, for the caller's chunk loop.
  bool run_fused(const Quad* qs, int n, DepthStage& depth, timing::WorkRecorder* rec,
                 int channels) {
    const BaryPlanes& p = setup_->planes;
    for (int k = 0; k < n; ++k)
      if (!(qs[k].x >= p.x0 && qs[k].x + 1 <= p.x1 && qs[k].y >= p.y0 && qs[k].y + 1 <= p.y1))
        return false;
    LaneCounts c;
    std::uint8_t live[Interpolator::kBatchQuads];
    const std::uint64_t outside =
        fixed_colour_lanes(interp_->simd_widths(), interp_->reciprocal().table().data(),
                           depth.config(), depth.eval(), p, setup_->blend, af_, t_, qs, n, live, c);
    depth.add(c);
    written += c.passed;
    stats_->fragments += c.lanes;
    stats_->reciprocals += c.lanes;
    // Live pixels whose perspective sum is not positive: the per-sample path, as
    // quads_lambda_lanes takes it.
    for (std::uint64_t m = outside; m; m &= m - 1) {
      const int j = __builtin_ctzll(m), bit = j & 3;
      const Quad& q = qs[j >> 2];
      const auto l = interp_->barycentrics(*tri_, q.x + (bit & 1), q.y + (bit >> 1), *stats_);
      std::array<std::int32_t, 4> c4;
      interp_->blend<4>(setup_->blend, l, c4);
      t_.color[t_.base(q) + t_.offset[bit]] = pack_rgba8(c4, af_);
    }
    if (rec)  // each quad's work, in order, as run_chunk records it (every live pixel interpolated)
      for (int k = 0; k < n; ++k)
        rec->quad(qs[k].x, qs[k].y, qs[k].mask, live[k], bits(live[k]), channels);
    return true;
  }

  std::uint64_t written = 0;  // colour writes

 private:
  const SetupTriangle* tri_;
  const Interpolator* interp_;
  const InterpSetup* setup_;
  InterpStats* stats_;
  int af_;
  bool interpolate_, colour_attrs_;
  std::array<std::uint8_t, 4> flat_;
  Targets t_;
  const QuadChunk* chunk_ = nullptr;  // prepare()'s

  int colour(std::size_t base, std::uint8_t live, const Interpolator::QuadBary& bary) {
    for (int bit = 0; bit < 4; ++bit) {
      if (!(live & (1u << bit))) continue;
      std::array<std::uint8_t, 4> px = flat_;
      if (colour_attrs_) {
        std::array<std::int32_t, 4> c4;
        interp_->blend<4>(setup_->blend, bary[std::size_t(bit)], c4);
        px = pack_rgba8(c4, af_);
      }
      t_.color[base + t_.offset[bit]] = px;
    }
    const int n = bits(live);
    written += unsigned(n);
    return n;
  }
};

// The programs of the deferred quads d.q[0, d.n), in order, each one's live colours written as
// ProgramColourStage::shade writes them; leaves d empty. (No stage reads the colour buffer, so
// writing a quad's colours after later quads' depth tests changes nothing: the writes keep
// their order.)
inline constexpr std::size_t kMaxDeferred = 256;
inline void shade_deferred(DeferredQuads& d, const Targets& t, QuadColors& out) {
  for (std::size_t i = 0; i < d.n; ++i) {
    const DeferredQuad& dq = d.q[i];
    dq.shader->shade_quad(dq.attr, dq.live, out);
    for (int bit = 0; bit < 4; ++bit)
      if (dq.live & (1u << bit)) t.color[dq.base + t.offset[bit]] = out[std::size_t(bit)];
  }
  d.n = 0;
}

// A fragment program (early z: a program never changes depth, so the depth stage ran first).
// Returns the pixels whose attributes were interpolated. `attr` and `out`, what the program
// reads and writes of a quad, are the raster core's, one pair for all its triangles (not zeroed
// per triangle nor copied per batch): the stage assigns every channel of the pixels the program
// reads (the live ones, or all four where it needs the quad: FragmentShader::needs_quad) and
// the program writes the live ones' colours, so the other slots' stale values are never read.
class ProgramColourStage {
 public:
  // `defer` (optional): each quad's attributes go there and its program runs later
  // (shade_deferred(), in draw order; the buffer is shaded here whenever it is full).
  ProgramColourStage(const SetupTriangle& tri, const Interpolator& interp, const InterpSetup& setup,
                     InterpStats& stats, FragmentShader& shader, const Targets& t,
                     QuadAttributes& attr, QuadColors& out, DeferredQuads* defer = nullptr)
      : tri_(&tri),
        interp_(&interp),
        setup_(&setup),
        stats_(&stats),
        shader_(&shader),
        all4_(shader.needs_quad()),
        t_(t),
        attr_(&attr),
        out_(&out),
        defer_(defer) {}

  bool chunked() const { return interp_->vector_barycentrics(); }  // as FixedColourStage's

  // As FixedColourStage::prepare(): the barycentrics of a program's quads with a live pixel, of
  // all four pixels where the program needs the whole quad.
  void prepare(const Quad* qs, const std::uint8_t* live, int n, QuadChunk& chunk) {
    chunk_ = &chunk;
    std::uint8_t masks[Interpolator::kBatchQuads];
    for (int k = 0; k < n; ++k)
      masks[k] = live[k] ? (all4_ ? std::uint8_t(0xF) : live[k]) : std::uint8_t(0);
    interp_->quads_barycentrics(*tri_, setup_->planes, qs, masks, n, chunk.bary, *stats_);
  }

  int run(const Quad& q, std::size_t base, std::uint8_t live) {
    if (!live) return 0;
    Interpolator::QuadBary bary;
    interp_->quad_barycentrics(*tri_, setup_->planes, q.x, q.y, all4_ ? 0xFu : live, bary, *stats_);
    return shade(base, live, bary);
  }
  int run(const Quad&, std::size_t base, std::uint8_t live, int k) {
    return live ? shade(base, live, chunk_->bary[k]) : 0;
  }

  std::uint64_t written = 0;  // colour writes

 private:
  const SetupTriangle* tri_;
  const Interpolator* interp_;
  const InterpSetup* setup_;
  InterpStats* stats_;
  FragmentShader* shader_;
  bool all4_;
  Targets t_;
  QuadAttributes* attr_;
  QuadColors* out_;
  DeferredQuads* defer_;
  const QuadChunk* chunk_ = nullptr;  // prepare()'s

  int shade(std::size_t base, std::uint8_t live, const Interpolator::QuadBary& bary) {
    const unsigned mask = all4_ ? 0xFu : live;
    if (defer_) {
      DeferredQuads& d = *defer_;
      if (d.n == d.q.size()) shade_deferred(d, t_, *out_);
      DeferredQuad& dq = d.q[d.n++];
      for (int bit = 0; bit < 4; ++bit)
        if (mask & (1u << bit))
          interp_->blend(setup_->blend, bary[std::size_t(bit)], dq.attr[std::size_t(bit)]);
      dq.shader = shader_;
      dq.base = base;
      dq.live = live;
      written += unsigned(bits(live));
      return all4_ ? 4 : bits(live);
    }
    QuadAttributes& attr = *attr_;
    QuadColors& out = *out_;
    for (int bit = 0; bit < 4; ++bit)
      if (mask & (1u << bit))
        interp_->blend(setup_->blend, bary[std::size_t(bit)], attr[std::size_t(bit)]);
    shader_->shade_quad(attr, live, out);  // records its FragmentWork when recording
    for (int bit = 0; bit < 4; ++bit)
      if (live & (1u << bit)) t_.color[base + t_.offset[bit]] = out[std::size_t(bit)];
    written += unsigned(bits(live));
    return all4_ ? 4 : bits(live);
  }
};

// One chunk of n <= kBatchQuads quads of a chunked() colour stage: the depth stage over the
// chunk's quads (in vector lanes where `lanes`: DepthStage::run_lanes), their barycentrics
// (and fixed colours) together, then the colour stage quad by quad. The quads of a batch (one
// triangle's) are distinct pixels, so the depth stage running ahead changes nothing the colour
// stage reads.
template <class ColourStage>
[[gnu::always_inline]] inline void run_chunk(const Quad* qs, int n, const Targets& t,
                                             DepthStage& depth, bool lanes, ColourStage& colour,
                                             QuadChunk& chunk, timing::WorkRecorder* rec,
                                             int channels) {
  std::size_t base[Interpolator::kBatchQuads];
  std::uint8_t live[Interpolator::kBatchQuads];
  for (int k = 0; k < n; ++k)
    base[k] = t.base(qs[k]);
  if (lanes && n > 2) {  // (one or two quads: the scalar loop costs less than the lanes' set-up)
    depth.run_lanes(qs, n, live);
  } else {
    for (int k = 0; k < n; ++k)
      live[k] = depth.run(qs[k], base[k]);
  }
  colour.prepare(qs, live, n, chunk);
  for (int k = 0; k < n; ++k) {
    const int interpolated = colour.run(qs[k], base[k], live[k], k);
    if (rec) rec->quad(qs[k].x, qs[k].y, qs[k].mask, live[k], interpolated, channels);
  }
}

// run_quads() for a colour stage that is chunked(), chunk by chunk: the depth stage in vector
// lanes where its 64-bit form applies and the CPU has AVX-512 VL (chunked() means the
// interpolators' lanes), and the fixed colour path's chunks with colour attributes through the
// fused kernel where it applies.
template <class ColourStage>
[[gnu::always_inline]] inline void run_chunks(const std::vector<Quad>& quads, const Targets& t,
                                              DepthStage& depth, ColourStage& colour,
                                              timing::WorkRecorder* rec, int channels) {
  constexpr int kChunk = Interpolator::kBatchQuads;
  QuadChunk chunk;
  const bool lanes = depth.lanes();
  if constexpr (std::is_same_v<ColourStage, FixedColourStage>) {
    if (lanes && colour.fused()) {
      for (std::size_t i = 0; i < quads.size(); i += kChunk) {
        const int n = int(std::min<std::size_t>(kChunk, quads.size() - i));
        if (!colour.run_fused(quads.data() + i, n, depth, rec, channels))
          run_chunk(quads.data() + i, n, t, depth, lanes, colour, chunk, rec, channels);
      }
      return;
    }
  }
  for (std::size_t i = 0; i < quads.size(); i += kChunk) {
    const int n = int(std::min<std::size_t>(kChunk, quads.size() - i));
    run_chunk(quads.data() + i, n, t, depth, lanes, colour, chunk, rec, channels);
  }
}

// A batch of quads through the depth stage and then the colour stage, each quad's work recorded
// for the timing model when `rec` is set (after the colour stage, whose fragment program has
// recorded its FragmentWork for the quad). The stages are run as local copies and their counts
// handed back at the end; except a fragment program's chunks: its call per quad (virtual, out
// of line) lets the compiler keep no field of either stage in a register across it, so copies
// would only cost their two block copies per batch (a batch is one triangle's, of one or two
// quads on the small triangles of a displaced mesh).
template <class ColourStage>
void run_quads(const std::vector<Quad>& quads, const Targets& targets, DepthStage& depth_io,
               ColourStage& colour_io, timing::WorkRecorder* rec, int channels) {
  const Targets t = targets;
  if constexpr (std::is_same_v<ColourStage, ProgramColourStage>) {
    if (colour_io.chunked()) {
      run_chunks(quads, t, depth_io, colour_io, rec, channels);
      return;
    }
  }
  DepthStage depth = depth_io;
  ColourStage colour = colour_io;
  if (colour.chunked()) {
    run_chunks(quads, t, depth, colour, rec, channels);
  } else if (depth.lanes()) {
    // The depth stage of a chunk in vector lanes, then the colour stage quad by quad (the
    // pixels are distinct, as in run_chunk): the fixed colour path without attributes (the
    // flat colour, the depth-only passes), and any stage whose interpolator widths keep it out
    // of the interpolators' lanes.
    constexpr int kChunk = Interpolator::kBatchQuads;
    std::uint8_t live[kChunk];
    for (std::size_t i = 0; i < quads.size(); i += kChunk) {
      const int n = int(std::min<std::size_t>(kChunk, quads.size() - i));
      const Quad* qs = quads.data() + i;
      depth.run_lanes(qs, n, live);
      for (int k = 0; k < n; ++k) {
        const int interpolated = colour.run(qs[k], t.base(qs[k]), live[k]);
        if (rec) rec->quad(qs[k].x, qs[k].y, qs[k].mask, live[k], interpolated, channels);
      }
    }
  } else {
    for (const Quad& q : quads) {
      const std::size_t base = t.base(q);
      const std::uint8_t live = depth.run(q, base);
      const int interpolated = colour.run(q, base, live);
      if (rec) rec->quad(q.x, q.y, q.mask, live, interpolated, channels);
    }
  }
  depth_io.tested = depth.tested;
  depth_io.passed = depth.passed;
  colour_io.written = colour.written;
}

}  // namespace fxr::back_end
