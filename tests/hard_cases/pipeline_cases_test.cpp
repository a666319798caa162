// tests/hard_cases/pipeline_cases_test.cpp — hard cases through clip_triangle and the raster
// core: triangles crossing the near plane, vertices with w <= 0, NaN/Inf clip coordinates, a
// 1000-triangle fan around one vertex (watertight), perspective interpolation with a w ratio of
// 1e6, and depth at a far:near ratio of 1e7 (docs/hard-cases.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "common/blocks.hpp"
#include "common/seed.hpp"
#include "depth/depth_oracle.hpp"
#include "hard_cases/hard_util.hpp"

namespace fxr::hard {
namespace {

ClipVertex cv(double x, double y, double z, double w) {
  ClipVertex v;
  v.pos = {float(x), float(y), float(z), float(w)};
  return v;
}

ClipTriangle ctri(ClipVertex a, ClipVertex b, ClipVertex c) {
  ClipTriangle t;
  t.v = {a, b, c};
  return t;
}

ClipConfig clip_cfg(int w, int h) {
  ClipConfig c;
  c.viewport = {0, 0, w, h};
  return c;
}

// Every window vertex clip produces is inside the guard band, inside the depth range and has a
// finite 1/w > 0.
void expect_window_bounds(const std::vector<WindowTriangle>& out, const ClipConfig& cc) {
  const float band = float(std::ldexp(1.0, cc.guard_band_bits) - 1);
  for (const WindowTriangle& t : out) {
    for (const WindowVertex& v : t.v) {
      EXPECT_LE(std::fabs(v.x), band);
      EXPECT_LE(std::fabs(v.y), band);
      EXPECT_GE(v.z, 0.0f);
      EXPECT_LE(v.z, 1.0f);
      EXPECT_TRUE(std::isfinite(v.inv_w));
      EXPECT_GT(v.inv_w, 0.0f);
    }
  }
}

// A full-width quad at w = 1 with z = y - 0.5 crosses the near plane (z = -w) at NDC y = -0.5,
// window y = 16 of 64: rows 16..63 are covered exactly once, rows 0..15 not at all, and the
// stored depth is (y_ndc + 0.5) / 2 at each centre, within the model's 1 LSB (+1 for the FP32
// front end; the clipped vertices are exact floats here).
TEST(HardCases, QuadCrossingTheNearPlane) {
  const ClipConfig cc = clip_cfg(64, 64);
  auto v = [](double x, double y) { return cv(x, y, y - 0.5, 1.0); };
  const std::vector<ClipTriangle> tris = {ctri(v(-1, -1), v(1, -1), v(1, 1)),
                                          ctri(v(-1, -1), v(1, 1), v(-1, 1))};
  std::vector<WindowTriangle> out;
  ClipStats cs;
  for (const auto& t : tris)
    clip_triangle(cc, t, out, cs);
  EXPECT_EQ(cs.clipped, 2u);
  expect_window_bounds(out, cc);
  const RenderResult r = render_clip_triangles(tris, core_config(64, 64), cc);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const std::size_t i = r.fb.index(x, y);
      ASSERT_EQ(r.fb.coverage[i], y >= 16 ? 1u : 0u) << x << "," << y;
      if (y < 16) continue;
      const double yn = (y + 0.5) / 32.0 - 1.0;
      const double want = std::nearbyint((yn + 0.5) / 2.0 * double((1 << 24) - 1));
      EXPECT_LE(std::fabs(double(r.fb.depth.at(x, y)) - want), 2.0) << x << "," << y;
    }
  }
}

