// The datapath cost proxy (fxr/study/datapath_cost.hpp, docs/accuracy-vs-cost.md, "The datapath
// cost model"): two configurations whose every block is derived by hand below from the doc's
// table (rule: an n-bit adder is n FA, an n x m multiplier n*m, a rounding of a w-bit value one
// w-bit adder, per-sample units times 4), the affine datapath, monotonicity in the knobs, the
// per-step cost of the reciprocal, the ROM, the column list and the refusal of foreign budgets.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fxr/common/errors.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/study/datapath_cost.hpp"

namespace fxr {
namespace {

// The small configuration: S = 4, D16 with ZF = 20 (so P >= ZF), QF = 16, BF = 12, AF = 8,
// M = 12, T = 6, no Newton-Raphson step, R = 12, SB = 4, LF = 4, CF = 8.
PrecisionConfig small_config() {
  PrecisionConfig p;
  p.subpixel_bits = 4;
  p.depth_format = DepthFormat::D16;
  p.depth_vertex_frac_bits = 20;
  p.inv_w_bits = 16;
  p.bary_frac_bits = 12;
  p.attr_frac_bits = 8;
  p.recip_input_bits = 12;
  p.recip_table_bits = 6;
  p.recip_iterations = 0;
  p.recip_output_bits = 12;
  p.texture.subtexel_bits = 4;
  p.texture.lod_frac_bits = 4;
  p.texture.coord_frac_bits = 8;
  return p;
}

DatapathCost cost_of(const PrecisionConfig& p) {
  return datapath_cost(p, derive_budgets(p));
}

// One Newton-Raphson step, written out from the doc's table: (M+1)(W+1) + (M+W+2) + (W+2) +
// (W+1)(W+2) + (2W+3), W = R + 2.
std::uint64_t recip_step(int M, int R) {
  const std::uint64_t W = std::uint64_t(R) + 2, m = std::uint64_t(M);
  return (m + 1) * (W + 1) + (m + W + 2) + (W + 2) + (W + 1) * (W + 2) + (2 * W + 3);
}

TEST(DatapathCost, DefaultConfigurationByHand) {
  const PrecisionConfig p;
  const Budgets b = derive_budgets(p);
  // The budgets the derivation uses (S = 8, g = 13, v = 12, T0 = 64, D24, ZF = 32, k = 4,
  // QF = 30): CB = g+S+3 = 24, AB = g+S+4 = 25; xs + xmax = 4160 2^9 + 2^22 = 6324224 < 2^23, so
  // emax = 2^24 (xs + xmax) < 2^47: EB = 48. n = 24, P = g+S+3+k = 28; DC = n+P+g+S+3 = 76,
  // DE = DC + CB + 1 = 101, DN = n + AB + 1 + ZF + 0 + 1 = 83; PS = (EB-1) + QF + 2 = 79.
  EXPECT_EQ(b.coord_bits, 24);
  EXPECT_EQ(b.edge_coef_bits, 25);
  EXPECT_EQ(b.edge_value_bits, 48);
  EXPECT_EQ(b.depth_out_bits, 24);
  EXPECT_EQ(b.depth_plane_frac, 28);
  EXPECT_EQ(b.depth_coef_bits, 76);
  EXPECT_EQ(b.depth_eval_bits, 101);
  EXPECT_EQ(b.depth_num_bits, 83);
  EXPECT_EQ(b.persp_sum_bits, 79);
  const DatapathCost c = datapath_cost(p, b);

  // edge: setup 3 (2 CB + 2 AB CB + EB) = 3 (48 + 1200 + 48) = 3888; area2 2 AB^2 + EB =
  // 1250 + 48 = 1298; evaluators 4 x 3 EB = 576. 3888 + 1298 + 576 = 5762.
  EXPECT_EQ(c.edge_fa, 5762u);

  // depth, setup: dZ 2 (ZF+2) = 68; numerators 2 (2 AB (ZF+2) + (AB+ZF+2)) = 2 (1700 + 59) =
  // 3518; scale 2 DN = 166; dividers 2 ((DC+1) EB + (DC+1)) = 2 (3696 + 77) = 7546; vertices
  // 3 (n+ZF+1) = 171 and, as P = 28 < ZF = 32, their roundings 171; zmin/zmax 3 (n+P+1) = 159.
  // Setup 68 + 3518 + 166 + 7546 + 342 + 159 = 11799.
  // First sample: 2 (CB+1) + 2 DC (CB+1) + 2 DE = 50 + 3800 + 202 = 4052; steps 3 DE = 303.
  // Per sample 4 (2 DE + DE + n) = 4 (202 + 101 + 24) = 1308.
  // 11799 + 4052 + 303 + 1308 = 17462.
  EXPECT_EQ(c.depth_fa, 17462u);

  // persp: 4 (3 EB QF + 2 PS + PS) = 4 (4320 + 158 + 79) = 4 x 4557 = 18228.
  EXPECT_EQ(c.persp_fa, 18228u);

  // recip: W = 26; a step 25 x 27 + 52 + 28 + 27 x 28 + 55 = 675 + 52 + 28 + 756 + 55 = 1566;
  // a unit k 1566 + (W+1) = 1593; four of them 6372. ROM 2^8 x 26 = 6656.
  EXPECT_EQ(recip_step(24, 24), 1566u);
  EXPECT_EQ(c.recip_fa, 6372u);
  EXPECT_EQ(c.recip_rom_bits, 6656u);

  // interp: n_i is EB + QF = 78 bits. lambda 2 (78 x 25 + 103) = 2 (1950 + 103) = 4106; fix-up
  // 3 (BF+2) = 54; blend per channel 2 (BF+1)(AF+17) + 3 (BF+AF+16) = 2 x 17 x 33 + 3 x 48 =
  // 1122 + 144 = 1266, four channels 5064. Per sample 4106 + 54 + 5064 = 9224, four samples
  // 36896; setup's differences 4 x 2 (AF+17) = 264. 36896 + 264 = 37160.
  EXPECT_EQ(c.interp_fa, 37160u);

  // texture (SB = 8, LF = 8, CF = 16): alpha/beta 2 CF = 32; complements 2 (SB+1) = 18; weights
  // 4 (SB+1)^2 = 324; per channel 4 (2SB+1) 8 + 3 (2SB+8) = 544 + 72 = 616, x4 = 2464; 2^LF -
  // delta LF+1 = 9; blend per channel 2 (LF+1)(2SB+8) + 2 (2SB+LF+8) = 432 + 64 = 496, x4 = 1984.
  // Per sample 32 + 18 + 324 + 2464 + 9 + 1984 = 4831, four samples 19324.
  EXPECT_EQ(c.texture_fa, 19324u);

  // total: 5762 + 17462 + 18228 + 6372 + 37160 + 19324 = 104308.
  EXPECT_EQ(c.total_fa, 104308u);
  EXPECT_EQ(c.depth_bytes, 8);  // D24 in a 32-bit word: 4 read + 4 written
  EXPECT_EQ(c.color_bytes, 4);
}

TEST(DatapathCost, SmallConfigurationByHand) {
  const PrecisionConfig p = small_config();
  const Budgets b = derive_budgets(p);
  // Budgets (S = 4, g = 13, v = 12, T0 = 64, D16, ZF = 20, k = 4, QF = 16): CB = 20, AB = 21;
  // xs + xmax = 4160 2^5 + 2^18 = 395264 < 2^19, emax = 2^20 (xs + xmax) < 2^39: EB = 40.
  // n = 16, P = 13+4+3+4 = 24; DC = 16+24+13+4+3 = 60, DE = 60 + 20 + 1 = 81,
  // DN = 16 + 21 + 1 + 20 + (24 - 20) + 1 = 63; PS = 39 + 16 + 2 = 57.
  EXPECT_EQ(b.coord_bits, 20);
  EXPECT_EQ(b.edge_coef_bits, 21);
  EXPECT_EQ(b.edge_value_bits, 40);
  EXPECT_EQ(b.depth_out_bits, 16);
  EXPECT_EQ(b.depth_plane_frac, 24);
  EXPECT_EQ(b.depth_coef_bits, 60);
  EXPECT_EQ(b.depth_eval_bits, 81);
  EXPECT_EQ(b.depth_num_bits, 63);
  EXPECT_EQ(b.persp_sum_bits, 57);
  const DatapathCost c = datapath_cost(p, b);

  // edge: 3 (2 x 20 + 2 x 21 x 20 + 40) = 3 (40 + 840 + 40) = 2760; area2 2 x 441 + 40 = 922;
  // evaluators 12 x 40 = 480. 2760 + 922 + 480 = 4162.
  EXPECT_EQ(c.edge_fa, 4162u);

  // depth, setup: dZ 2 x 22 = 44; numerators 2 (2 x 21 x 22 + 43) = 2 (924 + 43) = 1934; scale
  // 2 x 63 = 126; dividers 2 (61 x 40 + 61) = 2 x 2501 = 5002; vertices 3 x 37 = 111 (P = 24 >=
  // ZF = 20: exact, no rounding); zmin/zmax 3 x 41 = 123. Setup 44 + 1934 + 126 + 5002 + 111 +
  // 123 = 7340. First sample 2 x 21 + 2 x 60 x 21 + 2 x 81 = 42 + 2520 + 162 = 2724; steps
  // 3 x 81 = 243. Per sample 4 (162 + 81 + 16) = 1036. 7340 + 2724 + 243 + 1036 = 11343.
  EXPECT_EQ(c.depth_fa, 11343u);

  // persp: 4 (3 x 40 x 16 + 2 x 57 + 57) = 4 (1920 + 171) = 8364.
  EXPECT_EQ(c.persp_fa, 8364u);

  // recip: W = 14, k = 0: only the output rounding, W + 1 = 15, four units 60. ROM 64 x 14 = 896.
  EXPECT_EQ(c.recip_fa, 60u);
  EXPECT_EQ(c.recip_rom_bits, 896u);

  // interp: n_i 40 + 16 = 56 bits, r 13. lambda 2 (56 x 13 + 69) = 2 (728 + 69) = 1594; fix-up
  // 3 x 14 = 42; blend per channel 2 x 13 x 25 + 3 x 36 = 650 + 108 = 758, x4 = 3032. Per sample
  // 1594 + 42 + 3032 = 4668, x4 = 18672; differences 4 x 2 x 25 = 200. 18672 + 200 = 18872.
  EXPECT_EQ(c.interp_fa, 18872u);

  // texture (SB = 4 < CF = 8, LF = 4): 2 x 8 + 2 x 5 + 4 x 25 = 16 + 10 + 100 = 126; per channel
  // 4 x 9 x 8 + 3 x 16 = 288 + 48 = 336, x4 = 1344; 2^LF - delta 5; blend per channel
  // 2 x 5 x 16 + 2 x 20 = 200, x4 = 800. Per sample 126 + 1344 + 5 + 800 = 2275, x4 = 9100.
  EXPECT_EQ(c.texture_fa, 9100u);

  // total: 4162 + 11343 + 8364 + 60 + 18872 + 9100 = 51901.
  EXPECT_EQ(c.total_fa, 51901u);
  EXPECT_EQ(c.depth_bytes, 4);  // D16: 2 read + 2 written
  EXPECT_EQ(c.color_bytes, 4);
}

TEST(DatapathCost, AffineHasNoPerSampleDivide) {
  PrecisionConfig p;
  p.interpolation = InterpMode::Affine;
  const DatapathCost c = cost_of(p);
  const DatapathCost persp = cost_of(PrecisionConfig{});
  // No E_i q_i: the sum is area2 at every sample, rounded to m once per triangle: EB = 48.
  EXPECT_EQ(c.persp_fa, 48u);
  // One reciprocal per triangle: 1566 + 27 = 1593; the ROM is the same table.
  EXPECT_EQ(c.recip_fa, 1593u);
  EXPECT_EQ(c.recip_rom_bits, persp.recip_rom_bits);
  // lambda from E_i (48 bits): 2 (48 x 25 + 73) = 2546 per sample instead of 4106; the rest of
  // interp as in perspective mode: 37160 - 4 (4106 - 2546) = 37160 - 6240 = 30920.
  EXPECT_EQ(c.interp_fa, 30920u);
  // Edge, depth and texture do not depend on the mode.
  EXPECT_EQ(c.edge_fa, persp.edge_fa);
  EXPECT_EQ(c.depth_fa, persp.depth_fa);
  EXPECT_EQ(c.texture_fa, persp.texture_fa);
  // 5762 + 17462 + 48 + 1593 + 30920 + 19324 = 75109.
  EXPECT_EQ(c.total_fa, 75109u);
}

TEST(DatapathCost, TotalIsTheSumOfTheBlocks) {
  for (const PrecisionConfig& p : {PrecisionConfig{}, small_config()}) {
    const DatapathCost c = cost_of(p);
    EXPECT_EQ(c.total_fa,
              c.edge_fa + c.depth_fa + c.persp_fa + c.recip_fa + c.interp_fa + c.texture_fa);
  }
}

TEST(DatapathCost, MoreSubpixelBitsAreNeverCheaper) {
  for (int g : {12, 13}) {
    std::uint64_t edge = 0, depth = 0, total = 0;
    for (int S = 0; S <= 16; ++S) {
      PrecisionConfig p;
      p.guard_band_bits = g;
      p.subpixel_bits = S;
      const DatapathCost c = cost_of(p);
      // Every edge width grows with S (CB = g+S+3, AB = g+S+4, EB), so strictly.
      EXPECT_GT(c.edge_fa, edge) << "g=" << g << " S=" << S;
      EXPECT_GE(c.depth_fa, depth) << "g=" << g << " S=" << S;
      EXPECT_GE(c.total_fa, total) << "g=" << g << " S=" << S;
      edge = c.edge_fa;
      depth = c.depth_fa;
      total = c.total_fa;
    }
  }
}

TEST(DatapathCost, EachRecipIterationAddsExactlyOneStep) {
  for (const InterpMode mode : {InterpMode::Perspective, InterpMode::Affine}) {
    // Four units per quad in perspective mode, one per triangle in affine mode.
    const std::uint64_t units = mode == InterpMode::Perspective ? 4 : 1;
    for (const auto& [M, R] :
         {std::pair{24, 24}, std::pair{12, 12}, std::pair{8, 20}, std::pair{32, 16}}) {
      PrecisionConfig p;
      p.interpolation = mode;
      p.recip_input_bits = M;
      p.recip_output_bits = R;
      p.recip_table_bits = 6;
      for (int k = 0; k < 4; ++k) {
        p.recip_iterations = k;
        const DatapathCost a = cost_of(p);
        p.recip_iterations = k + 1;
        const DatapathCost b = cost_of(p);
        EXPECT_EQ(b.recip_fa - a.recip_fa, units * recip_step(M, R)) << "M=" << M << " R=" << R;
        EXPECT_EQ(b.total_fa - a.total_fa, units * recip_step(M, R));
        EXPECT_EQ(b.recip_rom_bits, a.recip_rom_bits);  // the table does not change
      }
    }
  }
}

TEST(DatapathCost, OneMoreTableBitDoublesTheRom) {
  PrecisionConfig p;
  for (int T = 1; T < 16; ++T) {
    p.recip_table_bits = T;
    const DatapathCost a = cost_of(p);
    p.recip_table_bits = T + 1;
    const DatapathCost b = cost_of(p);
    EXPECT_EQ(b.recip_rom_bits, 2 * a.recip_rom_bits) << "T=" << T;
    EXPECT_EQ(b.total_fa, a.total_fa);  // a wider index is no adder
  }
}

TEST(DatapathCost, DepthBytesFollowTheStoredWord) {
  PrecisionConfig p;
  const std::pair<DepthFormat, int> cases[] = {
      {DepthFormat::D16, 4}, {DepthFormat::D24, 8}, {DepthFormat::D32F, 8}};
  for (const auto& [format, bytes] : cases) {
    p.depth_format = format;
    EXPECT_EQ(cost_of(p).depth_bytes, bytes) << name(format);
    EXPECT_EQ(cost_of(p).color_bytes, 4);
  }
}

TEST(DatapathCost, ColumnsInTheirFixedOrder) {
  const DatapathCost c = cost_of(PrecisionConfig{});
  const auto cols = datapath_cost_columns(c);
  const std::vector<std::string> names = {
      "cost_edge_fa",    "cost_depth_fa", "cost_persp_fa",       "cost_recip_fa", "cost_interp_fa",
      "cost_texture_fa", "cost_total_fa", "cost_recip_rom_bits", "bytes_depth",   "bytes_color"};
  ASSERT_EQ(cols.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i)
    EXPECT_EQ(cols[i].first, names[i]) << i;
  const std::vector<std::uint64_t> values = {
      c.edge_fa,    c.depth_fa, c.persp_fa,       c.recip_fa, c.interp_fa,
      c.texture_fa, c.total_fa, c.recip_rom_bits, 8,          4};
  for (std::size_t i = 0; i < values.size(); ++i)
    EXPECT_EQ(cols[i].second, values[i]) << names[i];
  // The names do not depend on the values (a CSV header comes from a default-constructed cost).
  const auto empty = datapath_cost_columns(DatapathCost{});
  ASSERT_EQ(empty.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(empty[i].first, names[i]);
    EXPECT_EQ(empty[i].second, 0u);
  }
}

TEST(DatapathCost, RefusesBudgetsOfAnotherPrecision) {
  const PrecisionConfig p;
  EXPECT_THROW(datapath_cost(p, derive_budgets(small_config())), InternalError);
  Budgets b = derive_budgets(p);
  b.edge_value_bits += 1;
  EXPECT_THROW(datapath_cost(p, b), InternalError);
  EXPECT_THROW(datapath_cost(p, Budgets{}), InternalError);
  EXPECT_NO_THROW(datapath_cost(p, derive_budgets(p)));
}

}  // namespace
}  // namespace fxr
