// sample_quad()'s vector lanes (docs/texture.md, "The filter in vector lanes") against the exact
// oracle (tests/texture/oracle.hpp) pixel by pixel, and against the scalar filter (the same
// texture built with FXR_SCALAR set) in every counter and every texel reported to a sink: random
// quads over every wrap mode, filter and mip mode, the precisions' ranges, the budget's extremes.
// Skipped, saying so, on a CPU without AVX-512.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>

#include "common/seed.hpp"
#include "fxr/texture/texture.hpp"
#include "texture/oracle.hpp"

namespace fxr {
namespace {

// The same texels built twice: with the lanes where this host has them, and with FXR_SCALAR set.
struct TwoWays {
  Texture lanes, scalar;
};
TwoWays two_ways(int w, int h, std::uint64_t seed) {
  std::mt19937_64 a(seed), b(seed);
  TwoWays t{test::random_texture(a, w, h, true), {}};
  const char* old = std::getenv("FXR_SCALAR");
  const std::string keep = old ? old : "";
  setenv("FXR_SCALAR", "1", 1);
  t.scalar = test::random_texture(b, w, h, true);
  if (old)
    setenv("FXR_SCALAR", keep.c_str(), 1);
  else
    unsetenv("FXR_SCALAR");
  return t;
}

// Every texel a sink is told of, in order.
struct Taps final : TexelSink {
  std::vector<std::array<int, 3>> taps;
  void texel(const Texture&, int level, int x, int y) override { taps.push_back({level, x, y}); }
};

void expect_same_counts(const TextureStats& a, const TextureStats& b) {
  EXPECT_EQ(a.quads, b.quads);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.texel_fetches, b.texel_fetches);
  EXPECT_EQ(a.magnified, b.magnified);
  EXPECT_EQ(a.minified, b.minified);
  EXPECT_EQ(a.trilinear, b.trilinear);
  EXPECT_EQ(a.level_samples, b.level_samples);
}

TEST(TextureLanes, SampleQuadEqualsTheExactOracle) {
  const std::uint64_t seed = test::test_seed(0x1A7E5ull);
  const std::array<TwoWays, 3> texs{two_ways(64, 32, seed), two_ways(1, 16, seed + 1),
                                    two_ways(8, 8, seed + 2)};
  if (!texs[0].lanes.vector_lanes()) {
    GTEST_SKIP() << (std::getenv("FXR_SCALAR") ? "FXR_SCALAR is set"
                                               : "this CPU has no AVX-512 F/DQ");
  }
  ASSERT_FALSE(texs[0].scalar.vector_lanes());
  std::mt19937_64 rng(seed);
  const std::array<int, 6> sbs{0, 1, 4, 8, 12, 16};
  const std::array<int, 5> lfs{0, 1, 4, 8, 16};
  const std::array<int, 5> cfs{4, 8, 12, 16, 24};
  TextureStats all_lanes, all_scalar;
  int pixels = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    const TwoWays& tex = texs[rng() % texs.size()];
    const SamplerConfig cfg = test::random_sampler(rng, sbs, lfs, cfs);
    const int cf = cfg.precision.coord_frac_bits;
    // A quad's first coordinates within a few repeats (sometimes anywhere in int32), the steps
    // to its neighbours from a texel's 1/8 to 16 texels, so that λ spans magnification, every
    // level and the trilinear blends.
    auto step = [&](int size) -> std::int32_t {
      const std::int64_t texel = (std::int64_t(1) << cf) / size;
      return std::int32_t((texel * std::int64_t(rng() % 128)) / 8 * (rng() % 2 ? 1 : -1));
    };
    const std::int32_t s0 = test::random_coord(rng, cf), t0 = test::random_coord(rng, cf);
    const std::int32_t dsx = step(tex.lanes.width()), dsy = step(tex.lanes.width());
    const std::int32_t dtx = step(tex.lanes.height()), dty = step(tex.lanes.height());
    std::array<std::int32_t, 4> s{}, t{};
    for (int p = 0; p < 4; ++p) {
      s[std::size_t(p)] = std::int32_t(std::uint32_t(s0) + std::uint32_t((p & 1) * dsx) +
                                       std::uint32_t((p >> 1) * dsy));
      t[std::size_t(p)] = std::int32_t(std::uint32_t(t0) + std::uint32_t((p & 1) * dtx) +
                                       std::uint32_t((p >> 1) * dty));
    }
    const std::uint8_t live = std::uint8_t(rng() % 16);
    std::array<Texel, 4> got{}, scalar{};
    TextureStats st_l, st_s;
    Taps taps_l, taps_s;  // a recorded render's sinks, in every other quad
    const bool rec = iter % 2 == 1;
    sample_quad(tex.lanes, cfg, s, t, live, got, st_l, rec ? &taps_l : nullptr);
    sample_quad(tex.scalar, cfg, s, t, live, scalar, st_s, rec ? &taps_s : nullptr);
    expect_same_counts(st_l, st_s);
    ASSERT_EQ(got, scalar) << "iteration " << iter;
    ASSERT_EQ(taps_l.taps, taps_s.taps) << "iteration " << iter;
    EXPECT_EQ(taps_l.taps.size(), rec ? st_l.texel_fetches : 0u);
    const std::int32_t lod = quad_lod(tex.lanes, cfg.precision, s, t);
    for (int p = 0; p < 4; ++p) {
      const Texel want = (live >> p) & 1 ? test::oracle_sample(tex.lanes, cfg, s[std::size_t(p)],
                                                               t[std::size_t(p)], lod)
                                         : Texel{};
      ASSERT_EQ(got[std::size_t(p)], want)
          << "iteration " << iter << " pixel " << p << " SB " << cfg.precision.subtexel_bits
          << " LF " << cfg.precision.lod_frac_bits << " CF " << cf;
      pixels += (live >> p) & 1;
    }
    all_lanes += st_l;
    all_scalar += st_s;
  }
  std::printf(
      "[texture lanes] %d pixels equal to the exact oracle; %llu trilinear, %llu "
      "magnified, %llu minified\n",
      pixels, static_cast<unsigned long long>(all_lanes.trilinear),
      static_cast<unsigned long long>(all_lanes.magnified),
      static_cast<unsigned long long>(all_lanes.minified));
  EXPECT_GT(all_lanes.trilinear, 2000u);
  EXPECT_GT(all_lanes.magnified, 2000u);
}