// Random perspective triangles with one or two vertices behind the near plane (some with
// w <= 0): window vertices within bounds, each triangle's clipped fan covers a pixel at most
// once, stored depth within [0, 2^24 - 1].
TEST(HardCases, RandomTrianglesCrossingNearAndBehindTheEye) {
  std::mt19937_64 rng(test::test_seed(2001));
  std::uniform_real_distribution<double> u(-1.0, 1.0), wd(0.1, 10.0);
  const ClipConfig cc = clip_cfg(64, 64);
  const auto cfg = core_config(64, 64);
  std::uint64_t produced = 0, culled = 0, nonpos_w = 0;
  for (int k = 0; k < 150; ++k) {
    std::array<ClipVertex, 3> vs;
    for (int i = 0; i < 3; ++i) {
      const bool behind = i < 1 + k % 2;  // 1 or 2 vertices in front of the eye / behind near
      double w = behind ? (k % 3 == 0 ? -wd(rng) : (k % 3 == 1 ? 0.0 : wd(rng) * 0.05)) : wd(rng);
      const double z = behind ? -std::fabs(w) - wd(rng) : u(rng) * w;
      if (w <= 0) ++nonpos_w;
      vs[i] = cv(u(rng) * 3 * std::fabs(w ? w : 1), u(rng) * 3 * std::fabs(w ? w : 1), z, w);
    }
    const ClipTriangle t = ctri(vs[0], vs[1], vs[2]);
    std::vector<WindowTriangle> out;
    ClipStats cs;
    clip_triangle(cc, t, out, cs);
    expect_window_bounds(out, cc);
    EXPECT_EQ(cs.triangles_in, cs.trivially_accepted + cs.clipped + cs.culled);
    produced += out.size();
    culled += cs.culled;
    const RenderResult r = render_clip_triangles({t}, cfg, cc);
    EXPECT_EQ(r.stats.clip.triangles_out, out.size());
    for (std::size_t i = 0; i < r.fb.coverage.size(); ++i) {
      ASSERT_LE(r.fb.coverage[i], 1u) << "triangle " << k;
      ASSERT_LE(r.fb.depth.data()[i], (1u << 24) - 1);
    }
  }
  std::printf("[hard] near/behind: %llu window triangles, %llu culled, %llu vertices w <= 0\n",
              (unsigned long long)produced, (unsigned long long)culled,
              (unsigned long long)nonpos_w);
  EXPECT_GT(produced, 0u);
  EXPECT_GT(nonpos_w, 0u);
}

// w <= 0 for every vertex: nothing is visible, culled and counted; w = 0 exactly and the
// all-zero vertex: clipped to w >= 2^-20 with finite window coordinates.
TEST(HardCases, VerticesBehindTheEye) {
  const ClipConfig cc = clip_cfg(64, 64);
  std::vector<WindowTriangle> out;
  ClipStats cs;
  clip_triangle(cc, ctri(cv(0, 0, 0, -1), cv(1, 0, 0, -1), cv(0, 1, 0, -2)), out, cs);
  clip_triangle(cc, ctri(cv(0, 0, 0, 0), cv(1, 0, 0, 0), cv(0, 1, 0, 0)), out, cs);
  EXPECT_EQ(cs.culled, 2u);
  EXPECT_TRUE(out.empty());
  clip_triangle(cc, ctri(cv(0, 0, 0, 0), cv(0.5, 0, 0, 1), cv(0, 0.5, 0, 1)), out, cs);
  clip_triangle(cc, ctri(cv(0.1, 0.1, 0.05, 0), cv(0.5, -0.5, 0, 1), cv(-0.5, 0.5, 0, 1)), out, cs);
  EXPECT_EQ(cs.triangles_in, 4u);
  EXPECT_EQ(cs.culled + cs.clipped, 4u);
  expect_window_bounds(out, cc);
  for (const auto& t : out)
    for (const auto& v : t.v)
      EXPECT_LE(v.inv_w, 0x1p20f * 1.0001f);
}

