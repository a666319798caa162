// Triangle setup, one property at a time, against hand-derived values: snapping and its
// rounding, the guard-band range check, zero area, culling for every cull mode and winding
// convention, counter-clockwise reordering (with depth, attributes and 1/w following their
// vertex), edge coefficients and tie bias per rule, the bounding box (exact floor/ceil near
// negative coordinates, viewport, scissor and 2^v clamps), attribute and 1/w formats, stats.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "fxr/depth/depth.hpp"
#include "setup/setup_test_util.hpp"

namespace fxr::test {
namespace {

WindowTriangle tri(float x0, float y0, float x1, float y1, float x2, float y2) {
  WindowTriangle w;
  w.v[0].x = x0;
  w.v[0].y = y0;
  w.v[1].x = x1;
  w.v[1].y = y1;
  w.v[2].x = x2;
  w.v[2].y = y2;
  return w;
}

TEST(Snap, RoundsTheScaledValueThenDoubles) {
  using fxp::Quant;
  // 2 * round(v * 2^S), hand-computed.
  EXPECT_EQ(snap_coordinate(1.5f, 0, Quant::RndConv), 4);    // round(1.5) = 2 (even)
  EXPECT_EQ(snap_coordinate(2.5f, 0, Quant::RndConv), 4);    // round(2.5) = 2 (even)
  EXPECT_EQ(snap_coordinate(-1.5f, 0, Quant::RndConv), -4);  // round(-1.5) = -2
  EXPECT_EQ(snap_coordinate(0.3f, 2, Quant::RndConv), 2);    // 1.2 -> 1
  EXPECT_EQ(snap_coordinate(-1.25f, 1, Quant::Trn), -6);     // floor(-2.5) = -3
  EXPECT_EQ(snap_coordinate(-1.25f, 1, Quant::Rnd), -4);     // half up: -2
  EXPECT_EQ(snap_coordinate(8191.5f, 16, Quant::RndConv), 2 * 536838144LL);  // exact
  EXPECT_EQ(snap_coordinate(0.5f, 0, Quant::RndInf), 2);  // half away from zero: 1
}

TEST(Setup, GuardBandRangeIsChecked) {
  Ctx c = make_ctx(8, TieRule::TopLeft, Rect{0, 0, 64, 64});
  SetupStats st;
  // |X| = 2^(g+S+1) exactly (x = 2^13 px) is accepted; one subpixel more is not.
  EXPECT_TRUE(setup_triangle(c.setup, tri(-8192, -8192, 8192, -8192, 0, 8192), st));
  EXPECT_FALSE(setup_triangle(c.setup, tri(-8192.00390625f, 0, 10, 0, 0, 10), st));
  EXPECT_FALSE(setup_triangle(c.setup, tri(0, 0, 10, 1e30f, 0, 10), st));
  EXPECT_FALSE(
      setup_triangle(c.setup, tri(0, 0, 10, 0, std::numeric_limits<float>::quiet_NaN(), 10), st));
  EXPECT_FALSE(
      setup_triangle(c.setup, tri(0, 0, std::numeric_limits<float>::infinity(), 0, 0, 10), st));
  EXPECT_EQ(st.triangles_in, 5u);
  EXPECT_EQ(st.rejected_range, 4u);
  EXPECT_EQ(st.triangles_out, 1u);
}

TEST(Setup, ConfigurationIsBuiltFromDerivedBudgets) {
  // The budgets must be those of the precision block: anything else is a caller's bug.
  PrecisionConfig p;
  PrecisionConfig q = p;
  q.subpixel_bits = 4;
  const Rect vp{0, 0, 64, 64};
  EXPECT_NO_THROW(make_setup_config(p, derive_budgets(p), vp));
  EXPECT_THROW(make_setup_config(p, derive_budgets(q), vp), InternalError);
  EXPECT_THROW(make_setup_config(p, Budgets{}, vp), InternalError);
  EXPECT_THROW(make_raster_config(p, derive_budgets(q)), InternalError);
  // A viewport beyond 2^max_viewport_bits or empty is bad input, named.
  try {
    make_setup_config(p, derive_budgets(p), Rect{0, 0, 4097, 64});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "viewport");
  }
  EXPECT_THROW(make_setup_config(p, derive_budgets(p), Rect{5, 5, 5, 9}), ConfigError);
}

TEST(Setup, ZeroArea) {
  Ctx c = make_ctx(0, TieRule::TopLeft, Rect{0, 0, 64, 64});
  SetupStats st;
  EXPECT_FALSE(setup_triangle(c.setup, tri(1, 1, 5, 5, 9, 9), st));  // collinear
  // Distinct in FP32, equal after snapping to whole pixels (S = 0).
  EXPECT_FALSE(setup_triangle(c.setup, tri(3.1f, 3.2f, 3.3f, 2.9f, 20, 20), st));
  EXPECT_EQ(st.zero_area, 2u);
  const Ctx c4 = make_ctx(4, TieRule::TopLeft, Rect{0, 0, 64, 64});  // at S = 4 it survives
  EXPECT_TRUE(setup_triangle(c4.setup, tri(3.1f, 3.2f, 3.3f, 2.9f, 20, 20), st));
}

TEST(Setup, CullingForEveryModeAndWinding) {
  const WindowTriangle ccw = tri(2, 2, 30, 4, 10, 25), cw = tri(2, 2, 10, 25, 30, 4);
  struct Row {
    CullMode cull;
    bool front_ccw;
    bool keep_ccw, keep_cw;  // hand table: front = (ccw == front_ccw)
  };
  const Row rows[] = {
      {CullMode::None, true, true, true},   {CullMode::None, false, true, true},
      {CullMode::Back, true, true, false},  {CullMode::Back, false, false, true},
      {CullMode::Front, true, false, true}, {CullMode::Front, false, true, false},
  };
  for (const Row& r : rows) {
    const Ctx c = make_ctx(ctx_precision(8, TieRule::TopLeft), Rect{0, 0, 64, 64}, std::nullopt,
                           r.cull, r.front_ccw);
    SetupStats st;
    auto a = setup_triangle(c.setup, ccw, st);
    auto b = setup_triangle(c.setup, cw, st);
    EXPECT_EQ(bool(a), r.keep_ccw) << name(r.cull) << " front_ccw=" << r.front_ccw;
    EXPECT_EQ(bool(b), r.keep_cw) << name(r.cull) << " front_ccw=" << r.front_ccw;
    if (a) {
      EXPECT_EQ(a->front_facing, r.front_ccw);
    }
    if (b) {
      EXPECT_EQ(b->front_facing, !r.front_ccw);
    }
    EXPECT_EQ(st.culled, std::uint64_t(!r.keep_ccw + !r.keep_cw));
  }
}

// Attributes in s15.AF: round half to even from the float's exact value, saturate, NaN 0, for
// every AF; the oracle is the fixed-point library's general conversion (fxp::from_double with
// the format's RndConv and Sat), over random magnitudes, exact halves of the last place, the
// saturation bounds and their neighbours, zeros, infinities and NaN. Both datapaths: the
// scalar one (FXR_SCALAR) and, on a CPU with AVX-512, the vector lanes (SetupConfig::lanes),
// with every channel count 0..16 (the lanes' masked tail: channels from the count on stay 0).
class SetupAttributes : public ::testing::TestWithParam<bool> {};

TEST_P(SetupAttributes, AreTheFixedPointLibrarysConversion) {
  const bool scalar = GetParam();
  std::mt19937_64 rng(test_seed(0xA77Bu));
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> expo(-30, 40);
  int compared = 0;
  for (int af = 4; af <= 16; ++af) {
    PrecisionConfig p = ctx_precision(8, TieRule::TopLeft);
    p.attr_frac_bits = af;
    if (scalar) setenv("FXR_SCALAR", "1", 1);
    const Ctx c = make_ctx(p, Rect{0, 0, 64, 64});
    if (scalar) {
      unsetenv("FXR_SCALAR");
      ASSERT_FALSE(c.setup.lanes);
    } else if (!c.setup.lanes) {
      GTEST_SKIP() << "no lanes (no AVX-512, or FXR_SCALAR set): the scalar run covers it";
    }
    const fxp::Format s15{16 + af, af, true, fxp::Quant::RndConv, fxp::Overflow::Sat};
    const float top = std::ldexp(1.0f, 15);
    const float ulp = std::ldexp(1.0f, -af);
    const std::vector<float> edges{0.0f,
                                   -0.0f,
                                   top,
                                   -top,
                                   top - ulp,
                                   top - ulp / 2,
                                   -top - ulp / 2,
                                   -top + ulp / 2,
                                   std::nextafter(top, 0.0f),
                                   std::nextafter(-top, 0.0f),
                                   std::numeric_limits<float>::infinity(),
                                   -std::numeric_limits<float>::infinity(),
                                   std::numeric_limits<float>::quiet_NaN(),
                                   std::numeric_limits<float>::denorm_min(),
                                   std::numeric_limits<float>::max(),
                                   -std::numeric_limits<float>::max()};
    for (int round = 0; round < 300; ++round) {
      WindowTriangle w = tri(2, 2, 30, 4, 10, 25);
      w.num_attributes = kMaxAttributes;
      std::array<float, kMaxAttributes> vals{};
      for (int k = 0; k < kMaxAttributes; ++k) {
        const int pick = (round * kMaxAttributes + k) % 4;
        if (round < int(edges.size()) && k == 0) {
          vals[std::size_t(k)] = edges[std::size_t(round)];
        } else if (pick == 0) {  // an odd multiple of half the last place: a tie
          const std::int64_t n = std::int64_t(unit(rng) * 1e6f);
          vals[std::size_t(k)] = float(2 * n + 1) * (ulp / 2);
        } else {
          vals[std::size_t(k)] = std::ldexp(unit(rng), expo(rng));
        }
      }
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < kMaxAttributes; ++k)
          w.v[i].attr[std::size_t(k)] = vals[std::size_t(k)];
      // Every count in turn (all sixteen in most rounds, so that each value is compared).
      const int n = round % 3 == 0 ? (round / 3) % (kMaxAttributes + 1) : kMaxAttributes;
      w.num_attributes = n;
      SetupStats st;
      const auto t = setup_triangle(c.setup, w, st);
      ASSERT_TRUE(t);
      for (int k = 0; k < kMaxAttributes; ++k) {
        const float v = vals[std::size_t(k)];
        const std::int32_t want = k >= n          ? 0
                                  : std::isnan(v) ? 0
                                  : std::isinf(v)
                                      ? std::int32_t(std::signbit(v) ? s15.min() : s15.max())
                                      : std::int32_t(fxp::from_double(double(v), s15));
        for (int i = 0; i < 3; ++i)
          ASSERT_EQ(t->attr[std::size_t(i)][std::size_t(k)], want)
              << "AF " << af << " value " << v << " channel " << k << " of " << n;
        compared += k < n;
      }
    }
  }
  EXPECT_GT(compared, 13 * 200 * kMaxAttributes);
}

