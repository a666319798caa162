// Texture filtering against the exact oracle (tests/texture/oracle.hpp): nearest, bilinear and
// trilinear results for random coordinates, λ, wrap modes and precisions; wrap modes at
// negative and large coordinates; quad sampling; a float64 comparison giving the error figures
// in docs/texture.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "common/seed.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/texture/texture.hpp"
#include "texture/oracle.hpp"

namespace fxr {
namespace {

using test::random_texture;

TEST(TextureFilter, RandomSamplesMatchExactOracle) {
  std::mt19937_64 rng(test::test_seed(0x7E57F117E5ull));
  const std::array<Texture, 3> texs{random_texture(rng, 16, 8, true),
                                    random_texture(rng, 1, 32, true),
                                    random_texture(rng, 5, 3, false)};
  const std::array<int, 5> sbs{0, 1, 4, 8, 16};
  const std::array<int, 4> lfs{0, 1, 4, 8};
  const std::array<int, 3> cfs{4, 12, 16};
  int checked = 0, trilinear = 0;
  for (int iter = 0; iter < 40000; ++iter) {
    const Texture& tex = texs[rng() % texs.size()];
    const SamplerConfig cfg = test::random_sampler(rng, sbs, lfs, cfs);
    const int cf = cfg.precision.coord_frac_bits;
    const std::int32_t s = test::random_coord(rng, cf), t = test::random_coord(rng, cf);
    const int lf = cfg.precision.lod_frac_bits;
    const std::int32_t lod = std::int32_t(std::int64_t(rng() % (9u << lf)) - (2 << lf));
    TextureStats st;
    const Texel got = sample_lod(tex, cfg, s, t, lod, st);
    const Texel want = test::oracle_sample(tex, cfg, s, t, lod);
    ASSERT_EQ(got, want) << "s=" << s << " t=" << t << " lod=" << lod
                         << " SB=" << cfg.precision.subtexel_bits << " LF=" << lf << " CF=" << cf
                         << " wrap " << name(cfg.wrap_s) << "/" << name(cfg.wrap_t) << " mag "
                         << name(cfg.mag) << " min " << name(cfg.min) << " mip " << name(cfg.mip)
                         << " tex " << tex.width() << "x" << tex.height();
    trilinear += int(st.trilinear);
    ++checked;
  }
  EXPECT_GT(trilinear, 1000);
  std::printf("checked %d samples, %d trilinear\n", checked, trilinear);
}

// Bilinear weights at the exact quantization boundaries: α exactly k/2^SB and ±1 LSB of the
// coordinate around the rounding midpoint (k + 1/2)/2^SB.
TEST(TextureFilter, WeightQuantizationBoundaries) {
  // A 2x1 texture 0 | 255 with clamp: the bilinear result between the texel centres is 255·α_q.
  const Texture tex = Texture::from_rgba8(2, 1, {{0, 0, 0, 0}, {255, 255, 255, 255}}, false);
  for (int sb : {0, 1, 3, 4, 8}) {
    SamplerConfig cfg;
    cfg.wrap_s = cfg.wrap_t = Wrap::ClampToEdge;
    cfg.mag = Filter::Linear;
    cfg.precision.subtexel_bits = sb;
    const int cf = cfg.precision.coord_frac_bits;  // 16
    // u = s·2 texels; α = u − 1/2 for u in [1/2, 3/2): s = (α + 1/2) / 2.
    for (int k = 0; k < (1 << sb); ++k) {
      // α_mid = (k + 1/2) / 2^SB exactly; in s units: s = (α_mid + 1/2)·2^cf / 2.
      const std::int64_t s_mid = ((2 * k + 1) << (cf - sb - 1 + 0)) / 2 + (1 << (cf - 2));
      for (int d : {-1, 0, 1}) {
        const std::int32_t s = std::int32_t(s_mid + d);
        // α in units of 2^-(cf-1): 2s − 2^(cf−1)
        const std::int64_t alpha_num = 2 * std::int64_t(s) - (1 << (cf - 1));  // / 2^cf
        // Expected α_q: k if below the midpoint, k + 1 at or above (round half up).
        const std::int64_t mid_num = (2 * k + 1) * (std::int64_t(1) << (cf - sb - 1));
        const std::int64_t aq = alpha_num < mid_num ? k : k + 1;
        // Result: round half up of 255·aq / 2^SB (β = 0: t at the row centre).
        const std::int64_t want = (2 * 255 * aq + (1 << sb)) / (2 << sb);
        TextureStats st;
        const Texel got = sample_lod(tex, cfg, s, 1 << (cf - 1), kLodMinusInfinity, st);
        EXPECT_EQ(got[0], want) << "SB=" << sb << " k=" << k << " d=" << d;
      }
    }
  }
}

// The seed's glTexCoord2d(4, 4): s, t from 0 to 4 across the quad repeat the texture four
// times; every texel centre of every repeat reads that texel.
TEST(TextureWrap, RepeatFourTimes) {
  std::mt19937_64 rng(test::test_seed(44));
  const Texture tex = random_texture(rng, 8, 4, true);
  SamplerConfig cfg;
  cfg.mag = Filter::Nearest;
  const int cf = cfg.precision.coord_frac_bits;
  for (int rep = 0; rep < 4; ++rep)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 8; ++x) {
        // texel centre (x + 1/2) / 8 + rep
        const std::int32_t s = std::int32_t(((2 * (x + 8 * rep) + 1) << cf) / 16);
        const std::int32_t t = std::int32_t(((2 * (y + 4 * rep) + 1) << cf) / 8);
        TextureStats st;
        EXPECT_EQ(sample_lod(tex, cfg, s, t, kLodMinusInfinity, st), tex.texel(0, x, y));
        cfg.mag = Filter::Linear;  // bilinear at a texel centre is that texel exactly
        EXPECT_EQ(sample_lod(tex, cfg, s, t, kLodMinusInfinity, st), tex.texel(0, x, y));
        cfg.mag = Filter::Nearest;
      }
}

// Negative and large coordinates for every wrap mode, nearest filtering, against the geometric
// definition of each mode written out here; a power-of-two width (the residue is a mask) and
// one that is not (a division).
TEST(TextureWrap, NegativeAndLargeCoordinates) {
  std::mt19937_64 rng(test::test_seed(45));
  for (const int W : {4, 5}) {
    const Texture tex = random_texture(rng, W, 2, false);
    SamplerConfig cfg;
    cfg.mag = Filter::Nearest;
    const int cf = cfg.precision.coord_frac_bits;
    for (Wrap w : {Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat}) {
      cfg.wrap_s = cfg.wrap_t = w;
      for (int i = -40; i <= 40; ++i) {  // texel index i along s: centre (i + 1/2) / W
        const std::int32_t s = std::int32_t(((2 * std::int64_t(i) + 1) << cf) / (2 * W));
        int want;
        if (w == Wrap::Repeat)
          want = ((i % W) + W) % W;
        else if (w == Wrap::ClampToEdge)
          want = std::clamp(i, 0, W - 1);
        else {  // tiles ... [3 2 1 0][0 1 2 3][3 2 1 0][0 1 2 3] ... with tile 0 at i = 0..W-1
          const int tile = i >= 0 ? i / W : -((-i + W - 1) / W);
          const int r = i - W * tile;
          want = (tile % 2 == 0) ? r : W - 1 - r;
        }
        TextureStats st;
        EXPECT_EQ(sample_lod(tex, cfg, s, 1 << (cf - 2), kLodMinusInfinity, st),
                  tex.texel(0, want, 0))
            << name(w) << " W=" << W << " i=" << i;
      }
      if (W != 4) continue;
      // The extremes of int32: s = ±2^15 repeats lands on texel 0 (repeat, mirror: even tile).
      TextureStats st;
      const std::int32_t big = std::int32_t(32767) << cf, neg = INT32_MIN;  // -32768 repeats
      const Texel a = sample_lod(tex, cfg, big, 0, kLodMinusInfinity, st);
      const Texel b = sample_lod(tex, cfg, neg, 0, kLodMinusInfinity, st);
      const int want_big = w == Wrap::ClampToEdge ? 3 : (w == Wrap::Repeat ? 0 : 3);
      EXPECT_EQ(a, tex.texel(0, want_big, 0)) << name(w);
      EXPECT_EQ(b, tex.texel(0, 0, 0)) << name(w);
    }
  }
}

// A quad: λ from the quad's differences, live mask respected, dead pixels fetch nothing.
TEST(TextureQuad, LodFromQuadAndLiveMask) {
  std::mt19937_64 rng(test::test_seed(46));
  const Texture tex = random_texture(rng, 64, 64, true);
  SamplerConfig cfg;
  const int cf = cfg.precision.coord_frac_bits, lf = cfg.precision.lod_frac_bits;
  // Step 4 texels per pixel in s, 1 in t: ρ = 4 -> λ = 2 exactly.
  const std::int32_t ds = (4 << cf) / 64, dt = (1 << cf) / 64;
  const std::int32_t s0 = 1000, t0 = 2000;
  const std::array<std::int32_t, 4> s{s0, s0 + ds, s0, s0 + ds};
  const std::array<std::int32_t, 4> t{t0, t0, t0 + dt, t0 + dt};
  EXPECT_EQ(quad_lod(tex, cfg.precision, s, t), 2 << lf);
  std::array<Texel, 4> out{};
  TextureStats st;
  sample_quad(tex, cfg, s, t, 0b1010, out, st);
  EXPECT_EQ(st.quads, 1u);
  EXPECT_EQ(st.samples, 2u);
  EXPECT_EQ(st.minified, 2u);
  EXPECT_EQ(st.trilinear, 0u);  // λ = 2 exactly: δ = 0, one level
  EXPECT_EQ(st.level_samples[2], 2u);
  EXPECT_EQ(st.texel_fetches, 8u);
  EXPECT_EQ(out[0], (Texel{0, 0, 0, 0}));
  EXPECT_EQ(out[2], (Texel{0, 0, 0, 0}));
  for (int i : {1, 3})
    EXPECT_EQ(out[std::size_t(i)],
              test::oracle_sample(tex, cfg, s[std::size_t(i)], t[std::size_t(i)], 2 << lf));
  // An empty mask does nothing.
  TextureStats st2;
  sample_quad(tex, cfg, s, t, 0, out, st2);
  EXPECT_EQ(st2.quads, 0u);
  EXPECT_EQ(st2.texel_fetches, 0u);
  // Magnification: equal coordinates -> λ = −∞ -> level 0 with the mag filter.
  const std::array<std::int32_t, 4> same{s0, s0, s0, s0};
  TextureStats st3;
  sample_quad(tex, cfg, same, same, 0xF, out, st3);
  EXPECT_EQ(st3.magnified, 4u);
  EXPECT_EQ(st3.level_samples[0], 4u);
}

// Budgets at their limit: SB = 16, LF = 16 trilinear (partial sums 255·2^48 < 2^56) on a
// 32768-wide texture with s at the int32 extremes (u = s·W up to 2^46).
TEST(TextureBudget, WidestConfiguration) {
  std::mt19937_64 rng(test::test_seed(47));
  const Texture wide = random_texture(rng, 32768, 2, true);
  SamplerConfig cfg = test::widest_sampler();
  for (Wrap w : {Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat}) {
    cfg.wrap_s = cfg.wrap_t = w;
    for (std::int32_t s : {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX - 1, INT32_MAX}) {
      for (std::int32_t lod : {kLodMinusInfinity, 1, (7 << 16) + 0xFFFF, 20 << 16}) {
        TextureStats st;
        EXPECT_EQ(sample_lod(wide, cfg, s, INT32_MAX - 7, lod, st),
                  test::oracle_sample(wide, cfg, s, INT32_MAX - 7, lod))
            << s << " " << lod;
      }
    }
  }
}

// Bilinear against a float64 bilinear with unquantized weights: the error is at most
// 255·2^−SB·(1/2 + 1/2) + 1/2 (each weight off by ≤ 2^−(SB+1), final rounding ≤ 1/2). Prints
// the measured maximum for docs/texture.md.
TEST(TextureFigures, BilinearErrorVsFloat64) {
  std::mt19937_64 rng(test::test_seed(48));
  const Texture tex = random_texture(rng, 16, 16, false);
  for (int sb : {2, 4, 6, 8, 10}) {
    SamplerConfig cfg;
    cfg.precision.subtexel_bits = sb;
    cfg.mag = Filter::Linear;
    const int cf = cfg.precision.coord_frac_bits;
    double max_err = 0, sum_err = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const std::int32_t s = std::int32_t(rng() % (1u << cf)), t = std::int32_t(rng() % (1u << cf));
      TextureStats st;
      const Texel got = sample_lod(tex, cfg, s, t, kLodMinusInfinity, st);
      // float64 bilinear, repeat wrap
      const double u = std::ldexp(double(s), -cf) * 16 - 0.5,
                   v = std::ldexp(double(t), -cf) * 16 - 0.5;
      const double fu = std::floor(u), fv = std::floor(v);
      const double a = u - fu, b = v - fv;
      auto tx = [&](double x, double y, int c) {
        const int xi = ((int(x) % 16) + 16) % 16, yi = ((int(y) % 16) + 16) % 16;
        return double(tex.texel(0, xi, yi)[std::size_t(c)]);
      };
      for (int c = 0; c < 4; ++c) {
        const double ref = (1 - a) * (1 - b) * tx(fu, fv, c) + a * (1 - b) * tx(fu + 1, fv, c) +
                           (1 - a) * b * tx(fu, fv + 1, c) + a * b * tx(fu + 1, fv + 1, c);
        const double err = std::fabs(double(got[std::size_t(c)]) - ref);
        max_err = std::max(max_err, err);
        sum_err += err;
      }
    }
    const double bound = 255.0 * std::ldexp(1.0, -sb) + 0.5;
    std::printf(
        "[figure] bilinear SB=%d: max |err| vs float64 = %.3f LSB (bound %.3f), mean %.3f\n", sb,
        max_err, bound, sum_err / (4.0 * n));
    EXPECT_LE(max_err, bound + 1e-9);
  }
}

