// Hierarchical rasterizer (fxr/raster/raster.hpp): walks the tile levels of
// precision.tile_levels over the triangle's bounding box with trivial reject / trivial accept at
// each tile, and evaluates 2x2 quads per pixel inside the partial tiles of the last level.
// Integer only: every edge value is an int64 whose range derive_budgets() proves (docs/raster.md).
// Coverage is the Vulkan `primsrast` sample test at pixel centres with the tie rule of setup
// (D3D11 functional spec 3.4.2.1 for the default top-left rule).
#include "fxr/raster/raster.hpp"

#include <algorithm>
#include <array>
#include <string>

namespace fxr {

RasterConfig make_raster_config(const PrecisionConfig& p, const Budgets& b) {
  if (!(b == derive_budgets(p)))
    throw InternalError("make_raster_config: the budgets were not derived from this precision");
  return RasterConfig(p.subpixel_bits, p.tile_levels);
}

RasterStats& RasterStats::operator+=(const TileCounts& t) {
  for (std::size_t l = 0; l < levels.size() && l < std::size_t(kMaxTileLevels); ++l) {
    levels[l].tested += t.tested[l];
    levels[l].rejected += t.rejected[l];
    levels[l].accepted += t.accepted[l];
    levels[l].partial += t.partial[l];
  }
  return *this;
}

RasterStats& RasterStats::operator+=(const RasterStats& o) {
  if (levels.size() < o.levels.size()) levels.resize(o.levels.size());
  for (std::size_t i = 0; i < o.levels.size(); ++i)
    levels[i] += o.levels[i];
  return add_counters(*this, o);
}

namespace {

// Set bits of a 4-bit quad mask.
constexpr std::array<std::uint8_t, 16> kBits{0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};

struct NoProbe {
  static constexpr bool enabled = false;
  void operator()(int, std::int64_t, std::int64_t, std::int64_t) const {}
};

struct FunctionProbe {
  static constexpr bool enabled = true;
  const EdgeProbe* fn;
  void operator()(int edge, std::int64_t x, std::int64_t y, std::int64_t v) const {
    (*fn)(EdgeSample{edge, x, y, v});
  }
};

// The walk of one triangle. Edge values are kept as E' = E - bias, so that a sample is inside
// all three edges iff (E'_0 | E'_1 | E'_2) >= 0 (no sign bit set).
template <class Probe>
class Walker {
 public:
  Walker(const RasterConfig& cfg, const SetupTriangle& tri, std::vector<Quad>& out,
         RasterStats& stats, Probe probe, const QuadSink* sink = nullptr,
         std::vector<std::uint32_t>* emits = nullptr, std::vector<WalkTest>* tests = nullptr)
      : S_(cfg.subpixel_bits),
        unit_(std::int64_t(1) << (S_ + 1)),
        half_(std::int64_t(1) << S_),
        levels_(int(cfg.tile_levels.size())),
        bb_(tri.bbox),
        out_(out),
        stats_(stats),
        probe_(probe),
        sink_(sink),
        emits_(emits),
        tests_(tests) {
    for (int i = 0; i < 3; ++i) {
      a_[i] = tri.edge[i].a;
      b_[i] = tri.edge[i].b;
      c_[i] = tri.edge[i].c - tri.edge[i].bias;
      dx_[i] = a_[i] * unit_;
      dy_[i] = b_[i] * unit_;
    }
    for (int l = 0; l < levels_; ++l) {
      size_[l] = cfg.tile_levels[l];
      // A tile's corner samples are its origin sample plus 0 or ext in x and y; the largest and
      // smallest E' over them are at the corners picked by the signs of a and b.
      const std::int64_t ext = std::int64_t(size_[l] - 1) * unit_;
      for (int i = 0; i < 3; ++i) {
        const TileOffsets o = tile_offsets(a_[i], b_[i], ext);
        hi_[l][i] = o.hi;
        lo_[l][i] = o.lo;
      }
    }
    if (stats_.levels.size() != std::size_t(levels_)) stats_.levels.resize(levels_);
    for (int l = 0; l < levels_; ++l)
      stats_.levels[l].tile_size = size_[l];
  }

  // The walk; returns the tile tests not yet handed to the sink (without one: all of them).
  TileCounts run() {
    ++stats_.triangles;
    if (bb_.empty()) return {};
    const int T = size_[0];
    for (int ty = bb_.y0 & ~(T - 1); ty < bb_.y1; ty += T) {
      for (int tx = bb_.x0 & ~(T - 1); tx < bb_.x1; tx += T) {
        tile(0, tx, ty);
        if (sink_ && !out_.empty()) {  // hand over each top-level tile's quads while in cache
          stats_ += group_;
          (*sink_)(out_, group_);
          out_.clear();
          clear_group();
          if (emits_) emits_->clear();
        }
      }
    }
    stats_ += group_;
    return group_;
  }