INSTANTIATE_TEST_SUITE_P(Datapaths, SetupAttributes, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return std::string(i.param ? "Scalar" : "Lanes");
                         });

TEST(Setup, ClockwiseInputIsReorderedWithItsVertexData) {
  Ctx c = make_ctx(8, TieRule::TopLeft, Rect{0, 0, 64, 64});
  WindowTriangle w = tri(2, 2, 10, 25, 30, 4);  // clockwise
  w.num_attributes = 2;
  for (int i = 0; i < 3; ++i) {
    w.v[i].z = 0.25f * float(i + 1);
    w.v[i].inv_w = 1.0f / float(1 << i);
    w.v[i].attr[0] = float(i);
    w.v[i].attr[1] = -float(i) / 4;
  }
  w.id = 17;
  w.flat_rgba = {1, 2, 3, 4};
  SetupStats st;
  auto t = setup_triangle(c.setup, w, st);
  ASSERT_TRUE(t);
  // Stored order is input (0, 2, 1); internal units are 2^-(S+1) = 1/512 px.
  EXPECT_EQ(t->x, (std::array<std::int64_t, 3>{2 * 512, 30 * 512, 10 * 512}));
  EXPECT_EQ(t->y, (std::array<std::int64_t, 3>{2 * 512, 4 * 512, 25 * 512}));
  const i128 area =
      i128(t->x[1] - t->x[0]) * (t->y[2] - t->y[0]) - i128(t->x[2] - t->x[0]) * (t->y[1] - t->y[0]);
  EXPECT_EQ(i128(t->area2), area);
  EXPECT_EQ(t->area2, 512LL * 512 * (28 * 23 - 8 * 2));
  EXPECT_EQ(t->attr[1][0], 2 << 16);  // vertex 2's attributes now at index 1
  EXPECT_EQ(t->attr[1][1], -(2 << 16) / 4);
  EXPECT_EQ(t->attr[2][0], 1 << 16);
  // 1/w = {1, 1/2, 1/4}, max 1 = 0.5 * 2^1: q = inv_w * 2^(QF-1), reordered.
  EXPECT_EQ(t->q, (std::array<std::int64_t, 3>{1LL << 29, 1LL << 27, 1LL << 28}));
  // Depth follows: 0.25 is vertex 0's; z = 0.25 as u0.32 is 2^30; D24 scale (2^24 - 1) and
  // P = g + S + 3 + k = 28 fraction bits: zmin = (2^24 - 1) * 2^30 * 2^(28 - 32).
  EXPECT_EQ(t->depth.zmin, i128((1 << 24) - 1) << 26);
  EXPECT_EQ(t->depth.zmax, i128((1 << 24) - 1) * (3LL << 26));
  const std::array<std::int64_t, 3> zv{quantize_vertex_depth(0.25f, 32),
                                       quantize_vertex_depth(0.75f, 32),
                                       quantize_vertex_depth(0.5f, 32)};
  const DepthPlane want =
      make_depth_plane(c.setup.budgets, c.setup.precision, t->x, t->y, zv, t->area2);
  EXPECT_EQ(t->depth.dzdx, want.dzdx);
  EXPECT_EQ(t->depth.dzdy, want.dzdy);
  EXPECT_EQ(t->depth.z0, want.z0);
  EXPECT_EQ(t->id, 17u);
  EXPECT_EQ(t->flat_rgba, (std::array<std::uint8_t, 4>{1, 2, 3, 4}));
  EXPECT_EQ(t->num_attributes, 2);
  EXPECT_FALSE(t->front_facing);  // clockwise with front_ccw
}

