// The depth-precision study (fxr/study/zfight.hpp) and depth bias through the pipeline and the
// scene format: the quick study's measured resolution against the analytic formula (within a
// stated factor), the analytic formula against a hand derivation, determinism, fighting below
// and above the resolution, a biased triangle's stored depth against an exact oracle, and the
// strict scene keys of depth bias.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "fxr/pipeline/pipeline.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/study/zfight.hpp"

namespace fxr {
namespace {

using study::DepthSetup;

DepthSetup setup_named(const std::string& name) {
  for (const DepthSetup& s : study::zfight_config(true).setups)
    if (s.name == name) return s;
  throw std::logic_error(name);
}

TEST(Zfight, AnalyticResolutionMatchesTheHandDerivation) {
  // UNORM: dz = z^2 (f - n) / (f n (2^b - 1)).
  const double n = 1, f = 1000;
  for (double z : {1.5, 30.0, 700.0}) {
    EXPECT_DOUBLE_EQ(study::analytic_resolution(setup_named("d24"), n, f, z),
                     z * z * (f - n) / (f * n * 16777215.0));
    EXPECT_DOUBLE_EQ(study::analytic_resolution(setup_named("d16"), n, f, z),
                     z * z * (f - n) / (f * n * 65535.0));
    // Reversed D24 is the same (a uniform grid reversed).
    EXPECT_DOUBLE_EQ(study::analytic_resolution(setup_named("d24_rev"), n, f, z),
                     z * z * (f - n) / (f * n * 16777215.0));
  }
  // D32F, standard: at z = 700, w = f (z - n) / ((f - n) z) = 0.99957 in [0.5, 1): ulp 2^-24.
  EXPECT_DOUBLE_EQ(study::analytic_resolution(setup_named("d32f"), n, f, 700.0),
                   700.0 * 700.0 * (f - n) / (f * n) * std::ldexp(1.0, -24));
  // D32F reversed: w = n (f - z) / ((f - n) z); at z = 700: w = 4.29e-4 in [2^-12, 2^-11):
  // ulp 2^-35, above the u0.48 quantum (zf48), below u0.32's 2^-32 (d32f_rev is model-limited).
  const double k = 700.0 * 700.0 * (f - n) / (f * n);
  EXPECT_DOUBLE_EQ(study::analytic_resolution(setup_named("d32f_rev_zf48"), n, f, 700.0),
                   k * std::ldexp(1.0, -35));
  EXPECT_DOUBLE_EQ(study::analytic_resolution(setup_named("d32f_rev"), n, f, 700.0, false),
                   k * std::ldexp(1.0, -35));
  EXPECT_DOUBLE_EQ(study::analytic_resolution(setup_named("d32f_rev"), n, f, 700.0, true),
                   k * std::ldexp(1.0, -32));
}

TEST(Zfight, FightingBelowAndNoneAboveTheResolution) {
  const DepthSetup s = setup_named("d24");
  const double n = 1, f = 1000, z = 31.6;
  const double dz = study::analytic_resolution(s, n, f, z);
  const study::PairRender lo = study::render_pair(s, 32, n, f, z, dz / 16, true);
  const study::PairRender hi = study::render_pair(s, 32, n, f, z, dz * 4, true);
  EXPECT_GT(lo.fraction, 0.3);
  EXPECT_EQ(hi.fraction, 0.0);
  EXPECT_EQ(hi.tris.size(), 4u);
  // Identical planes tie everywhere: fighting everywhere.
  EXPECT_EQ(study::render_pair(s, 32, n, f, z, 0.0, false).fraction, 1.0);
}

// The case precision.vertex_arithmetic was asked for: two facing planes whose exact window depths
// are k / (2^24 - 1) and (k + 1) / (2^24 - 1) (one D24 step apart; z from the inverse of the
// study's depth mapping w(z) = f (z - n) / (z (f - n))), drawn from clip space. An exact front end
// stores k and k + 1: no pixel fights. The FP64 front end does that for every k tried; the FP32
// one (its clip z rounded to float, then the divide) merges some of them (the count is printed).
TEST(Zfight, PlanesOneD24StepApartAndTheFrontEnd) {
  const DepthSetup s = setup_named("d24");
  const double n = 1, f = 1000, one = 16777215.0;
  PrecisionConfig p64 = study::pair_precision(s), p32 = p64;
  p64.vertex_arithmetic = VertexArithmetic::FP64;
  int fights32 = 0, tried = 0;
  for (std::int64_t k = 9000000; k < 16700000; k += 250000) {
    auto z_of = [&](double w) { return f * n / (f - w * (f - n)); };
    const double z0 = z_of(double(k) / one), z1 = z_of(double(k + 1) / one);
    EXPECT_EQ(study::render_pair(p64, false, 16, n, f, z0, z1 - z0, false).fraction, 0.0)
        << "k=" << k;
    fights32 += study::render_pair(p32, false, 16, n, f, z0, z1 - z0, false).fraction > 0;
    ++tried;
  }
  std::printf("FP32 front end: %d of %d one-step pairs fight; FP64: none\n", fights32, tried);
  EXPECT_GT(fights32, 0);
}

TEST(Zfight, QuickStudyAgreesWithTheAnalyticResolution) {
  study::ZfightConfig cfg = study::zfight_config(true);
  cfg.bias_sweep = false;
  const study::ZfightResult r = study::run_zfight(cfg);
  // Stated factor: every resolved tilted-pair configuration's measured smallest clean
  // separation is within [1/4, 4] (float set-ups [1/8, 4]) of the analytic resolution
  // (docs/depth-precision.md), and the median within [0.5, 2] over the UNORM set-ups. (Facing pairs
  // have one depth per plane: their threshold is the distance to the next rounding boundary,
  // anywhere in [0, 1] step.)
  for (const study::ZfightRow& row : r.rows) {
    if (row.pair != "tilted" || row.d_min < 0) continue;
    const double q = row.d_min / row.analytic;
    // Float set-ups: 1/8 (FP32 vertex depths quantize the separation, docs/depth-precision.md).
    const double lo = row.setup.rfind("d32f", 0) == 0 ? 0.125 : 0.25;
    EXPECT_GE(q, lo) << row.setup << " f:n " << row.ratio << " z " << row.z;
    EXPECT_LE(q, 4.0) << row.setup << " f:n " << row.ratio << " z " << row.z;
  }
  for (const char* su : {"d16", "d24", "d24_rev"}) {
    const study::Agreement a = study::agreement(r, "tilted", su);
    EXPECT_EQ(a.unresolved, 0) << su;
    EXPECT_GE(a.median, 0.5) << su;
    EXPECT_LE(a.median, 2.0) << su;
    std::printf("[zfight] %s tilted: measured/analytic median %.3f range %.3f..%.3f\n", su,
                a.median, a.min, a.max);
  }
}

TEST(Zfight, Deterministic) {
  study::ZfightConfig cfg = study::zfight_config(true);
  cfg.setups.resize(3);
  cfg.ratios = {1e3};
  const study::ZfightResult a = study::run_zfight(cfg), b = study::run_zfight(cfg);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].fight, b.rows[i].fight);
    EXPECT_EQ(a.rows[i].d_min, b.rows[i].d_min);
  }
  ASSERT_EQ(a.bias.size(), b.bias.size());
  for (std::size_t i = 0; i < a.bias.size(); ++i) {
    EXPECT_EQ(a.bias[i].constant, b.bias[i].constant);
    EXPECT_EQ(a.bias[i].slope, b.bias[i].slope);
  }
}

