// Where the walk finds the tiles it hands to quad coverage (rasterize_streamed's `emits`, the
// timing trace's TileGroupWork::first_emit): against the independent walk of
// tests/common/walk_oracle.hpp (the walk's documented order and the tile test's definition,
// evaluated in 128 bits).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <map>
#include <optional>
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

// Triangles whose bounding box lies inside one tile of the last level (the small triangles most
// of the gallery's are, and large ones a small scissor cuts to one tile: the only way a tile of
// the last level is accepted there, or a tile above it rejected), walked through
// rasterize_streamed against the independent walk and the brute force: the tile tests (level,
// outcome, quads) in order, their counts per level in the groups handed over and in the stats,
// the quads handed to the sink in order; with and without the recording. Each way such a walk
// can end is seen (checked at the end).
TEST(Walk, BoxesInsideOneLastLevelTileEqualAnIndependentWalk) {
  std::mt19937_64 rng(test_seed(20261225));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<std::vector<int>> level_sets = {{4}, {8}, {16, 4}, {64, 16, 4}, {32, 8, 2}};
  long walked = 0;
  std::map<std::pair<int, int>, long> ends;  // (level from the bottom, outcome) -> triangles
  for (int n = 0; n < 16000; ++n) {
    const std::vector<int>& levels = level_sets[rng() % level_sets.size()];
    const int S = std::array<int, 3>{2, 4, 8}[rng() % 3], L = levels.back();
    std::optional<Rect> scissor;
    const double scale = std::array<double, 4>{0.7, 3.0, 6.0, 400.0}[rng() % 4];
    double cx = u(rng) * 512, cy = u(rng) * 512;
    if (scale > 100 || rng() % 4 == 0) {  // a scissor of at most one last-level tile
      const int sx = int(rng() % (512 / L)) * L, sy = int(rng() % (512 / L)) * L;
      const int x0 = sx + int(rng() % 3 == 0 ? 0 : rng() % L);
      const int y0 = sy + int(rng() % 3 == 0 ? 0 : rng() % L);
      const int x1 = rng() % 3 == 0 ? sx + L : x0 + 1 + int(rng() % (sx + L - x0));
      const int y1 = rng() % 3 == 0 ? sy + L : y0 + 1 + int(rng() % (sy + L - y0));
      scissor = Rect{x0, y0, x1, y1};
      if (scale > 100) cx = sx + (u(rng) - 0.5) * 300, cy = sy + (u(rng) - 0.5) * 300;
    }
    const Ctx ctx =
        make_ctx(ctx_precision(S, TieRule::TopLeft, levels), Rect{0, 0, 512, 512}, scissor);
    WindowTriangle w;
    for (int i = 0; i < 3; ++i) {
      w.v[i].x = float(std::clamp(cx + scale * (u(rng) - 0.5), -100.0, 612.0));
      w.v[i].y = float(std::clamp(cy + scale * (u(rng) - 0.5), -100.0, 612.0));
    }
    SetupStats ss;
    const auto st = setup_triangle(ctx.setup, w, ss);
    if (!st) continue;
    const Rect& bb = st->bbox;
    if (bb.x0 / L != (bb.x1 - 1) / L || bb.y0 / L != (bb.y1 - 1) / L) continue;
    WalkOracle o{*st, levels, S, {}, {}, {}};
    o.run();
    std::vector<Quad> brute;
    rasterize_brute_force(ctx.raster, *st, brute);

    for (const bool record : {true, false}) {
      std::vector<WalkTest> tests;
      std::vector<std::uint32_t> emits;
      std::vector<Quad> scratch, got;
      RasterStats rs;
      TileCounts sum;
      const auto add = [&](const TileCounts& t) {
        for (std::size_t l = 0; l < levels.size(); ++l) {
          sum.tested[l] += t.tested[l];
          sum.rejected[l] += t.rejected[l];
          sum.accepted[l] += t.accepted[l];
          sum.partial[l] += t.partial[l];
        }
      };
      add(rasterize_streamed(
          ctx.raster, *st, scratch, rs,
          [&](const std::vector<Quad>& q, const TileCounts& t) {
            got.insert(got.end(), q.begin(), q.end());
            add(t);
          },
          record ? &emits : nullptr, record ? &tests : nullptr));
      if (record) {
        expect_same_tests(tests, o.tests, n);
        if (::testing::Test::HasFatalFailure()) return;
      }
      // One test per level from the top until the walk ends: the counts of the oracle's tests.
      for (std::size_t l = 0; l < levels.size(); ++l) {
        std::uint32_t t = 0, r = 0, a = 0, p = 0;
        for (const WalkTest& x : o.tests) {
          if (x.level != l) continue;
          ++t;
          r += x.outcome == WalkOutcome::Reject;
          a += x.outcome == WalkOutcome::Accept;
          p += x.outcome == WalkOutcome::Partial || x.outcome == WalkOutcome::Descend;
        }
        ASSERT_LE(t, 1u) << "triangle " << n;
        ASSERT_EQ(sum.tested[l], t) << "triangle " << n << " level " << l;
        ASSERT_EQ(sum.rejected[l], r) << "triangle " << n << " level " << l;
        ASSERT_EQ(sum.accepted[l], a) << "triangle " << n << " level " << l;
        ASSERT_EQ(sum.partial[l], p) << "triangle " << n << " level " << l;
        ASSERT_EQ(rs.levels[l].tested, t) << "triangle " << n << " level " << l;
        ASSERT_EQ(rs.levels[l].accepted, a) << "triangle " << n << " level " << l;
      }
      // Inside one tile the walk's order is the brute force's (rows from the bottom).
      ASSERT_EQ(got.size(), brute.size()) << "triangle " << n;
      std::uint64_t fragments = 0;
      for (std::size_t i = 0; i < got.size(); ++i) {
        ASSERT_TRUE(got[i].x == brute[i].x && got[i].y == brute[i].y &&
                    got[i].mask == brute[i].mask)
            << "triangle " << n << " quad " << i;
        fragments += unsigned(std::popcount(unsigned(got[i].mask)));
      }
      ASSERT_EQ(rs.quads, got.size()) << "triangle " << n;
      ASSERT_EQ(rs.fragments, fragments) << "triangle " << n;
      ASSERT_EQ(rs.triangles, 1u) << "triangle " << n;
    }
    const WalkTest& last = o.tests.back();
    ++ends[{int(levels.size()) - 1 - int(last.level), int(last.outcome)}];
    ++walked;
  }
  std::printf("%ld triangles with their box inside one last-level tile; how their walks ended:\n",
              walked);
  for (const auto& [k, count] : ends)
    std::printf("  level %d from the bottom, outcome %d: %ld\n", k.first, k.second, count);
  EXPECT_GT(walked, 3000);
  EXPECT_GT((ends[{0, int(WalkOutcome::Partial)}]), 500);  // walked per quad
  EXPECT_GT((ends[{0, int(WalkOutcome::Accept)}]), 20);    // a scissor's whole tile covered
  EXPECT_GT((ends[{0, int(WalkOutcome::Reject)}]), 20);
  EXPECT_GT((ends[{1, int(WalkOutcome::Reject)}]), 5);  // a tile above the last rejected
  EXPECT_GT((ends[{2, int(WalkOutcome::Reject)}]), 5);
}

}  // namespace
}  // namespace fxr::test
