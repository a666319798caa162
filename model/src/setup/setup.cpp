// Triangle setup (fxr/setup/setup.hpp): snap the FP32 window vertices to the subpixel grid, then
// integer only: signed area, facing and culling, counter-clockwise reordering, the three edge
// equations with their tie-rule bias, the pixel bounding box, the depth plane and the attribute
// and 1/w formats. Follows D3D11 functional spec 3.4.2.1 (top-left rule) and 15.16 (snapping to
// a 2^-S grid), Vulkan `primsrast` (polygon area sign, sample at pixel centres). Formats, bounds
// and the budget derivation are in docs/setup.md.
#include "fxr/setup/setup.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "fxr/common/host_cpu.hpp"
#include "fxr/depth/depth.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
// GCC 12's AVX-512 headers start some intrinsics from _mm512_undefined_epi32(), which its
// -Wuninitialized reports where they are inlined (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#define FXR_SETUP_LANES 1
#endif

namespace fxr {

using fxp::i128;

std::int64_t snap_coordinate(float v, int subpixel_bits, fxp::Quant rounding) {
  const i128 s = fxp::from_double(v, subpixel_bits, rounding);
  if (!fxp::fits(s, 62, true)) {
    throw fxp::OverflowError("snap_coordinate: " + std::to_string(v) + " * 2^" +
                             std::to_string(subpixel_bits) + " does not fit 62 bits");
  }
  return static_cast<std::int64_t>(2 * s);
}

namespace {

// Snap v and check it against the guard band: |X| <= limit. A non-finite value, or one whose
// binary exponent already puts it far outside (so that from_double cannot overflow), is out of
// range too. Exponent inspection is exact; no float arithmetic.
// (An FP32 coordinate arrives as the double of the same value.)
bool snap_checked(double v, int S, fxp::Quant rounding, std::int64_t limit, std::int64_t& out) {
  if (!std::isfinite(v)) return false;
  // floor(log2 |v|) = exp + 52 for the decomposition's mantissa in [2^52, 2^53).
  if (v != 0.0 && fxp::decompose(v).exp + 52 + S > 60) return false;
  const i128 x = 2 * fxp::from_double(v, S, rounding);
  if (x > limit || x < -limit) return false;
  out = static_cast<std::int64_t>(x);
  return true;
}

// Does the tie rule make the edge from v_j to v_k (d = v_k - v_j) of a counter-clockwise
// triangle inclusive? y is up (GL window coordinates); see docs/setup.md, "Tie rules".
bool edge_inclusive(TieRule rule, std::int64_t dx, std::int64_t dy) {
  switch (rule) {
    case TieRule::TopLeft:  // left edges (going down) and bottom edges (going right)
      return dy < 0 || (dy == 0 && dx > 0);
    case TieRule::TopLeftYUp:  // left edges and top edges (going left)
      return dy < 0 || (dy == 0 && dx < 0);
    case TieRule::BottomRight:  // right edges (going up) and top edges
      return dy > 0 || (dy == 0 && dx < 0);
    case TieRule::AllInclusive:
      return true;
    case TieRule::AllExclusive:
      return false;
  }
  return true;
}

// floor(v / 2^k) and ceil(v / 2^k) for any sign (>> is arithmetic in C++20).
std::int64_t floor_shift(std::int64_t v, int k) {
  return v >> k;
}
std::int64_t ceil_shift(std::int64_t v, int k) {
  return -((-v) >> k);
}

// An attribute as s15.AF (a format fixed at run time by precision.attr_frac_bits, 4..16): round
// half to even from its exact binary value, saturate. NaN maps to 0, infinities saturate. The
// saturation bounds are integers in units of 2^-AF, so clamping v to them first and then
// rounding (fxp::from_double's fast path: an exact double scale) is rounding then clamping: the
// same integers as fxp::from_double(v, s15.AF with RndConv and Sat), whose general form was a
// tenth of fx-bump-displace's render; tests/setup compares the two.
std::int32_t attribute_fixed(float v, int AF) {
  if (std::isnan(v)) return 0;
  const double ulp = std::bit_cast<double>(std::uint64_t(1023 - AF) << 52);  // 2^-AF
  const double c = std::clamp(double(v), -32768.0, 32768.0 - ulp);
  return std::int32_t(fxp::from_double(c, AF, fxp::Quant::RndConv));
}

#ifdef FXR_SETUP_LANES
// attribute_fixed() of channels [0, n) of one vertex, eight a step in double lanes: each lane
// the scalar operations (a NaN to 0; the clamp to [-32768, 32768 - 2^-AF]; the exact scale by
// 2^AF; round half to even, which roundscale does exactly for every double and from_double's
// fast path does for these, |x| < 2^52; the integer, below 2^31 in magnitude, converted
// exactly). Channels from n on are neither read nor written.
__attribute__((target("avx512f"))) void attributes_fixed_lanes(const float* in, int n, int AF,
                                                               std::int32_t* out) {
  static_assert(kMaxAttributes <= 16);
  const __m512d lo = _mm512_set1_pd(-32768.0);
  const __m512d hi =
      _mm512_set1_pd(32768.0 - std::bit_cast<double>(std::uint64_t(1023 - AF) << 52));
  const __m512d scale = _mm512_set1_pd(std::bit_cast<double>(std::uint64_t(1023 + AF) << 52));
  const __mmask16 m = __mmask16((1u << n) - 1);  // n in [0, 16]
  const __m512 f = _mm512_maskz_loadu_ps(m, in);
  auto half = [&](__m256 h) __attribute__((target("avx512f"))) {
    const __m512d v = _mm512_cvtps_pd(h);
    const __mmask8 ordered = _mm512_cmp_pd_mask(v, v, _CMP_ORD_Q);
    const __m512d x = _mm512_mul_pd(_mm512_min_pd(_mm512_max_pd(v, lo), hi), scale);
    const __m512d r = _mm512_roundscale_pd(x, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    return _mm512_maskz_cvtpd_epi32(ordered, r);
  };
  const __m256i q0 = half(_mm512_castps512_ps256(f));
  const __m256i q1 = half(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(f), 1)));
  _mm512_mask_storeu_epi32(out, m, _mm512_inserti64x4(_mm512_castsi256_si512(q0), q1, 1));
}
#endif

// Block-normalized 1/w: the largest of the three scaled into [2^(QF-1), 2^QF), the others by the
// same power of two; each clamped to [1, 2^QF - 1] so that no vertex weight is 0 and the u0.QF
// width holds. Non-positive or non-finite 1/w (clip prevents them) fall back to equal weights.
// (FP32 values arrive as the doubles of the same values.)
std::array<std::int64_t, 3> inverse_w_fixed(const std::array<double, 3>& inv_w, int QF) {
  const std::int64_t half = std::int64_t(1) << (QF - 1);
  const std::int64_t qmax = (std::int64_t(1) << QF) - 1;
  std::array<std::int64_t, 3> q{half, half, half};
  for (double w : inv_w) {
    if (!std::isfinite(w)) return q;
  }
  const double m = std::max({inv_w[0], inv_w[1], inv_w[2]});
  if (!(m > 0.0)) return q;
  const int e = fxp::decompose(m).exp + 53;  // m in [2^(e-1), 2^e), exact
  for (int i = 0; i < 3; ++i) {
    const i128 r = fxp::from_double(inv_w[i], QF - e, fxp::Quant::RndConv);
    q[i] = static_cast<std::int64_t>(std::clamp<i128>(r, 1, qmax));
  }
  return q;
}

}  // namespace