// NaN and Inf in any clip-space position component: rejected and counted, nothing produced.
TEST(HardCases, NonFiniteClipCoordinatesRejectedAndCounted) {
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(),
                       std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  std::vector<ClipTriangle> tris;
  for (float b : bad) {
    for (int vtx = 0; vtx < 3; ++vtx) {
      for (int comp = 0; comp < 4; ++comp) {
        ClipTriangle t = ctri(cv(-0.5, -0.5, 0, 1), cv(0.5, -0.5, 0, 1), cv(0, 0.5, 0, 1));
        t.v[vtx].pos[comp] = b;
        tris.push_back(t);
      }
    }
  }
  const std::size_t n_bad = tris.size();
  tris.push_back(ctri(cv(-0.5, -0.5, 0, 1), cv(0.5, -0.5, 0, 1), cv(0, 0.5, 0, 1)));
  tris.back().num_attributes = 4;
  tris.back().v[0].attr[0] = bad[0];  // a NaN attribute is not a position: defined colour
  const RenderResult r = render_clip_triangles(tris, core_config(64, 64), clip_cfg(64, 64));
  EXPECT_EQ(r.stats.clip.triangles_in, tris.size());
  EXPECT_EQ(r.stats.clip.rejected_nonfinite, n_bad);
  EXPECT_EQ(r.stats.clip.triangles_out, 1u);
  EXPECT_EQ(r.stats.setup.triangles_out, 1u);
  EXPECT_GT(r.stats.raster.fragments, 0u);
}

// A fan of 1000 triangles around a vertex that sits exactly on a pixel centre (it lies on all
// 1000 shared edges), with the spokes at 0, 45, 90, ... degrees through rows, columns and
// diagonals of centres: every centre well inside is covered exactly once, none outside, none
// twice — at S = 8 and S = 0 and for each tie rule that owns shared edges once.
TEST(HardCases, FanOfThousandTrianglesIsWatertight) {
  const int N = 1000;
  const double cx = 128.5, cy = 128.5, R = 100.0;
  for (int S : {8, 0}) {
    for (TieRule rule : {TieRule::TopLeft, TieRule::TopLeftYUp, TieRule::BottomRight}) {
      const double grid = std::ldexp(1.0, -S);
      std::vector<std::pair<double, double>> rim(N);
      for (int k = 0; k < N; ++k) {
        const double a = 2 * std::numbers::pi * k / N;
        double dx = std::nearbyint(R * std::cos(a) / grid) * grid;
        double dy = std::nearbyint(R * std::sin(a) / grid) * grid;
        if (k % 125 == 0) {  // axis and diagonal spokes: exact through pixel centres
          const int o = k / 125;
          const double sx[] = {1, 0.7, 0, -0.7, -1, -0.7, 0, 0.7};
          const double sy[] = {0, 0.7, 1, 0.7, 0, -0.7, -1, -0.7};
          dx = sx[o] * R;
          dy = sy[o] * R;
        }
        rim[k] = {cx + dx, cy + dy};
      }
      std::vector<WindowTriangle> tris;
      for (int k = 0; k < N; ++k) {
        const auto [x1, y1] = rim[k];
        const auto [x2, y2] = rim[(k + 1) % N];
        tris.push_back(wtri(cx, cy, x1, y1, x2, y2));
      }
      auto cfg = core_config(256, 256);
      cfg.precision.subpixel_bits = S;
      cfg.precision.tie_rule = rule;
      const RenderResult r = render_window_triangles(tris, cfg);
      const double r_in = R * 0.7 - 1.0;  // inside the 45-degree chords and the snapped rim
      int inner = 0;
      for (int y = 0; y < 256; ++y) {
        for (int x = 0; x < 256; ++x) {
          const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
          const std::uint32_t c = r.fb.coverage[r.fb.index(x, y)];
          ASSERT_LE(c, 1u) << "pixel " << x << "," << y << " S=" << S << " " << name(rule);
          if (d < r_in) {
            ASSERT_EQ(c, 1u) << "hole at " << x << "," << y << " S=" << S << " " << name(rule);
            ++inner;
          }
          if (d > R + 1.0) {
            ASSERT_EQ(c, 0u) << x << "," << y;
          }
        }
      }
      EXPECT_EQ(r.fb.coverage[r.fb.index(128, 128)], 1u);  // the shared vertex's own centre
      EXPECT_EQ(r.stats.setup.triangles_out + r.stats.setup.zero_area + r.stats.setup.outside,
                std::uint64_t(N));
      EXPECT_GT(inner, 10000);
    }
  }
}

