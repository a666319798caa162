// The hierarchical tile walk against the per-pixel oracle rasterize_brute_force() (whose
// sample test covers() evaluates in 128 bits): thousands of random triangles, from sub-pixel
// slivers to viewport-sized, at random subpixel precisions, tie rules, scissors and tile level
// lists. Also the walk's stats, hand-derived for two cases, and their consistency.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>

#include "setup/setup_test_util.hpp"

namespace fxr::test {
namespace {

bool quad_less(const Quad& a, const Quad& b) {
  return a.y != b.y ? a.y < b.y : a.x != b.x ? a.x < b.x : a.mask < b.mask;
}

// A random chain of tile sizes: powers of two, decreasing, each dividing the one before.
std::vector<int> random_levels(std::mt19937_64& rng) {
  int t = 1 << (1 + rng() % 10);  // 2 .. 1024
  std::vector<int> v{t};
  while (t > 2 && rng() % 3 != 0) {
    t >>= 1 + rng() % std::min<int>(3, std::countr_zero(unsigned(t)) - 1);
    v.push_back(t);
  }
  return v;
}

TEST(Walk, EqualsBruteForceOnRandomTriangles) {
  std::mt19937_64 rng(test_seed(20240601));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int kTriangles = 8000;
  const double scales[] = {0.02, 0.3, 1.0, 3.0, 12.0, 60.0, 200.0, 600.0};
  long compared = 0, fragments = 0, slivers = 0;
  for (int n = 0; n < kTriangles; ++n) {
    const int S = std::array<int, 7>{0, 1, 2, 4, 8, 12, 16}[rng() % 7];
    const TieRule rule = kAllRules[rng() % kAllRules.size()];
    // Viewport up to 512 px somewhere in [0, 2^12); scissor inside it, sometimes smaller.
    const int vw = 16 + int(rng() % 497), vh = 16 + int(rng() % 497);
    const int vx = int(rng() % (4096 - vw)), vy = int(rng() % (4096 - vh));
    const Rect vp{vx, vy, vx + vw, vy + vh};
    const std::vector<int> levels = random_levels(rng);
    std::optional<Rect> scissor;
    if (rng() % 3 == 0) {
      const int sx = vx + int(rng() % vw), sy = vy + int(rng() % vh);
      const int sw = 1 + int(rng() % (vp.x1 - sx));
      scissor = Rect{sx, sy, sx + sw, sy + 1 + int(rng() % (vp.y1 - sy))};
    }
    const Ctx ctx = make_ctx(ctx_precision(S, rule, levels), vp, scissor);
    const double scale = scales[rng() % std::size(scales)];
    const double cx = vx - 20 + u(rng) * (vw + 40), cy = vy - 20 + u(rng) * (vh + 40);
    WindowTriangle w;
    for (int i = 0; i < 3; ++i) {
      w.v[i].x = float(cx + scale * (u(rng) - 0.5));
      w.v[i].y = float(cy + scale * (u(rng) - 0.5));
    }
    if (rng() % 4 == 0) {  // a sliver: the third vertex close to the line through the others
      const double t = u(rng), off = (u(rng) - 0.5) * std::ldexp(1.0, -int(rng() % 12));
      w.v[2].x = float(w.v[0].x + t * (w.v[1].x - w.v[0].x) + off);
      w.v[2].y = float(w.v[0].y + t * (w.v[1].y - w.v[0].y) - off);
      ++slivers;
    }
    SetupStats ss;
    auto st = setup_triangle(ctx.setup, w, ss);
    if (!st) continue;
    std::vector<Quad> walk, brute;
    RasterStats rs;
    rasterize(ctx.raster, *st, walk, rs);
    rasterize_brute_force(ctx.raster, *st, brute);
    std::uint64_t frag = 0;
    for (const Quad& q : brute)
      frag += unsigned(std::popcount(unsigned(q.mask)));
    ASSERT_EQ(rs.fragments, frag) << "triangle " << n;
    ASSERT_EQ(rs.quads, brute.size()) << "triangle " << n;
    std::sort(walk.begin(), walk.end(), quad_less);
    ASSERT_EQ(walk.size(), brute.size()) << "triangle " << n;
    for (std::size_t i = 0; i < walk.size(); ++i) {
      ASSERT_TRUE(walk[i].x == brute[i].x && walk[i].y == brute[i].y &&
                  walk[i].mask == brute[i].mask)
          << "triangle " << n << " quad " << i << ": walk (" << walk[i].x << ", " << walk[i].y
          << ", " << int(walk[i].mask) << ") brute (" << brute[i].x << ", " << brute[i].y << ", "
          << int(brute[i].mask) << ")";
      ASSERT_TRUE(walk[i].x % 2 == 0 && walk[i].y % 2 == 0 && walk[i].mask != 0);
    }
    // Stats add up: every tested tile is rejected, accepted or partial; only partial tiles
    // have children, at most (T_l / T_l+1)^2 each.
    ASSERT_EQ(rs.levels.size(), ctx.raster.tile_levels.size());
    for (std::size_t l = 0; l < rs.levels.size(); ++l) {
      const RasterLevelStats& ls = rs.levels[l];
      ASSERT_EQ(ls.tile_size, ctx.raster.tile_levels[l]);
      ASSERT_EQ(ls.tested, ls.rejected + ls.accepted + ls.partial);
      if (l + 1 < rs.levels.size()) {
        const std::uint64_t k = std::uint64_t(ls.tile_size / rs.levels[l + 1].tile_size);
        ASSERT_LE(rs.levels[l + 1].tested, ls.partial * k * k);
        ASSERT_GE(rs.levels[l + 1].tested, ls.partial);
      }
    }
    ++compared;
    fragments += long(frag);
  }
  std::printf("%ld triangles compared (%ld slivers generated), %ld fragments\n", compared, slivers,
              fragments);
  EXPECT_GT(compared, kTriangles / 4);
}

// A triangle containing the 64 x 64 tile at the origin: one accepted top-level tile.
// With a scissor of 60 x 60 the top tile is partial (not inside the box); of its 16 children,
// the 3 x 3 inside [0, 60)^2 are accepted and the 7 others partial; their 4 x 4 children that
// meet the box, 3 x 4 + 4 x 3 + 3 x 4 ... = 81, are all inside it and accepted.
TEST(Walk, StatsHandDerived) {
  Ctx ctx = make_ctx(8, TieRule::TopLeft, Rect{0, 0, 64, 64});
  WindowTriangle w;
  w.v[0].x = -10, w.v[0].y = -10;
  w.v[1].x = 200, w.v[1].y = -10;
  w.v[2].x = -10, w.v[2].y = 200;
  SetupStats ss;
  auto st = setup_triangle(ctx.setup, w, ss);
  ASSERT_TRUE(st);
  std::vector<Quad> q;
  RasterStats rs;
  rasterize(ctx.raster, *st, q, rs);
  ASSERT_EQ(rs.levels.size(), 3u);
  EXPECT_EQ(rs.levels[0].tested, 1u);
  EXPECT_EQ(rs.levels[0].accepted, 1u);
  EXPECT_EQ(rs.levels[1].tested, 0u);
  EXPECT_EQ(rs.quads, 1024u);
  EXPECT_EQ(rs.fragments, 4096u);
  EXPECT_EQ(rs.triangles, 1u);

  const Ctx scissored =
      make_ctx(ctx_precision(8, TieRule::TopLeft), Rect{0, 0, 64, 64}, Rect{0, 0, 60, 60});
  st = setup_triangle(scissored.setup, w, ss);
  ASSERT_TRUE(st);
  RasterStats rs2;
  q.clear();
  rasterize(ctx.raster, *st, q, rs2);
  EXPECT_EQ(rs2.levels[0].tested, 1u);
  EXPECT_EQ(rs2.levels[0].partial, 1u);
  EXPECT_EQ(rs2.levels[1].tested, 16u);
  EXPECT_EQ(rs2.levels[1].accepted, 9u);
  EXPECT_EQ(rs2.levels[1].partial, 7u);
  EXPECT_EQ(rs2.levels[2].tested, 81u);
  EXPECT_EQ(rs2.levels[2].accepted, 81u);
  EXPECT_EQ(rs2.quads, 900u);
  EXPECT_EQ(rs2.fragments, 3600u);

  // The triangle y >= 1, x <= 63, y - 1 <= x - 40: every edge has an inside corner of the top
  // tile (partial); of the four 16 px tiles meeting its box [40, 63) x [1, 24), the one at
  // (32, 16) has y - 1 >= 15.5 > 7.5 >= x - 40 at all its corners: rejected.
  w.v[0].x = 40, w.v[0].y = 1;
  w.v[1].x = 63, w.v[1].y = 1;
  w.v[2].x = 63, w.v[2].y = 24;
  st = setup_triangle(ctx.setup, w, ss);
  ASSERT_TRUE(st);
  RasterStats rs3;
  q.clear();
  rasterize(ctx.raster, *st, q, rs3);
  EXPECT_EQ(rs3.levels[0].partial, 1u);
  EXPECT_EQ(rs3.levels[1].tested, 4u);
  EXPECT_EQ(rs3.levels[1].rejected, 1u);
  EXPECT_EQ(rs3.levels[1].partial, 3u);

  rs += rs2;
  EXPECT_EQ(rs.levels[1].tested, 16u);
  EXPECT_EQ(rs.levels[0].tested, 2u);
  EXPECT_EQ(rs.quads, 1924u);
  EXPECT_EQ(rs.triangles, 2u);
}

// The tile-level rule is checked once, when the precision block is (derive_budgets), naming the
// level; a walk is only ever configured from a checked block (make_raster_config).
TEST(Walk, RefusesBadTileLevels) {
  for (const std::vector<int>& bad :
       {std::vector<int>{}, {3}, {16, 32}, {16, 6}, {1}, {2048}, {64, 16, 4, 1}}) {
    PrecisionConfig p;
    p.tile_levels = bad;
    EXPECT_THROW(derive_budgets(p), ConfigError) << ::testing::PrintToString(bad);
  }
  PrecisionConfig ten;  // the longest legal list: every power of two from 1024 down to 2
  ten.tile_levels = {1024, 512, 256, 128, 64, 32, 16, 8, 4, 2};
  EXPECT_NO_THROW(derive_budgets(ten));
  EXPECT_EQ(int(ten.tile_levels.size()), kMaxTileLevels);
}

}  // namespace
}  // namespace fxr::test