 private:
  std::int64_t sample(int p) const { return std::int64_t(p) * unit_ + half_; }

  void clear_group() {  // only the levels in use are ever counted
    for (int l = 0; l < levels_; ++l)
      group_.tested[l] = group_.rejected[l] = group_.accepted[l] = group_.partial[l] = 0;
    group_tests_ = 0;
  }

  // A tile handed to quad coverage: where in the group the walk found it (rasterize_streamed).
  void note_emit() {
    if (emits_) emits_->push_back(group_tests_);
  }
  // A tile test and its outcome, in walk order (rasterize_streamed's `tests`).
  void note_test(int level, WalkOutcome o, std::uint32_t quads = 0) {
    if (tests_) tests_->push_back(WalkTest{quads, std::uint8_t(level), o});
  }

  void tile(int level, int tx, int ty) {
    ++group_.tested[level];
    ++group_tests_;
    const int T = size_[level];
    const std::int64_t sx = sample(tx), sy = sample(ty);
    std::array<std::int64_t, 3> e{};
    for (int i = 0; i < 3; ++i) {
      e[i] = a_[i] * sx + b_[i] * sy + c_[i];
      if constexpr (Probe::enabled) {
        const std::int64_t ext = std::int64_t(T - 1) * unit_;
        probe_(i, sx, sy, e[i]);
        probe_(i, sx + (a_[i] > 0 ? ext : 0), sy + (b_[i] > 0 ? ext : 0), e[i] + hi_[level][i]);
        probe_(i, sx + (a_[i] < 0 ? ext : 0), sy + (b_[i] < 0 ? ext : 0), e[i] + lo_[level][i]);
      }
    }
    const TileTest test = tile_test(e, hi_[level], lo_[level]);  // fxr/raster/raster.hpp
    if (test == TileTest::Reject) {  // some edge is outside at all four corners
      ++group_.rejected[level];
      note_test(level, WalkOutcome::Reject);
      return;
    }
    const bool inside = tx >= bb_.x0 && ty >= bb_.y0 && tx + T <= bb_.x1 && ty + T <= bb_.y1;
    if (test == TileTest::Accept && inside) {
      ++group_.accepted[level];
      note_emit();
      note_test(level, WalkOutcome::Accept, std::uint32_t(T / 2) * std::uint32_t(T / 2));
      emit_full(tx, ty, T);
      return;
    }
    ++group_.partial[level];
    if (level + 1 < levels_) {
      note_test(level, WalkOutcome::Descend);
      const int C = size_[level + 1];
      const int x0 = std::max(tx, bb_.x0 & ~(C - 1)), x1 = std::min(tx + T, bb_.x1);
      const int y0 = std::max(ty, bb_.y0 & ~(C - 1)), y1 = std::min(ty + T, bb_.y1);
      for (int cy = y0; cy < y1; cy += C) {
        for (int cx = x0; cx < x1; cx += C)
          tile(level + 1, cx, cy);
      }
    } else {
      note_emit();
      note_test(level, WalkOutcome::Partial);
      const std::size_t before = out_.size();
      quads(tx, ty, T, e, inside);
      if (tests_) tests_->back().quads = std::uint32_t(out_.size() - before);
    }
  }

  // An accepted tile: every quad fully covered, no per-pixel test.
  void emit_full(int tx, int ty, int T) {
    for (int qy = ty; qy < ty + T; qy += 2) {
      for (int qx = tx; qx < tx + T; qx += 2)
        out_.push_back(Quad{qx, qy, 0xF});
    }
    stats_.quads += std::uint64_t(T / 2) * (T / 2);
    stats_.fragments += std::uint64_t(T) * T;
  }

