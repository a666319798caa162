// The texture unit's texel sink (fxr/texture/texture.hpp, TexelSink): every texel the unit reads
// is reported once, in the order read, with its level and coordinates after wrapping, against
// the exact oracle's list of texels (tests/texture/oracle.hpp); the results and counters are the
// same with and without a sink; a cube quad reports each pixel's own face.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "common/seed.hpp"
#include "fxr/texture/texture.hpp"
#include "texture/oracle.hpp"

namespace fxr {
namespace {

using test::random_texture;
using test::RecordingSink;

TEST(TextureTaps, EveryTexelReadIsReportedInOrder) {
  std::mt19937_64 rng(test::test_seed(0x7A95));
  const std::array<Texture, 3> texs{random_texture(rng, 16, 8, true),
                                    random_texture(rng, 1, 32, true),
                                    random_texture(rng, 5, 3, false)};
  int trilinear = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    const Texture& tex = texs[rng() % texs.size()];
    SamplerConfig cfg;
    cfg.precision.subtexel_bits = int(rng() % 9);
    cfg.precision.lod_frac_bits = int(rng() % 9);
    cfg.precision.coord_frac_bits = 4 + int(rng() % 13);
    cfg.wrap_s = Wrap(rng() % 3);
    cfg.wrap_t = Wrap(rng() % 3);
    cfg.mag = Filter(rng() % 2);
    cfg.min = Filter(rng() % 2);
    cfg.mip = MipFilter(rng() % 3);
    const int cf = cfg.precision.coord_frac_bits, lf = cfg.precision.lod_frac_bits;
    auto coord = [&]() -> std::int32_t {
      if (rng() % 8 == 0) return std::int32_t(std::uint32_t(rng()));
      return std::int32_t(std::int64_t(rng() % (6u << cf)) - (3 << cf));
    };
    const std::int32_t s = coord(), t = coord();
    const std::int32_t lod = std::int32_t(std::int64_t(rng() % (9u << lf)) - (2 << lf));
    std::vector<test::OracleTap> want;
    test::oracle_sample(tex, cfg, s, t, lod, &want);
    RecordingSink sink;
    TextureStats with, without;
    const Texel a = sample_lod(tex, cfg, s, t, lod, with, &sink);
    const Texel b = sample_lod(tex, cfg, s, t, lod, without);
    ASSERT_EQ(a, b);
    ASSERT_EQ(with.texel_fetches, without.texel_fetches);
    ASSERT_EQ(sink.taps.size(), with.texel_fetches);
    ASSERT_EQ(sink.taps.size(), want.size())
        << "s=" << s << " t=" << t << " lod=" << lod << " mip " << name(cfg.mip);
    for (std::size_t i = 0; i < want.size(); ++i) {
      EXPECT_EQ(sink.taps[i].tex, &tex);
      EXPECT_EQ(sink.taps[i].level, want[i].level) << i;
      EXPECT_EQ(sink.taps[i].x, want[i].x) << i << " s=" << s << " wrap " << name(cfg.wrap_s);
      EXPECT_EQ(sink.taps[i].y, want[i].y) << i << " t=" << t << " wrap " << name(cfg.wrap_t);
    }
    trilinear += int(with.trilinear);
  }
  EXPECT_GT(trilinear, 500);
}

// A quad: the live pixels' taps in pixel order, none for a dead pixel; the same texels without
// a sink.
TEST(TextureTaps, QuadReportsLivePixelsInOrder) {
  std::mt19937_64 rng(test::test_seed(0x7A96));
  const Texture tex = random_texture(rng, 64, 32, true);
  SamplerConfig cfg;  // bilinear, trilinear
  const int cf = cfg.precision.coord_frac_bits;
  for (int iter = 0; iter < 2000; ++iter) {
    std::array<std::int32_t, 4> s{}, t{};
    const std::int32_t s0 = std::int32_t(rng() % (4u << cf)), t0 = std::int32_t(rng() % (4u << cf));
    const std::int32_t ds = std::int32_t(rng() % (1u << (cf - 3))),
                       dt = std::int32_t(rng() % (1u << (cf - 3)));
    for (int i = 0; i < 4; ++i) {
      s[std::size_t(i)] = s0 + (i & 1) * ds;
      t[std::size_t(i)] = t0 + (i >> 1) * dt;
    }
    const std::uint8_t live = std::uint8_t(rng() % 16);
    RecordingSink sink;
    TextureStats st, st2;
    std::array<Texel, 4> with{}, without{};
    sample_quad(tex, cfg, s, t, live, with, st, &sink);
    sample_quad(tex, cfg, s, t, live, without, st2);
    ASSERT_EQ(with, without);
    ASSERT_EQ(sink.taps.size(), st.texel_fetches);
    const std::int32_t lod = quad_lod(tex, cfg.precision, s, t);
    std::vector<test::OracleTap> want;
    for (int i = 0; i < 4; ++i)
      if (live & (1u << i))
        test::oracle_sample(tex, cfg, s[std::size_t(i)], t[std::size_t(i)], lod, &want);
    ASSERT_EQ(sink.taps.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
      EXPECT_EQ(sink.taps[i].level, want[i].level);
      EXPECT_EQ(sink.taps[i].x, want[i].x);
      EXPECT_EQ(sink.taps[i].y, want[i].y);
    }
  }
}

// A cube quad reports its taps on the face each live pixel selects (the face's own Texture),
// at the texels the oracle reads there.
TEST(TextureTaps, CubeQuadReportsEachPixelsFace) {
  std::mt19937_64 rng(test::test_seed(0x7A97));
  std::array<Texture, 6> faces;
  for (auto& f : faces)
    f = random_texture(rng, 16, 16, true);
  const CubeMap cube = CubeMap::from_faces(std::move(faces));
  SamplerConfig cfg;
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int iter = 0; iter < 2000; ++iter) {
    std::array<std::array<float, 3>, 4> dir{};
    const std::array<float, 3> d0{u(rng), u(rng), u(rng)};
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k)
        dir[std::size_t(i)][std::size_t(k)] = d0[std::size_t(k)] + 0.05f * u(rng);
    const std::uint8_t live = std::uint8_t(1 + rng() % 15);
    RecordingSink sink;
    TextureStats st, st2;
    std::array<Texel, 4> with{}, without{};
    sample_cube_quad(cube, cfg, dir, live, with, st, &sink);
    sample_cube_quad(cube, cfg, dir, live, without, st2);
    ASSERT_EQ(with, without);
    ASSERT_EQ(sink.taps.size(), st.texel_fetches);
    // The expected texels from the header's rule: λ from pixels 0..2 projected on the face of
    // the lowest live pixel (the coarsest level where one points away), then per live pixel its
    // own face, clamped to the edge, through the oracle.
    int ref = 0;
    while (!(live & (1u << ref)))
      ++ref;
    const auto& r = dir[std::size_t(ref)];
    const CubeFace ref_face = cube_face_coords(r[0], r[1], r[2], cfg.precision).face;
    std::array<std::int32_t, 4> ps{}, pt{};
    bool ok = true;
    for (std::size_t i = 0; i < 3; ++i) {
      const CubeCoord c = cube_project(ref_face, dir[i][0], dir[i][1], dir[i][2], cfg.precision);
      ok = ok && c.valid;
      ps[i] = c.s;
      pt[i] = c.t;
    }
    const Texture& rt = cube.faces[std::size_t(ref_face)];
    const std::int32_t lod =
        ok ? quad_lod(rt, cfg.precision, ps, pt)
           : std::int32_t((rt.num_levels() - 1) << cfg.precision.lod_frac_bits);
    SamplerConfig face_cfg = cfg;
    face_cfg.wrap_s = face_cfg.wrap_t = Wrap::ClampToEdge;
    std::vector<test::OracleTap> want;
    std::vector<const Texture*> want_tex;
    for (int i = 0; i < 4; ++i) {
      if (!(live & (1u << i))) continue;
      const auto& d = dir[std::size_t(i)];
      const CubeCoord c = cube_face_coords(d[0], d[1], d[2], cfg.precision);
      const Texture& face = cube.faces[std::size_t(c.face)];
      test::oracle_sample(face, face_cfg, c.s, c.t, lod, &want);
      want_tex.resize(want.size(), &face);
    }
    ASSERT_EQ(sink.taps.size(), want.size());
    std::size_t k = 0;
    for (std::size_t j = 0; j < want.size(); ++j, ++k) {
      EXPECT_EQ(sink.taps[j].tex, want_tex[j]) << j;
      EXPECT_EQ(sink.taps[j].level, want[j].level) << j;
      EXPECT_EQ(sink.taps[j].x, want[j].x) << j;
      EXPECT_EQ(sink.taps[j].y, want[j].y) << j;
    }
    EXPECT_EQ(k, sink.taps.size());
  }
}

}  // namespace
}  // namespace fxr