// sample_lod_sets() (the bump map's three heights of a quad at one λ) against sample_lod() called
// pixel by pixel, set by set, on the scalar texture: the same texels (also against the exact
// oracle), counts and, with a sink, the same texels reported in the same order; without a sink
// the lanes texture takes the vector lanes set by set. λ over magnification, every level, the
// blends and past the last level; one to three sets; every live mask.
TEST(TextureLanes, LodSetsEqualSampleLodOneByOne) {
  const std::uint64_t seed = test::test_seed(0xB0B5ull);
  const std::array<TwoWays, 3> texs{two_ways(64, 32, seed), two_ways(16, 1, seed + 1),
                                    two_ways(8, 8, seed + 2)};
  std::mt19937_64 rng(seed);
  const std::array<int, 4> sbs{0, 4, 8, 16};
  const std::array<int, 4> lfs{0, 1, 8, 16};
  const std::array<int, 4> cfs{8, 12, 16, 24};
  int samples = 0;
  for (int iter = 0; iter < 6000; ++iter) {
    const TwoWays& tex = texs[rng() % texs.size()];
    const SamplerConfig cfg = test::random_sampler(rng, sbs, lfs, cfs);
    const int cf = cfg.precision.coord_frac_bits, lf = cfg.precision.lod_frac_bits;
    const int k = 1 + int(rng() % 3);
    std::array<std::array<std::int32_t, 4>, 3> s{}, t{};
    for (auto& a : s)
      for (auto& v : a)
        v = test::random_coord(rng, cf);
    for (auto& a : t)
      for (auto& v : a)
        v = test::random_coord(rng, cf);
    // λ: magnified (or -infinity), within the levels (a blend where its fraction is not 0), or
    // past the last level.
    const int pick = int(rng() % 4);
    const std::int32_t lod =
        pick == 0   ? (rng() % 2 ? kLodMinusInfinity : -std::int32_t(rng() % 1000))
        : pick == 3 ? std::int32_t((tex.lanes.num_levels() + int(rng() % 3)) << lf)
                    : std::int32_t(rng() % (std::uint64_t(tex.lanes.num_levels()) << lf));
    const std::uint8_t live = std::uint8_t(rng() % 16);
    const bool rec = iter % 2 == 1;
    std::array<std::array<Texel, 4>, 3> want{}, got{}, got_scalar{};
    TextureStats st_w, st_l, st_s;
    Taps taps_w, taps_l, taps_s;
    for (std::size_t p = 0; p < 4; ++p) {
      if (!((live >> p) & 1)) continue;
      for (int j = 0; j < k; ++j)
        want[std::size_t(j)][p] =
            sample_lod(tex.scalar, cfg, s[std::size_t(j)][p], t[std::size_t(j)][p], lod, st_w,
                       rec ? &taps_w : nullptr);
    }
    sample_lod_sets(tex.lanes, cfg, s.data(), t.data(), k, lod, live, got.data(), st_l,
                    rec ? &taps_l : nullptr);
    sample_lod_sets(tex.scalar, cfg, s.data(), t.data(), k, lod, live, got_scalar.data(), st_s,
                    rec ? &taps_s : nullptr);
    ASSERT_EQ(got, want) << "iteration " << iter;
    ASSERT_EQ(got_scalar, want) << "iteration " << iter;
    expect_same_counts(st_l, st_w);
    expect_same_counts(st_s, st_w);
    ASSERT_EQ(taps_l.taps, taps_w.taps) << "iteration " << iter;
    ASSERT_EQ(taps_s.taps, taps_w.taps) << "iteration " << iter;
    for (int j = 0; j < k; ++j)
      for (std::size_t p = 0; p < 4; ++p)
        if ((live >> p) & 1) {
          ASSERT_EQ(
              got[std::size_t(j)][p],
              test::oracle_sample(tex.lanes, cfg, s[std::size_t(j)][p], t[std::size_t(j)][p], lod))
              << "iteration " << iter;
          ++samples;
        }
  }
  EXPECT_GT(samples, 15000);
}

