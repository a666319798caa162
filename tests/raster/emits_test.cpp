// Where the walk finds the tiles it hands to quad coverage (rasterize_streamed's `emits`, the
// timing trace's TileGroupWork::first_emit): against the independent walk of
// tests/common/walk_oracle.hpp (the walk's documented order and the tile test's definition,
// evaluated in 128 bits).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "common/walk_oracle.hpp"
#include "setup/setup_test_util.hpp"

namespace fxr::test {
namespace {

TEST(Walk, EmitPositionsEqualAnIndependentWalk) {
  std::mt19937_64 rng(test_seed(20261223));
  const std::vector<std::vector<int>> level_sets = {{4}, {8}, {16, 4}, {64, 16, 4}, {32, 8, 2}};
  long emitted = 0, groups = 0;
  const auto walk = [&](int n, const Ctx& ctx, const SetupTriangle& st, const WalkOracle& o) {
    const std::vector<int>& levels = o.levels;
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
        ctx.raster, st, scratch, rs, [&](const std::vector<Quad>&, const TileCounts& t) { add(t); },
        &emits);
    add(tail);
    ASSERT_EQ(before, o.tests.size()) << "triangle " << n;
    ASSERT_EQ(got, o.emits()) << "triangle " << n;
    emitted += long(got.size());
  };
  const long triangles = for_each_walked_triangle(rng, level_sets, 1500, walk);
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
