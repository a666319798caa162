// Depth bias (polygon offset): fixed-point factors, the offset against a float64 oracle of the
// Vulkan formula for every format, r convention and slope form, the clamp, the stored depth of a
// biased plane against an exact-plane + float64-offset oracle, the integer hypot against exact
// cases and float64, and the budget at its limits (saturation of the slope term).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "common/seed.hpp"
#include "depth/depth_oracle.hpp"
#include "fxr/depth/depth.hpp"
#include "fxr/depth/depth_bias.hpp"

namespace fxr {
namespace {

using fxp::i128;
using fxp::u128;

struct Tri {
  std::array<std::int64_t, 3> x{}, y{}, zv{};
  std::int64_t area2 = 0;
};

// A random ccw triangle (snapped, even internal coordinates) inside a 64-pixel box.
Tri random_tri(std::mt19937_64& rng, int S, int zf, int depth_kind) {
  for (;;) {
    Tri t;
    std::uniform_int_distribution<std::int64_t> c(0, (std::int64_t(64) << S));
    for (int i = 0; i < 3; ++i) {
      t.x[i] = 2 * c(rng);
      t.y[i] = 2 * c(rng);
    }
    t.area2 = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.x[2] - t.x[0]) * (t.y[1] - t.y[0]);
    if (t.area2 == 0) continue;
    if (t.area2 < 0) {
      std::swap(t.x[1], t.x[2]);
      std::swap(t.y[1], t.y[2]);
      t.area2 = -t.area2;
    }
    const std::int64_t one = std::int64_t(1) << zf;
    std::uniform_int_distribution<std::int64_t> z(0, one);
    std::uniform_int_distribution<std::int64_t> band(0, one >> 12);
    const std::int64_t base = z(rng) / 2;
    for (int i = 0; i < 3; ++i)
      t.zv[i] = depth_kind == 0 ? z(rng) : std::min(one, base + band(rng));
    return t;
  }
}

PrecisionConfig precision(DepthFormat f, DepthBiasR r, DepthBiasSlope m) {
  PrecisionConfig p;
  p.depth_format = f;
  p.depth_bias_r = r;
  p.depth_bias_slope = m;
  return p;
}

// Oracle: the Vulkan formula in float64 from the exact plane gradient (depth units per pixel).
struct OracleBias {
  double o = 0;    // depth units
  double tol = 0;  // depth units: slope rounding of the model's plane and the two roundings
};
OracleBias oracle_bias(const Tri& t, const PrecisionConfig& p, const Budgets& b,
                       const DepthBiasFactors& f) {
  const int S = p.subpixel_bits, zf = p.depth_vertex_frac_bits, n = b.depth_out_bits;
  // Exact gradient: dz/dX = sum_i (Y_j - Y_k) zv_i / (area2 2^ZF), per internal unit.
  i128 sx = 0, sy = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    sx += i128(t.y[j] - t.y[k]) * t.zv[i];
    sy += i128(t.x[k] - t.x[j]) * t.zv[i];
  }
  const double unit = std::ldexp(1.0, S + 1) / (double(t.area2) * std::ldexp(1.0, zf));
  const double gx = double(sx) * unit, gy = double(sy) * unit;
  const double m = p.depth_bias_slope == DepthBiasSlope::Max
                       ? std::max(std::fabs(gx), std::fabs(gy))
                       : std::hypot(gx, gy);
  double r = 0;
  if (p.depth_format == DepthFormat::D32F) {
    const double zmax = double(std::max({t.zv[0], t.zv[1], t.zv[2]})) / std::ldexp(1.0, zf);
    int e = -126;
    if (zmax > 0) {
      std::frexp(zmax, &e);  // zmax = f * 2^e, f in [0.5, 1): exponent e - 1
      e = std::max(e - 1, -126);
    }
    r = std::ldexp(1.0, e - 23);
    if (p.depth_bias_r == DepthBiasR::Double || p.depth_bias_r == DepthBiasR::Vendor) r *= 2;
  } else {
    switch (p.depth_bias_r) {
      case DepthBiasR::Exact:
        r = std::ldexp(1.0, -n);
        break;
      case DepthBiasR::Double:
        r = 2 * std::ldexp(1.0, -n);
        break;
      case DepthBiasR::Vendor:
        r = std::ldexp(1.0, -(n - 1));
        break;
      case DepthBiasR::Lsb:
        r = 1.0 / (std::ldexp(1.0, n) - 1);
        break;
    }
  }
  const double c = double(f.constant_q) / 65536.0, s = double(f.slope_q) / 65536.0;
  const double clamp = double(f.clamp_q) / std::ldexp(1.0, 48);
  double o = m * s + r * c;
  if (clamp > 0) o = std::min(o, clamp);
  if (clamp < 0) o = std::max(o, clamp);
  // The model saturates |o| at 2^(n+P) plane units (beyond the whole range, docs/depth.md).
  const double sat =
      p.depth_format == DepthFormat::D32F ? 1.0 : std::ldexp(1.0, n) / (std::ldexp(1.0, n) - 1);
  o = std::clamp(o, -sat, sat);
  // Plane unit in depth: 1 / (scale 2^P). The model's slopes are within 1/2 plane unit per
  // internal unit, i.e. 2^S per pixel (m within sqrt(2) 2^S + 1/2); two roundings of 1/2.
  const double scale =
      p.depth_format == DepthFormat::D32F ? std::ldexp(1.0, zf) : std::ldexp(1.0, n) - 1;
  const double pu = 1.0 / (scale * std::ldexp(1.0, b.depth_plane_frac));
  const double tol = (std::fabs(s) * (1.5 * std::ldexp(1.0, S) + 1) + 1.5) * pu +
                     4e-16 * (std::fabs(m * s) + std::fabs(r * c));
  return {o, tol};
}