// The budget's extremes in the lanes: SB = 16 (a weight of 2^32), LF = 16 trilinear (sums to
// 255 * 2^48), CF = 4 on a 32768-wide texture with s at int32's ends (u = s * W up to 2^46).
TEST(TextureLanes, WidestConfiguration) {
  const TwoWays wide = two_ways(32768, 2, test::test_seed(48));
  if (!wide.lanes.vector_lanes()) GTEST_SKIP() << "no vector lanes on this host";
  SamplerConfig cfg = test::widest_sampler();
  for (Wrap w : {Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat}) {
    cfg.wrap_s = cfg.wrap_t = w;
    for (std::int32_t s : {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX - 1, INT32_MAX}) {
      // Steps of 0 (magnified) and of 2^k texels (level k; +1 LSB: a blend near it).
      for (std::int32_t d : {0, 1, 2, 3, 16, 17, 1 << 10, (1 << 10) + 5}) {
        const std::array<std::int32_t, 4> ss{s, std::int32_t(std::uint32_t(s) + std::uint32_t(d)),
                                             s, std::int32_t(std::uint32_t(s) + std::uint32_t(d))};
        const std::array<std::int32_t, 4> tt{INT32_MAX - 7, INT32_MAX - 7, INT32_MAX - 8,
                                             INT32_MAX - 8};
        std::array<Texel, 4> got{}, scalar{};
        TextureStats a, b;
        sample_quad(wide.lanes, cfg, ss, tt, 0xF, got, a);
        sample_quad(wide.scalar, cfg, ss, tt, 0xF, scalar, b);
        expect_same_counts(a, b);
        const std::int32_t lod = quad_lod(wide.lanes, cfg.precision, ss, tt);
        for (int p = 0; p < 4; ++p)
          ASSERT_EQ(got[std::size_t(p)], test::oracle_sample(wide.lanes, cfg, ss[std::size_t(p)],
                                                             tt[std::size_t(p)], lod))
              << name(w) << " s " << s << " d " << d << " pixel " << p;
      }
    }
  }
}

