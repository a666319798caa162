// Depth plane setup: the plane through the snapped vertices, in output units with P fraction
// bits (docs/formats.md, "Depth"). Integer only.
#include <algorithm>

#include "fxr/depth/depth.hpp"

namespace fxr {

using fxp::i128;

std::int64_t quantize_vertex_depth(float z, int vertex_frac_bits) {
  double d = z;
  if (!(d > 0.0)) d = 0.0;  // also maps NaN to 0; clip rejects non-finite vertices before
  if (d > 1.0) d = 1.0;
  return static_cast<std::int64_t>(fxp::from_double(d, vertex_frac_bits, fxp::Quant::RndConv));
}

DepthPlane make_depth_plane(const Budgets& budgets, const PrecisionConfig& p,
                            const std::array<std::int64_t, 3>& x,
                            const std::array<std::int64_t, 3>& y,
                            const std::array<std::int64_t, 3>& zv, std::int64_t area2) {
  const int P = budgets.depth_plane_frac;
  const int ZF = p.depth_vertex_frac_bits;
  const i128 scale = p.depth_format == DepthFormat::D32F
                         ? (i128(1) << ZF)
                         : (i128(1) << budgets.depth_out_bits) - 1;
  DepthPlane pl;
  pl.frac = P;
  pl.x_ref = x[0];
  pl.y_ref = y[0];
  // Vertex values scale * zv / 2^ZF with P fraction bits (exact when P >= ZF).
  std::array<i128, 3> zvert{};
  for (int i = 0; i < 3; ++i) zvert[i] = fxp::requantize(scale * zv[i], ZF, P, fxp::Quant::RndConv);
  pl.z0 = zvert[0];
  pl.zmin = std::min({zvert[0], zvert[1], zvert[2]});
  pl.zmax = std::max({zvert[0], zvert[1], zvert[2]});
  // dz/dx = sum_i a_i * zv_i / area2 with a_i = dE_i/dx of the edge opposite vertex i; since
  // sum_i a_i = 0 the vertex-0-relative form keeps the numerator small.
  i128 sx = 0, sy = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const i128 a = i128(y[j]) - y[k];
    const i128 b = i128(x[k]) - x[j];
    sx += a * (i128(zv[i]) - zv[0]);
    sy += b * (i128(zv[i]) - zv[0]);
  }
  const int up = std::max(P - ZF, 0), down = std::max(ZF - P, 0);
  const i128 den = i128(area2) << down;
  pl.dzdx = fxp::div_round((scale * sx) << up, den, fxp::Quant::RndConv);
  pl.dzdy = fxp::div_round((scale * sy) << up, den, fxp::Quant::RndConv);
  return pl;
}

}  // namespace fxr