double plane_to_depth(const PrecisionConfig& p, const Budgets& b, i128 v) {
  const double scale = p.depth_format == DepthFormat::D32F
                           ? std::ldexp(1.0, p.depth_vertex_frac_bits)
                           : std::ldexp(1.0, b.depth_out_bits) - 1;
  return double(v) / (scale * std::ldexp(1.0, b.depth_plane_frac));
}

TEST(DepthBias, FactorsConvertToFixedPointRoundingToNearestEven) {
  const DepthBiasFactors f = depth_bias_factors(1.5, -0.25, 0.001);
  EXPECT_EQ(f.constant_q, 98304);  // 1.5 * 2^16
  EXPECT_EQ(f.slope_q, -16384);
  // 0.001 * 2^48 = 281474976710.656 -> 281474976711 (nearest).
  EXPECT_EQ(f.clamp_q, 281474976711LL);
  // 1/3 * 2^16 = 21845.33 -> 21845; 2^-17 is a tie between 0 and 1 -> 0 (even).
  EXPECT_EQ(depth_bias_factors(1.0 / 3.0, 0, 0).constant_q, 21845);
  EXPECT_EQ(depth_bias_factors(std::ldexp(1.0, -17), 0, 0).constant_q, 0);
  EXPECT_EQ(depth_bias_factors(3 * std::ldexp(1.0, -17), 0, 0).constant_q, 2);
  EXPECT_EQ(depth_bias_factors(16777216.0, 65536.0, -1.0).constant_q, std::int64_t(1) << 40);
  EXPECT_FALSE(depth_bias_factors(0, 0, 0.5).enabled());
  for (auto bad : {std::array<double, 3>{16777217.0, 0, 0},
                   {0, 65537.0, 0},
                   {0, 0, 1.5},
                   {NAN, 0, 0},
                   {0, INFINITY, 0}}) {
    try {
      depth_bias_factors(bad[0], bad[1], bad[2]);
      ADD_FAILURE() << "accepted " << bad[0] << " " << bad[1] << " " << bad[2];
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.path().rfind("depth_bias.", 0), 0u) << e.what();
    }
  }
}

