// Where the walk finds the tiles it hands to quad coverage (rasterize_streamed's `emits`, the
// timing trace's TileGroupWork::first_emit): against an independent walk written here from the
// walk's documented order (raster.hpp: top-level tiles in row-major order from the bounding box's
// aligned corner, a partial tile's children recursively in the same order, clipped to the box)
// and the tile test's definition (a tile is rejected when some edge is outside at all four corner
// samples, accepted when every edge is inside at all four and the tile lies inside the box),
// evaluated in 128 bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "fixedpoint/core.hpp"
#include "setup/setup_test_util.hpp"

namespace fxr::test {
namespace {

using fxp::i128;

struct Oracle {
  const SetupTriangle& tri;
  const std::vector<int>& levels;
  int S;
  std::uint32_t tests = 0;
  std::vector<std::uint32_t> emits;  // global test numbers of the tiles for coverage

  i128 edge(int i, int px, int py) const {
    const i128 unit = i128(1) << (S + 1), half = i128(1) << S;
    const EdgeEq& e = tri.edge[i];
    return i128(e.a) * (i128(px) * unit + half) + i128(e.b) * (i128(py) * unit + half) + e.c -
           e.bias;
  }
  void tile(std::size_t l, int tx, int ty) {
    ++tests;
    const int T = levels[l];
    const Rect& bb = tri.bbox;
    bool all_in = true;
    for (int i = 0; i < 3; ++i) {
      int out = 0;
      for (int c = 0; c < 4; ++c) {
        const i128 v = edge(i, tx + (c & 1) * (T - 1), ty + (c >> 1) * (T - 1));
        out += v < 0;
      }
      if (out == 4) return;  // rejected
      all_in = all_in && out == 0;
    }
    const bool inside = tx >= bb.x0 && ty >= bb.y0 && tx + T <= bb.x1 && ty + T <= bb.y1;
    if ((all_in && inside) || l + 1 == levels.size()) {
      emits.push_back(tests);
      return;
    }
    const int C = levels[l + 1];
    for (int cy = std::max(ty, bb.y0 & ~(C - 1)); cy < std::min(ty + T, bb.y1); cy += C)
      for (int cx = std::max(tx, bb.x0 & ~(C - 1)); cx < std::min(tx + T, bb.x1); cx += C)
        tile(l + 1, cx, cy);
  }
  void run() {
    const int T = levels[0];
    const Rect& bb = tri.bbox;
    if (bb.empty()) return;
    for (int ty = bb.y0 & ~(T - 1); ty < bb.y1; ty += T)
      for (int tx = bb.x0 & ~(T - 1); tx < bb.x1; tx += T)
        tile(0, tx, ty);
  }
};

TEST(Walk, EmitPositionsEqualAnIndependentWalk) {
  std::mt19937_64 rng(test_seed(20261223));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<std::vector<int>> level_sets = {{4}, {8}, {16, 4}, {64, 16, 4}, {32, 8, 2}};
  const double scales[] = {0.5, 4.0, 20.0, 90.0, 300.0};
  long triangles = 0, emitted = 0, groups = 0;
  for (int n = 0; n < 1500; ++n) {
    const std::vector<int>& levels = level_sets[rng() % level_sets.size()];
    const int S = std::array<int, 3>{2, 4, 8}[rng() % 3];
    const Ctx ctx = make_ctx(ctx_precision(S, TieRule::TopLeft, levels), Rect{0, 0, 512, 512});
    const double scale = scales[rng() % std::size(scales)];
    const double cx = u(rng) * 512, cy = u(rng) * 512;
    WindowTriangle w;
    for (int i = 0; i < 3; ++i) {
      w.v[i].x = float(cx + scale * (u(rng) - 0.5));
      w.v[i].y = float(cy + scale * (u(rng) - 0.5));
    }
    if (rng() % 3 == 0) {  // a sliver along the first edge
      w.v[2].x = float(0.5 * (w.v[0].x + w.v[1].x) + (u(rng) - 0.5));
      w.v[2].y = float(0.5 * (w.v[0].y + w.v[1].y) + (u(rng) - 0.5));
    }
    SetupStats ss;
    const auto st = setup_triangle(ctx.setup, w, ss);
    if (!st) continue;
    ++triangles;
    Oracle o{*st, levels, S, 0, {}};
    o.run();

    std::vector<std::uint32_t> got, emits;
    std::vector<Quad> scratch;
    RasterStats rs;
    std::uint32_t before = 0;  // tile tests of the earlier groups
    const auto add = [&](const TileCounts& t) {
      std::uint32_t tests = 0, tiles = t.partial[levels.size() - 1];
      for (std::size_t l = 0; l < levels.size(); ++l) {
        tests += t.tested[l];
        tiles += t.accepted[l];
      }
      ASSERT_EQ(emits.size(), tiles) << "triangle " << n;  // one position per tile for coverage
      for (const std::uint32_t e : emits) {
        ASSERT_TRUE(e >= 1 && e <= tests) << "triangle " << n;
        got.push_back(before + e);
      }
      before += tests;
      ++groups;
    };
    const TileCounts tail = rasterize_streamed(
        ctx.raster, *st, scratch, rs,
        [&](const std::vector<Quad>&, const TileCounts& t) { add(t); }, &emits);
    add(tail);
    ASSERT_EQ(before, o.tests) << "triangle " << n;
    ASSERT_EQ(got, o.emits) << "triangle " << n;
    emitted += long(got.size());
  }
  std::printf("%ld triangles, %ld tile groups, %ld tiles for coverage\n", triangles, groups,
              emitted);
  EXPECT_GT(triangles, 1000);
  EXPECT_GT(emitted, 10000);
}

// Without `emits` the walk is the same walk (the quads and counts do not depend on it).
TEST(Walk, EmitRecordingChangesNothing) {
  const Ctx ctx = make_ctx(ctx_precision(4, TieRule::TopLeft), Rect{0, 0, 256, 256});
  WindowTriangle w;
  w.v[0].x = 3.3f, w.v[0].y = 7.1f;
  w.v[1].x = 250.2f, w.v[1].y = 40.6f;
  w.v[2].x = 90.7f, w.v[2].y = 230.9f;
  SetupStats ss;
  const auto st = setup_triangle(ctx.setup, w, ss);
  ASSERT_TRUE(st);
  std::vector<Quad> a, b, scratch;
  std::vector<std::uint32_t> emits;
  RasterStats ra, rb;
  const TileCounts ta = rasterize_streamed(ctx.raster, *st, scratch, ra,
                                           [&](const std::vector<Quad>& q, const TileCounts&) {
                                             a.insert(a.end(), q.begin(), q.end());
                                           });
  const TileCounts tb = rasterize_streamed(
      ctx.raster, *st, scratch, rb,
      [&](const std::vector<Quad>& q, const TileCounts&) { b.insert(b.end(), q.begin(), q.end()); },
      &emits);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_TRUE(a[i].x == b[i].x && a[i].y == b[i].y && a[i].mask == b[i].mask);
  EXPECT_EQ(ra.quads, rb.quads);
  EXPECT_EQ(ta.tested, tb.tested);
}

}  // namespace
}  // namespace fxr::test
