// The logic-depth model (fxr/timing/logic_depth.hpp, docs/timing.md "Logic depth"). Each unit's
// path is the chain of the units that datapath_cost (docs/accuracy-vs-cost.md) counts for the same
// block, in the order a value passes through them; units side by side (the four samples of a
// quad, the channels, the two slopes) are one level of the path, and what that model counts free
// (constant shifts, sign tests, muxes, constant clamps) adds no level. A 3:2 compressor that
// merges a third operand into a sum is one level.
#include "fxr/timing/logic_depth.hpp"

#include <algorithm>

namespace fxr::timing {

int add_levels(int n) {
  int levels = 0;
  while ((1 << levels) < n)
    ++levels;
  return std::max(levels, 1);
}

int wallace_stages(int rows) {
  int stages = 0;
  while (rows > 2) {
    rows = 2 * (rows / 3) + rows % 3;
    ++stages;
  }
  return stages;
}

int mul_levels(int n, int m) {
  return wallace_stages(std::min(n, m)) + add_levels(n + m);
}

int rom_levels(int address_bits) {
  return add_levels(address_bits) + 2;
}

namespace {

constexpr int kCsa = 1;  // a 3:2 compressor level: a third operand merged into a sum
constexpr int kTexelBits = 8;

// E = a x + b y + c at the first sample (AB x CB products, the three terms in one 3:2 level and
// an EB-bit adder), then the one-pixel (coverage) or tile-size (tile test) offsets: a second
// EB-bit adder. The inside test is the sign bit (the tie bias is the carry-in), the tile's
// largest and smallest corner are selected by the coefficients' signs (a mux).
int edge_levels(const Budgets& b) {
  return mul_levels(b.edge_coef_bits, b.coord_bits) + kCsa + add_levels(b.edge_value_bits) +
         add_levels(b.edge_value_bits);
}

// dx = x_s - x_ref ((CB+1)-bit subtractor), dzdx dx (DC x (CB+1)), z0 + dzdx dx + dzdy dy (3:2
// and a DE-bit adder), the one-pixel step of samples 1..3 (DE), the clamp to [zmin, zmax] (two
// DE-bit comparators side by side), the rounding of the DE-bit value (UNORM rnd_conv and D32F;
// trn truncates) and the depth test (a comparator of the stored width: n, or 32 for D32F).
int depth_levels(const PrecisionConfig& p, const Budgets& b) {
  const bool unorm = p.depth_format != DepthFormat::D32F;
  const bool rounds = !unorm || p.depth_rounding == fxp::Quant::RndConv;
  const int DE = b.depth_eval_bits;
  return add_levels(b.coord_bits + 1) + mul_levels(b.depth_coef_bits, b.coord_bits + 1) + kCsa +
         add_levels(DE) + add_levels(DE) + add_levels(DE) + (rounds ? add_levels(DE) : 0) +
         add_levels(unorm ? b.depth_out_bits : 32);
}

// The seed table (T address bits); per Newton-Raphson step m r ((M+1) x (W+1)) and its rounding
// to u1.W (an (M+W+2)-bit adder), 2 - p ((W+2) bits), r (2 - p) ((W+1) x (W+2)) and its rounding
// ((2W+3) bits); the output rounding of the (W+1)-bit iterate to R bits (the clamp's bounds are
// constants). W = R + 2.
int reciprocal_levels(const PrecisionConfig& p) {
  const int M = p.recip_input_bits, W = p.recip_output_bits + 2;
  const int step = mul_levels(M + 1, W + 1) + add_levels(M + W + 2) + add_levels(W + 2) +
                   mul_levels(W + 1, W + 2) + add_levels(2 * W + 3);
  return rom_levels(p.recip_table_bits) + p.recip_iterations * step + add_levels(W + 1);
}

// The interpolator without the reciprocal. Perspective: n_i = E_i q_i (EB x QF) and their sum
// (3:2 and a PS-bit adder), the reciprocal's input; then, as in affine mode (n_i = E_i):
// lambda_i = n_i r (NW x (R+1)) rounded to u1.BF (an (NW+R+1)-bit adder), the convex fix-up
// ((BF+2)-bit adders), per channel the blend l_1 (a_1 - a_0) + l_2 (a_2 - a_0) + a_0 2^BF
// ((BF+1) x (AF+17) products, 3:2 and a (BF+AF+16)-bit adder) and its rounding (BF+AF+16).
int interp_levels(const PrecisionConfig& p, const Budgets& b) {
  const int EB = b.edge_value_bits, QF = p.inv_w_bits, R = p.recip_output_bits;
  const int BF = p.bary_frac_bits, AF = p.attr_frac_bits;
  const bool persp = p.interpolation == InterpMode::Perspective;
  const int NW = persp ? EB + QF : EB;
  int levels = persp ? mul_levels(EB, QF) + kCsa + add_levels(b.persp_sum_bits) : 0;
  levels += mul_levels(NW, R + 1) + add_levels(NW + R + 1) + add_levels(BF + 2);
  levels +=
      mul_levels(BF + 1, AF + 17) + kCsa + add_levels(BF + AF + 16) + add_levels(BF + AF + 16);
  return levels;
}

// The texture filter (the part of the texture stage the precision sizes): alpha, beta rounded
// half up from the CF-bit fraction to SB bits (a CF-bit adder where SB < CF, else a shift),
// 2^SB - alpha ((SB+1) bits), the weights (SB+1) x (SB+1), weight x texel ((2SB+1) x 8), the sum
// of four (two 3:2 levels and a (2SB+8)-bit adder); trilinear (LF > 0): (2^LF - delta) S_lo +
// delta S_hi ((LF+1) x (2SB+8), one adder of 2SB+LF+8 bits) and the rounding to u8; LF = 0: the
// bilinear sum's rounding only.
int texture_levels(const TexturePrecision& t) {
  const int SB = t.subtexel_bits, LF = t.lod_frac_bits, CF = t.coord_frac_bits;
  int levels = (SB < CF ? add_levels(CF) : 0) + add_levels(SB + 1) + mul_levels(SB + 1, SB + 1) +
               mul_levels(2 * SB + 1, kTexelBits) + 2 * kCsa + add_levels(2 * SB + 8);
  if (LF > 0)
    levels += mul_levels(LF + 1, 2 * SB + 8) + 2 * add_levels(2 * SB + LF + 8);
  else
    levels += add_levels(2 * SB + 8);
  return levels;
}

}  // namespace

UnitLevels unit_levels(const PrecisionConfig& p, const Budgets& b) {
  UnitLevels u;
  u.tile_walk = edge_levels(b);
  u.coverage = edge_levels(b);
  u.depth = depth_levels(p, b);
  u.reciprocal = reciprocal_levels(p);
  u.interp = interp_levels(p, b);
  u.texture = texture_levels(p.texture);
  return u;
}

UnitLevels unit_levels(const PrecisionConfig& p) {
  return unit_levels(p, derive_budgets(p));
}

PrecisionConfig calibration_precision(const PrecisionConfig& p) {
  PrecisionConfig c;
  c.vertex_arithmetic = p.vertex_arithmetic;
  c.snap_rounding = p.snap_rounding;
  c.tie_rule = p.tie_rule;
  c.depth_format = p.depth_format;
  c.depth_rounding = p.depth_rounding;
  c.depth_bias_r = p.depth_bias_r;
  c.depth_bias_slope = p.depth_bias_slope;
  c.interpolation = p.interpolation;
  c.recip_iterations = p.recip_iterations;
  return c;
}

int latency_from_levels(int calibration_latency, int levels, int calibration_levels,
                        int levels_per_cycle) {
  const int d = levels - calibration_levels, n = std::max(levels_per_cycle, 1);
  const int cycles = d > 0 ? (d + n - 1) / n : -((-d) / n);
  return std::max(1, calibration_latency + cycles);
}

}  // namespace fxr::timing