TEST(DepthBias, HypotRoundIsExact) {
  // Small values against an integer search of the nearest integer to sqrt(a^2 + b^2).
  for (u128 a = 0; a < 200; ++a) {
    for (u128 b = 0; b < 200; ++b) {
      const u128 n = a * a + b * b;
      u128 r = 0;
      while ((r + 1) * (r + 1) <= n)
        ++r;
      if (4 * n >= (2 * r + 1) * (2 * r + 1)) ++r;  // sqrt(n) >= r + 1/2
      ASSERT_EQ(hypot_round(a, b), r) << int(a) << " " << int(b);
    }
  }
  // Pythagorean triples scaled to the top of the range: exact.
  for (int k = 0; k <= 124; k += 4) {
    const u128 s = u128(1) << k;
    EXPECT_EQ(hypot_round(3 * s, 4 * s), 5 * s) << k;
    EXPECT_EQ(hypot_round(20 * (s >> 3), 21 * (s >> 3)), 29 * (s >> 3)) << k;
  }
  // Large random values against float64 hypot (relative 2^-50).
  std::mt19937_64 rng(fxr::test::test_seed(5150));
  for (int i = 0; i < 2000; ++i) {
    const int ka = int(rng() % 126), kb = int(rng() % 126);
    const u128 a = ((u128(rng()) << 64) | rng()) >> (127 - ka);
    const u128 b = ((u128(rng()) << 64) | rng()) >> (127 - kb);
    const double ref = std::hypot(double(a), double(b));
    const double got = double(hypot_round(a, b));
    ASSERT_LE(std::fabs(got - ref), ref * std::ldexp(1.0, -50) + 1.0) << ka << " " << kb;
  }
}

TEST(DepthBias, OffsetMatchesFloat64OracleForEveryConvention) {
  std::mt19937_64 rng(fxr::test::test_seed(20260101));
  int checked = 0;
  double worst = 0;  // |model - oracle| / tol
  for (DepthFormat fmt : {DepthFormat::D16, DepthFormat::D24, DepthFormat::D32F}) {
    for (DepthBiasR r :
         {DepthBiasR::Exact, DepthBiasR::Double, DepthBiasR::Vendor, DepthBiasR::Lsb}) {
      for (DepthBiasSlope sl : {DepthBiasSlope::Max, DepthBiasSlope::Sqrt}) {
        const PrecisionConfig p = precision(fmt, r, sl);
        const Budgets b = derive_budgets(p);
        std::uniform_real_distribution<double> uc(-4000, 4000), us(-8, 8);
        for (int i = 0; i < 120; ++i) {
          const DepthBiasFactors f =
              depth_bias_factors(i % 3 == 1 ? 0.0 : uc(rng), i % 3 == 2 ? 0.0 : us(rng), 0.0);
          const DepthBiasSetup s = make_depth_bias(f, p, b);
          const Tri t = random_tri(rng, p.subpixel_bits, p.depth_vertex_frac_bits, i % 2);
          const DepthPlane pl = make_depth_plane(b, p, t.x, t.y, t.zv, t.area2);
          const OracleBias ob = oracle_bias(t, p, b, f);
          DepthBiasTrace tr;
          const double got = plane_to_depth(p, b, depth_bias_offset(s, pl, &tr));
          if (!s.enabled) {
            EXPECT_EQ(got, 0.0);
            continue;
          }
          ASSERT_FALSE(tr.slope_saturated);
          ASSERT_NEAR(got, ob.o, ob.tol)
              << name(fmt) << " " << name(r) << " " << name(sl) << " " << i;
          worst = std::max(worst, std::fabs(got - ob.o) / ob.tol);
          ++checked;
        }
      }
    }
  }
  std::printf(
      "[depth_bias] %d offsets against the float64 oracle, worst |error| = %.3f of the "
      "tolerance\n",
      checked, worst);
}