// Perspective interpolation with a w ratio of 1e6 between vertices: barycentrics sum to exactly
// 2^BF and lie in [0, 2^BF], every attribute stays within its vertices' range (s15.AF), and
// through clip + RasterCore every RGBA8 channel stays within the vertices' 8-bit range.
TEST(HardCases, PerspectiveWithWRatioOfAMillion) {
  std::mt19937_64 rng(test::test_seed(2002));
  std::uniform_real_distribution<double> pos(0.0, 64.0), val(-4.0, 4.0);
  PrecisionConfig p;
  const SetupConfig sc = setup_config(p, {0, 0, 64, 64});
  const Interpolator ip = test::make_interpolator(p);
  std::uint64_t samples = 0;
  for (int k = 0; k < 60; ++k) {
    WindowTriangle t = wtri(pos(rng), pos(rng), pos(rng), pos(rng), pos(rng), pos(rng));
    const float ws[3] = {1.0f, 1e6f, k % 2 ? 1e3f : 1e6f};
    t.num_attributes = 8;
    for (int i = 0; i < 3; ++i) {
      t.v[(i + k) % 3].inv_w = 1.0f / ws[i];
      for (int c = 0; c < 8; ++c)
        t.v[i].attr[c] = float(val(rng));
    }
    SetupStats ss;
    const auto st = setup_triangle(sc, t, ss);
    if (!st) continue;
    std::vector<Quad> quads;
    RasterStats rs;
    rasterize(raster_config(p), *st, quads, rs);
    InterpStats is;
    for (const auto& [px, py] : quad_pixels(quads)) {
      const auto b = ip.barycentrics(*st, px, py, is);
      ASSERT_EQ(b[0] + b[1] + b[2], std::int64_t(1) << p.bary_frac_bits);
      for (auto l : b) {
        ASSERT_GE(l, 0);
        ASSERT_LE(l, std::int64_t(1) << p.bary_frac_bits);
      }
      std::array<std::int32_t, kMaxAttributes> a{};
      ip.attributes(*st, b, a);
      for (int c = 0; c < 8; ++c) {
        const auto [lo, hi] = std::minmax({st->attr[0][c], st->attr[1][c], st->attr[2][c]});
        ASSERT_GE(a[c], lo) << "channel " << c;
        ASSERT_LE(a[c], hi) << "channel " << c;
      }
      ++samples;
    }
  }
  std::printf("[hard] w ratio 1e6: %llu samples within the vertex range\n",
              (unsigned long long)samples);
  EXPECT_GT(samples, 1000u);

  // Through clip: positions scaled by w, colours k/255 so the 8-bit range is exact.
  std::vector<ClipTriangle> tris;
  std::uniform_int_distribution<int> c8(0, 255);
  std::uniform_real_distribution<double> ndc(-1.0, 1.0);
  for (int k = 0; k < 30; ++k) {
    ClipTriangle t;
    t.num_attributes = 4;
    const double ws[3] = {1.0, 1e6, 1e3};
    for (int i = 0; i < 3; ++i) {
      const double w = ws[(i + k) % 3];
      t.v[i] = cv(ndc(rng) * w, ndc(rng) * w, 0.0, w);
      for (int c = 0; c < 4; ++c)
        t.v[i].attr[c] = float(c8(rng)) / 255.0f;
    }
    tris.push_back(t);
  }
  for (const ClipTriangle& t : tris) {
    const RenderResult r = render_clip_triangles({t}, core_config(64, 64), clip_cfg(64, 64));
    for (std::size_t i = 0; i < r.fb.coverage.size(); ++i) {
      if (!r.fb.coverage[i]) continue;
      for (int c = 0; c < 4; ++c) {
        const auto [lo, hi] = std::minmax({t.v[0].attr[c], t.v[1].attr[c], t.v[2].attr[c]});
        ASSERT_GE(r.fb.color[i][c], int(std::lround(lo * 255))) << "channel " << c;
        ASSERT_LE(r.fb.color[i][c], int(std::lround(hi * 255))) << "channel " << c;
      }
    }
  }
}

