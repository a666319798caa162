// Depth unit: plane evaluation at the pixel centre, conversion to the stored format (UNORM n
// bits or IEEE binary32 bits, both by integer rounding), the eight comparison functions and the
// clear-value conversion. Integer only (docs/depth.md).
//
// Follows the Vulkan spec, `fundamentals` ("Fixed-Point Data Conversions": an UNORM value is
// round(f * (2^n - 1)); float results round to nearest even) and `fragops` ("Depth Test": the
// comparison functions, depth clamped to the range before conversion).
#include <algorithm>
#include <bit>
#include <string>

#include "fxr/depth/depth.hpp"

namespace fxr {

using fxp::i128;
using fxp::u128;

namespace {

constexpr std::uint32_t kF32Inf = 0x7f800000u;

int unorm_bits(DepthFormat f) {
  return f == DepthFormat::D16 ? 16 : 24;
}

[[noreturn]] void eval_overflow(const char* what) {
  throw fxp::OverflowError(std::string("depth plane evaluation: ") + what +
                           " leaves 127 bits (sample outside the budgeted range)");
}

i128 checked_mul(i128 a, i128 b, const char* what) {
  i128 r = 0;
  if (__builtin_mul_overflow(a, b, &r)) eval_overflow(what);
  return r;
}

i128 checked_add(i128 a, i128 b, const char* what) {
  i128 r = 0;
  if (__builtin_add_overflow(a, b, &r)) eval_overflow(what);
  return r;
}

// Bits of the double nearest to num / den (ties to even), 0 < num <= den < 2^32: a normal
// double in [2^-32, 1]. Long division to 55-56 quotient bits plus a sticky remainder.
std::uint64_t f64_bits_of_ratio(std::uint64_t num, std::uint64_t den) {
  const int ln = fxp::bit_length(num), ld = fxp::bit_length(den);
  const int sh = 55 - (ln - ld);  // num * 2^sh / den lies in [2^54, 2^56)
  const u128 n = u128(num) << sh;
  const u128 q = n / den;
  const bool sticky = (n % den) != 0;
  const int lq = fxp::bit_length(q);
  const int drop = lq - 53;  // 2 or 3 bits below the 53-bit mantissa
  u128 kept = q >> drop;
  const u128 low = q & ((u128(1) << drop) - 1), half = u128(1) << (drop - 1);
  if (low > half || (low == half && (sticky || (kept & 1)))) ++kept;
  int lead = (lq - 1) - sh;  // exponent of q's leading bit in the value num / den
  if (kept == (u128(1) << 53)) {
    kept >>= 1;
    ++lead;
  }
  return (std::uint64_t(lead + 1023) << 52) | std::uint64_t(kept - (u128(1) << 52));
}

}  // namespace

std::uint32_t f32_bits_round(i128 v, int frac) {
  if (v <= 0) return 0;
  const int len = fxp::bit_length(static_cast<u128>(v));
  const long lead = long(len) - 1 - frac;  // exponent of v's leading bit in v * 2^-frac
  if (lead > 127) return kF32Inf;
  // Exponent of the result's LSB: 23 below the leading bit, but never below the subnormal
  // quantum 2^-149. The mantissa is round(v * 2^-frac / 2^lsb) = round(v / 2^s).
  const long lsb = std::max(lead - 23, -149L);
  const long s = long(frac) + lsb;
  i128 m = 0;
  if (s <= 0) {
    m = v << -s;  // exact: v has at most 24 bits here
  } else if (s > len) {
    m = 0;  // v / 2^s < 2^(len - s) <= 1/2: nearest is 0
  } else if (s == len) {
    m = (v == (i128(1) << (len - 1))) ? 0 : 1;  // v / 2^s in [1/2, 1): a tie goes to even 0
  } else {
    m = fxp::round_shift(v, int(s), fxp::Quant::RndConv);
  }
  // Normal: bits = (lsb + 150) << 23 | (m - 2^23); subnormal (lsb = -149): bits = m. Both read
  // ((lsb + 149) << 23) + m, and a mantissa carry (m = 2^24, or 2^23 from a subnormal) steps
  // into the exponent field by itself.
  const long bits = ((lsb + 149) << 23) + long(m);
  return bits >= long(kF32Inf) ? kF32Inf : std::uint32_t(bits);
}

std::uint32_t depth_from_double(DepthFormat f, fxp::Quant rounding, double d) {
  if (!(d > 0.0)) return 0;  // negative, zero and NaN
  if (d >= 1.0) return depth_max_value(f);
  const fxp::ExactDouble e = fxp::decompose(d);  // d = mant * 2^exp exactly, exp < 0
  if (f == DepthFormat::D32F) return f32_bits_round(e.mant, -e.exp);
  const int n = unorm_bits(f);
  const i128 num = i128(e.mant) * ((i128(1) << n) - 1);  // < 2^77
  const int s = -e.exp;
  if (s > 126) return 0;  // d * (2^n - 1) < 2^(77 - 127): every allowed rounding gives 0
  const i128 r = fxp::round_shift(num, s, rounding);
  return std::uint32_t(std::clamp<i128>(r, 0, depth_max_value(f)));
}

double depth_to_double(DepthFormat f, std::uint32_t stored) {
  if (f == DepthFormat::D32F) return double(std::bit_cast<float>(stored));
  const std::uint32_t max = depth_max_value(f);
  if (stored == 0) return 0.0;
  if (stored >= max) return 1.0;
  return std::bit_cast<double>(f64_bits_of_ratio(stored, max));
}

i128 depth_plane_value(const DepthPlane& plane, std::int64_t xs, std::int64_t ys,
                       DepthEvalTrace* trace) {
  DepthEvalTrace t;
  t.dx = i128(xs) - plane.x_ref;
  t.dy = i128(ys) - plane.y_ref;
  t.term_x = checked_mul(plane.dzdx, t.dx, "dzdx * dx");
  t.term_y = checked_mul(plane.dzdy, t.dy, "dzdy * dy");
  t.sum_x = checked_add(plane.z0, t.term_x, "z0 + dzdx * dx");
  t.sum = checked_add(t.sum_x, t.term_y, "z0 + dzdx * dx + dzdy * dy");
  if (trace) *trace = t;
  return t.sum;
}

DepthConfig make_depth_config(const PrecisionConfig& p, DepthFunc func, bool write, double clear) {
  derive_budgets(p);  // the ranges of the depth keys (and every other)
  if (!(clear >= 0.0 && clear <= 1.0)) throw ConfigError("clear.depth", "must be in [0, 1]");
  return DepthConfig(p.depth_format, p.depth_rounding, func, write, clear,
                     p.depth_vertex_frac_bits);
}

std::uint32_t depth_encode(const DepthConfig& cfg, i128 z, int frac) {
  if (z < 0) z = 0;
  if (cfg.format == DepthFormat::D32F) {
    const std::uint32_t bits = f32_bits_round(z, cfg.vertex_frac_bits + frac);
    return std::min(bits, depth_max_value(DepthFormat::D32F));
  }
  const std::uint32_t max = depth_max_value(cfg.format);
  if (unorm64_ok(cfg.rounding, frac) && z < (i128(1) << 62))
    return unorm_round64(std::uint64_t(z), frac, cfg.rounding == fxp::Quant::RndConv, max);
  const i128 r = fxp::round_shift(z, frac, cfg.rounding);
  return std::uint32_t(std::clamp<i128>(r, 0, max));
}

std::uint32_t depth_at(const DepthConfig& cfg, const DepthPlane& plane, int px, int py,
                       int subpixel_bits) {
  const i128 z =
      depth_plane_value(plane, sample_coord(px, subpixel_bits), sample_coord(py, subpixel_bits));
  // Clamp to the vertices' own range: outside the triangle (helper samples) the plane may
  // extrapolate past it, inside it the exact plane never does.
  return depth_encode(cfg, std::clamp(z, plane.zmin, plane.zmax), plane.frac);
}

std::uint32_t depth_at64(const DepthConfig& cfg, const DepthPlane& plane, int px, int py,
                         int subpixel_bits) {
  const i128 lim = i128(1) << 62;
  auto fits = [&](i128 v) { return v > -lim && v < lim; };
  if (cfg.format != DepthFormat::D32F && unorm64_ok(cfg.rounding, plane.frac) && fits(plane.z0) &&
      fits(plane.dzdx) && fits(plane.dzdy) && fits(plane.zmin) && fits(plane.zmax) &&
      plane.zmin >= 0) {
    const std::int64_t dx = sample_coord(px, subpixel_bits) - plane.x_ref;
    const std::int64_t dy = sample_coord(py, subpixel_bits) - plane.y_ref;
    std::int64_t tx = 0, ty = 0, z = 0;
    if (!__builtin_mul_overflow(std::int64_t(plane.dzdx), dx, &tx) &&
        !__builtin_mul_overflow(std::int64_t(plane.dzdy), dy, &ty) &&
        !__builtin_add_overflow(std::int64_t(plane.z0), tx, &z) &&
        !__builtin_add_overflow(z, ty, &z)) {
      // 0 <= zmin <= z <= zmax < 2^62: unorm_round64 is exact there (its sum stays below 2^63).
      z = std::clamp(z, std::int64_t(plane.zmin), std::int64_t(plane.zmax));
      return unorm_round64(std::uint64_t(z), plane.frac, cfg.rounding == fxp::Quant::RndConv,
                           depth_max_value(cfg.format));
    }
  }
  return depth_at(cfg, plane, px, py, subpixel_bits);
}

DepthQuadEval depth_quad_setup(const DepthPlane& plane, const Rect& bbox, int subpixel_bits) {
  DepthQuadEval ev;
  ev.x0 = bbox.x0;
  ev.y0 = bbox.y0;
  ev.zmin = plane.zmin;
  ev.zmax = plane.zmax;
  ev.frac = plane.frac;
  const i128 unit = i128(1) << (subpixel_bits + 1);
  ev.z_org = depth_plane_value(plane, sample_coord(bbox.x0, subpixel_bits),
                               sample_coord(bbox.y0, subpixel_bits));
  ev.step_x = plane.dzdx * unit;
  ev.step_y = plane.dzdy * unit;
  const i128 lim = i128(1) << 62;
  const i128 w = std::max(bbox.width() - 1, 0), h = std::max(bbox.height() - 1, 0);
  // A quad's pixels reach from one step before the box's first column and row (a quad starts
  // on an even pixel) to one step past its last. The plane is linear, so its values over that
  // rectangle lie between those at its four corners, and the values the 64-bit path forms (the
  // origin, every partial sum of a quad's value, the quads' pixels) lie inside it. (Until the
  // twelfth round of issue 13 the list named sixteen values, two corners of the reach missing;
  // the thirteenth round reduced it to the corners, the same decision for every plane.)
  bool narrow = true;
  for (const i128 v :
       {ev.zmin, ev.zmax, ev.step_x, ev.step_y, ev.z_org - ev.step_x - ev.step_y,
        ev.z_org + ev.step_x * (w + 1) - ev.step_y, ev.z_org - ev.step_x + ev.step_y * (h + 1),
        ev.z_org + ev.step_x * (w + 1) + ev.step_y * (h + 1)}) {
    narrow = narrow && v > -lim && v < lim;
  }
  ev.narrow = narrow;
  if (narrow) {
    ev.z_org64 = std::int64_t(ev.z_org);
    ev.step_x64 = std::int64_t(ev.step_x);
    ev.step_y64 = std::int64_t(ev.step_y);
  }
  return ev;
}

}  // namespace fxr