TEST(DepthBias, ConstantTermIsExactInPlaneUnits) {
  // A flat plane (no slope): o = c * r exactly, by hand, at D24 (n = 24, P = 28).
  const PrecisionConfig p = precision(DepthFormat::D24, DepthBiasR::Exact, DepthBiasSlope::Max);
  const Budgets b = derive_budgets(p);
  ASSERT_EQ(b.depth_plane_frac, 28);
  DepthPlane pl;
  pl.frac = 28;
  pl.z0 = pl.zmin = pl.zmax = i128(1) << 50;
  const i128 lsb = i128(1) << 28;
  const i128 r_exact = ((i128(1) << 24) - 1) * 16;  // 2^-24 = (2^24 - 1)/2^24 LSB = that / 2^28
  auto off = [&](double c, double clamp, DepthBiasR r) {
    PrecisionConfig q = p;
    q.depth_bias_r = r;
    return depth_bias_offset(make_depth_bias(depth_bias_factors(c, 0, clamp), q, b), pl);
  };
  EXPECT_EQ(off(100, 0, DepthBiasR::Exact), 100 * r_exact);
  EXPECT_EQ(off(100, 0, DepthBiasR::Double), 200 * r_exact);
  EXPECT_EQ(off(100, 0, DepthBiasR::Vendor), 200 * r_exact);
  EXPECT_EQ(off(100, 0, DepthBiasR::Lsb), 100 * lsb);
  EXPECT_EQ(off(-3, 0, DepthBiasR::Lsb), -3 * lsb);
  // Clamp: > 0 is an upper bound, < 0 a lower bound, 0 none; clamp in depth units 2^-25 is
  // (2^24 - 1) 2^28 / 2^25 = (2^24 - 1) * 8 plane units.
  const double c25 = std::ldexp(1.0, -25);
  const i128 c25p = ((i128(1) << 24) - 1) * 8;
  EXPECT_EQ(off(100, c25, DepthBiasR::Exact), c25p);
  EXPECT_EQ(off(100, std::ldexp(1.0, -10), DepthBiasR::Exact), 100 * r_exact);  // not reached
  EXPECT_EQ(off(-100, -c25, DepthBiasR::Exact), -c25p);
  EXPECT_EQ(off(100, -c25, DepthBiasR::Exact), 100 * r_exact);  // lower bound below o
  EXPECT_EQ(off(-100, c25, DepthBiasR::Exact), -100 * r_exact);
}

TEST(DepthBias, D32FConstantFollowsTheExponentOfTheLargestDepth) {
  const PrecisionConfig p = precision(DepthFormat::D32F, DepthBiasR::Exact, DepthBiasSlope::Max);
  const Budgets b = derive_budgets(p);
  const int W = p.depth_vertex_frac_bits + b.depth_plane_frac;  // 1.0 = 2^W plane units
  const DepthBiasSetup s = make_depth_bias(depth_bias_factors(1, 0, 0), p, b);
  DepthPlane pl;
  pl.frac = b.depth_plane_frac;
  // zmax in [0.5, 1): e = -1, r = 2^-24; zmax = 2^-10 exactly: r = 2^-33; zmax = 0: 2^-149.
  for (auto [zmax, e] : {std::pair<i128, int>{(i128(3) << W) / 4, -1},
                         {i128(1) << (W - 10), -10},
                         {(i128(1) << (W - 10)) - 1, -11},
                         {i128(1) << W, 0}}) {
    pl.zmax = zmax;
    EXPECT_EQ(depth_bias_offset(s, pl), i128(1) << (W + e - 23)) << e;
  }
  pl.zmax = 0;
  EXPECT_EQ(depth_bias_offset(s, pl), 0);  // 2^(-149 + W) < 1/2 plane unit at W = 60
}