// A window-space triangle at constant depth 1/2 with a constant bias of 100 r (exact, D24):
// stored = round((2^24 - 1) (1/2 + 100 / 2^24)), computed here with integers.
TEST(DepthBiasPipeline, BiasedTriangleStoresTheOracleDepth) {
  RasterCoreConfig c;
  c.width = c.height = 16;
  c.viewport = Rect{0, 0, 16, 16};
  WindowTriangle t;
  const float xy[3][2] = {{-4, -4}, {40, -4}, {-4, 40}};
  for (int i = 0; i < 3; ++i) {
    t.v[i].x = xy[i][0];
    t.v[i].y = xy[i][1];
    t.v[i].z = 0.5f;
  }
  const std::int64_t max = (std::int64_t(1) << 24) - 1;
  for (double cf : {100.0, -100.0, 0.5}) {
    c.depth_bias = depth_bias_factors(cf, 0, 0);
    const RenderResult r = render_window_triangles({t}, c);
    // (2^24 - 1)(2^23 + cf) / 2^24, to nearest (even); cf * 2 is an integer here.
    const __int128 num = __int128(max) * (2 * (std::int64_t(1) << 23) + std::int64_t(2 * cf));
    const __int128 den = __int128(2) << 24;
    __int128 q = num / den, rem = num % den;
    if (2 * rem > den || (2 * rem == den && (q & 1))) ++q;
    EXPECT_EQ(r.fb.depth.at(7, 7), std::uint32_t(q)) << cf;
  }
  // Clamp 2^-30 limits the offset to that much.
  c.depth_bias = depth_bias_factors(100, 0, std::ldexp(1.0, -30));
  const RenderResult rc = render_window_triangles({t}, c);
  EXPECT_EQ(rc.fb.depth.at(3, 3), std::uint32_t(max / 2 + 1));  // 8388607.5 + 0.0156 -> ...608
}