SetupConfig make_setup_config(const PrecisionConfig& p, const Budgets& b, const Rect& viewport,
                              const std::optional<Rect>& scissor, CullMode cull, bool front_ccw) {
  if (!(b == derive_budgets(p)))
    throw InternalError("make_setup_config: the budgets were not derived from this precision");
  const int vmax = 1 << p.max_viewport_bits;
  if (viewport.empty() || viewport.x0 < 0 || viewport.y0 < 0 || viewport.x1 > vmax ||
      viewport.y1 > vmax) {
    throw ConfigError("viewport", "must be non-empty and inside [0, " + std::to_string(vmax) +
                                      ")^2 (precision.max_viewport_bits)");
  }
  Rect s = scissor.value_or(viewport);
  s.x0 = std::max(s.x0, viewport.x0);
  s.y0 = std::max(s.y0, viewport.y0);
  s.x1 = std::min(s.x1, viewport.x1);
  s.y1 = std::min(s.y1, viewport.y1);
  bool lanes = false;
#ifdef FXR_SETUP_LANES
  lanes = __builtin_cpu_supports("avx512f") && !scalar_only();
#endif
  return SetupConfig(p, b, cull, front_ccw, viewport, s, lanes);
}

const char* name(SetupOutcome o) {
  switch (o) {
    case SetupOutcome::Accepted:
      return "accepted";
    case SetupOutcome::ZeroArea:
      return "zero_area";
    case SetupOutcome::Culled:
      return "culled";
    case SetupOutcome::Outside:
      return "outside";
    case SetupOutcome::RejectedRange:
      return "rejected_range";
  }
  return "?";
}