TEST(DepthBias, StoredDepthOfABiasedPlaneAgainstTheOracle) {
  std::mt19937_64 rng(fxr::test::test_seed(4242));
  int samples = 0, off_by_one = 0;
  for (DepthFormat fmt : {DepthFormat::D16, DepthFormat::D24, DepthFormat::D32F}) {
    const PrecisionConfig p = precision(fmt, DepthBiasR::Exact, DepthBiasSlope::Sqrt);
    const Budgets b = derive_budgets(p);
    const DepthConfig dc = make_depth_config(p);
    const int S = p.subpixel_bits;
    std::uniform_real_distribution<double> uc(-3000, 3000), us(-4, 4);
    for (int i = 0; i < 300; ++i) {
      const DepthBiasFactors f =
          depth_bias_factors(uc(rng), us(rng), i % 4 == 0 ? std::ldexp(1.0, -14) : 0.0);
      const DepthBiasSetup s = make_depth_bias(f, p, b);
      const Tri t = random_tri(rng, S, p.depth_vertex_frac_bits, i % 2);
      DepthPlane pl = make_depth_plane(b, p, t.x, t.y, t.zv, t.area2);
      apply_depth_bias(s, pl);
      const OracleBias ob = oracle_bias(t, p, b, f);
      const double zone = std::ldexp(1.0, p.depth_vertex_frac_bits);
      const double zlo =
          std::clamp(double(std::min({t.zv[0], t.zv[1], t.zv[2]})) / zone + ob.o, 0.0, 1.0);
      const double zhi =
          std::clamp(double(std::max({t.zv[0], t.zv[1], t.zv[2]})) / zone + ob.o, 0.0, 1.0);
      for (int k = 0; k < 6; ++k) {
        const int px = int(rng() % 64), py = int(rng() % 64);
        const std::int64_t xs = sample_coord(px, S), ys = sample_coord(py, S);
        const test::ExactDepth ex =
            test::exact_depth(t.x, t.y, t.zv, xs, ys, p.depth_vertex_frac_bits);
        const double z = std::clamp(double(ex.num) / double(ex.den) + ob.o, zlo, zhi);
        const std::uint32_t got = depth_at(dc, pl, px, py, S);
        if (fmt == DepthFormat::D32F) {
          float gf;
          std::memcpy(&gf, &got, 4);
          const double ulp = std::ldexp(1.0, std::ilogb(std::max(z, 1e-30)) - 23);
          ASSERT_LE(std::fabs(double(gf) - z), 2 * ulp + ob.tol + std::ldexp(1.0, -36))
              << i << " " << k;
        } else {
          const double scale = std::ldexp(1.0, b.depth_out_bits) - 1;
          const double want = std::nearbyint(z * scale);
          ASSERT_LE(std::fabs(double(got) - want), 1.0) << name(fmt) << " " << i << " " << k;
          off_by_one += double(got) != want;
        }
        ++samples;
      }
    }
  }
  std::printf(
      "[depth_bias] %d biased samples within 1 LSB / 2 ulp of the oracle (%d UNORM "
      "samples 1 LSB off)\n",
      samples, off_by_one);
}

