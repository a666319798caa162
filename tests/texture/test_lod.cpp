// The level of detail against exact arithmetic: log2_fixed and lod_from_derivatives against
// floor(2^F·log2 q) computed exactly as the bit length of q^(2^F) (big integers,
// tests/texture/oracle.hpp), and against long double log2; mip level selection.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/seed.hpp"
#include "fxr/texture/texture.hpp"
#include "texture/oracle.hpp"

namespace fxr {
namespace {

using u128 = unsigned __int128;

u128 random_q(std::mt19937_64& rng, int max_bits) {
  const int bits = 1 + int(rng() % std::uint64_t(max_bits));
  u128 q = (u128(rng()) << 64) | rng();
  if (bits < 128) q &= (u128(1) << bits) - 1;
  return q == 0 ? 1 : q;
}

TEST(TextureLog2, ExactForPowersOfTwoAndSmallValues) {
  for (int f = 0; f <= 24; ++f) {
    for (int k = 0; k < 127; ++k)
      EXPECT_EQ(log2_fixed(u128(1) << k, f), std::int64_t(k) << f) << k << " " << f;
  }
  for (int f = 0; f <= 10; ++f)
    for (unsigned q = 1; q < (f <= 6 ? 2000u : 64u); ++q)
      ASSERT_EQ(log2_fixed(q, f), test::exact_floor_log2_scaled(q, f)) << q << " F=" << f;
  EXPECT_EQ(log2_fixed(0, 8), kLodMinusInfinity);
}

// The fraction bits come in order, one squaring each: log2_fixed(q, F + 2) >> 2 is
// log2_fixed(q, F) bit for bit, and log2_fixed(q, 1) >> 2 is log2_fixed(q, 0) >> 1 (what
// lod_from_derivatives relies on to take LF − 1 bits instead of LF + 1), for random q of every
// width and every F.
TEST(TextureLog2, FewerBitsArePrefixes) {
  std::mt19937_64 rng(test::test_seed(0x9F1ull));
  for (int iter = 0; iter < 20000; ++iter) {
    const int bits = 1 + int(rng() % 127);
    u128 q = (u128(rng()) << 64) | rng();
    q >>= 128 - bits;
    if (q == 0) q = 1;
    for (int f = 0; f <= 22; ++f)
      ASSERT_EQ(log2_fixed(q, f + 2) >> 2, log2_fixed(q, f)) << "F=" << f;
    ASSERT_EQ(log2_fixed(q, 1) >> 2, log2_fixed(q, 0) >> 1);
  }
}

TEST(TextureLog2, RandomWideValuesMatchExactFloor) {
  std::mt19937_64 rng(test::test_seed(0x1062ull));
  int n = 0;
  // The oracle squares q F times (q^(2^F) has 2^F·log2 q bits), so wide q with small F and
  // narrower q with larger F.
  for (auto [f, bits, count] : std::array<std::array<int, 3>, 6>{{{0, 127, 300},
                                                                  {1, 127, 300},
                                                                  {2, 127, 300},
                                                                  {5, 127, 300},
                                                                  {9, 48, 80},
                                                                  {12, 8, 40}}}) {
    for (int i = 0; i < count; ++i) {
      const u128 q = random_q(rng, bits);
      ASSERT_EQ(log2_fixed(q, f), test::exact_floor_log2_scaled(q, f))
          << "q=" << double(q) << " F=" << f;
      ++n;
    }
  }
  // F = 24 (the widest): against long double, which resolves log2 to ~2^-56 relative.
  for (int i = 0; i < 2000; ++i) {
    const u128 q = random_q(rng, 100);
    const long double exact = std::log2l((long double)q) * std::ldexp(1.0L, 24);
    const std::int32_t got = log2_fixed(q, 24);
    const long double fl = std::floor(exact);
    if (exact - fl > 1e-6L)
      ASSERT_EQ((long double)got, fl) << double(q);
    else
      ASSERT_TRUE(got == fl || got == fl - 1) << double(q);
  }
  std::printf("log2_fixed: %d exact comparisons\n", n);
}

// λ·2^LF + CF·2^LF = floor(2^(LF−1)·log2(ρmax²·2^(2CF))) exactly: for LF >= 1 the bit length
// of Q^(2^(LF−1)) minus one; for LF = 0, floor(floor(log2 Q) / 2).
std::int64_t exact_lod(u128 q, int lf, int cf) {
  std::int64_t l;
  if (lf == 0)
    l = test::floor_div(test::exact_floor_log2_scaled(q, 0), 2);
  else
    l = test::exact_floor_log2_scaled(q, lf - 1);
  return l - (std::int64_t(cf) << lf);
}

TEST(TextureLod, DerivativesMatchExactLog2) {
  std::mt19937_64 rng(test::test_seed(0x10Dull));
  for (int iter = 0; iter < 1500; ++iter) {
    TexturePrecision p;
    p.lod_frac_bits = int(rng() % 9);
    p.coord_frac_bits = 4 + int(rng() % 21);
    // Derivatives up to 2^47 in magnitude (int32 coordinate differences times 2^15 texels);
    // the oracle's Q^(2^(LF−1)) is kept to a few thousand bits (for LF >= 5, narrower ones).
    const int lf = p.lod_frac_bits;
    const int max_bits = lf <= 4 ? 48 : std::min(48, (4096 >> (lf - 1)) / 2);
    auto d = [&]() {
      const int bits = int(rng() % std::uint64_t(max_bits));
      const std::int64_t m = bits == 0 ? 0 : std::int64_t(rng() & ((std::uint64_t(1) << bits) - 1));
      return (rng() & 1) ? -m : m;
    };
    const std::int64_t a = d(), b = d(), c = d(), e = d();
    const u128 qx =
        u128(a < 0 ? -a : a) * u128(a < 0 ? -a : a) + u128(b < 0 ? -b : b) * u128(b < 0 ? -b : b);
    const u128 qy =
        u128(c < 0 ? -c : c) * u128(c < 0 ? -c : c) + u128(e < 0 ? -e : e) * u128(e < 0 ? -e : e);
    const u128 q = qx > qy ? qx : qy;
    const std::int32_t got = lod_from_derivatives(a, b, c, e, p);
    if (q == 0) {
      EXPECT_EQ(got, kLodMinusInfinity);
      continue;
    }
    ASSERT_EQ(got, exact_lod(q, p.lod_frac_bits, p.coord_frac_bits))
        << a << " " << b << " " << c << " " << e << " LF=" << p.lod_frac_bits
        << " CF=" << p.coord_frac_bits;
    // And within one LSB below the long double λ.
    const long double rho = std::sqrt((long double)q) / std::ldexp(1.0L, p.coord_frac_bits);
    const long double lam = std::log2l(rho) * std::ldexp(1.0L, p.lod_frac_bits);
    EXPECT_LE((long double)got, lam + 1e-9L);
    EXPECT_GT((long double)got, lam - 1 - 1e-9L);
  }
}

// quad_plan_lod skips the logarithm only where λ < 0 (ρmax < 1): on quads whose steps are a
// texel give or take a few LSB (ρ just below, at and just above 1) and on random ones, it is
// quad_lod wherever quad_lod is positive and not positive wherever quad_lod is not.
TEST(TextureLod, PlanLodSkipsOnlyMagnifiedQuads) {
  std::mt19937_64 rng(test::test_seed(0x9A7ull));
  int skipped = 0, positive = 0, at_one = 0;
  std::vector<Texture> texs(11 * 11);
  for (int iter = 0; iter < 40000; ++iter) {
    TexturePrecision p;
    p.lod_frac_bits = int(rng() % 17);
    p.coord_frac_bits = 4 + int(rng() % 21);
    const int lw = int(rng() % 11), lh = int(rng() % 11), w = 1 << lw, h = 1 << lh;
    Texture& tex = texs[std::size_t(lw * 11 + lh)];  // only its size is read
    if (tex.empty()) tex = Texture::from_rgba8(w, h, std::vector<Texel>(std::size_t(w) * h), false);
    const std::int64_t one = std::int64_t(1) << p.coord_frac_bits;
    // A step in s of about one texel (one / w), a few LSB either way, and small other steps.
    auto step = [&](int size) -> std::int32_t {
      const std::int64_t texel = one / size;
      if (iter % 3 == 0) return std::int32_t(std::int64_t(rng() % 4096) - 2048);
      return std::int32_t(texel + std::int64_t(rng() % 9) - 4);
    };
    const std::int32_t s0 = std::int32_t(rng() % 100000), t0 = std::int32_t(rng() % 100000);
    const std::int32_t dsx = step(w), dty = iter % 2 ? step(h) : 0;
    const std::int32_t dtx = std::int32_t(rng() % 3) - 1, dsy = std::int32_t(rng() % 3) - 1;
    const std::array<std::int32_t, 4> s{s0, s0 + dsx, s0 + dsy, s0 + dsx + dsy};
    const std::array<std::int32_t, 4> t{t0, t0 + dtx, t0 + dty, t0 + dtx + dty};
    const std::int32_t want = quad_lod(tex, p, s, t), got = quad_plan_lod(tex, p, s, t);
    if (want > 0) {
      ASSERT_EQ(got, want) << "iteration " << iter;
      ++positive;
    } else {
      ASSERT_LE(got, 0) << "iteration " << iter;
      skipped += got != want;
    }
    at_one += want == 0;
  }
  std::printf("%d quads minified (plan λ = λ), %d magnified without the logarithm, %d at λ = 0\n",
              positive, skipped, at_one);
  EXPECT_GT(positive, 5000);
  EXPECT_GT(skipped, 5000);
  EXPECT_GT(at_one, 100);
}

// The widest inputs: int32 coordinate extremes on a 32768-texel texture (derivatives ±2^47,
// squares summed to 2^95 in 128 bits).
TEST(TextureLod, BudgetAtTheExtremes) {
  TexturePrecision p;
  p.lod_frac_bits = 4;
  p.coord_frac_bits = 4;
  const std::int64_t big = (std::int64_t(INT32_MAX) - INT32_MIN) * 32768;
  const u128 q = 2 * u128(big) * u128(big);
  EXPECT_EQ(lod_from_derivatives(big, -big, 0, 0, p), exact_lod(q, 4, 4));
  EXPECT_EQ(lod_from_derivatives(0, 0, -big, big, p), exact_lod(q, 4, 4));
  // LF = 16 (an exact oracle would need q^32768): against long double.
  p.lod_frac_bits = 16;
  const long double lam =
      (std::log2l((long double)q) / 2 - 4) * std::ldexp(1.0L, 16);  // not near an integer
  EXPECT_EQ((long double)lod_from_derivatives(big, -big, 0, 0, p), std::floor(lam));
  // One texel per pixel: λ = 0; two: λ = 1; half: λ = −1.
  TexturePrecision d;
  const std::int64_t one = std::int64_t(1) << d.coord_frac_bits;
  EXPECT_EQ(lod_from_derivatives(one, 0, 0, one, d), 0);
  EXPECT_EQ(lod_from_derivatives(2 * one, 0, 0, one, d), 1 << d.lod_frac_bits);
  EXPECT_EQ(lod_from_derivatives(0, one / 2, one / 2, 0, d), -(1 << d.lod_frac_bits));
}

// Mip level selection from λ, with solid-colour levels told apart: a texture whose level-0
// texels are all equal gives equal levels, so use a 1-texel checkerboard (level 0 alternates 0 /
// 255 within each 2x2, level >= 1 is 128) and check the Vulkan rules at λ boundaries.
TEST(TextureLod, LevelSelectionAtBoundaries) {
  const Texture tex = Texture::checkerboard(16, 16, {0, 0, 0, 0}, {255, 255, 255, 255}, true);
  ASSERT_EQ(tex.num_levels(), 5);
  SamplerConfig cfg;
  cfg.min = Filter::Nearest;
  cfg.mag = Filter::Nearest;
  const int lf = cfg.precision.lod_frac_bits;
  const std::int32_t s = 1 << (cfg.precision.coord_frac_bits - 5);  // texel (0, 0): black
  TextureStats st;
  // Nearest mip: λ in (0, 1/2] -> level 0; (1/2, 3/2] -> level 1.
  cfg.mip = MipFilter::Nearest;
  EXPECT_EQ(sample_lod(tex, cfg, s, s, 1 << (lf - 1), st)[0], 0);
  EXPECT_EQ(sample_lod(tex, cfg, s, s, (1 << (lf - 1)) + 1, st)[0], 128);
  // Linear mip: λ = 1/4 blends 3/4 of level 0 (0) and 1/4 of level 1 (128): 32.
  cfg.mip = MipFilter::Linear;
  EXPECT_EQ(sample_lod(tex, cfg, s, s, 1 << (lf - 2), st)[0], 32);
  // λ <= 0: magnification, level 0.
  EXPECT_EQ(sample_lod(tex, cfg, s, s, 0, st)[0], 0);
  // λ beyond the last level clamps to it.
  EXPECT_EQ(sample_lod(tex, cfg, s, s, 100 << lf, st)[0], 128);
  // mip none: level 0 under minification.
  cfg.mip = MipFilter::None;
  EXPECT_EQ(sample_lod(tex, cfg, s, s, 3 << lf, st)[0], 0);
}

}  // namespace
}  // namespace fxr