namespace {

template <class Real>
SetupResult setup_triangle_t(const SetupConfig& cfg, const WindowTriangleT<Real>& in,
                             SetupStats& stats) {
  const PrecisionConfig& p = cfg.precision;
  const int S = p.subpixel_bits;
  ++stats.triangles_in;
  SetupResult r;  // every return names r (one object, constructed in place)

  // Snap. The guard band bound |X| <= 2^(g+S+1) is what the edge budget assumes.
  const std::int64_t limit = std::int64_t(1) << (p.guard_band_bits + S + 1);
  std::array<std::int64_t, 3> sx{}, sy{};
  for (int i = 0; i < 3; ++i) {
    if (!snap_checked(in.v[i].x, S, p.snap_rounding, limit, sx[i]) ||
        !snap_checked(in.v[i].y, S, p.snap_rounding, limit, sy[i])) {
      ++stats.rejected_range;
      r.outcome = SetupOutcome::RejectedRange;
      return r;
    }
  }

  // Twice the signed area (exact in 128 bits; |area2| <= 2 * (2 * limit)^2 / 2 fits 64 bits).
  const i128 area = i128(sx[1] - sx[0]) * (sy[2] - sy[0]) - i128(sx[2] - sx[0]) * (sy[1] - sy[0]);
  if (area == 0) {
    ++stats.zero_area;
    r.outcome = SetupOutcome::ZeroArea;
    return r;
  }
  const bool front = (area > 0) == cfg.front_ccw;
  if ((cfg.cull == CullMode::Back && !front) || (cfg.cull == CullMode::Front && front)) {
    ++stats.culled;
    r.outcome = SetupOutcome::Culled;
    return r;
  }

  // Counter-clockwise order: swap vertices 1 and 2 of a clockwise triangle.
  const std::array<int, 3> order =
      area > 0 ? std::array<int, 3>{0, 1, 2} : std::array<int, 3>{0, 2, 1};
  r.outcome = SetupOutcome::Accepted;
  SetupTriangle& t = r.tri;
  t.id = in.id;
  t.front_facing = front;
  t.area2 = static_cast<std::int64_t>(area > 0 ? area : -area);
  for (int i = 0; i < 3; ++i) {
    t.x[i] = sx[order[i]];
    t.y[i] = sy[order[i]];
  }

  // Edge i, opposite vertex i, from v_j to v_k: E_i = (xk - xj)(y - yj) - (yk - yj)(x - xj).
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    EdgeEq& e = t.edge[i];
    e.a = t.y[j] - t.y[k];
    e.b = t.x[k] - t.x[j];
    e.c = static_cast<std::int64_t>(-(i128(e.a) * t.x[j] + i128(e.b) * t.y[j]));
    e.bias = edge_inclusive(p.tie_rule, e.b, -e.a) ? 0 : 1;
  }

