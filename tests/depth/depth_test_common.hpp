// tests/depth/depth_test_common.hpp — configurations, random triangle generators and the
// per-sample comparison against the rational oracle, shared by the depth test files.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "depth/depth_oracle.hpp"
#include "fxr/depth/depth.hpp"
#include "interp/tri_builder.hpp"

namespace fxr::test {

struct DepthCase {
  std::string name;
  int S = 8, g = 13, v = 12;
  DepthFormat format = DepthFormat::D24;
  int zf = 32, k = 4;
  fxp::Quant rounding = fxp::Quant::RndConv;

  PrecisionConfig precision() const {
    PrecisionConfig p;
    p.subpixel_bits = S;
    p.guard_band_bits = g;
    p.max_viewport_bits = std::min(v, g);
    p.depth_format = format;
    p.depth_vertex_frac_bits = zf;
    p.depth_plane_guard_bits = k;
    p.depth_rounding = rounding;
    return p;
  }
  DepthConfig depth_config() const { return make_depth_config(precision()); }
};

// A triangle with its snapped vertices (ccw), depths and plane.
struct DepthTri {
  std::array<std::int64_t, 3> x{}, y{}, zv{};
  std::int64_t area2 = 0;
  Rect bbox;
  DepthPlane plane;
};

inline std::optional<DepthTri> make_depth_tri(const DepthCase& c, const Budgets& b, TriInput in) {
  const auto t = build_triangle(in, c.S);
  if (!t) return std::nullopt;
  DepthTri d;
  d.x = t->x;
  d.y = t->y;
  d.zv = ccw_depths(in);
  d.area2 = t->area2;
  d.bbox = t->bbox;
  d.plane = make_depth_plane(b, c.precision(), d.x, d.y, d.zv, d.area2);
  return d;
}

// Distance of the stored value from the oracle: UNORM in LSB, D32F in units of the last place
// (difference of the bit patterns, exact for non-negative floats).
inline std::int64_t oracle_value(const DepthCase& c, const ExactDepth& e) {
  if (c.format == DepthFormat::D32F) return oracle_f32(e.num, e.den);
  return oracle_unorm(e, c.format == DepthFormat::D16 ? 16 : 24, c.rounding == fxp::Quant::RndConv);
}

// Accumulates the comparison of model and oracle over many samples.
struct Tally {
  std::uint64_t samples = 0, exact = 0;
  std::int64_t max_err = 0;  // LSB (UNORM) or ulp (D32F at z >= 2^(24-ZF-k))
  // D32F below the 1-ulp threshold: worst |f - z| / (ulp(f)/2 + 2^-(ZF+k)), must stay <= 1,
  // and the worst distance in ulps there (for information).
  std::uint64_t small_samples = 0;
  double max_small_ratio = 0;
  std::int64_t max_small_ulps = 0;
  void print(const std::string& what) const {
    std::cout << "[depth] " << what << ": " << samples
              << " samples, max |stored - oracle| = " << max_err << ", exactly correctly rounded "
              << exact << " ("
              << 100.0 * double(exact) / double(std::max<std::uint64_t>(samples, 1)) << "%)";
    if (small_samples) {
      std::cout << "; " << small_samples
                << " below the 1-ulp threshold: worst error / bound = " << max_small_ratio << " ("
                << max_small_ulps << " ulp)";
    }
    std::cout << "\n";
  }
};

// Value of binary32 bits as a long double (exact).
inline long double f32_value(std::uint32_t bits) {
  const int e = int(bits >> 23);
  const std::uint32_t m = bits & 0x7fffffu;
  if (e == 0) return std::ldexp((long double)m, -149);
  return std::ldexp((long double)(m | 0x800000u), e - 150);
}

// Compares depth_at with the oracle at pixel (px, py); returns false (and records a gtest
// failure) when the proven bound is violated.
inline bool check_sample(const DepthCase& c, const DepthTri& t, int px, int py, Tally& tally) {
  const std::int64_t xs = sample_coord(px, c.S), ys = sample_coord(py, c.S);
  const ExactDepth e = exact_depth(t.x, t.y, t.zv, xs, ys, c.zf);
  const std::int64_t want = oracle_value(c, e);
  const std::int64_t got = depth_at(c.depth_config(), t.plane, px, py, c.S);
  const std::int64_t err = std::abs(got - want);
  ++tally.samples;
  if (err == 0) ++tally.exact;
  if (c.format != DepthFormat::D32F) {
    tally.max_err = std::max(tally.max_err, err);
    EXPECT_LE(err, 1) << c.name << " pixel (" << px << ", " << py << ") oracle " << want
                      << " stored " << got;
    return err <= 1;
  }
  // D32F: <= 1 ulp where z >= 2^(24 - ZF - k); everywhere |f - z| < ulp(f)/2 + 2^-(ZF+k).
  const long double z = (long double)e.num / (long double)e.den;
  if (z >= std::ldexp(1.0L, 24 - c.zf - c.k)) {
    tally.max_err = std::max(tally.max_err, err);
    EXPECT_LE(err, 1) << c.name << " pixel (" << px << ", " << py << ") z " << double(z);
    return err <= 1;
  }
  const long double f = f32_value(std::uint32_t(got));
  const int fexp = int(std::uint32_t(got) >> 23);
  const long double half_ulp = std::ldexp(1.0L, std::max(fexp, 1) - 150 - 1);
  const long double bound = half_ulp + std::ldexp(1.0L, -(c.zf + c.k));
  const double ratio = double(std::fabs(f - z) / bound);
  ++tally.small_samples;
  tally.max_small_ulps = std::max(tally.max_small_ulps, err);
  tally.max_small_ratio = std::max(tally.max_small_ratio, ratio);
  EXPECT_LE(ratio, 1.0 + 1e-12) << c.name << " pixel (" << px << ", " << py << ")";
  return ratio <= 1.0 + 1e-12;
}

}  // namespace fxr::test
