// The fragment back end's fused AVX-512 kernel (model/src/pipeline/back_end_lanes.hpp: depth,
// perspective barycentrics and RGBA8 colours of a chunk of quads in vector lanes) against the
// scalar datapath alone (FXR_SCALAR=1: DepthStage::run, the per-quad barycentrics, blend<4> and
// pack_rgba8, each tested against its own oracle elsewhere), unrecorded and recorded (the work
// recorder takes each quad's live mask from the kernel; Cli.ScalarAndVectorDatapathsWriteTheSame
// Outputs compares the timing reports): the same colour, depth and coverage bytes and the same
// counters, over random overlapping triangles with per-vertex colours and 1/w,
// every depth function, depth writes on and off, D16, D24 and D32F, both depth roundings,
// perspective and affine, odd framebuffer sizes (partial quads on the edges) and a few widths.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>

#include "common/seed.hpp"
#include "fxr/pipeline/pipeline.hpp"
#include "fxr/pipeline/stats_json.hpp"
#include "fxr/timing/trace.hpp"

namespace fxr {
namespace {

// Random triangles, with three kinds of hard case among them: the constant depth 1/2, exactly
// halfway between two stored UNORM values (0.5 (2^n - 1) = 2^(n-1) - 1/2, whose round half to even
// is up and truncation down: with the default widths the only binary32 depth that is a tie of the
// depth rounding for D16 and D24), the far plane 1 (2^n - 1 stored), and a left edge through a
// column of pixel centres, where lambda_0 is 0 and lambda_1 + lambda_2, each rounded, can pass 2^BF
// (the clamp l2 <= 2^BF - l1).
std::vector<WindowTriangle> random_triangles(std::mt19937& rng, int w, int h, int count) {
  std::uniform_real_distribution<float> x(-6.0f, float(w) + 6.0f), y(-6.0f, float(h) + 6.0f);
  std::uniform_real_distribution<float> z(0.0f, 1.0f), inv_w(0.2f, 1.0f), c(-0.2f, 1.2f);
  std::uniform_int_distribution<int> attrs(0, 9), coplanar(0, 7), kind(0, 5);
  std::uniform_int_distribution<int> column(0, w - 1);
  std::vector<WindowTriangle> out;
  for (int i = 0; i < count; ++i) {
    WindowTriangle t;
    const int a = attrs(rng);
    t.num_attributes = a < 7 ? 4 : a == 7 ? 5 : a == 8 ? 3 : 0;  // mostly the fused path's 4
    for (auto& v : t.v) {
      v.x = x(rng);
      v.y = y(rng);
      v.z = z(rng);
      v.inv_w = inv_w(rng);
      for (int k = 0; k < t.num_attributes; ++k)
        v.attr[std::size_t(k)] = c(rng);
    }
    const int k = kind(rng);
    if (k == 0 || k == 2) {  // the depth tie; the far plane (the largest stored value)
      for (auto& v : t.v)
        v.z = k == 0 ? 0.5f : 1.0f;
    } else if (k == 1) {  // the edge v1 v2 through pixel centres, v0 to its right
      const float ex = float(column(rng)) + 0.5f;
      t.v[1].x = t.v[2].x = ex;
      t.v[1].y = std::floor(t.v[1].y) + 0.5f;
      t.v[2].y = std::floor(t.v[2].y) + 0.5f;
      t.v[0].x = ex + 3.0f + std::abs(t.v[0].x - ex);
    }
    t.id = std::uint32_t(i);
    t.flat_rgba = {std::uint8_t(i), 40, 80, 255};
    out.push_back(t);
    // Sometimes the same triangle again, other colours: equal depths for the equality tests.
    if (coplanar(rng) == 0) {
      for (auto& v : t.v)
        for (int k = 0; k < t.num_attributes; ++k)
          v.attr[std::size_t(k)] = 1.0f - v.attr[std::size_t(k)];
      out.push_back(t);
    }
  }
  return out;
}

RenderResult render(const std::vector<WindowTriangle>& tris, const RasterCoreConfig& cfg,
                    bool scalar, bool record) {
  if (scalar)
    setenv("FXR_SCALAR", "1", 1);
  else
    unsetenv("FXR_SCALAR");
  timing::WorkRecorder rec;
  RenderResult r = render_window_triangles(tris, cfg, record ? &rec : nullptr);
  unsetenv("FXR_SCALAR");
  return r;
}

void expect_same(const RenderResult& a, const RenderResult& b, const std::string& what) {
  EXPECT_EQ(a.fb.color, b.fb.color) << what;
  EXPECT_EQ(a.fb.depth.data(), b.fb.depth.data()) << what;
  EXPECT_EQ(a.fb.coverage, b.fb.coverage) << what;
  auto counters = [](const RenderResult& r) {
    auto j = stats_to_json(r.stats);
    j.erase("host");
    return j;
  };
  EXPECT_EQ(counters(a), counters(b)) << what;
}

TEST(BackEndLanes, FusedKernelEqualsTheScalarDatapath) {
  const char* env = std::getenv("FXR_SCALAR");
  const std::string saved = env ? env : "";
  std::mt19937 rng(test::test_seed(41));
  // The last: a coarse reciprocal (a 4-bit seed table, no Newton-Raphson step), whose error of
  // either sign makes lambda_1 + lambda_2 pass 2^BF on many pixels.
  // And a reciprocal wider than the interpolators' lanes take (R = 40 > 30): its triangles keep
  // the scalar barycentrics, with the depth stage in lanes.
  struct Widths {
    int subpixel_bits, bary_frac_bits, attr_frac_bits;
    InterpMode mode;
    int recip_table_bits, recip_iterations, recip_output_bits;
  };
  const Widths widths[] = {{8, 16, 16, InterpMode::Perspective, 8, 1, 24},
                           {4, 12, 8, InterpMode::Perspective, 8, 2, 24},
                           {8, 20, 12, InterpMode::Affine, 8, 1, 24},
                           {6, 16, 16, InterpMode::Perspective, 4, 0, 24},
                           {8, 16, 16, InterpMode::Perspective, 8, 1, 40}};
  const DepthFormat formats[] = {DepthFormat::D24, DepthFormat::D16, DepthFormat::D32F};
  const fxp::Quant roundings[] = {fxp::Quant::RndConv, fxp::Quant::Trn};
  std::uniform_int_distribution<int> size(9, 70), func(0, 7), flag(0, 1);
  std::uniform_real_distribution<double> clear(0.0, 1.0);
  int cases = 0;
  std::uint64_t written = 0;
  for (const Widths& wd : widths) {
    for (const DepthFormat f : formats) {
      for (const fxp::Quant q : roundings) {
        for (int rep = 0; rep < 4; ++rep) {
          RasterCoreConfig cfg;
          cfg.width = size(rng);
          cfg.height = size(rng);
          cfg.viewport = {0, 0, cfg.width, cfg.height};
          cfg.precision.subpixel_bits = wd.subpixel_bits;
          cfg.precision.bary_frac_bits = wd.bary_frac_bits;
          cfg.precision.attr_frac_bits = wd.attr_frac_bits;
          cfg.precision.interpolation = wd.mode;
          cfg.precision.recip_table_bits = wd.recip_table_bits;
          cfg.precision.recip_iterations = wd.recip_iterations;
          cfg.precision.recip_output_bits = wd.recip_output_bits;
          cfg.precision.depth_format = f;
          cfg.precision.depth_rounding = q;
          cfg.depth_func = DepthFunc(func(rng));
          cfg.depth_write = flag(rng) == 1;
          cfg.clear_depth = rep == 0 ? 1.0 : clear(rng);
          const auto tris = random_triangles(rng, cfg.width, cfg.height, 60);
          const std::string what = "case " + std::to_string(cases) + ": " +
                                   std::to_string(cfg.width) + "x" + std::to_string(cfg.height) +
                                   " func " + std::to_string(int(cfg.depth_func)) + " write " +
                                   std::to_string(cfg.depth_write);
          const RenderResult fused = render(tris, cfg, false, false);
          expect_same(fused, render(tris, cfg, true, false), what + " (scalar)");
          expect_same(fused, render(tris, cfg, false, true), what + " (recorded)");
          written += fused.stats.rop.pixels_written;
          ++cases;
        }
      }
    }
  }
  if (!saved.empty()) setenv("FXR_SCALAR", saved.c_str(), 1);
  EXPECT_GT(written, 20000u);
  std::cout << "[back end] " << cases << " cases; the fused kernel "
            << (fused_back_end_lanes() ? "ran (this CPU has the lanes)"
                                       : "did not run (no AVX-512 VL here, or FXR_SCALAR set)")
            << "\n";
}

}  // namespace
}  // namespace fxr