// Edge i runs from vertex i+1 to vertex i+2: E_i(v_i) = area2, E_i = 0 on its end points.
TEST(Setup, EdgeEquationsAndBiasPerRule) {
  // (0,0), (4,0), (0,4) px at S = 0 (internal = 2x): the hypotenuse (edge 0) is a right edge,
  // edge 1 (v2 -> v0) a left edge, edge 2 (v0 -> v1) the bottom edge.
  // (0,0), (4,4), (0,4): edge 0 the top edge, edge 1 a left edge, edge 2 a right edge.
  struct Case {
    WindowTriangle t;
    std::array<std::int64_t, 3> a, b, c;
    // bias per rule: top_left, top_left_yup, bottom_right, all_inclusive, all_exclusive
    std::array<std::array<std::int64_t, 3>, 5> bias;
  };
  const Case cases[] = {
      {tri(0, 0, 4, 0, 0, 4),
       {-8, 8, 0},
       {-8, 0, 8},
       {64, 0, 0},
       {{{1, 0, 0}, {1, 0, 1}, {0, 1, 1}, {0, 0, 0}, {1, 1, 1}}}},
      {tri(0, 0, 4, 4, 0, 4),
       {0, 8, -8},
       {-8, 0, 8},
       {64, 0, 0},
       {{{1, 0, 1}, {0, 0, 1}, {0, 1, 0}, {0, 0, 0}, {1, 1, 1}}}},
  };
  for (const Case& k : cases) {
    for (std::size_t r = 0; r < kAllRules.size(); ++r) {
      Ctx c = make_ctx(0, kAllRules[r], Rect{0, 0, 8, 8});
      SetupStats st;
      auto t = setup_triangle(c.setup, k.t, st);
      ASSERT_TRUE(t);
      EXPECT_EQ(t->area2, 64);
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(t->edge[i].a, k.a[i]) << i;
        EXPECT_EQ(t->edge[i].b, k.b[i]) << i;
        EXPECT_EQ(t->edge[i].c, k.c[i]) << i;
        EXPECT_EQ(t->edge[i].bias, k.bias[r][i]) << "edge " << i << ", rule " << name(kAllRules[r]);
        EXPECT_EQ(t->edge[i].eval(t->x[i], t->y[i]), t->area2);
        EXPECT_EQ(t->edge[i].eval(t->x[(i + 1) % 3], t->y[(i + 1) % 3]), 0);
        EXPECT_EQ(t->edge[i].eval(t->x[(i + 2) % 3], t->y[(i + 2) % 3]), 0);
      }
    }
  }
}

