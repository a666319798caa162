// Interpolators: perspective-correct (or affine) barycentrics through the reciprocal unit, the
// attribute blend and the RGBA8 pack (docs/interp.md). Integer only.
//
// Follows the Vulkan spec, `primsrast` ("Basic Polygon Rasterization": perspective-correct
// barycentrics a_i / w_i normalized by their sum; noperspective uses the screen-space ones) and
// `fundamentals` ("Fixed-Point Data Conversions": UNORM8 = round(clamp(c, 0, 1) * 255)).
#include "fxr/interp/interp.hpp"

#include <algorithm>
#include <string>

#include "fxr/common/host_cpu.hpp"

namespace fxr {

using fxp::i128;

namespace {

RecipConfig recip_config(const PrecisionConfig& p) {
  return RecipConfig{p.recip_input_bits, p.recip_table_bits, p.recip_iterations,
                     p.recip_output_bits};
}

}  // namespace

InterpConfig make_interp_config(const PrecisionConfig& p, const Budgets& b) {
  if (!(b == derive_budgets(p)))
    throw InternalError("make_interp_config: the budgets were not derived from this precision");
  // |E_i| < 2^(edge_value_bits - 1), q_i < 2^QF, r <= 2^R: E_i * q_i * r needs
  // edge_value_bits + QF + R signed bits (= persp_sum_bits + R - 1).
  const int bits = b.edge_value_bits + p.inv_w_bits + p.recip_output_bits;
  if (bits > 128) {
    throw ConfigError("precision.recip_output_bits",
                      "the barycentric product E*q*r needs " + std::to_string(bits) +
                          " bits; the widest supported is 128: lower recip_output_bits or "
                          "inv_w_bits");
  }
  return InterpConfig(p, bits);
}

Interpolator::Interpolator(const InterpConfig& cfg)
    : cfg_(cfg), recip_(recip_config(cfg.precision)) {
  blend_lanes_ = interp_detail::simd_bary_cpu() && !scalar_only();
  simd_ = blend_lanes_ &&
          interp_detail::simd_bary_fits(recip_, cfg.precision.bary_frac_bits, simd_widths_);
}

std::array<std::int64_t, 3> Interpolator::barycentrics_from_edges(
    const std::array<i128, 3>& e, const std::array<std::int64_t, 3>& q_in,
    InterpStats& stats) const {
  const PrecisionConfig& p = cfg_.precision;
  const int M = p.recip_input_bits, R = p.recip_output_bits, BF = p.bary_frac_bits;
  const bool affine = p.interpolation == InterpMode::Affine;
  std::array<i128, 3> q{};
  for (int i = 0; i < 3; ++i)
    q[i] = affine ? i128(1) : i128(q_in[i]);

  std::array<i128, 3> n{};
  auto weigh = [&](bool clamp_negative) {
    i128 s = 0;
    for (int i = 0; i < 3; ++i) {
      n[i] = (clamp_negative ? std::max(e[i], i128(0)) : e[i]) * q[i];
      s += n[i];
    }
    return s;
  };
  i128 sum = weigh(false);
  ++stats.fragments;
  if (sum <= 0) {
    // Only outside the triangle, where the extrapolated 1/w reaches 0. With negative edge values
    // clamped, sum(E) >= area2 > 0; if every q is 0 as well, fall back to affine weights.
    ++stats.clamped_outside;
    sum = weigh(true);
    if (sum <= 0) {
      q = {1, 1, 1};
      sum = weigh(true);
    }
    // No positive edge value at all (impossible for edge values of a triangle, whose sum is
    // area2 > 0): vertex 0's value.
    if (sum <= 0) return {std::int64_t(1) << BF, 0, 0};
  }

  // sum = m * 2^lead with m in [1, 2) as u1.M, rounded half-to-even.
  int lead = fxp::bit_length(static_cast<fxp::u128>(sum)) - 1;
  i128 m = 0;
  if (lead > M) {
    m = fxp::round_shift(sum, lead - M, fxp::Quant::RndConv);
    if (m == (i128(2) << M)) {  // rounded up to 2: renormalize
      m >>= 1;
      ++lead;
    }
  } else {
    m = sum << (M - lead);
  }
  const i128 r = i128(recip_(std::uint64_t(m)));  // ~ 2^R / m
  ++stats.reciprocals;

  // lambda_i * 2^BF = n_i / sum * 2^BF ~ n_i * r * 2^(BF - R - lead).
  const i128 one = i128(1) << BF;
  const int s = R + lead - BF;
  auto lambda = [&](int i) -> i128 {
    const i128 v = n[i] * r;  // |v| < 2^(product_bits - 1) <= 2^127
    if (v <= 0) return 0;
    if (s >= 0) return std::min(fxp::round_shift(v, s, fxp::Quant::RndConv), one);
    // Scale up: a value of at least 2^(BF+1) before the shift clamps anyway.
    if (fxp::bit_length(static_cast<fxp::u128>(v)) > BF + 1) return one;
    return std::min(v << -s, one);
  };
  std::array<std::int64_t, 3> l{};
  l[1] = std::int64_t(lambda(1));
  l[2] = std::int64_t(lambda(2));
  if (l[1] + l[2] > one) l[2] = std::int64_t(one) - l[1];
  l[0] = std::int64_t(one) - l[1] - l[2];
  return l;
}

std::array<std::int64_t, 3> Interpolator::barycentrics(const SetupTriangle& tri, int px, int py,
                                                       InterpStats& stats) const {
  const int S = cfg_.precision.subpixel_bits;
  const i128 xs = sample_coord(px, S), ys = sample_coord(py, S);
  std::array<i128, 3> e{};
  for (int i = 0; i < 3; ++i) {
    const EdgeEq& ed = tri.edge[i];
    e[i] = i128(ed.a) * xs + i128(ed.b) * ys + ed.c;  // unbiased: the tie bias is not applied
  }
  return barycentrics_from_edges(e, tri.q, stats);
}

void Interpolator::attributes(const SetupTriangle& tri, const std::array<std::int64_t, 3>& bary,
                              std::array<std::int32_t, kMaxAttributes>& out) const {
  const int BF = cfg_.precision.bary_frac_bits;
  const int count = std::clamp(tri.num_attributes, 0, kMaxAttributes);
  out.fill(0);
  for (int c = 0; c < count; ++c) {
    i128 acc = 0;  // |acc| <= 2^BF * 2^31: a convex combination of int32 values
    for (int i = 0; i < 3; ++i)
      acc += i128(bary[i]) * tri.attr[i][c];
    out[c] = std::int32_t(fxp::round_shift(acc, BF, fxp::Quant::RndConv));
  }
}

void Interpolator::sums_barycentrics(const i128* n1, const i128* n2, const i128* sum, int count,
                                     std::array<std::int64_t, 3>* out, InterpStats& stats) const {
  if (!simd_) {
    for (int j = 0; j < count; ++j)
      out[j] = from_sums(n1[j], n2[j], sum[j], stats);
    return;
  }
  for (int j0 = 0; j0 < count; j0 += interp_detail::kSimdBaryLanes) {
    LaneBatch b;
    int dest[interp_detail::kSimdBaryLanes];
    const int n = std::min(count - j0, interp_detail::kSimdBaryLanes);
    for (int j = j0; j < j0 + n; ++j) {
      if (add_lane(b, n1[j], n2[j], sum[j]))
        dest[b.count - 1] = j;
      else
        out[j] = from_sums(n1[j], n2[j], sum[j], stats);
    }
    finish_lanes(b, stats,
                 [&](int lane, const std::array<std::int64_t, 3>& l) { out[dest[lane]] = l; });
  }
}

BaryPlanes Interpolator::planes(const SetupTriangle& tri) const {
  BaryPlanes p;
  planes_into(tri, p);
  return p;
}

void Interpolator::planes_into(const SetupTriangle& tri, BaryPlanes& p) const {
  const bool affine = cfg_.precision.interpolation == InterpMode::Affine;
  const int step = cfg_.precision.subpixel_bits + 1;  // one pixel is 2^(S+1) internal units
  // The members the narrow form sets, as a new BaryPlanes has them until then.
  p.narrow = false;
  p.x0 = p.y0 = 0;
  p.x1 = p.y1 = -1;
  p.n_org = p.dx64 = p.dy64 = {};
  for (int i = 0; i < 3; ++i) {
    const i128 q = affine ? i128(1) : i128(tri.q[std::size_t(i)]);
    const EdgeEq& e = tri.edge[std::size_t(i)];
    p.a[i] = i128(e.a) * q;
    p.b[i] = i128(e.b) * q;
    p.c[i] = i128(e.c) * q;
    p.dx[i] = p.a[i] * (i128(1) << step);
    p.dy[i] = p.b[i] * (i128(1) << step);
  }
  // The narrow form over the bounding box widened to whole quads (a quad's first pixel is even).
  const Rect& bb = tri.bbox;
  if (bb.empty()) return;
  const int x0 = bb.x0 & ~1, y0 = bb.y0 & ~1, x1 = (bb.x1 - 1) | 1, y1 = (bb.y1 - 1) | 1;
  const int S = cfg_.precision.subpixel_bits;
  const i128 limit = i128(1) << 61;
  auto value = [&](int i, int px, int py) {
    return p.a[i] * sample_coord(px, S) + p.b[i] * sample_coord(py, S) + p.c[i];
  };
  bool fits = true;
  for (int i = 0; i < 3; ++i)
    for (const int px : {x0, x1})
      for (const int py : {y0, y1}) {
        const i128 v = value(i, px, py);
        fits = fits && v <= limit && v >= -limit;
      }
  if (!fits) return;
  p.narrow = true;
  p.x0 = x0;
  p.y0 = y0;
  p.x1 = x1;
  p.y1 = y1;
  for (int i = 0; i < 3; ++i) {
    // |dx_i| = |n_i(x0 + 1, y0) - n_i(x0, y0)| <= 2^62 (x1 > x0: the range is whole quads).
    p.n_org[i] = std::int64_t(value(i, x0, y0));
    p.dx64[i] = std::int64_t(p.dx[i]);
    p.dy64[i] = std::int64_t(p.dy[i]);
  }
}

AttrBlend Interpolator::attr_blend(const SetupTriangle& tri) const {
  AttrBlend ab;
  attr_blend_into(tri, ab);
  return ab;
}

void Interpolator::attr_blend_into(const SetupTriangle& tri, AttrBlend& ab) const {
  const int BF = cfg_.precision.bary_frac_bits;
  ab.count = std::clamp(tri.num_attributes, 0, kMaxAttributes);
  for (int c = 0; c < ab.count; ++c) {
    const std::int64_t a0 = tri.attr[0][c], a1 = tri.attr[1][c], a2 = tri.attr[2][c];
    ab.base[c] = std::uint64_t(a0) << BF;  // a0 * 2^BF in two's complement
    ab.d1[c] = std::uint64_t(a1 - a0);
    ab.d2[c] = std::uint64_t(a2 - a0);
  }
  for (int c = ab.count; c < kMaxAttributes; ++c)  // 0 from count on, as in a new one
    ab.base[c] = ab.d1[c] = ab.d2[c] = 0;
}

void Interpolator::blend(const AttrBlend& ab, const std::array<std::int64_t, 3>& bary,
                         std::array<std::int32_t, kMaxAttributes>& out) const {
  const int BF = cfg_.precision.bary_frac_bits;
  if (blend_lanes_) {
    interp_detail::simd_blend_attrs(ab.base.data(), ab.d1.data(), ab.d2.data(), ab.count, BF,
                                    bary[1], bary[2], out.data());
    return;
  }
  const std::uint64_t l1 = std::uint64_t(bary[1]), l2 = std::uint64_t(bary[2]);
  out.fill(0);
  for (int c = 0; c < ab.count; ++c) {
    const std::int64_t acc = std::int64_t(ab.base[c] + l1 * ab.d1[c] + l2 * ab.d2[c]);
    out[c] = std::int32_t(interp_detail::rne_i64(acc, BF));
  }
}

std::array<std::uint8_t, 4> pack_rgba8(const std::array<std::int32_t, kMaxAttributes>& attr,
                                       int attr_frac_bits) {
  std::array<std::uint8_t, 4> px{};
  const std::int64_t one = std::int64_t(1) << attr_frac_bits;
  for (int c = 0; c < 4; ++c) {
    const std::int64_t v = std::clamp<std::int64_t>(attr[c], 0, one);
    px[c] = std::uint8_t(fxp::round_shift(i128(v) * 255, attr_frac_bits, fxp::Quant::RndConv));
  }
  return px;
}

}  // namespace fxr
