// The edge budget driven to its limit. At the widest accepted configuration (S = 16, g = 13,
// v = 12: 64-bit edge values) triangles with vertices at the guard band, |x| = 2^13 px, are
// rasterized with the probed walk; every edge value the int64 datapath computes is recomputed
// in __int128 from the triangle's coefficients and must be equal (no wrap-around) and within
// 2^(edge_value_bits - 1). The same at the default S = 8 (48-bit values: the range check bites
// there). Setup's coefficients stay within their widths. derive_budgets refuses g = 14 with
// S = 16, naming precision.subpixel_bits. The lone-quad datapath (quad_coverage) is checked at
// the same triangles, at quads anywhere in the 4096^2 viewport.
#include <gtest/gtest.h>

#include <cstdlib>

#include "setup/setup_test_util.hpp"

namespace fxr::test {
namespace {

struct ProbeCheck {
  int bits = 0;
  long samples = 0, errors = 0;
  int max_bits = 0;  // bit length of the largest |value| seen
};

// Rasterizes with the probe and checks each value; also checks walk == brute force.
void probe_triangle(const Ctx& ctx, const SetupTriangle& t, ProbeCheck& pc) {
  const i128 lim = i128(1) << (pc.bits - 1);
  EdgeProbe probe = [&](const EdgeSample& s) {
    const EdgeEq& e = t.edge[s.edge];
    const i128 exact = i128(e.a) * s.x + i128(e.b) * s.y + e.c - e.bias;
    ++pc.samples;
    const i128 mag = exact < 0 ? -exact : exact;
    pc.max_bits = std::max(pc.max_bits, fxp::bit_length(fxp::u128(mag)));
    if (exact != s.value || exact < -lim || exact >= lim) {
      if (++pc.errors <= 5) {
        ADD_FAILURE() << "edge " << s.edge << " at (" << s.x << ", " << s.y << "): int64 "
                      << s.value << ", exact " << fxp::to_string(exact);
      }
    }
  };
  std::vector<Quad> walk, brute;
  RasterStats rs;
  rasterize_probed(ctx.raster, t, walk, rs, probe);
  if (std::int64_t(t.bbox.width()) * t.bbox.height() > (1 << 16)) return;  // oracle too slow
  rasterize_brute_force(ctx.raster, t, brute);
  std::uint64_t n = 0;
  for (const Quad& q : brute)
    n += unsigned(std::popcount(unsigned(q.mask)));
  EXPECT_EQ(rs.fragments, n);
  EXPECT_EQ(rs.quads, brute.size());
}

// fxr::quad_coverage (the quad datapath on its own, as the coverage unit's vectors and the RTL use
// it) at quads anywhere in the max viewport, its corners included, against the sample test in
// __int128 with no bounding box.
void check_quad_coverage(const Ctx& ctx, const SetupTriangle& t, std::mt19937_64& rng,
                         long& quads) {
  const int S = ctx.raster.subpixel_bits, V = 1 << ctx.setup.precision.max_viewport_bits;
  auto covered = [&](int px, int py) {
    const i128 x = (i128(px) << (S + 1)) + (i128(1) << S),
               y = (i128(py) << (S + 1)) + (i128(1) << S);
    for (const EdgeEq& e : t.edge)
      if (i128(e.a) * x + i128(e.b) * y + e.c < e.bias) return false;
    return true;
  };
  for (int q = 0; q < 36; ++q) {
    int qx = int(rng() % unsigned(V)) & ~1, qy = int(rng() % unsigned(V)) & ~1;
    if (q < 4) {
      qx = q & 1 ? V - 2 : 0;
      qy = q & 2 ? V - 2 : 0;
    }
    unsigned want = 0;
    for (unsigned bit = 0; bit < 4; ++bit)
      want |= unsigned(covered(qx + int(bit & 1), qy + int(bit >> 1))) << bit;
    ASSERT_EQ(quad_coverage(t.edge, qx, qy, S), want) << "quad " << qx << "," << qy;
    ++quads;
  }
}

void check_setup_widths(const Ctx& ctx, const SetupTriangle& t) {
  const Budgets& b = ctx.setup.budgets;
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(fxp::fits(t.x[i], b.coord_bits, true));
    EXPECT_TRUE(fxp::fits(t.y[i], b.coord_bits, true));
    EXPECT_TRUE(fxp::fits(t.edge[i].a, b.edge_coef_bits, true));
    EXPECT_TRUE(fxp::fits(t.edge[i].b, b.edge_coef_bits, true));
    EXPECT_TRUE(fxp::fits(t.edge[i].c, b.edge_value_bits, true));
  }
  EXPECT_TRUE(fxp::fits(t.area2, b.edge_value_bits, true));
}

// Extreme vertices: the corners and edge midpoints of the guard-band square, |x| = 2^13 px
// (accepted: |X| = 2^(g+S+1)), and points a subpixel inside.
std::vector<std::array<float, 2>> extreme_points() {
  const float L = 8192.0f, l = 8191.984375f;  // 2^13 and 2^13 - 2^-6
  return {{-L, -L}, {L, -L}, {L, L}, {-L, L}, {-l, -L},   {L, -l},       {l, L},       {-L, l},
          {0, -L},  {L, 0},  {0, L}, {-L, 0}, {-l, 7.5f}, {4095.5f, -L}, {-L, 4095.5f}};
}

void run_limit(int S, int seed_offset, long& total_samples, int& max_bits) {
  std::mt19937_64 rng(test_seed(9000 + seed_offset));
  const auto pts = extreme_points();
  const std::vector<std::vector<int>> lists{{1024, 128, 16, 2}, {64, 16, 4}, {1024}, {8}};
  // Small scissors at the far corner, the origin and in between: tile corners far from the
  // vertices, with few pixels; plus the full viewport for a few triangles.
  const std::vector<Rect> scissors{{3968, 3968, 4096, 4096}, {0, 0, 128, 128},
                                   {4000, 0, 4096, 96},      {0, 4000, 96, 4096},
                                   {2000, 2040, 2100, 2100}, {0, 0, 4096, 4096}};
  ProbeCheck pc;
  long kept = 0, quads = 0;
  for (int n = 0; n < 400; ++n) {
    const bool full = n % 100 == 0;
    const TieRule rule = kAllRules[rng() % 5];
    const std::vector<int>& levels = full ? lists[1] : lists[rng() % lists.size()];
    const Rect scissor = full ? scissors.back() : scissors[rng() % (scissors.size() - 1)];
    const Ctx ctx = make_ctx(ctx_precision(S, rule, levels), Rect{0, 0, 4096, 4096}, scissor);
    pc.bits = ctx.setup.budgets.edge_value_bits;
    WindowTriangle w;
    for (int i = 0; i < 3; ++i) {
      const auto& p = pts[rng() % pts.size()];
      w.v[i].x = p[0];
      w.v[i].y = p[1];
    }
    if (rng() % 2) {  // one vertex inside the viewport: edges cross the scissor windows
      w.v[rng() % 3].x = float(rng() % 4096) + 0.25f;
      w.v[rng() % 3].y = float(rng() % 4096) + 0.75f;
    }
    SetupStats ss;
    auto t = setup_triangle(ctx.setup, w, ss);
    EXPECT_EQ(ss.rejected_range, 0u);
    if (!t) continue;
    ++kept;
    check_setup_widths(ctx, *t);
    probe_triangle(ctx, *t, pc);
    check_quad_coverage(ctx, *t, rng, quads);
  }
  EXPECT_EQ(pc.errors, 0);
  EXPECT_GT(kept, 200);
  std::printf(
      "S=%d: %ld edge values checked, largest |E| has %d bits (budget %d signed); %ld lone quads "
      "(quad_coverage) equal the 128-bit sample test\n",
      S, pc.samples, pc.max_bits, pc.bits, quads);
  total_samples += pc.samples;
  max_bits = pc.max_bits;
}

TEST(BudgetLimit, WidestConfigurationEveryEdgeValueExact) {
  long samples = 0;
  int max_bits = 0;
  run_limit(16, 16, samples, max_bits);
  EXPECT_GT(samples, 100000);
  EXPECT_GE(max_bits, 61) << "the extreme triangles should come near the 64-bit budget";
}

TEST(BudgetLimit, DefaultConfigurationEveryEdgeValueInRange) {
  long samples = 0;
  int max_bits = 0;
  run_limit(8, 8, samples, max_bits);
  EXPECT_GE(max_bits, 45) << "the extreme triangles should come near the 48-bit budget";
}

TEST(BudgetLimit, RefusesGuardBand14WithSubpixel16) {
  PrecisionConfig p;
  p.subpixel_bits = 16;
  p.guard_band_bits = 14;
  try {
    derive_budgets(p);
    FAIL() << "S=16, g=14 accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "precision.subpixel_bits");
    EXPECT_NE(std::string(e.what()).find("precision.subpixel_bits"), std::string::npos);
  }
}

}  // namespace
}  // namespace fxr::test
