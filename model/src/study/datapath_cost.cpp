// The datapath cost proxy (docs/accuracy-vs-cost.md, "The datapath cost model"): each block's
// adders and multipliers, as the model's datapath forms them, sized by the precision fields and
// the budgets. Every line below is one row of the doc's table; tests/study derives the numbers of
// two configurations by hand from that table.
//
// The rules: an n-bit adder, subtractor or comparator is n full adders (FA); an n x m multiplier
// is n*m; an array divider of q quotient bits by a d-bit divisor is q*d; a rounding (RNE or half
// up) of a w-bit value is one w-bit adder (the half-LSB constant and the tie bit carried through
// the value); shifts (by constants, or by a normalizer), muxes, sign tests, OR trees, constant
// clamps, registers and control are free. An adder is as wide as its result.
#include "fxr/study/datapath_cost.hpp"

namespace fxr {

namespace {

using u64 = std::uint64_t;

// Samples of a 2x2 quad, evaluated in parallel: every per-sample unit is replicated this often.
constexpr u64 kQuadSamples = 4;
// Colour channels of the attribute blend and of the texture filter (RGBA).
constexpr u64 kChannels = 4;
// Texel channel width (RGBA8).
constexpr u64 kTexelBits = 8;

u64 add(int n) {
  return u64(n);
}
u64 mul(int n, int m) {
  return u64(n) * u64(m);
}

// Setup's edges (once per triangle) and the rasterizer's per-sample edge evaluators.
u64 edge_cost(const Budgets& b) {
  const int CB = b.coord_bits, AB = b.edge_coef_bits, EB = b.edge_value_bits;
  // Per edge: a = Y_j - Y_k, b = X_k - X_j (two CB-bit subtractors) and c = -(a X_j + b Y_j)
  // (two AB x CB products, one EB-bit adder; the tie bias is its carry-in).
  const u64 edges = 3 * (2 * add(CB) + 2 * mul(AB, CB) + add(EB));
  // area2 = b_2 a_1 - b_1 a_2 from the coefficients already formed: two AB x AB products, one
  // EB-bit adder.
  const u64 area = 2 * mul(AB, AB) + add(EB);
  // Per sample and edge one EB-bit adder: sample 0 is the walker's quad step, samples 1..3 add
  // the one-pixel steps a 2^(S+1), b 2^(S+1) (shifts). The inside test is the OR's sign bit.
  const u64 samples = kQuadSamples * 3 * add(EB);
  return edges + area + samples;
}

// The depth plane: setup (once per triangle), the quad's first sample, the per-sample steps,
// clamp, encoding and test (as the RTL depth unit, docs/rtl.md, and the fragment path's quads).
u64 depth_cost(const PrecisionConfig& p, const Budgets& b) {
  const int AB = b.edge_coef_bits, EB = b.edge_value_bits, CB = b.coord_bits;
  const int DC = b.depth_coef_bits, DE = b.depth_eval_bits, DN = b.depth_num_bits;
  const int n = b.depth_out_bits, P = b.depth_plane_frac, ZF = p.depth_vertex_frac_bits;
  const bool unorm = p.depth_format != DepthFormat::D32F;
  // -- setup --
  // dZ_i = zv_i - zv_0 (i = 1, 2) of the u0.ZF vertex depths: two (ZF+2)-bit subtractors.
  u64 c = 2 * add(ZF + 2);
  // Per slope sum_i a_i dZ_i (b_i for dz/dy): two AB x (ZF+2) products and their adder.
  c += 2 * (2 * mul(AB, ZF + 2) + add(AB + ZF + 2));
  // The output scale: UNORM 2^n - 1, a shift and a DN-bit subtractor per slope; D32F 2^ZF, a
  // shift. (2^max(P - ZF, 0) is a shift too.)
  if (unorm) c += 2 * add(DN);
  // Per slope the division by area2: DC + 1 quotient bits (one for the rounding) of EB-bit
  // subtracts, and the rounding adder of the DC + 1 bits.
  c += 2 * (mul(DC + 1, EB) + add(DC + 1));
  // The three vertex values scale * zv / 2^ZF with P fraction bits: UNORM (zv << n) - zv, an
  // (n+ZF+1)-bit subtractor, rounded where P < ZF; D32F zv << P exactly, free.
  if (unorm) c += 3 * (add(n + ZF + 1) + (P < ZF ? add(n + ZF + 1) : 0));
  // zmin, zmax of the three: three comparators of n + P + 1 bits.
  c += 3 * add(n + P + 1);
  // -- the quad's first sample --
  // dx = x_s - x_ref, dy (CB+1 bits), dzdx dx and dzdy dy (DC x (CB+1) products, DE bits wide)
  // and z0 + both (two DE-bit adders).
  c += 2 * add(CB + 1) + 2 * mul(DC, CB + 1) + 2 * add(DE);
  // Samples 1..3: one DE-bit adder each (the one-pixel steps dzdx 2^(S+1), dzdy 2^(S+1)).
  c += (kQuadSamples - 1) * add(DE);
  // -- per sample --
  // Clamp to [zmin, zmax] (two DE-bit comparators; >= 0 is the sign); the encoding's rounding
  // of the DE-bit value (UNORM rnd_conv and D32F; trn is a truncation, free; the float's
  // normalizer is a shift); the depth test (a comparator of the stored width).
  const bool rounds = !unorm || p.depth_rounding == fxp::Quant::RndConv;
  const int stored = unorm ? n : 32;
  c += kQuadSamples * (2 * add(DE) + (rounds ? add(DE) : 0) + add(stored));
  return c;
}

// Perspective: n_i = E_i q_i and their sum per sample, and the sum's rounding to the
// reciprocal's input m (the leading-one normalizer is a shift). Affine (q_i all equal): n_i =
// E_i, whose sum is area2 at every sample, so m is area2's, rounded once per triangle.
u64 persp_cost(const PrecisionConfig& p, const Budgets& b) {
  const int EB = b.edge_value_bits, PS = b.persp_sum_bits, QF = p.inv_w_bits;
  if (p.interpolation == InterpMode::Affine) return add(EB);
  return kQuadSamples * (3 * mul(EB, QF) + 2 * add(PS) + add(PS));
}

// One Newton-Raphson step r' = r (2 - m r): m r ((M+1) x (W+1)) rounded to u1.W, 2 - p ((W+2)
// bits), r (2 - p) ((W+1) x (W+2)) rounded to u1.W.
u64 recip_step_cost(int M, int W) {
  return mul(M + 1, W + 1) + add(M + W + 2) + add(W + 2) + mul(W + 1, W + 2) + add(2 * W + 3);
}

// The reciprocal unit: k steps unrolled and the output rounding of the (W+1)-bit iterate to R
// bits (the clamp's bounds are constants). One unit per sample in perspective mode; one per
// triangle in affine mode, where m is area2's.
u64 recip_cost(const PrecisionConfig& p) {
  const int M = p.recip_input_bits, W = p.recip_output_bits + 2;
  const u64 unit = u64(p.recip_iterations) * recip_step_cost(M, W) + add(W + 1);
  return p.interpolation == InterpMode::Affine ? unit : kQuadSamples * unit;
}

// Barycentrics from n_i and r, the convex-combination fix-up, and the RGBA blend.
u64 interp_cost(const PrecisionConfig& p, const Budgets& b) {
  const int EB = b.edge_value_bits, QF = p.inv_w_bits, R = p.recip_output_bits;
  const int BF = p.bary_frac_bits, AF = p.attr_frac_bits;
  const int NW = p.interpolation == InterpMode::Affine ? EB : EB + QF;  // width of n_i
  // lambda_1, lambda_2: n_i x r (NW x (R+1)) and its rounding to u1.BF (the clamp to 2^BF is a
  // constant compare).
  u64 sample = 2 * (mul(NW, R + 1) + add(NW + R + 1));
  // l_1 + l_2, 2^BF - l_1 (the clamp of l_2), 2^BF - l_1 - l_2 = l_0: three (BF+2)-bit adders.
  sample += 3 * add(BF + 2);
  // Per channel a_0 2^BF + l_1 (a_1 - a_0) + l_2 (a_2 - a_0): attributes are s15.AF (16 + AF
  // bits), their differences AF + 17; two (BF+1) x (AF+17) products, two adders and the rounding
  // of the (BF+AF+16)-bit sum (a convex combination; the two's complement wrap of narrower
  // adders leaves it exact).
  sample += kChannels * (2 * mul(BF + 1, AF + 17) + 2 * add(BF + AF + 16) + add(BF + AF + 16));
  // Setup's part of the blend: the differences a_1 - a_0, a_2 - a_0 per channel, once.
  const u64 triangle = kChannels * 2 * add(AF + 17);
  return kQuadSamples * sample + triangle;
}

// One bilinear RGBA filter per sample and the trilinear blend of two levels' unrounded sums
// (fxr/texture, docs/texture.md). The second level's sum is the same filter's second pass. Not
// counted: addressing and wrap (integer parts of u, v), the LOD unit (sized by the int32
// coordinates, the maximum texture size and its log2's 64-bit mantissa, not by a knob).
u64 texture_cost(const TexturePrecision& t) {
  const int SB = t.subtexel_bits, LF = t.lod_frac_bits, CF = t.coord_frac_bits;
  // alpha, beta: the CF-bit fraction of u - 1/2 (subtracting 1/2 from the fraction flips its top
  // bit) rounded half up to SB bits, where SB < CF (else a shift).
  u64 sample = SB < CF ? 2 * add(CF) : 0;
  // 2^SB - alpha, 2^SB - beta and the four weights (SB+1) x (SB+1), each at most 2^2SB.
  sample += 2 * add(SB + 1) + 4 * mul(SB + 1, SB + 1);
  // Per channel four weight x texel products ((2SB+1) x 8) and their sum (below 2^(2SB+8)).
  sample += kChannels * (4 * mul(2 * SB + 1, kTexelBits) + 3 * add(2 * SB + 8));
  // Trilinear: 2^LF - delta, then per channel (2^LF - delta) S_lo + delta S_hi ((LF+1) x
  // (2SB+8) products, one adder) and the one rounding of the (2SB+LF+8)-bit result to u8. A
  // bilinear sample takes the blend with delta = 0: the same rounding. LF = 0: delta is always 0,
  // no blend, only the bilinear sum's rounding.
  if (LF > 0) {
    sample += add(LF + 1) + kChannels * (2 * mul(LF + 1, 2 * SB + 8) + add(2 * SB + LF + 8) +
                                         add(2 * SB + LF + 8));
  } else {
    sample += kChannels * add(2 * SB + 8);
  }
  return kQuadSamples * sample;
}

}  // namespace

DatapathCost datapath_cost(const PrecisionConfig& p, const Budgets& b) {
  if (!(b == derive_budgets(p)))
    throw InternalError("datapath_cost: the budgets were not derived from this precision");
  DatapathCost c;
  c.edge_fa = edge_cost(b);
  c.depth_fa = depth_cost(p, b);
  c.persp_fa = persp_cost(p, b);
  c.recip_fa = recip_cost(p);
  // The table's W fraction bits per entry (u1.W entries in (1/2, 1], integer bit 0): the
  // contents of one copy, whatever the read ports of the per-sample units cost.
  c.recip_rom_bits = (u64(1) << p.recip_table_bits) * u64(p.recip_output_bits + 2);
  c.interp_fa = interp_cost(p, b);
  c.texture_fa = texture_cost(p.texture);
  c.total_fa = c.edge_fa + c.depth_fa + c.persp_fa + c.recip_fa + c.interp_fa + c.texture_fa;
  // Depth read for the test and written on a pass (the worst case, per covered sample): D24 is
  // held in a 32-bit word, as the model's depth buffer and the X8_D24 / D24S8 formats hold it.
  const int word = p.depth_format == DepthFormat::D16 ? 2 : 4;
  c.depth_bytes = 2 * word;
  c.color_bytes = 4;  // RGBA8 written; the model has no blending, so nothing is read
  return c;
}

std::vector<std::pair<std::string, std::uint64_t>> datapath_cost_columns(const DatapathCost& c) {
  return {{"cost_edge_fa", c.edge_fa},
          {"cost_depth_fa", c.depth_fa},
          {"cost_persp_fa", c.persp_fa},
          {"cost_recip_fa", c.recip_fa},
          {"cost_interp_fa", c.interp_fa},
          {"cost_texture_fa", c.texture_fa},
          {"cost_total_fa", c.total_fa},
          {"cost_recip_rom_bits", c.recip_rom_bits},
          {"bytes_depth", std::uint64_t(c.depth_bytes)},
          {"bytes_color", std::uint64_t(c.color_bytes)}};
}

}  // namespace fxr