// sample_cube_quad() takes the lanes for a quad whose live pixels are all on the reference
// face, without seamless edges (the face as a 2D texture clamped to its edge): against the same
// cube built with FXR_SCALAR set (CubeTexels' scalar filter), in every texel, counter (faces
// among them) and reported texel, for quads within a face, across its edges and corners, with
// directions of zero length or not finite, seamless on and off, every filter and precision.
TEST(TextureLanes, CubeQuadEqualsTheScalarFilter) {
  const std::uint64_t seed = test::test_seed(0xC0BEull);
  std::mt19937_64 rng(seed);
  const int f = 32;
  std::vector<Texel> px(std::size_t(4 * f) * std::size_t(3 * f));
  for (Texel& t : px)
    for (std::uint8_t& c : t)
      c = std::uint8_t(rng());
  const CubeMap lanes = CubeMap::from_cross_rgba8(4 * f, 3 * f, px, true);
  const char* old = std::getenv("FXR_SCALAR");
  const std::string keep = old ? old : "";
  setenv("FXR_SCALAR", "1", 1);
  const CubeMap scalar = CubeMap::from_cross_rgba8(4 * f, 3 * f, px, true);
  if (old)
    setenv("FXR_SCALAR", keep.c_str(), 1);
  else
    unsetenv("FXR_SCALAR");
  if (!lanes.faces[0].vector_lanes()) GTEST_SKIP() << "no vector lanes on this host";
  ASSERT_FALSE(scalar.faces[0].vector_lanes());
  const std::array<int, 5> sbs{0, 1, 4, 8, 16};
  const std::array<int, 4> lfs{0, 1, 8, 16};
  const std::array<int, 4> cfs{8, 12, 16, 24};
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  TextureStats all;
  int one_face = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    SamplerConfig cfg = test::random_sampler(rng, sbs, lfs, cfs);
    cfg.seamless = rng() % 4 == 0;
    // A direction and its neighbours a small step away (1/4000 to 1/4 of the face), so that
    // most quads stay on one face and some cross an edge or a corner.
    const std::array<float, 3> d0{u(rng), u(rng), u(rng)};
    const float step = std::ldexp(1.0f, -int(rng() % 12) - 2);
    std::array<std::array<float, 3>, 4> dir{};
    for (std::size_t p = 0; p < 4; ++p)
      for (std::size_t c = 0; c < 3; ++c)
        dir[p][c] = d0[c] + step * u(rng);
    if (iter % 50 == 0) dir[rng() % 4] = {0.0f, 0.0f, 0.0f};
    if (iter % 50 == 1) dir[rng() % 4][rng() % 3] = std::numeric_limits<float>::quiet_NaN();
    const std::uint8_t live = std::uint8_t(rng() % 16);
    std::array<Texel, 4> got{}, want{};
    TextureStats st_l, st_s;
    Taps taps_l, taps_s;
    const bool rec = iter % 2 == 1;
    sample_cube_quad(lanes, cfg, dir, live, got, st_l, rec ? &taps_l : nullptr);
    sample_cube_quad(scalar, cfg, dir, live, want, st_s, rec ? &taps_s : nullptr);
    expect_same_counts(st_l, st_s);
    ASSERT_EQ(st_l.cube_faces, st_s.cube_faces) << "iteration " << iter;
    ASSERT_EQ(got, want) << "iteration " << iter;
    ASSERT_EQ(taps_l.taps, taps_s.taps) << "iteration " << iter;
    int faces = 0;
    for (std::uint64_t n : st_l.cube_faces)
      faces += n > 0;
    one_face += faces == 1 && !cfg.seamless;
    all += st_l;
  }
  std::printf("[cube lanes] %llu samples (%d quads on one face, not seamless), %llu trilinear\n",
              static_cast<unsigned long long>(all.samples), one_face,
              static_cast<unsigned long long>(all.trilinear));
  EXPECT_GT(one_face, 5000);
  EXPECT_GT(all.trilinear, 2000u);
}

}  // namespace
}  // namespace fxr
