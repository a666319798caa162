// fxr/raster/raster.hpp — hierarchical tile walk with trivial reject / trivial accept, emitting
// 2x2 quads with coverage masks. Integer only.
//
// Each level's tiles are tested against the three edges at their extreme sample positions
// (the edge functions are linear, so the extremes over a tile's pixel centres are at its corner
// samples): all-outside for some edge -> rejected; all-inside for every edge and inside the
// bounding box -> accepted whole (its quads need no per-pixel test); else partial -> descend.
// Below the last level, 2x2 quads are evaluated per pixel. Pixels outside the bounding box
// (viewport ∩ scissor ∩ triangle bounds) are never covered.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "fxr/common/fields.hpp"
#include "fxr/setup/setup.hpp"

namespace fxr {

// The rasterizer's configuration: built once by make_raster_config() from a precision block and
// its budgets (derive_budgets() has checked the tile-level rule), immutable afterwards; the walk
// trusts it.
class RasterConfig {
 public:
  const int subpixel_bits;
  const std::vector<int> tile_levels;  // at most kMaxTileLevels

 private:
  RasterConfig(int s, std::vector<int> levels) : subpixel_bits(s), tile_levels(std::move(levels)) {}
  friend RasterConfig make_raster_config(const PrecisionConfig&, const Budgets&);
};

// `budgets` must be derive_budgets(precision) (InternalError otherwise).
RasterConfig make_raster_config(const PrecisionConfig& precision, const Budgets& budgets);

struct RasterLevelStats {
  int tile_size = 0;
  std::uint64_t tested = 0, rejected = 0, accepted = 0, partial = 0;
  RasterLevelStats& operator+=(const RasterLevelStats& o) {
    if (tile_size == 0) tile_size = o.tile_size;
    return add_counters(*this, o);
  }
};
inline constexpr CounterField<RasterLevelStats> kRasterLevelStatsFields[] = {
    {"tested", &RasterLevelStats::tested, "tiles", "tiles of this level tested against the edges"},
    {"rejected", &RasterLevelStats::rejected, "tiles", "trivially rejected: outside an edge"},
    {"accepted", &RasterLevelStats::accepted, "tiles",
     "trivially accepted: inside every edge and the bounding box (quads emitted whole)"},
    {"partial", &RasterLevelStats::partial, "tiles",
     "partial: descended to the next level, or walked per quad at the last"},
};
constexpr std::span<const CounterField<RasterLevelStats>> stat_fields(const RasterLevelStats*) {
  return kRasterLevelStatsFields;
}
// Besides the counters: tile_size (an int, padded to 8 bytes).
static_assert(table_complete(kRasterLevelStatsFields, sizeof(std::uint64_t)),
              "RasterLevelStats: a member is missing from its field table");

// The tile tests of one stretch of a walk, per level (index = level): what the walker hands to
// the back end with each top-level tile's quads, and what RasterStats::levels sums. 32 bits
// suffice: a level has at most (2^16 / 2)^2 = 2^30 tiles in a viewport of at most 2^16 pixels.
struct TileCounts {
  std::array<std::uint32_t, kMaxTileLevels> tested{}, rejected{}, accepted{}, partial{};
  bool any() const {
    for (std::uint32_t t : tested)
      if (t) return true;
    return false;
  }
};

struct RasterStats {
  std::vector<RasterLevelStats> levels;  // one per tile level, in order
  std::uint64_t triangles = 0, quads = 0, fragments = 0;
  RasterStats& operator+=(const RasterStats& o);
  RasterStats& operator+=(const TileCounts& t);  // into levels (which must have their sizes)
};
inline constexpr CounterField<RasterStats> kRasterStatsFields[] = {
    {"triangles", &RasterStats::triangles, "triangles", "triangles walked"},
    {"quads", &RasterStats::quads, "quads", "2x2 quads emitted with a non-empty coverage mask"},
    {"fragments", &RasterStats::fragments, "samples", "covered samples (pixel centres)"},
};
constexpr std::span<const CounterField<RasterStats>> stat_fields(const RasterStats*) {
  return kRasterStatsFields;
}
// Besides the counters: `levels`, whose elements have their own table.
static_assert(table_complete(kRasterStatsFields, sizeof(std::vector<RasterLevelStats>)),
              "RasterStats: a member is missing from its field table");

// A 2x2 quad: pixels (x, y), (x+1, y), (x, y+1), (x+1, y+1) are mask bits 0, 1, 2, 3.
// x and y are even. A set bit means the pixel centre is covered.
struct Quad {
  std::int32_t x = 0, y = 0;
  std::uint8_t mask = 0;
};

// Rasterize one triangle; appends its quads to `out` in walk order (tiles in row-major order
// from the bottom-left, recursively). Deterministic.
void rasterize(const RasterConfig& cfg, const SetupTriangle& tri, std::vector<Quad>& out,
               RasterStats& stats);

// rasterize() handing the quads of each top-level tile to `sink` as soon as that tile has been
// walked (the same walk and order; `scratch` holds one tile's quads at a time and is left
// empty), so that the back end consumes quads while they and their pixels are in cache. With
// the quads comes the tile group: the tile tests since the previous call (those of this
// top-level tile, and of the tiles before it that produced no quads). Returns the tail: the
// tests after the last tile that produced quads. The counts are also added to stats.
// `emits` (optional, for the timing trace): where in the group the walk found the tiles it hands
// to quad coverage (each trivially accepted tile and each partial tile of the last level), in walk
// order, as the number of the group's tile tests up to and including that tile's test; it holds
// the current group's during the sink's call and is cleared after it (what is left on return
// belongs to the tail).
// `tests` (optional, for the timing trace): every tile test of the triangle in walk (depth-first)
// order, with its level, its outcome and, for a tile handed to quad coverage, the quads it gave
// (WalkTest, fxr/common/records.hpp).
using QuadSink = std::function<void(const std::vector<Quad>&, const TileCounts&)>;
TileCounts rasterize_streamed(const RasterConfig& cfg, const SetupTriangle& tri,
                              std::vector<Quad>& scratch, RasterStats& stats, const QuadSink& sink,
                              std::vector<std::uint32_t>* emits = nullptr,
                              std::vector<WalkTest>* tests = nullptr);

// One edge value the walk computed, for budget tests: edge index, the sample position in
// internal units, and the value E(x, y) - bias as the int64 datapath produced it.
struct EdgeSample {
  int edge = 0;
  std::int64_t x = 0, y = 0;
  std::int64_t value = 0;
};
using EdgeProbe = std::function<void(const EdgeSample&)>;

// rasterize() with every edge value it computes reported to `probe` (the same walk: one
// template instantiated with and without the probe). Slow; for tests and studies.
void rasterize_probed(const RasterConfig& cfg, const SetupTriangle& tri, std::vector<Quad>& out,
                      RasterStats& stats, const EdgeProbe& probe);

// The oracle: per-pixel evaluation of every pixel centre in the bounding box, no tiles.
// Returns coverage as quads in the same layout (for tests and vector generation).
void rasterize_brute_force(const RasterConfig& cfg, const SetupTriangle& tri,
                           std::vector<Quad>& out);

// Is the centre of pixel (px, py) covered by the triangle? (The per-sample test used by both.)
bool covers(const SetupTriangle& tri, int px, int py, int subpixel_bits);

// The walk's quad datapath (its last stage, the one rtl_ref/'s coverage unit implements): from
// e[i] = E_i - bias_i at the quad's first pixel centre and the one-pixel steps dx[i] = a_i *
// 2^(S+1), dy[i] = b_i * 2^(S+1), the values at the four pixel centres, and a pixel covered iff
// no edge's value is negative (one sign test of the OR over the edges). Mask bits as in Quad.
inline unsigned quad_mask(const std::array<std::int64_t, 3>& e,
                          const std::array<std::int64_t, 3>& dx,
                          const std::array<std::int64_t, 3>& dy) {
  std::int64_t m0 = 0, m1 = 0, m2 = 0, m3 = 0;  // per pixel: OR over the three edges
  for (int i = 0; i < 3; ++i) {
    const std::int64_t p0 = e[i], p1 = p0 + dx[i], p2 = p0 + dy[i], p3 = p1 + dy[i];
    m0 |= p0;
    m1 |= p1;
    m2 |= p2;
    m3 |= p3;
  }
  return unsigned(m0 >= 0) | unsigned(m1 >= 0) << 1 | unsigned(m2 >= 0) << 2 |
         unsigned(m3 >= 0) << 3;
}

// One 2x2 quad with first pixel (qx, qy) on its own, through the walk's int64 datapath: the edge
// values at the first pixel centre from the coefficients (two products per edge), then
// quad_mask(). No bounding box. Exact wherever the walk's datapath is: every pixel of the
// precision's max viewport is inside the edge budget (docs/raster.md); the coverage unit's
// vectors and the RTL use it per transaction.
inline unsigned quad_coverage(const std::array<EdgeEq, 3>& edge, int qx, int qy,
                              int subpixel_bits) {
  const std::int64_t unit = std::int64_t(1) << (subpixel_bits + 1);
  const std::int64_t half = std::int64_t(1) << subpixel_bits;
  const std::int64_t sx = std::int64_t(qx) * unit + half, sy = std::int64_t(qy) * unit + half;
  std::array<std::int64_t, 3> e{}, dx{}, dy{};
  for (int i = 0; i < 3; ++i) {
    e[i] = edge[i].a * sx + edge[i].b * sy + (edge[i].c - edge[i].bias);
    dx[i] = edge[i].a * unit;
    dy[i] = edge[i].b * unit;
  }
  return quad_mask(e, dx, dy);
}

// The walk's tile test (Walker::tile() in model/src/raster/raster.cpp, the stage rtl_ref/'s tile
// unit implements), without the bounding box. Edge values are E' = E - bias.
enum class TileTest : std::uint8_t { Reject = 0, Partial = 1, Accept = 2 };  // the vectors' codes

// The corner offsets of a tile for an edge with coefficients (a, b): the tile's corner samples are
// its origin sample plus 0 or ext = (T - 1) * 2^(S+1) in x and y, so over them E' is largest at
// origin + hi and smallest at origin + lo (E' is linear; the corners picked by the signs of a, b).
struct TileOffsets {
  std::int64_t hi = 0, lo = 0;
};
inline TileOffsets tile_offsets(std::int64_t a, std::int64_t b, std::int64_t ext) {
  return {std::max<std::int64_t>(a, 0) * ext + std::max<std::int64_t>(b, 0) * ext,
          std::min<std::int64_t>(a, 0) * ext + std::min<std::int64_t>(b, 0) * ext};
}

// From e[i] = E'_i at the tile's origin sample and the offsets: Reject when some edge's largest
// corner value is negative (the OR of the maxima has its sign bit set), Accept when no edge's
// smallest corner value is (the OR of the minima is >= 0), else Partial.
inline TileTest tile_test(const std::array<std::int64_t, 3>& e,
                          const std::array<std::int64_t, 3>& hi,
                          const std::array<std::int64_t, 3>& lo) {
  std::int64_t some_out = 0, all_in = 0;  // OR of the maxima, OR of the minima
  for (int i = 0; i < 3; ++i) {
    some_out |= e[i] + hi[i];
    all_in |= e[i] + lo[i];
  }
  if (some_out < 0) return TileTest::Reject;
  return all_in >= 0 ? TileTest::Accept : TileTest::Partial;
}

// One tile of `size` pixels with first pixel (tx, ty) on its own, through the walk's int64
// datapath: E' at the origin sample (two products per edge), the corner offsets, tile_test().
// No bounding box, so Accept is the walk's trivial accept before its bounding-box condition. Exact
// wherever the walk's datapath is (every corner inside the edge budget). The RTL tile unit is
// checked against it per transaction; the `tile` vector unit classifies with covers() at the four
// corners instead, so the golden files check it independently.
inline TileTest tile_class(const std::array<EdgeEq, 3>& edge, int tx, int ty, int size,
                           int subpixel_bits) {
  const std::int64_t unit = std::int64_t(1) << (subpixel_bits + 1);
  const std::int64_t half = std::int64_t(1) << subpixel_bits;
  const std::int64_t sx = std::int64_t(tx) * unit + half, sy = std::int64_t(ty) * unit + half;
  const std::int64_t ext = std::int64_t(size - 1) * unit;
  std::array<std::int64_t, 3> e{}, hi{}, lo{};
  for (int i = 0; i < 3; ++i) {
    e[i] = edge[i].a * sx + edge[i].b * sy + (edge[i].c - edge[i].bias);
    const TileOffsets o = tile_offsets(edge[i].a, edge[i].b, ext);
    hi[i] = o.hi;
    lo[i] = o.lo;
  }
  return tile_test(e, hi, lo);
}

}  // namespace fxr
