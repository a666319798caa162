// The edge-equation bit budgets of derive_budgets() (model/src/common/precision.cpp) against
// hand derivations (docs/setup.md, "Bit budget"), the widest accepted configuration, the first
// refused ones, and the printout the docs quote:
//   build-raster/tests/test_setup --gtest_filter='Budgets.PrintForDocs'
#include <gtest/gtest.h>

#include <cstdio>

#include "fxr/common/precision.hpp"

namespace fxr {
namespace {

// depth_plane_guard_bits = 2 keeps the depth plane's budget (a separate datapath, docs/depth.md)
// out of the way of the edge budgets tested here; Budgets.DepthBudgetBinds... tests it.
PrecisionConfig config(int S, int g, int v, std::vector<int> levels = {64, 16, 4}) {
  PrecisionConfig p;
  p.depth_plane_guard_bits = 2;
  p.subpixel_bits = S;
  p.guard_band_bits = g;
  p.max_viewport_bits = v;
  p.tile_levels = std::move(levels);
  return p;
}

// Hand derivation, with xmax = 2^(g+S+1), amax = 2^(g+S+2), xs = (2^v + T0) * 2^(S+1):
// |E| <= 2 * amax * (xs + xmax).
TEST(Budgets, DefaultConfiguration) {
  // S = 8, g = 13, v = 12, T0 = 64: xmax = 2^22 -> 24-bit coordinates, amax = 2^23 -> 25 bits;
  // xs + xmax = 4160 * 2^9 + 2^22 = 6324224 (23 bits), emax = 2^24 * 6324224 < 2^47: 48 bits.
  const Budgets b = derive_budgets(PrecisionConfig{});
  EXPECT_EQ(b.coord_bits, 24);
  EXPECT_EQ(b.edge_coef_bits, 25);
  EXPECT_EQ(b.edge_value_bits, 48);
  EXPECT_EQ(b.edge_accum_bits, 64);
}

TEST(Budgets, WidestAcceptedConfiguration) {
  // S = 16, g = 13, v = 12, T0 = 64: xmax = 2^30 (32 bits), amax = 2^31 (33 bits);
  // xs + xmax = 4160 * 2^17 + 2^30 = 12352 * 2^17 (14 + 17 bits), emax = 2^32 * that < 2^63.
  Budgets b = derive_budgets(config(16, 13, 12));
  EXPECT_EQ(b.coord_bits, 32);
  EXPECT_EQ(b.edge_coef_bits, 33);
  EXPECT_EQ(b.edge_value_bits, 64);
  EXPECT_EQ(b.edge_accum_bits, 64);
  // The largest top-level tile still fits: 5120 * 2^17 + 2^30 = 13312 * 2^17 < 2^31.
  b = derive_budgets(config(16, 13, 12, {1024, 64, 8}));
  EXPECT_EQ(b.edge_value_bits, 64);
  // S = 15 with g = 14: xs + xmax = 4160 * 2^16 + 2^30 = 20544 * 2^16 (15 + 16 bits), amax 2^31.
  b = derive_budgets(config(15, 14, 12));
  EXPECT_EQ(b.edge_value_bits, 64);
}

void expect_refused(const PrecisionConfig& p, const char* key) {
  try {
    derive_budgets(p);
    ADD_FAILURE() << "accepted S=" << p.subpixel_bits << " g=" << p.guard_band_bits;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), key);
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("64 bits"), std::string::npos) << e.what();
  }
}

TEST(Budgets, RefusesWhatNeedsMoreThan64Bits) {
  // S = 16, g = 14: xmax = 2^31, amax = 2^32, xs + xmax > 2^31: emax > 2^64.
  expect_refused(config(16, 14, 12), "precision.subpixel_bits");
  // S = 16, g = 13, v = 13: xs + xmax = 8256 * 2^17 + 2^30 = 16448 * 2^17 > 2^31: 65 bits.
  expect_refused(config(16, 13, 13), "precision.subpixel_bits");
  expect_refused(config(16, 20, 12), "precision.subpixel_bits");
}

// The depth plane evaluation needs (n + P + g + S + 2) slope bits plus (g + S + 5) with
// P = g + S + 3 + k (docs/depth.md): at S = 16, g = 13, D24 that is 121 + k bits, so k = 6 is
// the largest accepted (127 bits) and k = 7 is refused, naming the depth key.
TEST(Budgets, DepthBudgetBindsAtTheWidestEdgeConfiguration) {
  PrecisionConfig p = config(16, 13, 12);
  p.depth_plane_guard_bits = 6;
  EXPECT_EQ(derive_budgets(p).depth_eval_bits, 127);
  p.depth_plane_guard_bits = 7;
  try {
    derive_budgets(p);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "precision.depth_vertex_frac_bits") << e.what();
  }
  p.depth_format = DepthFormat::D16;  // 8 fewer bits: accepted again
  EXPECT_EQ(derive_budgets(p).edge_value_bits, 64);
}

TEST(Budgets, PrintForDocs) {
  std::printf("default (S=8, g=13, v=12, tiles 64,16,4):\n%s",
              derive_budgets(PrecisionConfig{}).str().c_str());
  std::printf("widest (S=16, g=13, v=12, tiles 64,16,4, depth_plane_guard_bits=2):\n%s",
              derive_budgets(config(16, 13, 12)).str().c_str());
  std::printf("S=0, g=13, v=12:\n%s", derive_budgets(config(0, 13, 12)).str().c_str());
}

}  // namespace
}  // namespace fxr
