// Depth bias (polygon offset): fixed-point factors, the offset o of a plane and its application
// to the plane (fxr/depth/depth_bias.hpp, docs/depth.md "Depth bias"). Integer only after the
// one conversion of the configuration's doubles.
#include "fxr/depth/depth_bias.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace fxr {

using fxp::i128;
using fxp::u128;

namespace {

// 256-bit unsigned (hi:lo) for the exact square-root form.
struct U256 {
  u128 hi = 0, lo = 0;
};
bool operator<=(const U256& a, const U256& b) {
  return a.hi != b.hi ? a.hi < b.hi : a.lo <= b.lo;
}
U256 add(U256 a, const U256& b) {
  const u128 lo = a.lo + b.lo;
  a.hi += b.hi + (lo < a.lo ? 1 : 0);
  a.lo = lo;
  return a;
}
U256 mul(u128 a, u128 b) {
  const std::uint64_t a0 = std::uint64_t(a), a1 = std::uint64_t(a >> 64);
  const std::uint64_t b0 = std::uint64_t(b), b1 = std::uint64_t(b >> 64);
  const u128 p00 = u128(a0) * b0, p01 = u128(a0) * b1, p10 = u128(a1) * b0, p11 = u128(a1) * b1;
  U256 r{p11, p00};
  r = add(r, U256{p01 >> 64, p01 << 64});
  r = add(r, U256{p10 >> 64, p10 << 64});
  return r;
}

// v * 2^s rounded to nearest even (s < 0: a right shift), for |v| * 2^s < 2^126.
i128 scale_round(i128 v, int s) {
  return s >= 0 ? v * (i128(1) << s) : fxp::round_shift(v, -s, fxp::Quant::RndConv);
}

ConfigError bad(const std::string& key, double v, double lim) {
  return ConfigError("depth_bias." + key,
                     "value " + std::to_string(v) + " must be finite and within [-" +
                         std::to_string(lim) + ", " + std::to_string(lim) + "]");
}

}  // namespace

u128 hypot_round(u128 a, u128 b) {
  if (a < b) std::swap(a, b);
  if (b == 0) return a;
  const U256 n = add(mul(a, a), mul(b, b));
  // The largest r with r^2 <= n lies in [a, a + b] (a <= sqrt(n) <= a + b).
  u128 lo = a, hi = a + b;
  while (lo < hi) {
    const u128 mid = lo + (hi - lo + 1) / 2;
    if (mul(mid, mid) <= n)
      lo = mid;
    else
      hi = mid - 1;
  }
  // sqrt(n) > lo + 1/2  <=>  n > lo^2 + lo + 1/4  <=>  n >= lo^2 + lo + 1 (n an integer).
  const U256 thr = add(mul(lo, lo), U256{0, lo + 1});
  return thr <= n ? lo + 1 : lo;
}

DepthBiasFactors depth_bias_factors(double constant, double slope, double clamp) {
  if (!std::isfinite(constant) || std::fabs(constant) > kDepthBiasConstantMax)
    throw bad("constant", constant, kDepthBiasConstantMax);
  if (!std::isfinite(slope) || std::fabs(slope) > kDepthBiasSlopeMax)
    throw bad("slope", slope, kDepthBiasSlopeMax);
  if (!std::isfinite(clamp) || std::fabs(clamp) > 1.0) throw bad("clamp", clamp, 1.0);
  DepthBiasFactors f;
  f.constant_q =
      std::int64_t(fxp::from_double(constant, kDepthBiasFactorFrac, fxp::Quant::RndConv));
  f.slope_q = std::int64_t(fxp::from_double(slope, kDepthBiasFactorFrac, fxp::Quant::RndConv));
  f.clamp_q = std::int64_t(fxp::from_double(clamp, kDepthBiasClampFrac, fxp::Quant::RndConv));
  return f;
}

DepthBiasSetup make_depth_bias(const DepthBiasFactors& f, const PrecisionConfig& p,
                               const Budgets& b) {
  DepthBiasSetup s;
  s.factors = f;
  s.enabled = f.enabled();
  s.format = p.depth_format;
  s.r = p.depth_bias_r;
  s.slope = p.depth_bias_slope;
  s.n = b.depth_out_bits;
  s.P = b.depth_plane_frac;
  s.S = p.subpixel_bits;
  s.zf = p.depth_vertex_frac_bits;
  const bool fl = s.format == DepthFormat::D32F;
  if (!s.enabled) return s;
  // Budget (docs/depth.md): the saturation argument needs sat = 2^(n+P) <= 2^107 and the
  // constant term |c * r| <= 2^24 * rmax <= 2^107 (rmax = 2^(P+1) UNORM, 2^(ZF+P-22) D32F).
  const int const_bits = 24 + (fl ? s.zf + s.P - 22 : s.P + 1);
  if (s.n + s.P > 107 || const_bits > 107) {
    throw ConfigError("depth_bias",
                      "depth bias needs depth_out_bits + depth_plane_frac <= 107 "
                      "(here " +
                          std::to_string(s.n + s.P) +
                          ") and a constant term within 2^107 (here 2^" +
                          std::to_string(const_bits) + ")");
  }
  s.sat = i128(1) << (s.n + s.P);
  s.full = fl ? (i128(1) << (s.zf + s.P)) : ((i128(1) << s.n) - 1) << s.P;
  // clamp_q * scale * 2^(P - 48), one rounding; |clamp_q| <= 2^48, scale < 2^25 (UNORM).
  s.clamp_plane =
      fl ? scale_round(f.clamp_q, s.zf + s.P - kDepthBiasClampFrac)
         : scale_round(i128(f.clamp_q) * ((i128(1) << s.n) - 1), s.P - kDepthBiasClampFrac);
  return s;
}

