// Depth format conversion and depth test (docs/depth.md, "Formats"): binary32 rounding by
// integer arithmetic against the FPU and a long-division oracle, the clear value conversion,
// depth_to_double, the eight comparison functions, stats.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "depth/depth_oracle.hpp"
#include "fxr/depth/depth.hpp"
#include "interp/tri_builder.hpp"

namespace fxr::test {
namespace {

// The FPU's binary32 of v * 2^-frac for v < 2^53: double(v) and the scaling are exact, the
// conversion to float is the one correctly rounded step (ties to even, subnormals included).
std::uint32_t fpu_f32(std::uint64_t v, int frac) {
  return std::bit_cast<std::uint32_t>(float(std::ldexp(double(v), -frac)));
}

TEST(DepthF32, ExhaustiveSmallIntegersMatchTheFpu) {
  // Every v < 2^20 at scales that keep 24 bits (exact), round (v > 2^24 after the shift is not
  // reached here, so use frac values that put v in the subnormal range too).
  for (int frac : {0, 20, 126, 140, 149, 160, 168}) {
    for (std::uint64_t v = 0; v < (1u << 20); ++v) {
      ASSERT_EQ(f32_bits_round(i128(v), frac), fpu_f32(v, frac)) << "v " << v << " frac " << frac;
    }
  }
}

TEST(DepthF32, RoundingWindowsMatchTheFpu) {
  // Windows around 2^24..2^27 where 1..3 bits are rounded away (ties included), and around
  // powers of two where the mantissa carries into the exponent.
  for (int frac : {24, 30, 52, 100, 170}) {
    for (int p = 24; p <= 52; p += 4) {
      const std::uint64_t base = std::uint64_t(1) << p;
      for (std::uint64_t d = 0; d < 4096; ++d) {
        for (std::uint64_t v : {base + d, base - d, base + (base >> 1) + d}) {
          ASSERT_EQ(f32_bits_round(i128(v), frac), fpu_f32(v, frac))
              << "v " << v << " frac " << frac;
        }
      }
    }
  }
  EXPECT_EQ(f32_bits_round(i128(1) << 126, -40), 0x7f800000u);  // overflow: +inf
  EXPECT_EQ(f32_bits_round(0, 10), 0u);
  EXPECT_EQ(f32_bits_round(-5, 10), 0u);  // negative clamps to +0
}

TEST(DepthF32, WideValuesMatchTheLongDivisionOracle) {
  const std::uint64_t seed = test_seed("DepthF32.WideValuesMatchTheLongDivisionOracle", 5);
  std::mt19937_64 rng(seed);
  for (int n = 0; n < 200000; ++n) {
    const int bits = 1 + int(rng() % 120);
    i128 v = (i128(rng()) << 64) | i128(rng());
    v &= (i128(1) << bits) - 1;
    v |= i128(1) << (bits - 1);
    if (bits > 32 && rng() % 4 == 0) v = (v >> 30) << 30 | (i128(1) << 29);  // exact ties
    const int frac = bits + int(rng() % 100);  // values in (2^-100, 1]
    if (frac > 125) continue;
    const i128 den = i128(1) << frac;
    ASSERT_EQ(f32_bits_round(v, frac), oracle_f32(v, den)) << "bits " << bits << " frac " << frac;
  }
}

TEST(DepthFormat, MaxValues) {
  EXPECT_EQ(depth_max_value(DepthFormat::D16), 65535u);
  EXPECT_EQ(depth_max_value(DepthFormat::D24), 16777215u);
  EXPECT_EQ(depth_max_value(DepthFormat::D32F), std::bit_cast<std::uint32_t>(1.0f));
}

TEST(DepthFormat, ClearValueConversion) {
  using fxp::Quant;
  // Hand-derived: 1/2 * (2^24 - 1) = 8388607.5, a tie: even 8388608, truncated 8388607.
  EXPECT_EQ(depth_from_double(DepthFormat::D24, Quant::RndConv, 0.5), 8388608u);
  EXPECT_EQ(depth_from_double(DepthFormat::D24, Quant::Trn, 0.5), 8388607u);
  EXPECT_EQ(depth_from_double(DepthFormat::D16, Quant::RndConv, 0.5), 32768u);
  for (DepthFormat f : {DepthFormat::D16, DepthFormat::D24, DepthFormat::D32F}) {
    EXPECT_EQ(depth_from_double(f, Quant::RndConv, 1.0), depth_max_value(f));
    EXPECT_EQ(depth_from_double(f, Quant::RndConv, 7.0), depth_max_value(f));
    EXPECT_EQ(depth_from_double(f, Quant::RndConv, 0.0), 0u);
    EXPECT_EQ(depth_from_double(f, Quant::RndConv, -0.0), 0u);
    EXPECT_EQ(depth_from_double(f, Quant::RndConv, -3.0), 0u);
    EXPECT_EQ(depth_from_double(f, Quant::RndConv, std::numeric_limits<double>::quiet_NaN()), 0u);
    EXPECT_EQ(depth_from_double(f, Quant::RndConv, std::numeric_limits<double>::infinity()),
              depth_max_value(f));
  }
  EXPECT_EQ(depth_from_double(DepthFormat::D24, Quant::RndConv, 1e-300), 0u);
  EXPECT_EQ(depth_from_double(DepthFormat::D32F, Quant::RndConv, 1e-300), 0u);
  EXPECT_EQ(depth_from_double(DepthFormat::D32F, Quant::RndConv, 1e-40),
            std::bit_cast<std::uint32_t>(float(1e-40)));  // a subnormal float

  // Random d = k / 2^53 against the rational oracle (UNORM) and the FPU (D32F).
  const std::uint64_t seed = test_seed("DepthFormat.ClearValueConversion", 11);
  std::mt19937_64 rng(seed);
  for (int n = 0; n < 100000; ++n) {
    const int sh = int(rng() % 60);
    const std::uint64_t k = (rng() >> 11) >> sh;  // < 2^53, spread over magnitudes
    const double d = std::ldexp(double(k), -53);  // exact
    const ExactDepth e{i128(k), i128(1) << 53};
    for (auto [f, bits] : {std::pair{DepthFormat::D16, 16}, std::pair{DepthFormat::D24, 24}}) {
      ASSERT_EQ(depth_from_double(f, Quant::RndConv, d), std::uint32_t(oracle_unorm(e, bits, true)))
          << d;
      ASSERT_EQ(depth_from_double(f, Quant::Trn, d), std::uint32_t(oracle_unorm(e, bits, false)))
          << d;
    }
    ASSERT_EQ(depth_from_double(DepthFormat::D32F, Quant::RndConv, d),
              std::bit_cast<std::uint32_t>(float(d)))
        << d;
  }
}

TEST(DepthFormat, ToDoubleIsCorrectlyRoundedAndRoundTrips) {
  for (std::uint32_t s = 0; s <= 65535u; ++s) {
    const double d = depth_to_double(DepthFormat::D16, s);
    ASSERT_EQ(d, double(s) / 65535.0) << s;  // one IEEE division: correctly rounded
    ASSERT_EQ(depth_from_double(DepthFormat::D16, fxp::Quant::RndConv, d), s);
  }
  const std::uint64_t seed = test_seed("DepthFormat.ToDoubleIsCorrectlyRoundedAndRoundTrips", 3);
  std::mt19937_64 rng(seed);
  for (int n = 0; n < 300000; ++n) {
    std::uint32_t s = std::uint32_t(rng() % (1u << 24));
    if (n < 64) s = n < 32 ? std::uint32_t(n) : (1u << 24) - 1 - std::uint32_t(n - 32);
    const double d = depth_to_double(DepthFormat::D24, s);
    ASSERT_EQ(d, double(s) / 16777215.0) << s;
    ASSERT_EQ(depth_from_double(DepthFormat::D24, fxp::Quant::RndConv, d), s);
  }
  for (float f : {0.0f, 1.0f, 0.5f, 1e-20f, 0.3f}) {
    EXPECT_EQ(depth_to_double(DepthFormat::D32F, std::bit_cast<std::uint32_t>(f)), double(f));
  }
}

TEST(DepthTest, AllEightFunctions) {
  // Oracle: the function's enum value is GL's 3-bit mask (bit 0: less, bit 1: equal,
  // bit 2: greater), NEVER = 0 ... ALWAYS = 7.
  const DepthFunc funcs[8] = {DepthFunc::Never,  DepthFunc::Less,    DepthFunc::Equal,
                              DepthFunc::LEqual, DepthFunc::Greater, DepthFunc::NotEqual,
                              DepthFunc::GEqual, DepthFunc::Always};
  const std::uint32_t values[] = {0, 1, 2, 1000, 0x7fffff, 0xffffff, 0x3f800000u};
  for (int fi = 0; fi < 8; ++fi) {
    for (std::uint32_t a : values) {
      for (std::uint32_t b : values) {
        const int rel = a < b ? 0 : (a == b ? 1 : 2);
        EXPECT_EQ(depth_test(funcs[fi], a, b), ((fi >> rel) & 1) != 0)
            << name(funcs[fi]) << " " << a << " vs " << b;
        // The branch-free form of the fragment back end against the same oracle.
        EXPECT_EQ(depth_test_table(depth_test_mask(funcs[fi]), a, b), ((fi >> rel) & 1) != 0)
            << name(funcs[fi]) << " " << a << " vs " << b;
      }
    }
  }
  // D32F: bit order of non-negative floats is float order.
  std::mt19937_64 rng(test_seed("DepthTest.AllEightFunctions", 9));
  for (int n = 0; n < 20000; ++n) {
    const float a = float(std::ldexp(double(rng() >> 11), -53 - int(rng() % 40)));
    const float b =
        (n % 5 == 0) ? a : float(std::ldexp(double(rng() >> 11), -53 - int(rng() % 40)));
    const std::uint32_t ua = std::bit_cast<std::uint32_t>(a), ub = std::bit_cast<std::uint32_t>(b);
    ASSERT_EQ(depth_test(DepthFunc::Less, ua, ub), a < b);
    ASSERT_EQ(depth_test(DepthFunc::LEqual, ua, ub), a <= b);
    ASSERT_EQ(depth_test(DepthFunc::Greater, ua, ub), a > b);
    ASSERT_EQ(depth_test(DepthFunc::Equal, ua, ub), a == b);
  }
}

TEST(DepthStatsTest, Accumulate) {
  DepthStats a{1, 2, 3, 4}, b{10, 20, 30, 40};
  a += b;
  EXPECT_EQ(a.tested, 11u);
  EXPECT_EQ(a.passed, 22u);
  EXPECT_EQ(a.failed, 33u);
  EXPECT_EQ(a.written, 44u);
}

TEST(DepthPlaneSetup, VertexValuesAreExactWhenPAtLeastZF) {
  // S=12, g=13: P = 32 >= ZF = 24, so z0, zmin, zmax are the vertex depths times 2^(P-ZF) * scale.
  PrecisionConfig p;
  p.subpixel_bits = 12;
  p.depth_vertex_frac_bits = 24;
  const Budgets b = derive_budgets(p);
  ASSERT_EQ(b.depth_plane_frac, 32);
  const std::array<std::int64_t, 3> x{0, 1 << 20, 0}, y{0, 0, 1 << 20}, zv{5, 1 << 24, 12345};
  const DepthPlane pl = make_depth_plane(b, p, x, y, zv, std::int64_t(1) << 40);
  const i128 scale = (i128(1) << 24) - 1;
  EXPECT_TRUE(pl.z0 == scale * 5 * (i128(1) << 8));
  EXPECT_TRUE(pl.zmin == scale * 5 * (i128(1) << 8));
  EXPECT_TRUE(pl.zmax == scale * (i128(1) << 24) * (i128(1) << 8));
  EXPECT_EQ(quantize_vertex_depth(0.5f, 24), 1 << 23);
  EXPECT_EQ(quantize_vertex_depth(-1.0f, 24), 0);
  EXPECT_EQ(quantize_vertex_depth(2.0f, 24), 1 << 24);
  EXPECT_EQ(quantize_vertex_depth(std::numeric_limits<float>::quiet_NaN(), 24), 0);
}

}  // namespace
}  // namespace fxr::test
