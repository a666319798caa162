// Throughput of the rasterizer on the reference workload: a 1024 x 1024 grid mesh of 8192
// triangles (64 x 64 cells of 16 px, each split along a diagonal), single-threaded, tile levels
// 64, 16, 4, S = 8. Prints covered pixels per second (docs/raster.md quotes it):
//   build-raster/tests/test_raster --gtest_filter='Perf.*'
// The mesh is watertight, so each pass must cover exactly 1024 * 1024 pixels. Set
// FXR_PERF_MIN (pixels per second) to turn the printed rate into an assertion.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>

#include "setup/setup_test_util.hpp"

namespace fxr::test {
namespace {

std::vector<WindowTriangle> grid_mesh(int size, int cells) {
  std::vector<WindowTriangle> tris;
  const float c = float(size) / float(cells);
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const float x0 = float(i) * c, y0 = float(j) * c, x1 = x0 + c, y1 = y0 + c;
      WindowTriangle a, b;
      a.v[0].x = x0, a.v[0].y = y0, a.v[1].x = x1, a.v[1].y = y0, a.v[2].x = x1, a.v[2].y = y1;
      b.v[0].x = x0, b.v[0].y = y0, b.v[1].x = x1, b.v[1].y = y1, b.v[2].x = x0, b.v[2].y = y1;
      tris.push_back(a);
      tris.push_back(b);
    }
  }
  return tris;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(Perf, GridMesh1024) {
  const Ctx ctx = make_ctx(8, TieRule::TopLeft, Rect{0, 0, 1024, 1024});
  const std::vector<WindowTriangle> mesh = grid_mesh(1024, 64);
  ASSERT_EQ(mesh.size(), 8192u);
  std::vector<SetupTriangle> set;
  set.reserve(mesh.size());
  SetupStats ss;
  double t_setup = 1e9;
  for (int pass = 0; pass < 3; ++pass) {
    set.clear();
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& w : mesh) {
      if (auto t = setup_triangle(ctx.setup, w, ss)) set.push_back(*t);
    }
    t_setup = std::min(t_setup, seconds(t0));
  }
  ASSERT_EQ(set.size(), 8192u);
  std::vector<Quad> quads;
  quads.reserve(1 << 19);
  double best = 1e9;
  for (int pass = 0; pass < 7; ++pass) {
    RasterStats rs;
    quads.clear();
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& t : set)
      rasterize(ctx.raster, t, quads, rs);
    best = std::min(best, seconds(t0));
    ASSERT_EQ(rs.fragments, 1024u * 1024u);
    if (pass == 0) {
      std::printf("stats: %llu quads;", static_cast<unsigned long long>(rs.quads));
      for (const auto& l : rs.levels) {
        std::printf(" level %d: tested %llu accepted %llu rejected %llu partial %llu;", l.tile_size,
                    static_cast<unsigned long long>(l.tested),
                    static_cast<unsigned long long>(l.accepted),
                    static_cast<unsigned long long>(l.rejected),
                    static_cast<unsigned long long>(l.partial));
      }
      std::printf("\n");
    }
  }
  const double rate = 1024.0 * 1024.0 / best;
  std::printf("setup: %.2f ms for 8192 triangles, best of 3 (%.2f M triangles/s)\n", t_setup * 1e3,
              8192 / t_setup / 1e6);
  std::printf(
      "raster: %.2f ms per pass (best of 7): %.1f M covered pixels/s, %.1f M "
      "triangles/s\n",
      best * 1e3, rate / 1e6, 8192 / best / 1e6);
  if (const char* m = std::getenv("FXR_PERF_MIN")) {
    EXPECT_GE(rate, std::strtod(m, nullptr));
  }
}

}  // namespace
}  // namespace fxr::test