  // Pixels whose centre 2^(S+1) p + 2^S lies in [min, max] of the vertices, clamped to the
  // viewport, the scissor and the budget's sample range [0, 2^v).
  const std::int64_t half = std::int64_t(1) << S;
  const auto [xmin, xmax] = std::minmax({t.x[0], t.x[1], t.x[2]});
  const auto [ymin, ymax] = std::minmax({t.y[0], t.y[1], t.y[2]});
  const std::int64_t vmax = std::int64_t(1) << p.max_viewport_bits;
  std::int64_t bx0 = ceil_shift(xmin - half, S + 1), bx1 = floor_shift(xmax - half, S + 1) + 1;
  std::int64_t by0 = ceil_shift(ymin - half, S + 1), by1 = floor_shift(ymax - half, S + 1) + 1;
  bx0 = std::max<std::int64_t>({bx0, cfg.viewport.x0, cfg.scissor.x0, 0});
  by0 = std::max<std::int64_t>({by0, cfg.viewport.y0, cfg.scissor.y0, 0});
  bx1 = std::min<std::int64_t>({bx1, cfg.viewport.x1, cfg.scissor.x1, vmax});
  by1 = std::min<std::int64_t>({by1, cfg.viewport.y1, cfg.scissor.y1, vmax});
  if (bx1 <= bx0 || by1 <= by0) {
    ++stats.outside;
    r.outcome = SetupOutcome::Outside;
    return r;
  }
  t.bbox = Rect{int(bx0), int(by0), int(bx1), int(by1)};

  // Depth plane through the snapped vertices (model/src/depth).
  std::array<std::int64_t, 3> zv{};
  for (int i = 0; i < 3; ++i)
    zv[i] = quantize_vertex_depth(in.v[order[i]].z, p.depth_vertex_frac_bits);
  t.depth = make_depth_plane(cfg.budgets, p, t.x, t.y, zv, t.area2);

  t.num_attributes = std::clamp(in.num_attributes, 0, kMaxAttributes);
  t.flat_rgba = in.flat_rgba;
#ifdef FXR_SETUP_LANES
  if (cfg.lanes) {
    for (int i = 0; i < 3; ++i)
      attributes_fixed_lanes(in.v[order[i]].attr.data(), t.num_attributes, p.attr_frac_bits,
                             t.attr[i].data());
  } else
#endif
  {
    for (int i = 0; i < 3; ++i) {  // none for a flat-coloured triangle ("only what is used")
      for (int c = 0; c < t.num_attributes; ++c)
        t.attr[i][c] = attribute_fixed(in.v[order[i]].attr[c], p.attr_frac_bits);
    }
  }
  // The 1/w weights are set even without attributes (three conversions): barycentrics stay
  // well defined for any consumer.
  if (p.interpolation == InterpMode::Affine) {
    t.q.fill(std::int64_t(1) << (p.inv_w_bits - 1));
  } else {
    t.q = inverse_w_fixed(
        {double(in.v[order[0]].inv_w), double(in.v[order[1]].inv_w), double(in.v[order[2]].inv_w)},
        p.inv_w_bits);
  }

  ++stats.triangles_out;
  return r;
}

}  // namespace

SetupResult setup_triangle(const SetupConfig& cfg, const WindowTriangle& in, SetupStats& stats) {
  return setup_triangle_t(cfg, in, stats);
}

SetupResult setup_triangle(const SetupConfig& cfg, const WindowTriangle64& in, SetupStats& stats) {
  return setup_triangle_t(cfg, in, stats);
}

}  // namespace fxr

#ifdef FXR_SETUP_LANES
#pragma GCC diagnostic pop
#endif