TEST(Setup, BoundingBoxIsThePixelsWhoseCentreCanBeInside) {
  // S = 2: one pixel = 8 internal units, pixel p's centre at 8p + 4.
  Ctx c = make_ctx(2, TieRule::TopLeft, Rect{0, 0, 64, 64});
  SetupStats st;
  // x in [1.25, 3.5]: centres 1.5, 2.5, 3.5 -> [1, 4). y in [1.5, 6.25]: centres 1.5 .. 5.5.
  auto t = setup_triangle(c.setup, tri(1.25f, 1.5f, 3.5f, 2, 2, 6.25f), st);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->bbox.x0, 1);
  EXPECT_EQ(t->bbox.x1, 4);
  EXPECT_EQ(t->bbox.y0, 1);
  EXPECT_EQ(t->bbox.y1, 6);
  // Entirely left of pixel 0's centre (max x = 0.25 px < 0.5): floor((2 - 4) / 8) = -1, so the
  // box is empty (a truncating division would give pixel 0).
  EXPECT_FALSE(setup_triangle(c.setup, tri(-3, 1, 0.25f, 2, -1, 6), st));
  EXPECT_EQ(st.outside, 1u);
  // Reaching pixel 0's centre exactly: x in [-3, 0.5] -> [0, 1).
  t = setup_triangle(c.setup, tri(-3, 1, 0.5f, 2, -1, 6), st);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->bbox.x0, 0);
  EXPECT_EQ(t->bbox.x1, 1);
}

