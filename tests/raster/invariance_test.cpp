// Invariances of setup + rasterizer: rotating the vertex order (0,1,2) -> (1,2,0) -> (2,0,1),
// and the clockwise orders, gives identical coverage and identical walk stats; translating a
// triangle by whole pixels translates its coverage exactly (vertices on the subpixel grid, so
// snapping is exact before and after), with every tie rule and tile level list.
#include <gtest/gtest.h>

#include <algorithm>

#include "setup/setup_test_util.hpp"

namespace fxr::test {
namespace {

using PixelSet = std::vector<std::pair<int, int>>;  // sorted

PixelSet pixels(const std::vector<Quad>& quads) {
  PixelSet s;
  for (const Quad& q : quads) {
    for (int bit = 0; bit < 4; ++bit) {
      if (q.mask & (1 << bit)) s.push_back({q.x + (bit & 1), q.y + (bit >> 1)});
    }
  }
  std::sort(s.begin(), s.end());
  return s;
}

struct Result {
  bool kept = false;
  PixelSet cov;
  RasterStats stats;
};

Result run(const Ctx& ctx, const WindowTriangle& w) {
  Result r;
  SetupStats ss;
  auto st = setup_triangle(ctx.setup, w, ss);
  if (!st) return r;
  r.kept = true;
  std::vector<Quad> q;
  rasterize(ctx.raster, *st, q, r.stats);
  r.cov = pixels(q);
  return r;
}

// A random triangle with vertices on the 2^-G grid (exact in FP32 below 2^(24-G) px).
WindowTriangle grid_triangle(std::mt19937_64& rng, int G, double lo, double size) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  WindowTriangle w;
  const double c = lo + u(rng) * 200;
  const double s = size * std::ldexp(1.0, -int(rng() % 6));
  for (int i = 0; i < 3; ++i) {
    w.v[i].x = grid_to_float(std::llround(std::ldexp(c + s * u(rng), G)), G);
    w.v[i].y = grid_to_float(std::llround(std::ldexp(c + s * u(rng), G)), G);
  }
  return w;
}

const std::array<int, 7> kS{0, 1, 3, 4, 8, 12, 16};
const std::vector<std::vector<int>> kLevelLists{{64, 16, 4}, {8}, {1024, 32, 2}, {16, 8, 4, 2}};

TEST(Invariance, VertexOrderDoesNotMatter) {
  std::mt19937_64 rng(test_seed(31337));
  static constexpr std::array<std::array<int, 3>, 5> kOthers{
      {{1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}}};
  int kept = 0;
  for (int n = 0; n < 1500; ++n) {
    const int S = kS[rng() % kS.size()];
    const Ctx ctx = make_ctx(S, kAllRules[rng() % 5], Rect{0, 0, 512, 512},
                             kLevelLists[rng() % kLevelLists.size()]);
    const WindowTriangle w = grid_triangle(rng, std::min(S, 13), 100, 300);
    const Result base = run(ctx, w);
    for (const auto& o : kOthers) {
      WindowTriangle r = w;
      for (int i = 0; i < 3; ++i)
        r.v[i] = w.v[o[i]];
      const Result other = run(ctx, r);
      ASSERT_EQ(other.kept, base.kept) << n;
      ASSERT_EQ(other.cov, base.cov) << "triangle " << n << ", order " << o[0] << o[1] << o[2];
      ASSERT_EQ(other.stats.fragments, base.stats.fragments);
      for (std::size_t l = 0; l < base.stats.levels.size(); ++l) {
        ASSERT_EQ(other.stats.levels[l].tested, base.stats.levels[l].tested);
        ASSERT_EQ(other.stats.levels[l].accepted, base.stats.levels[l].accepted);
        ASSERT_EQ(other.stats.levels[l].rejected, base.stats.levels[l].rejected);
      }
    }
    kept += base.kept;
  }
  EXPECT_GT(kept, 1000);
}

TEST(Invariance, TranslationByWholePixels) {
  std::mt19937_64 rng(test_seed(271828));
  int nonempty = 0;
  for (int n = 0; n < 1500; ++n) {
    const int S = kS[rng() % kS.size()];
    const int G = std::min(S, 12);
    const Ctx ctx = make_ctx(S, kAllRules[rng() % 5], Rect{0, 0, 1024, 1024},
                             kLevelLists[rng() % kLevelLists.size()]);
    const WindowTriangle w = grid_triangle(rng, G, 300, 250);
    const int dx = int(rng() % 401) - 200, dy = int(rng() % 401) - 200;
    WindowTriangle t = w;
    for (auto& v : t.v) {
      v.x = grid_to_float(std::llround(std::ldexp(double(v.x) + dx, G)), G);
      v.y = grid_to_float(std::llround(std::ldexp(double(v.y) + dy, G)), G);
    }
    const Result a = run(ctx, w), b = run(ctx, t);
    ASSERT_EQ(a.kept, b.kept) << n;
    PixelSet shifted;
    for (const auto& [x, y] : a.cov)
      shifted.push_back({x + dx, y + dy});
    ASSERT_EQ(b.cov, shifted) << "triangle " << n << " moved by (" << dx << ", " << dy << ")";
    nonempty += !a.cov.empty();
  }
  EXPECT_GT(nonempty, 1000);
}

}  // namespace
}  // namespace fxr::test
