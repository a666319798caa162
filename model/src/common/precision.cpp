// derive_budgets(): range checks of the precision block, and the bit budgets of every integer
// datapath (derivations in docs/formats.md; each bound below is computed exactly in 128 bits).
#include "fxr/common/precision.hpp"

#include <algorithm>
#include <sstream>

namespace fxr {
namespace {

void check_range(const std::string& path, long long v, long long lo, long long hi) {
  if (v < lo || v > hi) {
    throw ConfigError(path, "value " + std::to_string(v) + " is out of range [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

// The range of every integer key (the table's); the rules between keys follow in derive_budgets.
struct RangeCheck {
  void operator()(const PrecisionKey& k, int v) const {
    check_range(std::string("precision.") + k.name, v, k.lo, k.hi);
  }
  void operator()(const PrecisionKey&, const TexturePrecision& t) const {
    validate(t, "precision.texture");
  }
  template <class Other>
  void operator()(const PrecisionKey&, const Other&) const {}  // enums, rounding, tile levels
};

int signed_bits_for(fxp::i128 magnitude) {  // two's complement width holding [-m, m]
  return fxp::bit_length(static_cast<fxp::u128>(magnitude)) + 1;
}

}  // namespace

void validate(const TexturePrecision& p, const std::string& key_prefix) {
  visit_texture_keys(p, [&](const PrecisionKey& k, int v) {
    check_range(key_prefix + "." + k.name, v, k.lo, k.hi);
  });
}

Budgets derive_budgets(const PrecisionConfig& c) {
  visit_precision_keys(c, RangeCheck{});
  if (c.max_viewport_bits > c.guard_band_bits) {
    throw ConfigError("precision.max_viewport_bits",
                      "the viewport (2^" + std::to_string(c.max_viewport_bits) +
                          " pixels) must fit inside the guard band (2^" +
                          std::to_string(c.guard_band_bits) + ")");
  }
  if (c.tile_levels.empty()) throw ConfigError("precision.tile_levels", "needs at least one level");
  for (std::size_t i = 0; i < c.tile_levels.size(); ++i) {
    const int t = c.tile_levels[i];
    const std::string key = "precision.tile_levels[" + std::to_string(i) + "]";
    if (t < kMinTileSize || t > kMaxTileSize || (t & (t - 1)) != 0)
      throw ConfigError(key, "tile size " + std::to_string(t) + " must be a power of two in [" +
                                 std::to_string(kMinTileSize) + ", " +
                                 std::to_string(kMaxTileSize) + "]");
    if (i > 0 && (t >= c.tile_levels[i - 1] || c.tile_levels[i - 1] % t != 0))
      throw ConfigError(key, "tile size " + std::to_string(t) +
                                 " must be smaller than and divide the level before (" +
                                 std::to_string(c.tile_levels[i - 1]) + ")");
  }
  if (c.depth_rounding != fxp::Quant::RndConv && c.depth_rounding != fxp::Quant::Trn)
    throw ConfigError("precision.depth_rounding", "must be rnd_conv or trn");
  // The seed table indexes the top T bits of the M-bit mantissa.
  check_range("precision.recip_table_bits", c.recip_table_bits, 1,
              std::min(16, c.recip_input_bits));

  using fxp::i128;
  const int S = c.subpixel_bits, g = c.guard_band_bits, v = c.max_viewport_bits;
  Budgets b;
  // Snapped vertices: |x_w| <= 2^g pixels, X = 2 * round(x_w * 2^S)  =>  |X| <= 2^(g+S+1).
  const i128 xmax = i128(1) << (g + S + 1);
  b.coord_bits = signed_bits_for(xmax);
  // A = Y_j - Y_k, B = X_k - X_j:  |A|, |B| <= 2 * xmax.
  const i128 amax = 2 * xmax;
  b.edge_coef_bits = signed_bits_for(amax);
  // Samples are visited inside the viewport [0, 2^v) plus, at tile corners and one step past
  // a tile, up to one top-level tile beyond it: 0 <= x_s < (2^v + T0) * 2^(S+1) = xs.
  const i128 smax = (i128(1) << v) + c.tile_levels.front();
  const i128 xs = smax << (S + 1);
  // E = A*x_s + B*y_s + C with C = -(A*X_j + B*Y_j), |C| <= 2 * amax * xmax, so every partial
  // sum of the evaluation, and E - bias, is bounded by |E| <= 2 * amax * (xs + xmax).
  const i128 emax = 2 * amax * (xs + xmax);
  b.edge_value_bits = signed_bits_for(emax);
  if (b.edge_value_bits > 64) {
    throw ConfigError("precision.subpixel_bits",
                      "edge functions need " + std::to_string(b.edge_value_bits) +
                          " bits (subpixel_bits=" + std::to_string(S) +
                          ", guard_band_bits=" + std::to_string(g) +
                          "); the widest supported accumulator is 64 bits: lower one of them");
  }
  b.edge_accum_bits = 64;  // the walk evaluates every edge in int64 (model/src/raster)

  // Depth plane (docs/formats.md, "Depth"): output scale 2^n - 1 (UNORM) or 2^ZF (D32F),
  // P = (g + S + 3) + k fraction bits below the output LSB. A covered sample is within
  // 2^(g+S+2) internal units of vertex 0 in x and in y, so the coefficient rounding (<= 1/2 unit
  // each) and z0's (<= 1/2) add up to at most 2^(g+S+2) + 1/2 < 2^(P-k) units.
  const int ZF = c.depth_vertex_frac_bits;
  b.depth_out_bits = c.depth_format == DepthFormat::D16   ? 16
                     : c.depth_format == DepthFormat::D24 ? 24
                                                          : ZF;
  b.depth_plane_frac = (g + S + 3) + c.depth_plane_guard_bits;
  // Coefficient numerator: (2^n - 1) * sum(A_i * (Zv_i - Zv_0)) * 2^max(P - ZF, 0), with
  // |sum| <= 2 * amax * 2^ZF.
  b.depth_num_bits =
      b.depth_out_bits + b.edge_coef_bits + 1 + ZF + std::max(b.depth_plane_frac - ZF, 0) + 1;
  // Slopes: dz/dx = scale * 2^P * sum(A_i * dZ_i) / (area2 * 2^ZF) rounded, with
  // |sum| <= 2 * amax * 2^ZF and area2 >= 4 (snapped coordinates are even, so area2 is a
  // non-zero multiple of 4): |dz/dx| <= 2^n * 2^P * 2 * 2^(g+S+2) / 4 + 1 <= 2^(n+P+g+S+2).
  const int slope_mag_bits = b.depth_out_bits + b.depth_plane_frac + g + S + 2;
  b.depth_coef_bits = slope_mag_bits + 1;
  // Evaluation z0 + dzdx*dx + dzdy*dy at any sample of the guard band, |dx|, |dy| <= 2 * xmax =
  // 2^(g+S+2): each term < 2^(slope_mag_bits + g+S+2), z0 <= 2^(n+P), so every partial sum is
  // below 2^(slope_mag_bits + g+S+4). (A sliver's terms cancel to a value in range, but the
  // partial sums must fit on the way.)
  b.depth_eval_bits = slope_mag_bits + g + S + 5;
  if (b.depth_num_bits > 127 || b.depth_eval_bits > 127) {
    throw ConfigError("precision.depth_vertex_frac_bits",
                      "depth plane needs " +
                          std::to_string(std::max(b.depth_num_bits, b.depth_eval_bits)) +
                          " bits; the widest supported intermediate is 127: lower "
                          "depth_vertex_frac_bits, depth_plane_guard_bits or subpixel_bits");
  }
  // Perspective interpolation: sum of three E_i * q_i with E_i >= 0, q_i < 2^QF.
  b.persp_sum_bits = (b.edge_value_bits - 1) + c.inv_w_bits + 2;
  if (b.persp_sum_bits > 126) {
    throw ConfigError("precision.inv_w_bits", "perspective sum needs " +
                                                  std::to_string(b.persp_sum_bits) +
                                                  " bits; the widest supported is 126");
  }
  return b;
}

std::string Budgets::str() const {
  std::ostringstream o;
  o << "vertex coordinate      s" << coord_bits - 1 << " (" << coord_bits << " bits)\n"
    << "edge coefficient A, B  " << edge_coef_bits << " bits\n"
    << "edge value E, C        " << edge_value_bits << " bits (accumulator " << edge_accum_bits
    << ")\n"
    << "depth output scale     " << depth_out_bits
    << " bits, plane fraction P = " << depth_plane_frac << "\n"
    << "depth plane setup      " << depth_num_bits << " bits (of 127)\n"
    << "depth plane slope      " << depth_coef_bits << " bits, evaluation " << depth_eval_bits
    << " bits (of 127)\n"
    << "perspective sum        " << persp_sum_bits << " bits (of 126)\n";
  return o.str();
}

}  // namespace fxr