TEST(Setup, BoundingBoxClampsToViewportScissorAndSampleRange) {
  // The scissor deliberately not inside the viewport.
  const Ctx c =
      make_ctx(ctx_precision(4, TieRule::TopLeft), Rect{10, 20, 50, 60}, Rect{15, 10, 70, 40});
  SetupStats st;
  auto t = setup_triangle(c.setup, tri(-100, -100, 300, -100, -100, 300), st);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->bbox.x0, 15);
  EXPECT_EQ(t->bbox.y0, 20);
  EXPECT_EQ(t->bbox.x1, 50);
  EXPECT_EQ(t->bbox.y1, 40);
  // Triangle inside the viewport but outside the scissor.
  EXPECT_FALSE(setup_triangle(c.setup, tri(20, 45, 30, 45, 25, 55), st));
  EXPECT_EQ(st.outside, 1u);
  // At v = 4 (16 px) the viewport may be the whole sample range [0, 16)^2.
  const Ctx c16 = make_ctx(4, TieRule::TopLeft, Rect{0, 0, 16, 16}, {8, 4}, 13, 4);
  t = setup_triangle(c16.setup, tri(-100, -100, 300, -100, -100, 300), st);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->bbox.x1, 16);
  EXPECT_EQ(t->bbox.y1, 16);
}

