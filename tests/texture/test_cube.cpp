// Cube maps: face selection against the Vulkan spec's table (written out here), on face
// centres, edges and corners (ties), the horizontal-cross layout checked by adjacency across
// every cube edge, and quad sampling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "common/seed.hpp"
#include "fxr/texture/texture.hpp"

namespace fxr {
namespace {

// The spec table: face -> (sc, tc, ma) as functions of (rx, ry, rz).
struct Row {
  CubeFace face;
  double sc, tc, ma;
};
Row table_row(CubeFace f, double x, double y, double z) {
  switch (f) {
    case CubeFace::PosX:
      return {f, -z, -y, x};
    case CubeFace::NegX:
      return {f, +z, -y, x};
    case CubeFace::PosY:
      return {f, +x, +z, y};
    case CubeFace::NegY:
      return {f, +x, -z, y};
    case CubeFace::PosZ:
      return {f, +x, -y, z};
    case CubeFace::NegZ:
      return {f, -x, -y, z};
  }
  return {};
}

// Expected (s, t) in s15.CF: s = (sc/|ma| + 1)/2, t = 1 − (tc/|ma| + 1)/2, rounded half to even.
void expect_coords(const CubeCoord& c, CubeFace f, double x, double y, double z, int cf) {
  const Row r = table_row(f, x, y, z);
  const double s = 0.5 * (r.sc / std::fabs(r.ma)) + 0.5;
  const double t = 1.0 - (0.5 * (r.tc / std::fabs(r.ma)) + 0.5);
  EXPECT_EQ(c.face, f) << x << " " << y << " " << z;
  // FP32 division and rounding in the model: within one LSB of the float64 value.
  EXPECT_NEAR(c.s, std::ldexp(s, cf), 1.0) << x << " " << y << " " << z;
  EXPECT_NEAR(c.t, std::ldexp(t, cf), 1.0) << x << " " << y << " " << z;
}

// cube_project's FP32 steps are the formula's with the C library's functions, bit for bit: the
// clamp fmin(fmax(q, -2^14), 2^14), the scale ldexp(v, CF) and nearbyint (written out here as
// the oracle; the model forms them without the calls), over every CF, random directions of
// every magnitude, exact halves, zeros, infinities and NaNs in the minor components.
std::int32_t library_fixed(float v, int cf) {
  return std::int32_t(std::nearbyint(std::ldexp(v, cf)));
}
TEST(CubeFaces, ProjectionEqualsTheLibraryFormula) {
  struct Axes {
    int ma, sc, tc;
    float ma_sign, sc_sign, tc_sign;
  };
  const Axes axes[6] = {{0, 2, 1, +1, -1, -1}, {0, 2, 1, -1, +1, -1}, {1, 0, 2, +1, +1, +1},
                        {1, 0, 2, -1, +1, -1}, {2, 0, 1, +1, +1, -1}, {2, 0, 1, -1, -1, -1}};
  std::mt19937 rng(std::uint32_t(test::test_seed(0xC0BE5EEDull)));
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> expo(-40, 40), pick(0, 15);
  const float specials[] = {0.0f,
                            -0.0f,
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::denorm_min(),
                            16384.0f,
                            -16384.0f,
                            1.0f,
                            -1.0f};
  int compared = 0, halves = 0, at_bound = 0;
  for (int cf = 4; cf <= 24; ++cf) {
    TexturePrecision p;
    p.coord_frac_bits = cf;
    for (int i = 0; i < 4000; ++i) {
      std::array<float, 3> r;
      for (float& v : r) {
        const int k = pick(rng);
        v = k < 10 ? std::ldexp(unit(rng), expo(rng)) : specials[std::size_t(k - 10 + (i % 5))];
      }
      if (i % 7 == 0) {  // an exact half of a fixed-point step: s = (k + 1/2) / 2^CF
        const float ma = 1.0f;
        const std::int32_t k = std::int32_t(i % (1 << std::min(cf, 12)));
        const float s = (float(k) + 0.5f) / float(1 << cf);
        r = {ma, 0.0f, 0.0f};
        r[2] = -(2.0f * s - 1.0f);  // +X: sc = -rz
        ++halves;
      }
      for (int f = 0; f < 6; ++f) {
        const Axes& a = axes[f];
        const CubeCoord got = cube_project(CubeFace(f), r[0], r[1], r[2], p);
        const float ma = r[std::size_t(a.ma)] * a.ma_sign;
        if (!(ma > 0.0f) || !std::isfinite(ma)) {
          EXPECT_FALSE(got.valid);
          continue;
        }
        const float lim = cf <= 17 ? 16384.0f : std::ldexp(1.0f, 31 - cf);  // int32's s15.CF
        const float qs = std::fmin(std::fmax(a.sc_sign * r[std::size_t(a.sc)] / ma, -lim), lim);
        const float qt = std::fmin(std::fmax(a.tc_sign * r[std::size_t(a.tc)] / ma, -lim), lim);
        ASSERT_TRUE(got.valid);
        // Every (s, t) fits s15.CF's int32 (the clamp's bound), at the largest CF too.
        const float s = 0.5f * qs + 0.5f, t = 0.5f - 0.5f * qt;
        ASSERT_LT(std::fabs(std::ldexp(double(s), cf)), 0x1p31);
        ASSERT_LT(std::fabs(std::ldexp(double(t), cf)), 0x1p31);
        if (std::fabs(qs) == lim || std::fabs(qt) == lim) ++at_bound;
        ASSERT_EQ(got.s, library_fixed(s, cf))
            << "CF " << cf << " face " << f << " r " << r[0] << " " << r[1] << " " << r[2];
        ASSERT_EQ(got.t, library_fixed(t, cf))
            << "CF " << cf << " face " << f << " r " << r[0] << " " << r[1] << " " << r[2];
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 100000);
  EXPECT_GT(halves, 10000);
  EXPECT_GT(at_bound, 1000);  // directions far off the forced face, at every CF
}

TEST(CubeFaces, CentresEdgesCornersAndTies) {
  TexturePrecision p;
  const int cf = p.coord_frac_bits;
  const std::int32_t half = 1 << (cf - 1), one = 1 << cf;
  struct Case {
    float x, y, z;
    CubeFace f;
    std::int32_t s, t;
  };
  const std::vector<Case> cases{
      // centres
      {1, 0, 0, CubeFace::PosX, half, half},
      {-1, 0, 0, CubeFace::NegX, half, half},
      {0, 1, 0, CubeFace::PosY, half, half},
      {0, -1, 0, CubeFace::NegY, half, half},
      {0, 0, 1, CubeFace::PosZ, half, half},
      {0, 0, -1, CubeFace::NegZ, half, half},
      // edges: ties |x| = |y| go to y, |x| = |z| and |y| = |z| to z
      {1, 1, 0, CubeFace::PosY, one, half},  // +Y: sc = x = 1, tc = z = 0
      {1, -1, 0, CubeFace::NegY, one, half},
      {-1, 1, 0, CubeFace::PosY, 0, half},
      {1, 0, 1, CubeFace::PosZ, one, half},    // +Z: sc = x, tc = −y
      {-1, 0, -1, CubeFace::NegZ, one, half},  // −Z: sc = −x = 1
      {0, 1, 1, CubeFace::PosZ, half, one},    // tc = −y = −1 -> t_table 0 -> t = 1 (top)
      {0, -1, -1, CubeFace::NegZ, half, 0},
      // corners: all three tie -> z
      {1, 1, 1, CubeFace::PosZ, one, one},
      {-1, -1, -1, CubeFace::NegZ, one, 0},
      {1, -1, 1, CubeFace::PosZ, one, 0},
      {-1, 1, -1, CubeFace::NegZ, one, one},
      // zero vector: +Z centre
      {0, 0, 0, CubeFace::PosZ, half, half},
  };
  for (const Case& c : cases) {
    const CubeCoord got = cube_face_coords(c.x, c.y, c.z, p);
    EXPECT_EQ(got.face, c.f) << c.x << " " << c.y << " " << c.z;
    EXPECT_EQ(got.s, c.s) << c.x << " " << c.y << " " << c.z;
    EXPECT_EQ(got.t, c.t) << c.x << " " << c.y << " " << c.z;
  }
  // Just off an edge, the face changes with the larger component (one float ULP apart).
  const float a = 1.0f, b = std::nextafter(1.0f, 2.0f);
  EXPECT_EQ(cube_face_coords(b, a, 0, p).face, CubeFace::PosX);
  EXPECT_EQ(cube_face_coords(a, b, 0, p).face, CubeFace::PosY);
  EXPECT_EQ(cube_face_coords(b, 0, a, p).face, CubeFace::PosX);
  EXPECT_EQ(cube_face_coords(0, b, -a, p).face, CubeFace::PosY);
  EXPECT_EQ(cube_face_coords(0, -a, -b, p).face, CubeFace::NegZ);
}

TEST(CubeFaces, RandomDirectionsMatchTheSpecTable) {
  std::mt19937_64 rng(test::test_seed(0xC0BEull));
  std::uniform_real_distribution<float> u(-3, 3);
  TexturePrecision p;
  for (int i = 0; i < 20000; ++i) {
    const float x = u(rng), y = u(rng), z = u(rng);
    const double ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
    CubeFace f;
    if (az >= ax && az >= ay)
      f = z >= 0 ? CubeFace::PosZ : CubeFace::NegZ;
    else if (ay >= ax)
      f = y >= 0 ? CubeFace::PosY : CubeFace::NegY;
    else
      f = x >= 0 ? CubeFace::PosX : CubeFace::NegX;
    expect_coords(cube_face_coords(x, y, z, p), f, x, y, z, p.coord_frac_bits);
  }
}

// A 4F x 3F cross whose every texel has a unique colour encoding its cross-image position
// (x in R + 256·(B & 1), y in G): for each of the 12 cube edges, nearest-sampling just either
// side of the edge must read texels that touch in the cross image (adjacent across the
// unfolded edge) — this checks the layout and the orientation of every face together.
TEST(CubeCross, LayoutIsContinuousAcrossEveryEdge) {
  const int f = 8, w = 4 * f, h = 3 * f;
  std::vector<Texel> px(std::size_t(w) * std::size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      px[std::size_t(y) * std::size_t(w) + std::size_t(x)] = {std::uint8_t(x), std::uint8_t(y), 0,
                                                              255};
  const CubeMap cube = CubeMap::from_cross_rgba8(w, h, px, false);
  SamplerConfig cfg;
  cfg.mag = cfg.min = Filter::Nearest;
  cfg.mip = MipFilter::None;
  // Memory position (row 0 = bottom) of a direction's nearest texel in the cross image.
  auto where = [&](float x, float y, float z) {
    const CubeCoord c = cube_face_coords(x, y, z, cfg.precision);
    TextureStats st;
    const Texel t = sample_lod(cube.faces[std::size_t(c.face)], cfg, c.s, c.t, 0, st);
    return std::array<int, 2>{t[0], t[1]};
  };
  // In file terms: +Y above +Z, −Y below, −X +Z +X −Z left to right (memory band 1).
  // +Z centre is the cross's centre face: column 1, band 1.
  {
    const auto c = where(0, 0, 1);
    EXPECT_EQ(c[0] / f, 1);
    EXPECT_EQ(c[1] / f, 1);
    const auto up = where(0, 1, 0);  // +Y: column 1, band 2 (the file's top band)
    EXPECT_EQ(up[0] / f, 1);
    EXPECT_EQ(up[1] / f, 2);
    const auto px_ = where(1, 0, 0);
    EXPECT_EQ(px_[0] / f, 2);
    const auto nz = where(0, 0, -1);
    EXPECT_EQ(nz[0] / f, 3);
    const auto nx = where(-1, 0, 0);
    EXPECT_EQ(nx[0] / f, 0);
    const auto dn = where(0, -1, 0);
    EXPECT_EQ(dn[0] / f, 1);
    EXPECT_EQ(dn[1] / f, 0);
  }
  // Points on each edge: direction = edge midpoint ± a small step towards either face, and a
  // point 1/3 along the edge (so a flipped orientation would be caught).
  const float e = 1e-3f;
  auto adjacent = [&](std::array<int, 2> a, std::array<int, 2> b, bool wrap_x) {
    int dx = std::abs(a[0] - b[0]);
    if (wrap_x) dx = std::min(dx, w - dx);
    const int dy = std::abs(a[1] - b[1]);
    return dx + dy == 1;
  };
  struct Edge {
    std::array<float, 3> axis1, axis2, along;
    bool in_image;  // the two faces touch in the unfolded cross (else: no check of adjacency)
    bool wrap_x;
  };
  const std::vector<Edge> edges{
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, true, false},   // +Z | +X
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}, true, false},  // +X | −Z
      {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}, true, true},  // −Z | −X (wraps around the band)
      {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}, true, false},  // −X | +Z
      {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}, true, false},   // +Z / +Y
      {{0, 0, 1}, {0, -1, 0}, {1, 0, 0}, true, false},  // +Z / −Y
  };
  for (const Edge& ed : edges) {
    for (float frac : {-0.5f, 0.0f, 1.0f / 3.0f}) {
      std::array<float, 3> d1{}, d2{};
      for (int k = 0; k < 3; ++k) {
        const float base =
            ed.axis1[std::size_t(k)] + ed.axis2[std::size_t(k)] + frac * ed.along[std::size_t(k)];
        d1[std::size_t(k)] = base + e * (ed.axis1[std::size_t(k)] - ed.axis2[std::size_t(k)]);
        d2[std::size_t(k)] = base - e * (ed.axis1[std::size_t(k)] - ed.axis2[std::size_t(k)]);
      }
      const auto a = where(d1[0], d1[1], d1[2]), b = where(d2[0], d2[1], d2[2]);
      EXPECT_TRUE(adjacent(a, b, ed.wrap_x))
          << "edge " << ed.axis1[0] << ed.axis1[1] << ed.axis1[2] << "|" << ed.axis2[0]
          << ed.axis2[1] << ed.axis2[2] << " frac " << frac << ": (" << a[0] << "," << a[1]
          << ") vs (" << b[0] << "," << b[1] << ")";
    }
  }
}

