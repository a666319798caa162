// tests/hard_cases/geometry_test.cpp — hard geometry through setup_triangle / rasterize /
// depth_at: slivers, needles across the guard band, guard-band-sized triangles, vertices at the
// maximum coordinate, collinear and coincident vertices, NaN/Inf window coordinates, subpixel
// bits 0 and 16, 1x1 and maximum-size viewports, tiny triangles between samples. Coverage is
// compared with the suite's own top-left-rule oracle (hard_util.hpp), depth with the exact
// rational oracle of tests/depth (docs/hard-cases.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>
#include <tuple>

#include "common/seed.hpp"
#include "depth/depth_oracle.hpp"
#include "hard_cases/hard_util.hpp"

namespace fxr::hard {
namespace {

// Setup + rasterize one triangle and check: coverage equals the oracle in `region`, the walk
// equals the brute-force walk, every edge value the walk computed equals its 128-bit
// recomputation and fits edge_value_bits, and depth_at at every covered pixel is within 1 LSB
// of the exact plane (D24). Returns the number of covered pixels (-1 when setup dropped it).
long long check_triangle(const PrecisionConfig& p, Rect vp, const WindowTriangle& t,
                         bool probe = true) {
  const SetupConfig sc = setup_config(p, vp);
  SetupStats ss;
  const auto st = setup_triangle(sc, t, ss);
  const auto expect = oracle_coverage(t, p.subpixel_bits, vp);
  if (!st) {
    EXPECT_TRUE(expect.empty()) << "setup dropped a triangle that covers pixels";
    EXPECT_EQ(ss.triangles_in, ss.zero_area + ss.outside + ss.rejected_range + ss.culled);
    return -1;
  }
  EXPECT_EQ(st->area2 % 4, 0);
  EXPECT_GT(st->area2, 0);
  const RasterConfig rc = raster_config(p);
  std::vector<Quad> quads;
  RasterStats rs;
  const i128 emax = i128(1) << (sc.budgets.edge_value_bits - 1);
  std::uint64_t bad = 0, probes = 0;
  if (probe) {
    rasterize_probed(rc, *st, quads, rs, [&](const EdgeSample& e) {
      const EdgeEq& q = st->edge[e.edge];
      const i128 exact = i128(q.a) * e.x + i128(q.b) * e.y + q.c - q.bias;
      ++probes;
      if (exact != e.value || exact >= emax || exact < -emax) ++bad;
    });
  } else {
    rasterize(rc, *st, quads, rs);
  }
  EXPECT_EQ(bad, 0u) << "edge values that overflowed or left edge_value_bits, of " << probes;
  const auto got = quad_pixels(quads);
  EXPECT_EQ(got, expect);
  EXPECT_EQ(rs.fragments, got.size());
  std::vector<Quad> brute;
  rasterize_brute_force(rc, *st, brute);
  EXPECT_EQ(quad_pixels(brute), got);

  const DepthConfig dc = make_depth_config(p);
  std::array<std::int64_t, 3> zv{};
  // The oracle's vertex depths: a clockwise input is reordered 0, 2, 1 (ccw); its sign comes
  // from the oracle's own snapped vertices.
  std::array<std::int64_t, 3> ox{}, oy{};
  for (int i = 0; i < 3; ++i) {
    ox[i] = oracle_snap(t.v[i].x, p.subpixel_bits);
    oy[i] = oracle_snap(t.v[i].y, p.subpixel_bits);
  }
  const bool cw = i128(ox[1] - ox[0]) * (oy[2] - oy[0]) - i128(ox[2] - ox[0]) * (oy[1] - oy[0]) < 0;
  for (int i = 0; i < 3; ++i) {
    const int src = cw && i > 0 ? 3 - i : i;
    zv[i] = quantize_vertex_depth(t.v[src].z, p.depth_vertex_frac_bits);
  }
  int worst = 0;
  for (const auto& [px, py] : got) {
    const std::uint32_t d = depth_at(dc, st->depth, px, py, p.subpixel_bits);
    const auto ex = test::exact_depth(st->x, st->y, zv, sample_coord(px, p.subpixel_bits),
                                      sample_coord(py, p.subpixel_bits), p.depth_vertex_frac_bits);
    const std::int64_t o = test::oracle_unorm(ex, 24, true);
    worst = std::max<int>(worst, int(std::llabs(std::int64_t(d) - o)));
  }
  EXPECT_LE(worst, 1) << "depth differs from the exact plane by more than 1 LSB";
  return static_cast<long long>(got.size());
}

// Slivers: twice the area is 1 or 2 subpixel^2 (area <= 1 subpixel^2), edges up to 300 px long.
TEST(HardCases, SliversOfAtMostOneSubpixelSquared) {
  std::mt19937_64 rng(test::test_seed(1001));
  PrecisionConfig p;
  const Rect vp{0, 0, 320, 320};
  std::uniform_int_distribution<int> coord(0, 300 * 256), dz(0, 1 << 24);
  int accepted = 0, covering = 0;
  for (int k = 0; k < 500; ++k) {
    // v0 and v1 = v0 + (dx, dy) with gcd(dx, dy) = 1; v2 = v0 + (ux, uy) with
    // dx*uy - dy*ux = +-1 or +-2 (extended Euclid), so twice the area is 1 or 2 subpixel^2.
    int x0 = coord(rng) / 2, y0 = coord(rng) / 2;
    long long dx = 1 + coord(rng) % 40000, dy = 1 + coord(rng) % 40000;
    long long a = dx, b = dy, s0 = 1, s1 = 0, t0 = 0, t1 = 1;
    while (b != 0) {
      const long long q = a / b;
      std::tie(a, b) = std::make_pair(b, a - q * b);
      std::tie(s0, s1) = std::make_pair(s1, s0 - q * s1);
      std::tie(t0, t1) = std::make_pair(t1, t0 - q * t1);
    }
    dx /= a;
    dy /= a;  // s0*dx + t0*dy = 1 for the reduced pair: (ux, uy) = (-t0, s0) gives cross 1
    const long long m = 1 + (k & 1);
    long long ux = -t0 * m, uy = s0 * m;
    ASSERT_EQ(dx * uy - dy * ux, m);
    // Mirror in x and/or y (the cross product keeps its magnitude m): every edge direction.
    if (k & 2) {
      dx = -dx;
      ux = -ux;
    }
    if (k & 4) {
      dy = -dy;
      uy = -uy;
    }
    // Half of them with the obtuse vertex v2 on a pixel centre, where the tie rule decides.
    if (k % 2 == 0) {
      x0 = int(((x0 + ux) >> 8) * 256 + 128 - ux);
      y0 = int(((y0 + uy) >> 8) * 256 + 128 - uy);
    }
    auto in = [](long long c) { return c >= 0 && c <= 319 * 256; };
    if (!in(x0) || !in(y0) || !in(x0 + dx) || !in(y0 + dy) || !in(x0 + ux) || !in(y0 + uy))
      continue;
    WindowTriangle t = wtri(x0 / 256.0, y0 / 256.0, (x0 + dx) / 256.0, (y0 + dy) / 256.0,
                            (x0 + ux) / 256.0, (y0 + uy) / 256.0, float(dz(rng)) / (1 << 24),
                            float(dz(rng)) / (1 << 24), float(dz(rng)) / (1 << 24));
    if (k % 3 == 0) std::swap(t.v[1], t.v[2]);  // clockwise too
    SetupStats ss;
    const auto st = setup_triangle(setup_config(p, vp), t, ss);
    if (st) {
      // Internal units are 2^-(S+1) px: twice the area is 4 * m subpixel^2.
      EXPECT_EQ(st->area2, 4 * m);
      ++accepted;
    }
    const long long n = check_triangle(p, vp, t, k < 60);
    if (n > 0) ++covering;
  }
  std::printf("[hard] slivers: %d accepted by setup, %d covered a pixel centre\n", accepted,
              covering);
  EXPECT_GT(accepted, 250);
  EXPECT_GT(covering, 20);  // the tie rule was exercised on covered centres
}

// Needles one subpixel wide from one side of the guard band to the other, at the default
// configuration and at the widest edge budget (S = 16, g = 13: 64-bit edge values).
TEST(HardCases, NeedlesAcrossTheGuardBand) {
  std::mt19937_64 rng(test::test_seed(1002));
  for (int S : {8, 16}) {
    PrecisionConfig p;
    p.subpixel_bits = S;
    const double band = std::ldexp(1.0, p.guard_band_bits);
    const double sub = std::ldexp(1.0, -S);
    const Rect vp{0, 0, 256, 256};
    std::uniform_int_distribution<int> yc(0, 255 * 256);
    long long covered = 0;
    for (int k = 0; k < 40; ++k) {
      // k % 4 == 0: along a row (column) of pixel centres, on the needle's inclusive long
      // edge (bottom, resp. left): all 256 centres of the viewport covered. Otherwise between
      // centres: nothing covered, dropped as outside.
      const double y = (yc(rng) / 256) + 0.5 + (k % 4) * 0.125;
      WindowTriangle t;
      if (k % 2 == 0) {  // horizontal needle, one subpixel tall at one end
        t = wtri(-band, y, band, y, band, y + sub);
      } else {  // vertical needle
        t = wtri(y, -band, y + sub, band, y, band);
      }
      const long long n = check_triangle(p, vp, t, k < 8);
      if (k % 4 == 0) {
        EXPECT_EQ(n, 256) << "needle " << k;
      } else {
        EXPECT_EQ(n, -1) << "needle " << k;
      }
      covered += std::max(0LL, n);
    }
    std::printf("[hard] needles S=%d: %lld pixels covered in 40 needles\n", S, covered);
  }
}

// The largest triangles the guard band admits: vertices at +-2^g px (the exact limit), covering
// the whole 256x256 viewport; plus its mirror (clockwise), through RasterCore: every pixel once.
TEST(HardCases, GuardBandSizedTriangles) {
  for (int S : {0, 8, 16}) {
    PrecisionConfig p;
    p.subpixel_bits = S;
    const double band = std::ldexp(1.0, p.guard_band_bits);
    const Rect vp{0, 0, 256, 256};
    // Corners (2^g, -2^g), (2^g, 2^g), (-2^g, 2^g): covers x + y >= 0, the whole viewport.
    const WindowTriangle big = wtri(band, -band, band, band, -band, band, 0.0f, 1.0f, 0.5f);
    EXPECT_EQ(check_triangle(p, vp, big, S == 16), 256 * 256);
    // The band square split along its diagonal, which runs through the centres (i+.5, i+.5).
    auto cfg = core_config(256, 256);
    cfg.precision = p;
    const WindowTriangle t = wtri(-band, -band, band, -band, band, band, 0.0f, 1.0f, 0.5f);
    const WindowTriangle u = wtri(-band, -band, band, band, -band, band, 0.25f, 0.75f, 1.0f);
    const RenderResult r = render_window_triangles({t, u}, cfg);
    EXPECT_EQ(r.stats.setup.triangles_out, 2u);
    EXPECT_EQ(r.stats.setup.rejected_range, 0u);
    for (std::uint32_t c : r.fb.coverage)
      ASSERT_EQ(c, 1u) << "S=" << S;
  }
}

// A vertex exactly at 2^g px is in range; one subpixel beyond is out of range and counted; a
// float that snaps onto the limit is in range.
TEST(HardCases, VerticesAtTheMaximumCoordinate) {
  for (int S : {0, 8, 16}) {
    PrecisionConfig p;
    p.subpixel_bits = S;
    const int g = p.guard_band_bits;
    const double band = std::ldexp(1.0, g), sub = std::ldexp(1.0, -S);
    const SetupConfig sc = setup_config(p, {0, 0, 64, 64});
    SetupStats ss;
    const auto at = setup_triangle(sc, wtri(0, 0, band, 0, 0, band), ss);
    ASSERT_TRUE(at);
    EXPECT_EQ(*std::max_element(at->x.begin(), at->x.end()), std::int64_t(1) << (g + S + 1));
    const auto neg = setup_triangle(sc, wtri(-band, -band, 10, 0, 0, 10), ss);
    ASSERT_TRUE(neg);
    EXPECT_EQ(*std::min_element(neg->x.begin(), neg->x.end()), -(std::int64_t(1) << (g + S + 1)));
    EXPECT_EQ(ss.rejected_range, 0u);
    // One subpixel (and, for S >= 10 where float has the bits, a quarter subpixel) beyond.
    const float beyond = float(band + sub);
    if (double(beyond) > band) {
      EXPECT_FALSE(setup_triangle(sc, wtri(0, 0, beyond, 0, 0, 10), ss));
      EXPECT_FALSE(setup_triangle(sc, wtri(0, 0, 10, 0, 0, -double(beyond)), ss));
      EXPECT_EQ(ss.rejected_range, 2u);
    }
    // A float just above 2^g that rounds (half-even) back onto the limit: in range.
    const float near_limit = std::nextafter(float(band), 1e30f);
    if (std::ldexp(double(near_limit) - band, S) < 0.5) {
      EXPECT_TRUE(setup_triangle(sc, wtri(0, 0, near_limit, 0, 0, 10), ss));
    }
    // Huge finite values are out of range, without overflow.
    const float huge = std::numeric_limits<float>::max();
    const std::uint64_t before = ss.rejected_range;
    EXPECT_FALSE(setup_triangle(sc, wtri(0, 0, huge, 0, 0, 10), ss));
    EXPECT_FALSE(setup_triangle(sc, wtri(0, 0, 10, 0, 0, -huge), ss));
    EXPECT_FALSE(setup_triangle(sc, wtri(1e20, 0, 10, 0, 0, 10), ss));
    EXPECT_EQ(ss.rejected_range, before + 3);
  }
}

// Collinear, coincident, and triangles that become collinear only after snapping: dropped as
// zero area, counted, nothing drawn.
TEST(HardCases, CollinearAndCoincidentVertices) {
  const std::vector<WindowTriangle> tris = {
      wtri(10, 10, 10, 10, 10, 10),                // all coincident
      wtri(10, 10, 10, 10, 50, 30),                // two coincident
      wtri(0.5, 0.5, 60.5, 60.5, 30.5, 30.5),      // collinear, on pixel centres
      wtri(-8000, -8000, 8000, 8000, 0.25, 0.25),  // collinear, across the guard band
      wtri(3, 7, 40, 7, 20, 7.001),                // snaps to collinear (0.001 px < 1/512)
      wtri(0, 0, 63.9, 0, 32, 0.0009),             // likewise
      wtri(5.5, 1.5, 5.5, 60.5, 5.5000019, 30.5),  // vertical, snaps collinear
  };
  auto cfg = core_config(64, 64);
  const RenderResult r = render_window_triangles(tris, cfg);
  EXPECT_EQ(r.stats.setup.triangles_in, tris.size());
  EXPECT_EQ(r.stats.setup.zero_area, tris.size());
  EXPECT_EQ(r.stats.setup.triangles_out, 0u);
  EXPECT_EQ(r.stats.raster.fragments, 0u);
  for (std::uint32_t c : r.fb.coverage)
    ASSERT_EQ(c, 0u);
}

// NaN and Inf window coordinates: rejected and counted by setup, never UB (this program runs
// under ASan+UBSan in CI). NaN/Inf in z, 1/w and attributes are mapped to defined values.
TEST(HardCases, NonFiniteWindowCoordinatesRejectedAndCounted) {
  const float bad[] = {
      std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
      -std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::quiet_NaN()};
  std::vector<WindowTriangle> tris;
  for (float b : bad) {
    for (int vtx = 0; vtx < 3; ++vtx) {
      for (int comp = 0; comp < 2; ++comp) {
        WindowTriangle t = wtri(1, 1, 60, 2, 20, 50);
        (comp == 0 ? t.v[vtx].x : t.v[vtx].y) = b;
        tris.push_back(t);
      }
    }
  }
  const std::size_t n_bad = tris.size();
  // Non-finite z, 1/w and attributes with finite x, y: drawn with defined values.
  for (float b : bad) {
    WindowTriangle t = wtri(1, 1, 60, 2, 20, 50);
    t.v[0].z = b;
    t.v[1].inv_w = b;
    t.num_attributes = 4;
    for (int c = 0; c < 4; ++c) {
      t.v[0].attr[c] = 0.5f;
      t.v[1].attr[c] = 0.5f;
      t.v[2].attr[c] = c == 1 ? b : 0.5f;
    }
    tris.push_back(t);
  }
  auto cfg = core_config(64, 64);
  for (auto mode : {InterpMode::Perspective, InterpMode::Affine}) {
    cfg.precision.interpolation = mode;
    const RenderResult r = render_window_triangles(tris, cfg);
    EXPECT_EQ(r.stats.setup.triangles_in, tris.size());
    EXPECT_EQ(r.stats.setup.rejected_range, n_bad);
    EXPECT_EQ(r.stats.setup.triangles_out, tris.size() - n_bad);
    EXPECT_GT(r.stats.raster.fragments, 0u);
    const std::uint32_t dmax = depth_max_value(cfg.precision.depth_format);
    for (std::size_t i = 0; i < r.fb.coverage.size(); ++i) {
      if (r.fb.coverage[i] == 0) continue;
      EXPECT_LE(r.fb.depth.data()[i], dmax);
      // Channels 0, 2, 3 are 0.5 at every vertex: 128 after RNE of 127.5.
      EXPECT_EQ(r.fb.color[i][0], 128);
      EXPECT_EQ(r.fb.color[i][2], 128);
    }
  }
  // snap_coordinate itself reports non-finite input by an exception, not by UB.
  EXPECT_THROW(snap_coordinate(bad[0], 8, fxp::Quant::RndConv), std::domain_error);
  EXPECT_THROW(snap_coordinate(bad[1], 8, fxp::Quant::RndConv), std::domain_error);
}

// Subpixel bits 0 and 16: random triangles against the oracle; with S = 0 a hand-counted case.
TEST(HardCases, SubpixelBitsZeroAndSixteen) {
  {
    // S = 0: (0,0), (4,0), (0,4). Centres (i+.5, j+.5) inside i + j + 1 < 4; the hypotenuse
    // (a right edge, exclusive) holds the centres with i + j + 1 = 4: 6 pixels covered.
    PrecisionConfig p;
    p.subpixel_bits = 0;
    EXPECT_EQ(check_triangle(p, {0, 0, 8, 8}, wtri(0, 0, 4, 0, 0, 4)), 6);
    // S = 0 snaps 0.49 to 0 and 0.5 to 0 (half-even), 1.5 to 2.
    EXPECT_EQ(check_triangle(p, {0, 0, 8, 8}, wtri(0.49, 0.5, 4.4, -0.5, 0.5, 3.5)), 6);
  }
  std::mt19937_64 rng(test::test_seed(1003));
  for (int S : {0, 16}) {
    PrecisionConfig p;
    p.subpixel_bits = S;
    const Rect vp{0, 0, 96, 96};
    std::uniform_real_distribution<double> c(-20.0, 116.0);
    std::uniform_real_distribution<float> z(0.0f, 1.0f);
    long long covered = 0;
    for (int k = 0; k < 150; ++k) {
      WindowTriangle t =
          wtri(c(rng), c(rng), c(rng), c(rng), c(rng), c(rng), z(rng), z(rng), z(rng));
      if (k % 5 == 0) {  // small ones, where the grid matters most
        for (int i = 1; i < 3; ++i) {
          t.v[i].x = t.v[0].x + float(c(rng) / 40.0);
          t.v[i].y = t.v[0].y + float(c(rng) / 40.0);
        }
      }
      covered += std::max(0LL, check_triangle(p, vp, t, k < 20));
    }
    std::printf("[hard] S=%d: %lld pixels covered by 150 random triangles\n", S, covered);
    EXPECT_GT(covered, 0);
  }
}

// 1x1 viewport: a triangle over the only centre covers it once; one beside it covers nothing.
TEST(HardCases, OneByOneViewport) {
  auto cfg = core_config(1, 1);
  const RenderResult r = render_window_triangles(
      {wtri(-100, -100, 100, -100, 0, 100), wtri(0.6, 0.6, 0.9, 0.6, 0.9, 0.9),
       wtri(0.5, 0.5, 1, 0.5, 0.5, 1)},  // centre on the bottom-left corner: inclusive edges
      cfg);
  EXPECT_EQ(r.fb.coverage[0], 2u);
  EXPECT_EQ(r.stats.raster.fragments, 2u);
  EXPECT_EQ(r.stats.setup.outside, 1u);
}

// Maximum-size viewports: 2^12 (default) rasterized whole, counting fragments without a
// framebuffer; 2^16 (g = 16) set up across the whole band, its corner pixels rasterized and
// depth evaluated at the four corners of the viewport.
TEST(HardCases, MaximumSizeViewport) {
  {
    PrecisionConfig p;  // v = 12
    const int n = 1 << p.max_viewport_bits;
    const double band = std::ldexp(1.0, p.guard_band_bits);
    const SetupConfig sc = setup_config(p, {0, 0, n, n});
    SetupStats ss;
    const auto st = setup_triangle(sc, wtri(band, -band, band, band, -band, band, 0, 1, 0.5f), ss);
    ASSERT_TRUE(st);
    EXPECT_EQ(st->bbox.width(), n);
    EXPECT_EQ(st->bbox.height(), n);
    std::vector<Quad> scratch;
    RasterStats rs;
    std::uint64_t bits = 0;
    rasterize_streamed(raster_config(p), *st, scratch, rs,
                       [&](const std::vector<Quad>& qs, const TileCounts&) {
                         for (const Quad& q : qs)
                           bits += std::uint64_t(__builtin_popcount(q.mask));
                       });
    EXPECT_EQ(bits, std::uint64_t(n) * n);
    EXPECT_EQ(rs.fragments, std::uint64_t(n) * n);
  }
  {
    PrecisionConfig p;
    p.guard_band_bits = 16;
    p.max_viewport_bits = 16;
    const int n = 1 << 16;
    const Budgets b = derive_budgets(p);
    EXPECT_LE(b.edge_value_bits, 64);
    EXPECT_LE(b.depth_eval_bits, 127);
    const double band = std::ldexp(1.0, p.guard_band_bits);
    const SetupConfig sc = setup_config(p, {0, 0, n, n});
    SetupStats ss;
    // Covers x + y >= 0: the whole 2^16 x 2^16 viewport, corners included.
    const WindowTriangle big = wtri(band, -band, band, band, -band, band, 0.0f, 1.0f, 0.25f);
    const auto st = setup_triangle(sc, big, ss);
    ASSERT_TRUE(st);
    EXPECT_EQ(st->bbox.width(), n);
    const DepthConfig dc = make_depth_config(p);
    const std::array<std::int64_t, 3> zv = {quantize_vertex_depth(0.0f, 32),
                                            quantize_vertex_depth(1.0f, 32),
                                            quantize_vertex_depth(0.25f, 32)};
    for (auto [px, py] : {std::pair{0, 0}, {n - 1, 0}, {0, n - 1}, {n - 1, n - 1}}) {
      const std::uint32_t d = depth_at(dc, st->depth, px, py, p.subpixel_bits);
      const auto ex =
          test::exact_depth(st->x, st->y, zv, sample_coord(px, 8), sample_coord(py, 8), 32);
      EXPECT_LE(std::llabs(std::int64_t(d) - test::oracle_unorm(ex, 24, true)), 1)
          << px << "," << py;
    }
    // A small triangle in the far corner, rasterized and checked against the oracle.
    const double e = n;
    // Small triangles in the far corner (vertices up to the band's edge, 2^16), rasterized and
    // checked against the oracle.
    EXPECT_GT(check_triangle(p, {0, 0, n, n}, wtri(e - 7.3, e - 9.1, e, e - 2, e - 1.7, e)), 10);
    EXPECT_GT(check_triangle(p, {n - 16, n - 16, n, n}, wtri(e - 15, e, e - 7, e - 15, e, e)), 50);
  }
}

// Tiny triangles between sample points: inside one pixel, clear of its centre. Those whose box
// holds no centre are dropped as outside; the others reach the walk and cover nothing.
TEST(HardCases, TinyTrianglesBetweenSamplesCoverNothing) {
  std::mt19937_64 rng(test::test_seed(1004));
  std::uniform_int_distribution<int> pix(0, 62);
  std::vector<WindowTriangle> off_box, in_box;
  for (int k = 0; k < 500; ++k) {
    const double x = pix(rng), y = pix(rng);
    // Box clear of the centre: in the upper-right quarter of the pixel.
    off_box.push_back(wtri(x + 0.6, y + 0.6, x + 0.95, y + 0.62, x + 0.7, y + 0.9));
    // Box around the centre, triangle below the line y = x - 0.1 (centre above it).
    in_box.push_back(wtri(x + 0.2, y + 0.1, x + 0.9, y + 0.1, x + 0.9, y + 0.8));
  }
  auto cfg = core_config(64, 64);
  const RenderResult a = render_window_triangles(off_box, cfg);
  EXPECT_EQ(a.stats.setup.triangles_in, off_box.size());
  EXPECT_EQ(a.stats.setup.outside, off_box.size());
  EXPECT_EQ(a.stats.raster.fragments, 0u);
  const RenderResult b = render_window_triangles(in_box, cfg);
  EXPECT_EQ(b.stats.setup.triangles_out, in_box.size());
  EXPECT_EQ(b.stats.raster.triangles, in_box.size());
  EXPECT_EQ(b.stats.raster.fragments, 0u);
  EXPECT_EQ(b.stats.raster.quads, 0u);
  for (std::uint32_t c : b.fb.coverage)
    ASSERT_EQ(c, 0u);
}

}  // namespace
}  // namespace fxr::hard