TEST(Setup, AttributesAsS15AFRoundedAndSaturated) {
  Ctx c = make_ctx(8, TieRule::TopLeft, Rect{0, 0, 64, 64});
  WindowTriangle w = tri(0, 0, 10, 0, 0, 10);
  w.num_attributes = 7;
  const float in[7] = {1.5f,
                       40000.0f,
                       -40000.0f,
                       std::numeric_limits<float>::quiet_NaN(),
                       std::ldexp(1.0f, -17),      // 0.5 LSB: ties to even 0
                       3 * std::ldexp(1.0f, -17),  // 1.5 LSB: ties to even 2
                       -std::numeric_limits<float>::infinity()};
  const std::int32_t want16[7] = {98304, INT32_MAX, INT32_MIN, 0, 0, 2, INT32_MIN};
  for (int i = 0; i < 7; ++i)
    w.v[1].attr[i] = in[i];
  SetupStats st;
  auto t = setup_triangle(c.setup, w, st);
  ASSERT_TRUE(t);
  for (int i = 0; i < 7; ++i)
    EXPECT_EQ(t->attr[1][i], want16[i]) << i;
  for (int i = 7; i < kMaxAttributes; ++i)
    EXPECT_EQ(t->attr[1][i], 0);
  // AF = 8: s15.8 is 24 bits, max 2^23 - 1.
  PrecisionConfig p8 = ctx_precision(8, TieRule::TopLeft);
  p8.attr_frac_bits = 8;
  const Ctx c8 = make_ctx(p8, Rect{0, 0, 64, 64});
  w.v[1].attr[0] = 32767.998f;  // * 256 = 8388607.5 (FP32 value 32767.998046875): ties to even
  w.v[1].attr[1] = 32768.0f;
  t = setup_triangle(c8.setup, w, st);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->attr[1][0], 8388607);  // 8388607.5 -> 8388608 (even) -> saturated to 8388607
  EXPECT_EQ(t->attr[1][1], 8388607);
  // No attribute channels (a flat-coloured triangle): no attribute setup.
  w.num_attributes = 0;
  t = setup_triangle(c8.setup, w, st);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->num_attributes, 0);
  EXPECT_EQ(t->attr[1][0], 0);
}

TEST(Setup, InverseWBlockNormalized) {
  Ctx c = make_ctx(8, TieRule::TopLeft, Rect{0, 0, 64, 64});
  WindowTriangle w = tri(0, 0, 10, 0, 0, 10);
  SetupStats st;
  // max 3 = 0.75 * 2^2 -> e = 2: q = inv_w * 2^28; 1e-12 * 2^28 rounds to 0 -> 1.
  w.v[0].inv_w = 3.0f;
  w.v[1].inv_w = 1.0f;
  w.v[2].inv_w = 1e-12f;
  auto t = setup_triangle(c.setup, w, st);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->q, (std::array<std::int64_t, 3>{3LL << 28, 1LL << 28, 1}));
  // QF = 16, max = 1 - 2^-24: e = 0, q = 65536 - 2^-8 rounds to 65536, clamped to 2^16 - 1.
  PrecisionConfig p16 = ctx_precision(8, TieRule::TopLeft);
  p16.inv_w_bits = 16;
  const Ctx c16 = make_ctx(p16, Rect{0, 0, 64, 64});
  w.v[0].inv_w = std::nextafter(1.0f, 0.0f);
  w.v[1].inv_w = 0.5f;
  w.v[2].inv_w = 0.25f;
  t = setup_triangle(c16.setup, w, st);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->q, (std::array<std::int64_t, 3>{65535, 32768, 16384}));
  // Affine: every weight 2^(QF-1).
  p16.interpolation = InterpMode::Affine;
  const Ctx affine = make_ctx(p16, Rect{0, 0, 64, 64});
  t = setup_triangle(affine.setup, w, st);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->q, (std::array<std::int64_t, 3>{32768, 32768, 32768}));
}

TEST(Setup, StatsAdd) {
  SetupStats a{1, 2, 3, 4, 5, 6}, b{10, 20, 30, 40, 50, 60};
  a += b;
  EXPECT_EQ(a.triangles_in, 11u);
  EXPECT_EQ(a.zero_area, 22u);
  EXPECT_EQ(a.culled, 33u);
  EXPECT_EQ(a.outside, 44u);
  EXPECT_EQ(a.rejected_range, 55u);
  EXPECT_EQ(a.triangles_out, 66u);
}

}  // namespace
}  // namespace fxr::test