i128 depth_bias_offset(const DepthBiasSetup& s, const DepthPlane& plane, DepthBiasTrace* trace) {
  DepthBiasTrace t;
  if (!s.enabled) {
    if (trace) *trace = t;
    return 0;
  }
  // m: the slopes per pixel (one pixel = 2^(S+1) internal units), exact integers.
  t.mx = fxp::magnitude(plane.dzdx) << (s.S + 1);
  t.my = fxp::magnitude(plane.dzdy) << (s.S + 1);
  t.m = s.slope == DepthBiasSlope::Max ? std::max(t.mx, t.my) : hypot_round(t.mx, t.my);
  // r = r_num * 2^r_exp plane units.
  if (s.format == DepthFormat::D32F) {
    // 2^(e - 23), e the exponent of the primitive's largest depth (at least -126, the normal
    // range; depth 0 gives -126): in plane units (2^(ZF+P) per 1.0) 2^(e + ZF + P - 23).
    const int L = fxp::bit_length(fxp::magnitude(plane.zmax));
    const int e_plane = std::max(L - 1, s.zf + s.P - 126);  // e + ZF + P
    t.r_num = 1;
    t.r_exp = e_plane - 23 + (s.r == DepthBiasR::Double || s.r == DepthBiasR::Vendor ? 1 : 0);
  } else {
    switch (s.r) {
      case DepthBiasR::Exact:  // 2^-n = (2^n - 1) 2^P * 2^-n
        t.r_num = (i128(1) << s.n) - 1;
        t.r_exp = s.P - s.n;
        break;
      case DepthBiasR::Double:  // 2 * 2^-n
      case DepthBiasR::Vendor:  // 2^-(n-1)
        t.r_num = (i128(1) << s.n) - 1;
        t.r_exp = s.P - s.n + 1;
        break;
      case DepthBiasR::Lsb:  // one step 1/(2^n - 1) = 2^P
        t.r_num = 1;
        t.r_exp = s.P;
        break;
    }
  }
  // Constant term: c_q * r_num * 2^(r_exp - 16), one rounding (|c_q * r_num| < 2^65).
  t.const_term = scale_round(i128(s.factors.constant_q) * t.r_num, t.r_exp - kDepthBiasFactorFrac);
  // Slope term: m * s_q / 2^16, one rounding. When the product could leave 126 bits the true
  // term is >= 2^109 in magnitude, beyond sat + |const_term| (both <= 2^107): it saturates to
  // +-2^111, which gives the same final o (docs/depth.md).
  const std::int64_t sq = s.factors.slope_q;
  const u128 sqm = fxp::magnitude(sq);
  if (sq == 0 || t.m == 0) {
    t.slope_term = 0;
  } else if (fxp::bit_length(t.m) + fxp::bit_length(sqm) <= 126) {
    t.slope_term = fxp::round_shift(i128(t.m) * sq, kDepthBiasFactorFrac, fxp::Quant::RndConv);
  } else {
    t.slope_saturated = true;
    t.slope_term = sq > 0 ? (i128(1) << 111) : -(i128(1) << 111);
  }
  t.unclamped = t.slope_term + t.const_term;
  i128 o = t.unclamped;
  if (s.clamp_plane > 0) o = std::min(o, s.clamp_plane);
  if (s.clamp_plane < 0) o = std::max(o, s.clamp_plane);
  t.o = std::clamp(o, -s.sat, s.sat);
  if (trace) *trace = t;
  return t.o;
}

void apply_depth_bias(const DepthBiasSetup& s, DepthPlane& plane) {
  if (!s.enabled) return;
  const i128 o = depth_bias_offset(s, plane);
  plane.z0 += o;
  plane.zmin = std::clamp(plane.zmin + o, i128(0), s.full);
  plane.zmax = std::clamp(plane.zmax + o, i128(0), s.full);
}

}  // namespace fxr
