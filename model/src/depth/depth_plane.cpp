// Depth plane setup: the plane through the snapped vertices, in output units with P fraction
// bits below the output LSB (docs/depth.md, "Plane setup" and "Bit budget"). Integer only.
//
// Z(x, y) = z0 + dzdx * (x - xr) + dzdy * (y - yr), where (xr, yr) is the reference vertex (the
// lowest in y, then x), z0 its depth, and the slopes are the exact plane gradient rounded to
// nearest even. With P = g + S + 3 + k the plane's error at any sample of the triangle's bounding
// box is below 2^-k output LSB (proof in docs/depth.md).
#include <algorithm>

#include "fxr/depth/depth.hpp"

namespace fxr {

using fxp::i128;

std::int64_t quantize_vertex_depth(double z, int vertex_frac_bits) {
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
  // Output scale: UNORM n bits stores round(z * (2^n - 1)); D32F keeps z * 2^ZF (the plane is
  // then z * 2^(ZF + P) and depth_encode rounds it to a float).
  const i128 scale = p.depth_format == DepthFormat::D32F ? (i128(1) << ZF)
                                                         : (i128(1) << budgets.depth_out_bits) - 1;
  DepthPlane pl;
  pl.frac = P;
  // Reference vertex: the lowest (y, then x) of the three, not vertex 0, so that the plane, and
  // with it every stored depth, is the same for every rotation of the vertex order (the rounded
  // slopes are order-independent; only z0 + slope*dx depends on the reference). Found by
  // fuzz/fuzz_raster (docs/fuzzing.md): with vertex 0, rotating a triangle's vertices changed
  // stored depths by 1 LSB. The vertices are distinct (area2 > 0), so the choice is unique.
  int r = 0;
  for (int i = 1; i < 3; ++i)
    if (y[i] < y[r] || (y[i] == y[r] && x[i] < x[r])) r = i;
  pl.x_ref = x[r];
  pl.y_ref = y[r];
  // Vertex values scale * zv / 2^ZF with P fraction bits (exact when P >= ZF, otherwise rounded
  // to nearest even: an error of at most 1/2 unit, counted in the bound).
  std::array<i128, 3> zvert{};
  for (int i = 0; i < 3; ++i)
    zvert[i] = fxp::requantize(scale * zv[i], ZF, P, fxp::Quant::RndConv);
  pl.z0 = zvert[r];
  pl.zmin = std::min({zvert[0], zvert[1], zvert[2]});
  pl.zmax = std::max({zvert[0], zvert[1], zvert[2]});
  // dz/dx = sum_i a_i * zv_i / area2 with a_i = dE_i/dx of the edge opposite vertex i; since
  // sum_i a_i = 0 the vertex-0-relative form keeps the numerator small (|sum| <= 2^(ZF+1) amax).
  i128 sx = 0, sy = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const i128 a = i128(y[j]) - y[k];
    const i128 b = i128(x[k]) - x[j];
    sx += a * (i128(zv[i]) - zv[0]);
    sy += b * (i128(zv[i]) - zv[0]);
  }
  // Slopes in units of 2^-P output LSB per internal unit: scale * s * 2^(P - ZF) / area2, one
  // rounding (the numerator width is Budgets::depth_num_bits <= 127).
  const int up = std::max(P - ZF, 0), down = std::max(ZF - P, 0);
  const i128 den = i128(area2) * (i128(1) << down);
  pl.dzdx = fxp::div_round(scale * sx * (i128(1) << up), den, fxp::Quant::RndConv);
  pl.dzdy = fxp::div_round(scale * sy * (i128(1) << up), den, fxp::Quant::RndConv);
  return pl;
}

}  // namespace fxr