// Trilinear against a float64 trilinear at the real λ (the model gets λ truncated to LF bits,
// as the LOD unit delivers it): the error adds |hi − lo|·2^−LF ≤ 255·2^−LF for the blend
// weight to the two levels' bilinear errors. Prints the figures in docs/texture.md.
TEST(TextureFigures, TrilinearErrorVsFloat64) {
  std::mt19937_64 rng(test::test_seed(49));
  const Texture tex = random_texture(rng, 32, 32, true);
  std::uniform_real_distribution<double> ul(1.0, 4.0);  // minification, levels 1..4
  for (auto [sb, lf] :
       std::array<std::array<int, 2>, 5>{{{8, 0}, {8, 2}, {8, 4}, {8, 8}, {4, 8}}}) {
    SamplerConfig cfg;
    cfg.precision.subtexel_bits = sb;
    cfg.precision.lod_frac_bits = lf;
    const int cf = cfg.precision.coord_frac_bits;
    double max_err = 0, sum_err = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const std::int32_t s = std::int32_t(rng() % (1u << cf)), t = std::int32_t(rng() % (1u << cf));
      const double lam = ul(rng);
      const std::int32_t lod = std::int32_t(std::floor(std::ldexp(lam, lf)));
      TextureStats st;
      const Texel got = sample_lod(tex, cfg, s, t, lod, st);
      auto bilerp = [&](int level, int c) {
        const int w = tex.level(level).width;
        const double u = std::ldexp(double(s), -cf) * w - 0.5,
                     v = std::ldexp(double(t), -cf) * w - 0.5;
        const double fu = std::floor(u), fv = std::floor(v), a = u - fu, b = v - fv;
        auto tx = [&](double x, double y) {
          const int xi = ((int(x) % w) + w) % w, yi = ((int(y) % w) + w) % w;
          return double(tex.texel(level, xi, yi)[std::size_t(c)]);
        };
        return (1 - a) * (1 - b) * tx(fu, fv) + a * (1 - b) * tx(fu + 1, fv) +
               (1 - a) * b * tx(fu, fv + 1) + a * b * tx(fu + 1, fv + 1);
      };
      const int d = int(std::floor(lam));
      const double delta = lam - d;
      for (int c = 0; c < 4; ++c) {
        const double ref = (1 - delta) * bilerp(d, c) + delta * bilerp(d + 1, c);
        const double err = std::fabs(double(got[std::size_t(c)]) - ref);
        max_err = std::max(max_err, err);
        sum_err += err;
      }
    }
    const double bound = 255.0 * std::ldexp(1.0, -sb) + 255.0 * std::ldexp(1.0, -lf) + 0.5;
    std::printf(
        "[figure] trilinear SB=%d LF=%d: max |err| vs float64 = %.3f LSB (bound %.3f), "
        "mean %.3f\n",
        sb, lf, max_err, bound, sum_err / (4.0 * n));
    EXPECT_LE(max_err, bound + 1e-9);
  }
}

TEST(TextureConfig, RangesAndNames) {
  TexturePrecision p;
  EXPECT_NO_THROW(validate(p));
  p.subtexel_bits = 17;
  try {
    validate(p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "precision.texture.subtexel_bits");
  }
  p = {};
  p.coord_frac_bits = 3;
  EXPECT_THROW(validate(p, "x"), ConfigError);
  for (Wrap w : {Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat}) {
    Wrap back{};
    EXPECT_TRUE(parse(name(w), back));
    EXPECT_EQ(back, w);
  }
  for (MipFilter m : {MipFilter::None, MipFilter::Nearest, MipFilter::Linear}) {
    MipFilter back{};
    EXPECT_TRUE(parse(name(m), back));
    EXPECT_EQ(back, m);
  }
  Filter f{};
  EXPECT_TRUE(parse("nearest", f));
  EXPECT_FALSE(parse("cubic", f));
  EXPECT_EQ(wrap_names(), "repeat, clamp_to_edge, mirrored_repeat");
}

}  // namespace
}  // namespace fxr
