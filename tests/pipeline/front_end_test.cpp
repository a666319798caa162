// precision.vertex_arithmetic (docs/vertex-clip.md, "The FP64 front end"): the FP64 front end's
// snapped window coordinates against the exact rational viewport transform, computed here in
// integers; and the depth-fighting case of the issue that asked for the knob: two planes exactly
// one D24 step apart, drawn from clip space, which an exact front end keeps apart everywhere.
// (That fp32 is today's front end, bit for bit, is shown by scripts/output-hashes.sh over the
// gallery, the study, the vectors and the raster lists: it leaves every image, depth, vector and
// list output identical.)
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "common/seed.hpp"
#include "fxr/clip/clip.hpp"
#include "fxr/pipeline/pipeline.hpp"

namespace fxr {
namespace {

using i128 = __int128;

// RNE(num / den), den > 0, exactly.
std::int64_t rne_div(i128 num, i128 den) {
  i128 q = num / den, r = num % den;
  if (r < 0) {
    q -= 1;
    r += den;
  }
  if (2 * r > den || (2 * r == den && (q & 1))) ++q;
  return std::int64_t(q);
}

template <class Real>
SetupResult through_front_end(const ClipConfig& cc, const SetupConfig& sc,
                              const ClipTriangleT<Real>& t) {
  std::vector<WindowTriangleT<Real>> win;
  ClipStats cs;
  EXPECT_EQ(clip_triangle(cc, t, win, cs), ClipOutcome::Accepted);
  SetupStats ss;
  return win.size() == 1 ? setup_triangle(sc, win[0], ss) : SetupResult{};
}

// Clip-space vertex 0 at integer (x, y) with integer w: its exact window position in the GL
// convention is ((x/w + 1) W/2, (y/w + 1) H/2), snapped (RNE) to 2^-S: RNE((x + w) W 2^S / (2w)).
// The FP64 front end gives that for every vertex tried (its rounding error, ~1e-11 of a subpixel
// here, is far below the distance 1/(2w) subpixels of any exact value from a tie); FP32 does not
// always (its error reaches ~0.1 subpixel at these magnitudes).
TEST(FrontEnd64, SnapsTheExactViewportTransform) {
  std::mt19937_64 rng(test::test_seed(71));
  const int W = 4096, H = 3000;
  PrecisionConfig p;
  ClipConfig cc;
  cc.viewport = {0, 0, W, H};
  cc.guard_band_bits = p.guard_band_bits;
  const Budgets b = derive_budgets(p);
  const SetupConfig sc = make_setup_config(p, b, cc.viewport, std::nullopt, CullMode::None, true);
  const int S = p.subpixel_bits;
  std::uniform_int_distribution<int> wd(1, 1000);
  int fp32_off = 0, n = 0;
  for (int k = 0; k < 4000; ++k) {
    const int w = wd(rng);
    std::uniform_int_distribution<int> xd(-(w * 7) / 10, (w * 7) / 10);
    const int x = xd(rng), y = xd(rng);
    ClipTriangle64 t64;
    ClipTriangle t32;
    const double d = 0.25 * w;  // vertices 1 and 2: a counter-clockwise right triangle
    const std::array<std::array<double, 2>, 3> xy{
        {{double(x), double(y)}, {double(x) + d, double(y)}, {double(x), double(y) + d}}};
    for (int v = 0; v < 3; ++v) {
      t64.v[v].pos = {xy[v][0], xy[v][1], 0.0, double(w)};
      t32.v[v].pos = {float(xy[v][0]), float(xy[v][1]), 0.0f, float(w)};
    }
    const SetupResult r64 = through_front_end(cc, sc, t64);
    const SetupResult r32 = through_front_end(cc, sc, t32);
    ASSERT_TRUE(r64.accepted() && r32.accepted()) << "x=" << x << " y=" << y << " w=" << w;
    // Setup keeps vertex 0 first (a counter-clockwise triangle is not reordered); snapped
    // coordinates are in internal units, 2 per 2^-S.
    const std::int64_t ex = 2 * rne_div(i128(x + w) * W << S, 2 * i128(w));
    const std::int64_t ey = 2 * rne_div(i128(y + w) * H << S, 2 * i128(w));
    EXPECT_EQ(r64->x[0], ex) << "x=" << x << " w=" << w;
    EXPECT_EQ(r64->y[0], ey) << "y=" << y << " w=" << w;
    fp32_off += (r32->x[0] != ex) + (r32->y[0] != ey);
    n += 2;
  }
  std::printf("FP32 front end: %d of %d snapped coordinates differ from the exact ones\n", fp32_off,
              n);
  EXPECT_GT(fp32_off, 0) << "the FP32 front end should round differently somewhere";
}

// Two planes facing the camera, their window depths exactly k / (2^24 - 1) and (k + 1) / (2^24 -
// 1), i.e. stored D24 values k and k + 1 for an exact front end, each drawn from clip space with
// w = 3 (clip z = (2 z_w - 1) w: the divide is inexact), one pair per 8x8 tile of a 64x64
// framebuffer with its own k. Drawn near-then-far and far-then-near with depth func less: a
// pixel fights where the far plane's colour shows in either order. FP64: no pixel fights; FP32:
// the rounding of the divide and the depth-range transform, about one D24 step, makes some tiles
// fight (the count is printed). FP64 also stores exactly k for the near plane at every pixel.
TEST(FrontEnd64, PlanesOneD24StepApartDoNotFight) {
  std::mt19937_64 rng(test::test_seed(72));
  const int N = 64, T = 8;
  const double step = 1.0 / 16777215.0;
  std::uniform_int_distribution<std::int64_t> kd(1000, 16000000);
  std::vector<std::int64_t> ks;
  for (int i = 0; i < (N / T) * (N / T); ++i)
    ks.push_back(kd(rng));
  const double w = 3;
  auto quads = [&](bool near_first, auto real) {
    using Real = decltype(real);
    std::vector<ClipTriangleT<Real>> tris;
    for (int ty = 0; ty < N / T; ++ty)
      for (int tx = 0; tx < N / T; ++tx) {
        const std::int64_t k = ks[std::size_t(ty * (N / T) + tx)];
        // NDC of the tile's corners, times w.
        const double x0 = (2.0 * tx * T / N - 1) * w, x1 = (2.0 * (tx + 1) * T / N - 1) * w;
        const double y0 = (2.0 * ty * T / N - 1) * w, y1 = (2.0 * (ty + 1) * T / N - 1) * w;
        for (int pass = 0; pass < 2; ++pass) {
          const bool near = (pass == 0) == near_first;
          const double zw = double(near ? k : k + 1) * step;
          const double zc = (2 * zw - 1) * w;
          const std::array<std::array<double, 2>, 4> c{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
          for (const auto& idx : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
            ClipTriangleT<Real> t;
            for (int v = 0; v < 3; ++v)
              t.v[v].pos = {Real(c[idx[v]][0]), Real(c[idx[v]][1]), Real(zc), Real(w)};
            t.flat_rgba = near ? std::array<std::uint8_t, 4>{255, 0, 0, 255}
                               : std::array<std::uint8_t, 4>{0, 0, 255, 255};
            t.id = std::uint32_t(tris.size());
            tris.push_back(t);
          }
        }
      }
    return tris;
  };
  RasterCoreConfig cfg;
  cfg.width = cfg.height = N;
  cfg.viewport = {0, 0, N, N};
  ClipConfig cc;
  cc.viewport = cfg.viewport;
  auto fights = [&](auto real, int& tiles) {
    std::vector<std::uint8_t> fight(std::size_t(N * N), 0);
    for (const bool near_first : {true, false}) {
      cfg.precision.vertex_arithmetic =
          sizeof(real) == 8 ? VertexArithmetic::FP64 : VertexArithmetic::FP32;
      const RenderResult r = render_clip_triangles(quads(near_first, real), cfg, cc);
      for (std::size_t i = 0; i < fight.size(); ++i)
        if (r.fb.color[i][2] == 255) fight[i] = 1;
      if (sizeof(real) == 8 && near_first) {  // FP64: the stored depth is k itself
        int off = 0;
        for (int y = 0; y < N; ++y)
          for (int x = 0; x < N; ++x)
            off += r.fb.depth.at(x, y) != std::uint32_t(ks[std::size_t((y / T) * (N / T) + x / T)]);
        EXPECT_EQ(off, 0) << "pixels whose stored depth is not the near plane's k";
      }
    }
    int pixels = 0;
    tiles = 0;
    for (int ty = 0; ty < N / T; ++ty)
      for (int tx = 0; tx < N / T; ++tx) {
        int f = 0;
        for (int y = ty * T; y < (ty + 1) * T; ++y)
          for (int x = tx * T; x < (tx + 1) * T; ++x)
            f += fight[std::size_t(y * N + x)];
        pixels += f;
        tiles += f > 0;
      }
    return pixels;
  };
  int tiles64 = 0, tiles32 = 0;
  EXPECT_EQ(fights(double(0), tiles64), 0);
  EXPECT_EQ(tiles64, 0);
  const int px32 = fights(float(0), tiles32);
  std::printf("FP32 front end: %d of %d tiles (%d pixels) fight; FP64: none\n", tiles32,
              (N / T) * (N / T), px32);
  EXPECT_GT(tiles32, 0) << "the FP32 front end should merge some pairs";
}

}  // namespace
}  // namespace fxr