// far : near = 1e7 (n = 0.01, f = 1e5). (a) Along the ray through one pixel centre, fronto-
// parallel triangles at 2000 log-spaced eye distances: the stored D24 depth never decreases
// with distance and is within 1 LSB of the exact rounding of the vertex depth (u0.32).
// (b) One triangle receding from 1.01 n to 0.99 f through clip (D24 and D32F): along every
// column the stored depth never decreases with the eye distance (upwards) and stays within the
// vertices' depth range.
TEST(HardCases, DepthAtFarNearRatioTenMillion) {
  const double n = 0.01, f = 1e5;
  auto window_z = [&](double d) { return f * (d - n) / ((f - n) * d); };  // GL, range [0, 1]
  {
    auto cfg = core_config(8, 8);
    std::uint32_t prev = 0;
    int distinct = 0;
    for (int k = 0; k < 2000; ++k) {
      const double d = n * std::pow(f / n, k / 1999.0);
      const float z = float(window_z(d));
      const RenderResult r = render_window_triangles({wtri(-4, -4, 12, -4, 4, 12, z, z, z)}, cfg);
      const std::uint32_t s = r.fb.depth.at(3, 3);
      ASSERT_EQ(r.fb.coverage[r.fb.index(3, 3)], 1u);
      ASSERT_GE(s, prev) << "depth decreased at eye distance " << d;
      if (s != prev) ++distinct;
      prev = s;
      const std::int64_t zv = quantize_vertex_depth(z, 32);
      const std::int64_t want = std::int64_t(
          test::oracle_div(test::i128(zv) * ((1 << 24) - 1), test::i128(1) << 32, true));
      ASSERT_LE(std::llabs(std::int64_t(s) - want), 1);
    }
    std::printf("[hard] f:n 1e7 ray: %d distinct D24 values over 2000 distances\n", distinct);
    EXPECT_GT(distinct, 500);
  }
  for (DepthFormat fmt : {DepthFormat::D24, DepthFormat::D32F}) {
    const double A = -(f + n) / (f - n), B = -2 * f * n / (f - n);
    auto eye = [&](double x, double y, double d) { return cv(x, y, A * -d + B, d); };
    const double d0 = 1.01 * n, d1 = 0.99 * f;
    const ClipTriangle t =
        ctri(eye(0, -0.5 * d0, d0), eye(0.5 * d1, 0.5 * d1, d1), eye(-0.5 * d1, 0.5 * d1, d1));
    auto cfg = core_config(64, 64);
    cfg.precision.depth_format = fmt;
    ClipConfig cc = clip_cfg(64, 64);
    const RenderResult r = render_clip_triangles({t}, cfg, cc);
    std::vector<WindowTriangle> out;
    ClipStats cs;
    clip_triangle(cc, t, out, cs);
    ASSERT_EQ(out.size(), 1u);
    const std::uint32_t zlo = depth_from_double(fmt, fxp::Quant::RndConv, out[0].v[0].z);
    const std::uint32_t zhi = depth_from_double(fmt, fxp::Quant::RndConv, out[0].v[1].z);
    int rows = 0;
    for (int x = 0; x < 64; ++x) {
      std::uint32_t prev = 0;
      for (int y = 0; y < 64; ++y) {
        if (!r.fb.coverage[r.fb.index(x, y)]) continue;
        const std::uint32_t s = r.fb.depth.at(x, y);
        ASSERT_GE(s, prev) << name(fmt) << " column " << x << " row " << y;
        ASSERT_GE(s + 1, zlo);
        ASSERT_LE(s, zhi + 1);
        prev = s;
        ++rows;
      }
    }
    EXPECT_GT(rows, 400);
  }
}

}  // namespace
}  // namespace fxr::hard