std::string scene_error(const std::string& text) {
  try {
    parse_scene(text, "scene.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DepthBiasScene, KeysAreParsedAndBadKeysRejectedWithTheirPath) {
  const Scene s = parse_scene(R"({
  "depth_bias": {"constant": 2.5, "slope": -1.25, "clamp": 0.001},
  "precision": {"depth_bias_r": "vendor", "depth_bias_slope": "sqrt"},
  "objects": []
})",
                              "scene.json");
  EXPECT_EQ(s.depth_bias.constant, 2.5);
  EXPECT_EQ(s.depth_bias.slope, -1.25);
  EXPECT_EQ(s.depth_bias.clamp, 0.001);
  EXPECT_EQ(s.precision.depth_bias_r, DepthBiasR::Vendor);
  EXPECT_EQ(s.precision.depth_bias_slope, DepthBiasSlope::Sqrt);
  const RasterCoreConfig rc = raster_config_for(s);
  EXPECT_EQ(rc.depth_bias.constant_q, 2.5 * 65536);
  EXPECT_EQ(rc.depth_bias.slope_q, -1.25 * 65536);

  struct Bad {
    const char* json;
    const char* path;
    int line;
  };
  const Bad bad[] = {
      {"{\n\"depth_bias\": {\"offset\": 1},\n\"objects\": []}", "depth_bias.offset", 2},
      {"{\n\"depth_bias\": {\n\"clamp\": 2},\n\"objects\": []}", "depth_bias.clamp", 3},
      {"{\n\"depth_bias\": {\"constant\": \"big\"},\n\"objects\": []}", "depth_bias.constant", 2},
      {"{\n\"depth_bias\": {\"slope\": 1e9},\n\"objects\": []}", "depth_bias.slope", 2},
      {"{\n\"depth_bias\": 3,\n\"objects\": []}", "depth_bias", 2},
      {"{\n\"precision\": {\"depth_bias_r\": \"half\"},\n\"objects\": []}",
       "precision.depth_bias_r", 2},
      {"{\n\"precision\": {\n\"depth_bias_slope\": 1},\n\"objects\": []}",
       "precision.depth_bias_slope", 3},
  };
  for (const Bad& b : bad) {
    const std::string msg = scene_error(b.json);
    SCOPED_TRACE(msg);
    EXPECT_EQ(msg.rfind(std::string(b.path) + ": ", 0), 0u) << b.path;
    EXPECT_NE(msg.find("scene.json"), std::string::npos);
    EXPECT_NE(msg.find("line " + std::to_string(b.line)), std::string::npos) << b.line;
  }
}

}  // namespace
}  // namespace fxr