TEST(DepthBias, BudgetHoldsForEveryAcceptedPrecisionAndSaturatesAtTheLimit) {
  // n + P <= 107 and the constant term within 2^107 follow from derive_budgets: every accepted
  // configuration of a grid over S, g, k, ZF and the format is accepted by make_depth_bias.
  const DepthBiasFactors fmax = depth_bias_factors(16777216.0, 65536.0, 0);
  int accepted = 0, widest = 0, steepest = 0;
  PrecisionConfig wide;
  for (DepthFormat fmt : {DepthFormat::D16, DepthFormat::D24, DepthFormat::D32F})
    for (int S : {0, 4, 8, 12, 16})
      for (int g : {4, 8, 13, 16, 20})
        for (int k : {1, 4, 8, 16})
          for (int zf : {8, 24, 32, 48, 60}) {
            PrecisionConfig p;
            p.depth_format = fmt;
            p.subpixel_bits = S;
            p.guard_band_bits = g;
            p.max_viewport_bits = std::min(g, 12);
            p.depth_plane_guard_bits = k;
            p.depth_vertex_frac_bits = zf;
            p.tile_levels = {std::min(64, 1 << std::min(g, 12)), 4, 2};
            Budgets b;
            try {
              b = derive_budgets(p);
            } catch (const ConfigError&) {
              continue;
            }
            ASSERT_NO_THROW(make_depth_bias(fmax, p, b)) << S << " " << g << " " << k << " " << zf;
            ++accepted;
            widest = std::max(widest, b.depth_out_bits + b.depth_plane_frac);
            // m per pixel < 2^(n + P + g + 2S + 3): the widest slope product.
            if (b.depth_out_bits + b.depth_plane_frac + g + 2 * S > steepest) {
              steepest = b.depth_out_bits + b.depth_plane_frac + g + 2 * S;
              wide = p;
            }
          }
  std::printf(
      "[depth_bias] %d accepted configurations, widest n + P = %d (of 107), widest m < "
      "2^%d\n",
      accepted, widest, steepest + 3);
  EXPECT_LE(widest, 107);

  // The steepest plane at the configuration with the widest slope (a sliver of area2 = 4 along the
  // guard band's diagonal with the full depth range) and the largest slope factor: the slope
  // product leaves 126 bits, the term saturates, and the biased depth is 1.0 (o > whole range), as
  // the oracle (o = m s >= 2^20 depth units) says; with slope -2^16 it is 0.
  const Budgets b = derive_budgets(wide);
  const int S = wide.subpixel_bits, g = wide.guard_band_bits;
  const std::int64_t X = std::int64_t(1) << (g + S + 1);
  const std::array<std::int64_t, 3> x{-X, X, -X + 2}, y{-X, X - 2, -X + 2};
  const std::int64_t area2 = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
  ASSERT_EQ(area2, 4);
  const std::array<std::int64_t, 3> zv{0, std::int64_t(1) << wide.depth_vertex_frac_bits, 0};
  for (double sf : {65536.0, -65536.0}) {
    DepthPlane pl = make_depth_plane(b, wide, x, y, zv, area2);
    const DepthBiasSetup s = make_depth_bias(depth_bias_factors(0.0, sf, 0), wide, b);
    DepthBiasTrace tr;
    depth_bias_offset(s, pl, &tr);
    EXPECT_TRUE(tr.slope_saturated);
    EXPECT_EQ(tr.o, sf > 0 ? s.sat : -s.sat);
    apply_depth_bias(s, pl);
    EXPECT_EQ(pl.zmin, sf > 0 ? s.full : 0);
    EXPECT_EQ(pl.zmax, sf > 0 ? s.full : 0);
  }
  // The largest constant (2^24) with the largest r (double, D16: 2^-15): 2^9 depth units,
  // saturates to the whole range; stored depth 1.0 everywhere.
  PrecisionConfig p16 = precision(DepthFormat::D16, DepthBiasR::Double, DepthBiasSlope::Max);
  const Budgets b16 = derive_budgets(p16);
  const DepthBiasSetup s16 = make_depth_bias(depth_bias_factors(16777216.0, 0, 0), p16, b16);
  const Tri t{{0, 64, 0}, {0, 0, 64}, {0, 0, 0}, 4096};
  DepthPlane pl16 = make_depth_plane(b16, p16, t.x, t.y, t.zv, t.area2);
  DepthBiasTrace tr16;
  depth_bias_offset(s16, pl16, &tr16);
  // 2^9 depth units = 2^9 (2^16 - 1) 2^P plane units.
  EXPECT_EQ(tr16.const_term, ((i128(1) << 16) - 1) << (9 + b16.depth_plane_frac));
  apply_depth_bias(s16, pl16);
  const DepthConfig dc = make_depth_config(p16);
  EXPECT_EQ(depth_at(dc, pl16, 0, 0, p16.subpixel_bits), 65535u);
}

}  // namespace
}  // namespace fxr