  // A partial tile of the last level: its quads that meet the bounding box, per pixel, by
  // incremental stepping from the tile's origin values e (one pixel = dx_, dy_).
  void quads(int tx, int ty, int T, const std::array<std::int64_t, 3>& e, bool inside) {
    const int x0 = std::max(tx, bb_.x0 & ~1), x1 = std::min(tx + T, bb_.x1);
    const int y0 = std::max(ty, bb_.y0 & ~1), y1 = std::min(ty + T, bb_.y1);
    std::array<std::int64_t, 3> row{};
    for (int i = 0; i < 3; ++i) {
      row[i] = e[i] + std::int64_t(x0 - tx) * dx_[i];
      if constexpr (Probe::enabled) probe_(i, sample(x0), sample(ty), row[i]);
      row[i] += std::int64_t(y0 - ty) * dy_[i];
      if constexpr (Probe::enabled) probe_(i, sample(x0), sample(y0), row[i]);
    }
    for (int qy = y0; qy < y1; qy += 2) {
      const unsigned ymask = (qy >= bb_.y0 ? 0x3u : 0u) | (qy + 1 < bb_.y1 ? 0xCu : 0u);
      std::array<std::int64_t, 3> cur = row;
      for (int qx = x0; qx < x1; qx += 2) {
        unsigned mask = quad_mask(cur, dx_, dy_);
        for (int i = 0; i < 3; ++i) {
          if constexpr (Probe::enabled) {
            const std::int64_t sx = sample(qx), sy = sample(qy), p1 = cur[i] + dx_[i];
            probe_(i, sx, sy, cur[i]);
            probe_(i, sx + unit_, sy, p1);
            probe_(i, sx, sy + unit_, cur[i] + dy_[i]);
            probe_(i, sx + unit_, sy + unit_, p1 + dy_[i]);
            probe_(i, sx + 2 * unit_, sy, p1 + dx_[i]);
          }
          cur[i] += 2 * dx_[i];
        }
        if (!inside) {
          const unsigned xmask = (qx >= bb_.x0 ? 0x5u : 0u) | (qx + 1 < bb_.x1 ? 0xAu : 0u);
          mask &= xmask & ymask;
        }
        if (mask) {
          out_.push_back(Quad{qx, qy, static_cast<std::uint8_t>(mask)});
          ++stats_.quads;
          stats_.fragments += kBits[mask];
        }
      }
      for (int i = 0; i < 3; ++i) {
        row[i] += 2 * dy_[i];
        if constexpr (Probe::enabled) probe_(i, sample(x0), sample(qy + 2), row[i]);
      }
    }
  }

  const int S_;
  const std::int64_t unit_, half_;  // 2^(S+1): one pixel; 2^S: the pixel centre offset
  const int levels_;
  const Rect bb_;
  std::vector<Quad>& out_;
  RasterStats& stats_;
  Probe probe_;
  const QuadSink* sink_;
  std::vector<std::uint32_t>* emits_;
  std::vector<WalkTest>* tests_;
  TileCounts group_;               // tile tests since the last hand-over to the sink
  std::uint32_t group_tests_ = 0;  // their number, all levels
  std::array<std::int64_t, 3> a_{}, b_{}, c_{}, dx_{}, dy_{};
  std::array<int, kMaxTileLevels> size_{};
  // The corner offsets of levels [0, levels_), set by the constructor (not zeroed first: the
  // 480 bytes' clearing was a tenth of the walk's set-up for a triangle of one or two quads).
  std::array<std::array<std::int64_t, 3>, kMaxTileLevels> hi_, lo_;
};

}  // namespace

void rasterize(const RasterConfig& cfg, const SetupTriangle& tri, std::vector<Quad>& out,
               RasterStats& stats) {
  Walker<NoProbe>(cfg, tri, out, stats, NoProbe{}).run();
}

TileCounts rasterize_streamed(const RasterConfig& cfg, const SetupTriangle& tri,
                              std::vector<Quad>& scratch, RasterStats& stats, const QuadSink& sink,
                              std::vector<std::uint32_t>* emits, std::vector<WalkTest>* tests) {
  scratch.clear();
  if (emits) emits->clear();
  if (tests) tests->clear();
  return Walker<NoProbe>(cfg, tri, scratch, stats, NoProbe{}, &sink, emits, tests).run();
}

void rasterize_probed(const RasterConfig& cfg, const SetupTriangle& tri, std::vector<Quad>& out,
                      RasterStats& stats, const EdgeProbe& probe) {
  Walker<FunctionProbe>(cfg, tri, out, stats, FunctionProbe{&probe}).run();
}

bool covers(const SetupTriangle& tri, int px, int py, int subpixel_bits) {
  const Rect& bb = tri.bbox;
  if (px < bb.x0 || px >= bb.x1 || py < bb.y0 || py >= bb.y1) return false;
  // Evaluated in 128 bits, independently of the int64 datapath of the walk.
  using fxp::i128;
  const i128 x = i128(px) * (i128(1) << (subpixel_bits + 1)) + (i128(1) << subpixel_bits);
  const i128 y = i128(py) * (i128(1) << (subpixel_bits + 1)) + (i128(1) << subpixel_bits);
  for (const EdgeEq& e : tri.edge) {
    if (i128(e.a) * x + i128(e.b) * y + e.c < e.bias) return false;
  }
  return true;
}

void rasterize_brute_force(const RasterConfig& cfg, const SetupTriangle& tri,
                           std::vector<Quad>& out) {
  const Rect& bb = tri.bbox;
  if (bb.empty()) return;
  for (int qy = bb.y0 & ~1; qy < bb.y1; qy += 2) {
    for (int qx = bb.x0 & ~1; qx < bb.x1; qx += 2) {
      unsigned mask = 0;
      for (unsigned bit = 0; bit < 4; ++bit) {
        if (covers(tri, qx + int(bit & 1), qy + int(bit >> 1), cfg.subpixel_bits))
          mask |= 1u << bit;
      }
      if (mask) out.push_back(Quad{qx, qy, static_cast<std::uint8_t>(mask)});
    }
  }
}

}  // namespace fxr