// The cross folded into a cube, built here from the picture alone: +Z in the middle seen from
// inside with image-right = +x and image-up = +y; +X (to its right) folds to right = −z;
// −Z (further right) right = −x; −X (left) right = +z; all four keep up = +y; +Y (above +Z)
// folds back with up = −z, right = +x; −Y (below) up = +z, right = +x. The direction to the
// centre of every texel of every face must read exactly that texel (nearest, level 0).
TEST(CubeCross, EveryTexelOfTheFoldedCross) {
  const int f = 8, w = 4 * f, h = 3 * f;
  std::vector<Texel> px(std::size_t(w) * std::size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      px[std::size_t(y) * std::size_t(w) + std::size_t(x)] = {std::uint8_t(x), std::uint8_t(y), 0,
                                                              255};
  const CubeMap cube = CubeMap::from_cross_rgba8(w, h, px, false);
  struct Fold {
    int col, band;  // band in memory order: 0 = bottom of the picture
    std::array<int, 3> n, right, up;
  };
  const std::array<Fold, 6> folds{{
      {1, 1, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}},    // +Z
      {2, 1, {1, 0, 0}, {0, 0, -1}, {0, 1, 0}},   // +X
      {3, 1, {0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},  // −Z
      {0, 1, {-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},   // −X
      {1, 2, {0, 1, 0}, {1, 0, 0}, {0, 0, -1}},   // +Y
      {1, 0, {0, -1, 0}, {1, 0, 0}, {0, 0, 1}},   // −Y
  }};
  SamplerConfig cfg;
  cfg.mag = cfg.min = Filter::Nearest;
  cfg.mip = MipFilter::None;
  for (const Fold& fo : folds) {
    for (int j = 0; j < f; ++j)
      for (int i = 0; i < f; ++i) {
        // Texel centre in [-1, 1]^2: a to the right, b up.
        const float a = (2.0f * float(i) + 1.0f) / float(f) - 1.0f;
        const float b = (2.0f * float(j) + 1.0f) / float(f) - 1.0f;
        std::array<float, 3> d{};
        for (std::size_t k = 0; k < 3; ++k)
          d[k] = float(fo.n[k]) + a * float(fo.right[k]) + b * float(fo.up[k]);
        const CubeCoord c = cube_face_coords(d[0], d[1], d[2], cfg.precision);
        TextureStats st;
        const Texel t = sample_lod(cube.faces[std::size_t(c.face)], cfg, c.s, c.t, 0, st);
        EXPECT_EQ(t[0], fo.col * f + i) << "face col " << fo.col << " band " << fo.band;
        EXPECT_EQ(t[1], fo.band * f + j) << "face col " << fo.col << " band " << fo.band;
      }
  }
}

TEST(CubeCross, BadLayoutNamesTheFile) {
  try {
    CubeMap::from_cross_rgba8(12, 12, std::vector<Texel>(144), false, "sky.png");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sky.png"), std::string::npos) << e.what();
  }
  std::array<Texture, 6> faces;
  for (auto& t : faces)
    t = Texture::from_rgba8(4, 4, std::vector<Texel>(16), false, "f4");
  faces[3] = Texture::from_rgba8(4, 2, std::vector<Texel>(8), false, "short.png");
  EXPECT_THROW(CubeMap::from_faces(faces), std::runtime_error);
}

TEST(CubeQuad, SamplesEachPixelsFace) {
  const int f = 16;
  std::vector<Texel> px(std::size_t(4 * f) * std::size_t(3 * f));
  for (std::size_t i = 0; i < px.size(); ++i)
    px[i] = {std::uint8_t(i), std::uint8_t(i >> 8), 7, 255};
  const CubeMap cube = CubeMap::from_cross_rgba8(4 * f, 3 * f, px, true);
  SamplerConfig cfg;
  // A quad straddling the +Z/+X edge: pixels 0, 2 on +Z, 1, 3 on +X.
  const std::array<std::array<float, 3>, 4> dir{
      {{0.99f, 0.0f, 1.0f}, {1.0f, 0.0f, 0.99f}, {0.99f, 0.01f, 1.0f}, {1.0f, 0.01f, 0.99f}}};
  std::array<Texel, 4> out{};
  TextureStats st;
  sample_cube_quad(cube, cfg, dir, 0xF, out, st);
  EXPECT_EQ(st.quads, 1u);
  EXPECT_EQ(st.cube_faces[std::size_t(CubeFace::PosZ)], 2u);
  EXPECT_EQ(st.cube_faces[std::size_t(CubeFace::PosX)], 2u);
  // Each pixel equals a single sample on its own face at the quad's λ.
  const CubeCoord r0 = cube_face_coords(dir[0][0], dir[0][1], dir[0][2], cfg.precision);
  std::array<std::int32_t, 4> ps{}, pt{};
  for (std::size_t i = 0; i < 4; ++i) {
    const CubeCoord c = cube_project(r0.face, dir[i][0], dir[i][1], dir[i][2], cfg.precision);
    ASSERT_TRUE(c.valid);
    ps[i] = c.s;
    pt[i] = c.t;
  }
  const std::int32_t lod = quad_lod(cube.faces[std::size_t(r0.face)], cfg.precision, ps, pt);
  SamplerConfig clamp = cfg;
  clamp.wrap_s = clamp.wrap_t = Wrap::ClampToEdge;
  for (std::size_t i = 0; i < 4; ++i) {
    const CubeCoord c = cube_face_coords(dir[i][0], dir[i][1], dir[i][2], cfg.precision);
    TextureStats s2;
    EXPECT_EQ(out[i], sample_lod(cube.faces[std::size_t(c.face)], clamp, c.s, c.t, lod, s2)) << i;
  }
  // A direction pointing away from the reference face: projection invalid.
  EXPECT_FALSE(cube_project(CubeFace::PosZ, 0, 0, -1, cfg.precision).valid);
}

}  // namespace
}  // namespace fxr
