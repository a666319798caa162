// End-to-end properties of the raster core (setup -> raster -> depth/ROP through RasterCore):
// determinism, invariance under vertex rotation and whole-pixel translation (coverage AND depth),
// watertight meshes through the whole back end, and "only what is used".
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <random>
#include <sstream>

#include "common/seed.hpp"
#include "fxr/io/triangles.hpp"
#include "fxr/pipeline/pipeline.hpp"
#include "fxr/pipeline/stats_json.hpp"

namespace fxr {
namespace {

RasterCoreConfig config(int w, int h) {
  RasterCoreConfig c;
  c.width = w;
  c.height = h;
  c.viewport = {0, 0, w, h};
  return c;
}

WindowTriangle make_tri(std::array<float, 9> v, std::uint32_t id = 0) {
  WindowTriangle t;
  for (int i = 0; i < 3; ++i) {
    t.v[i].x = v[3 * i];
    t.v[i].y = v[3 * i + 1];
    t.v[i].z = v[3 * i + 2];
  }
  t.id = id;
  t.flat_rgba = {std::uint8_t(10 + id), 20, 30, 255};
  return t;
}

// A random triangle with vertices on the 2^-8 grid inside [lo, hi)^2 and depths in [0, 1].
WindowTriangle random_tri(std::mt19937& rng, float lo, float hi) {
  std::uniform_int_distribution<int> c(int(lo * 256), int(hi * 256) - 1);
  std::uniform_int_distribution<int> z(0, 1 << 20);
  std::array<float, 9> v{};
  for (int i = 0; i < 3; ++i) {
    v[3 * i] = float(c(rng)) / 256.0f;
    v[3 * i + 1] = float(c(rng)) / 256.0f;
    v[3 * i + 2] = float(z(rng)) / float(1 << 20);
  }
  return make_tri(v);
}

// A per-vertex colour line (fxr/io/triangles.hpp) through the raster core, by hand: the
// triangle (0,0) red, (8,0) green, (8,8) blue covers the centre (1.5, 0.5) with barycentrics
// (13/16, 1/8, 1/16) and (7.5, 6.5) with (1/16, 1/8, 13/16). Twice the area is a power of two
// (64 px^2 in internal units), so the normalized sum is exactly 1, the reciprocal unit returns
// exactly 1, and the barycentrics are exact in u1.16; the colours are round(l * 255):
// 207.1875 -> 207, 31.875 -> 32, 15.9375 -> 16.
TEST(Pipeline, PerVertexColourListIsInterpolated) {
  std::istringstream in("0 0 0.5 1 0 0  8 0 0.5 0 1 0  8 8 0.5 0 0 1\n");
  const RenderResult r = render_window_triangles(parse_window_triangles(in, "t.txt"), config(8, 8));
  using C = std::array<std::uint8_t, 4>;
  EXPECT_EQ(r.fb.color[r.fb.index(1, 0)], (C{207, 32, 16, 255}));
  EXPECT_EQ(r.fb.color[r.fb.index(7, 6)], (C{16, 32, 207, 255}));
  EXPECT_EQ(r.stats.interp.fragments, r.stats.rop.pixels_written);
}

// The per-step host times (RasterCore::ticks(), turned into seconds when settled): the steps of
// a draw loop lie inside the time the core has lived, so setup + raster is positive and at most
// the steady clock's time from before the core was built to after the times were settled; a
// clear() drops the ticks not yet settled with the other counters.
TEST(Pipeline, HostTimesLieInsideTheCoresLife) {
  std::mt19937 rng(test::test_seed(11));
  std::vector<WindowTriangle> tris;
  for (int i = 0; i < 500; ++i)
    tris.push_back(random_tri(rng, 0, 256));
  const auto before = std::chrono::steady_clock::now();
  RasterCore core(config(256, 256));
  auto lap = RasterCore::ticks();
  for (const WindowTriangle& t : tris)
    lap = core.draw(t, lap);
  core.settle_host_times();
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count();
  const HostTimes& h = core.stats().host;
  EXPECT_GT(h.setup, 0);
  EXPECT_GT(h.raster, 0);
  EXPECT_LE(h.setup + h.raster, elapsed);
  for (const WindowTriangle& t : tris)
    core.draw(t);
  core.clear();
  core.settle_host_times();
  EXPECT_EQ(core.stats().host.setup, 0);
  EXPECT_EQ(core.stats().host.raster, 0);
}

TEST(Pipeline, SameInputGivesIdenticalBytes) {
  std::mt19937 rng(test::test_seed(7));
  std::vector<WindowTriangle> tris;
  for (int i = 0; i < 200; ++i)
    tris.push_back(random_tri(rng, 0, 128));
  const RenderResult a = render_window_triangles(tris, config(128, 128));
  const RenderResult b = render_window_triangles(tris, config(128, 128));
  EXPECT_EQ(a.fb.color, b.fb.color);
  EXPECT_EQ(a.fb.depth.data(), b.fb.depth.data());
  EXPECT_EQ(a.fb.coverage, b.fb.coverage);
  EXPECT_GT(a.stats.raster.fragments, 0u);
}

// Rotating the vertex order must not change coverage or the stored depth of any pixel.
TEST(Pipeline, VertexRotationInvariantCoverageAndDepth) {
  std::mt19937 rng(test::test_seed(11));
  for (int depth_fmt = 0; depth_fmt < 3; ++depth_fmt) {
    for (int k = 0; k < 100; ++k) {
      WindowTriangle t = random_tri(rng, 0, 64);
      auto cfg = config(64, 64);
      cfg.precision.depth_format = DepthFormat(depth_fmt);
      cfg.depth_func = DepthFunc::Always;
      const RenderResult r0 = render_window_triangles({t}, cfg);
      for (int rot = 1; rot < 3; ++rot) {
        WindowTriangle u = t;
        for (int i = 0; i < 3; ++i)
          u.v[i] = t.v[(i + rot) % 3];
        const RenderResult r = render_window_triangles({u}, cfg);
        ASSERT_EQ(r.fb.coverage, r0.fb.coverage) << "triangle " << k << " rotation " << rot;
        ASSERT_EQ(r.fb.depth.data(), r0.fb.depth.data()) << "triangle " << k << " rotation " << rot;
      }
    }
  }
}

// Translating by whole pixels translates coverage and depth exactly.
TEST(Pipeline, WholePixelTranslationInvariant) {
  std::mt19937 rng(test::test_seed(13));
  std::uniform_int_distribution<int> d(1, 40);
  for (int k = 0; k < 100; ++k) {
    WindowTriangle t = random_tri(rng, 0, 60);
    const int dx = d(rng), dy = d(rng);
    WindowTriangle u = t;
    for (auto& v : u.v) {
      v.x += float(dx);
      v.y += float(dy);
    }
    auto cfg = config(128, 128);
    cfg.depth_func = DepthFunc::Always;
    const RenderResult a = render_window_triangles({t}, cfg);
    const RenderResult b = render_window_triangles({u}, cfg);
    for (int y = 0; y + dy < 128; ++y) {
      for (int x = 0; x + dx < 128; ++x) {
        const std::size_t i = a.fb.index(x, y), j = b.fb.index(x + dx, y + dy);
        ASSERT_EQ(a.fb.coverage[i], b.fb.coverage[j]) << "pixel " << x << "," << y;
        ASSERT_EQ(a.fb.depth.data()[i], b.fb.depth.data()[j]) << "pixel " << x << "," << y;
      }
    }
  }
}

// A jittered grid mesh drawn through the whole back end: every pixel of the covered rectangle
// gets exactly one fragment, and with depth test `less` on equal-depth neighbours nothing is lost.
TEST(Pipeline, JitteredGridIsWatertightEndToEnd) {
  std::mt19937 rng(test::test_seed(17));
  std::uniform_int_distribution<int> jit(-200, 200);  // in 1/256 px
  const int n = 12, cell = 8, org = 4;
  std::vector<std::array<float, 2>> p((n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const bool border = i == 0 || j == 0 || i == n || j == n;
      p[j * (n + 1) + i] = {float(org + i * cell) + (border ? 0.0f : float(jit(rng)) / 256.0f),
                            float(org + j * cell) + (border ? 0.0f : float(jit(rng)) / 256.0f)};
    }
  }
  std::vector<WindowTriangle> tris;
  auto at = [&](int i, int j) { return p[j * (n + 1) + i]; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      auto a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      tris.push_back(make_tri({a[0], a[1], 0.5f, b[0], b[1], 0.5f, c[0], c[1], 0.5f}));
      tris.push_back(make_tri({a[0], a[1], 0.5f, c[0], c[1], 0.5f, d[0], d[1], 0.5f}));
    }
  }
  const RenderResult r = render_window_triangles(tris, config(112, 112));
  const int x0 = org, x1 = org + n * cell;
  for (int y = 0; y < 112; ++y) {
    for (int x = 0; x < 112; ++x) {
      const bool inside = x >= x0 && x < x1 && y >= x0 && y < x1;  // centres inside the square
      ASSERT_EQ(r.fb.coverage[r.fb.index(x, y)], inside ? 1u : 0u) << "pixel " << x << "," << y;
    }
  }
}

TEST(Pipeline, FlatTrianglesSkipInterpolation) {
  auto cfg = config(32, 32);
  const RenderResult r =
      render_window_triangles({make_tri({1, 1, 0.5f, 30, 2, 0.5f, 4, 29, 0.5f})}, cfg);
  EXPECT_GT(r.stats.raster.fragments, 0u);
  EXPECT_EQ(r.stats.interp.fragments, 0u);
  EXPECT_FALSE(stats_to_json(r.stats).contains("interp"));
}

TEST(Pipeline, DepthTestLessKeepsNearerSurface) {
  auto cfg = config(32, 32);
  WindowTriangle far_t = make_tri({0, 0, 0.75f, 32, 0, 0.75f, 0, 32, 0.75f}, 1);
  WindowTriangle near_t = make_tri({0, 0, 0.25f, 32, 0, 0.25f, 0, 32, 0.25f}, 2);
  for (const auto& order : {std::vector{far_t, near_t}, std::vector{near_t, far_t}}) {
    const RenderResult r = render_window_triangles(order, cfg);
    const std::size_t i = r.fb.index(3, 3);
    EXPECT_EQ(r.fb.color[i], near_t.flat_rgba);
    EXPECT_EQ(r.fb.coverage[i], 2u);
    // 0.25 * (2^24 - 1) rounded half-even, by hand: 4194303.75 -> 4194304.
    EXPECT_EQ(r.fb.depth.at(3, 3), 4194304u);
  }
}

}  // namespace
}  // namespace fxr
