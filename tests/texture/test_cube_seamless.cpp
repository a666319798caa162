// Seamless cube filtering (SamplerConfig::seamless; Vulkan §"Cube Map Edge Handling"): the
// unit's edge and corner rule against an oracle written here from the spec's face table alone
// (float64: the centre of the texel beyond the edge is turned into a direction, the face is
// selected again and the direction projected on it), at every edge texel of every face and at
// every corner for several face sizes; whole samples (values and taps, every level) against an
// exact rational filter built on that oracle; continuity across the 12 edges of a cube painted
// with a function continuous on the sphere; and "off" equal to the per-face clamp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "common/seed.hpp"
#include "fxr/texture/texture.hpp"
#include "texture/oracle.hpp"

namespace fxr {
namespace {

using test::random_texture;
using test::RecordingSink;

// ---- the oracle: the spec's table, (sc, tc, ma) as signed components of (rx, ry, rz) ----

// For face f, coefficient[k] = (sc, tc, ma) picked from component k: row = M · r.
struct SignedPick {
  int comp;  // 0 = rx, 1 = ry, 2 = rz
  int sign;
};
struct SpecRow {
  SignedPick sc, tc, ma;
};
// Vulkan 1.3, "Cube map face and coordinate selection" (ma taken with the face's sign so that
// it is positive on its own face).
SpecRow spec_row(int face) {
  switch (face) {
    case 0:  // +X: sc = −rz, tc = −ry, ma = rx
      return {{2, -1}, {1, -1}, {0, +1}};
    case 1:  // −X: sc = +rz, tc = −ry, ma = −rx
      return {{2, +1}, {1, -1}, {0, -1}};
    case 2:  // +Y: sc = +rx, tc = +rz, ma = ry
      return {{0, +1}, {2, +1}, {1, +1}};
    case 3:  // −Y: sc = +rx, tc = −rz, ma = −ry
      return {{0, +1}, {2, -1}, {1, -1}};
    case 4:  // +Z: sc = +rx, tc = −ry, ma = rz
      return {{0, +1}, {1, -1}, {2, +1}};
    default:  // −Z: sc = −rx, tc = −ry, ma = −rz
      return {{0, -1}, {1, -1}, {2, -1}};
  }
}

using D3 = std::array<double, 3>;

// The direction of face coordinates (sc, tc) on face f (ma = 1): the transpose of the table's
// signed permutation.
D3 face_direction(int f, double sc, double tc) {
  const SpecRow r = spec_row(f);
  D3 d{};
  d[std::size_t(r.sc.comp)] = r.sc.sign * sc;
  d[std::size_t(r.tc.comp)] = r.tc.sign * tc;
  d[std::size_t(r.ma.comp)] = r.ma.sign * 1.0;
  return d;
}

// Major axis with Vulkan's preferred tie order (z, then y, then x); none arise below except at
// the corners, which are handled separately.
int select_face(const D3& d) {
  const double ax = std::fabs(d[0]), ay = std::fabs(d[1]), az = std::fabs(d[2]);
  if (az >= ax && az >= ay) return d[2] >= 0 ? 4 : 5;
  if (ay >= ax) return d[1] >= 0 ? 2 : 3;
  return d[0] >= 0 ? 0 : 1;
}

// (s, t) in [0, 1] on face f, t measured from the bottom row (row 0 = bottom).
std::pair<double, double> face_st(int f, const D3& d) {
  const SpecRow r = spec_row(f);
  const double ma = r.ma.sign * d[std::size_t(r.ma.comp)];
  const double sc = r.sc.sign * d[std::size_t(r.sc.comp)];
  const double tc = r.tc.sign * d[std::size_t(r.tc.comp)];
  return {0.5 * (sc / ma) + 0.5, 1.0 - (0.5 * (tc / ma) + 0.5)};
}

struct OTexel {
  int face, x, y;
  bool operator<(const OTexel& o) const {
    return std::tie(face, x, y) < std::tie(o.face, o.x, o.y);
  }
  bool operator==(const OTexel& o) const { return face == o.face && x == o.x && y == o.y; }
};

int texel_index(double v, int n) {
  return std::clamp(int(std::floor(v * n)), 0, n - 1);
}

// The texel (i, j) of face f (n x n) beyond exactly one edge: its centre's direction, the face
// that direction selects, and the texel it lands in there.
OTexel oracle_edge(int f, int n, int i, int j) {
  const double sc = 2.0 * (i + 0.5) / n - 1.0, tc = 1.0 - 2.0 * (j + 0.5) / n;
  const D3 d = face_direction(f, sc, tc);
  const int g = select_face(d);
  const auto [s, t] = face_st(g, d);
  return {g, texel_index(s, n), texel_index(t, n)};
}

// The three texels at the cube corner beyond (i, j) (both out of face f): the corner vertex,
// and on each of the three faces that contain it, the texel touching it.
std::set<OTexel> oracle_corner(int f, int n, int i, int j) {
  const D3 v = face_direction(f, i < 0 ? -1.0 : 1.0, j < 0 ? 1.0 : -1.0);
  std::set<OTexel> out;
  for (int k = 0; k < 3; ++k) {
    const int g = 2 * k + (v[std::size_t(k)] < 0 ? 1 : 0);
    const auto [s, t] = face_st(g, v);
    out.insert({g, texel_index(s, n), texel_index(t, n)});
  }
  return out;
}

OTexel from_unit(const CubeTexel& c) {
  return {int(c.face), c.x, c.y};
}

// (a) The edge rule at every texel beyond every edge of every face, and all 8 corners seen
// from each of their 3 faces, for 1x1 up to 16x16 faces (the sizes of a 16x16 cube's levels,
// and odd sizes of unmipmapped cubes).
TEST(CubeSeamless, EdgeAndCornerTexelsMatchTheSpecTable) {
  int edges = 0;
  for (int n : {1, 2, 3, 4, 5, 8, 16}) {
    for (int f = 0; f < 6; ++f) {
      for (int k = 0; k < n; ++k) {
        for (const auto& [i, j] :
             std::vector<std::pair<int, int>>{{-1, k}, {n, k}, {k, -1}, {k, n}}) {
          const OTexel want = oracle_edge(f, n, i, j);
          EXPECT_EQ(from_unit(cube_edge_texel(CubeFace(f), n, i, j)), want)
              << "face " << f << " n " << n << " (" << i << ", " << j << ")";
          ++edges;
        }
      }
      std::set<std::pair<int, OTexel>> corners_seen;
      for (int i : {-1, n})
        for (int j : {-1, n}) {
          const std::set<OTexel> want = oracle_corner(f, n, i, j);
          ASSERT_EQ(want.size(), 3u);
          const auto got = cube_corner_texels(CubeFace(f), n, i, j);
          std::set<OTexel> gs;
          for (const CubeTexel& c : got)
            gs.insert(from_unit(c));
          EXPECT_EQ(gs, want) << "face " << f << " n " << n << " corner (" << i << ", " << j << ")";
          // The first is the face's own corner texel.
          EXPECT_EQ(got[0].face, CubeFace(f));
          EXPECT_EQ(got[0].x, std::clamp(i, 0, n - 1));
          EXPECT_EQ(got[0].y, std::clamp(j, 0, n - 1));
        }
    }
  }
  EXPECT_EQ(edges, 6 * 4 * (1 + 2 + 3 + 4 + 5 + 8 + 16));
  // The edge rule is an involution: from the neighbour's texel, one of its own steps across an
  // edge leads back to the first face's texel.
  for (int n : {1, 2, 7, 16})
    for (int f = 0; f < 6; ++f)
      for (int k = 0; k < n; ++k)
        for (const auto& [i, j] :
             std::vector<std::pair<int, int>>{{-1, k}, {n, k}, {k, -1}, {k, n}}) {
          const CubeTexel a = cube_edge_texel(CubeFace(f), n, i, j);
          const OTexel back{f, std::clamp(i, 0, n - 1), std::clamp(j, 0, n - 1)};
          int found = 0;
          for (const auto& [di, dj] :
               std::vector<std::pair<int, int>>{{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
            const int bi = a.x + di, bj = a.y + dj;
            if (bi >= 0 && bi < n && bj >= 0 && bj < n) continue;
            found += from_unit(cube_edge_texel(a.face, n, bi, bj)) == back;
          }
          EXPECT_EQ(found, 1) << "n " << n << " face " << f << " (" << i << ", " << j << ")";
        }
  // Out of contract: refused.
  EXPECT_THROW(cube_edge_texel(CubeFace::PosX, 4, -1, -1), std::invalid_argument);
  EXPECT_THROW(cube_edge_texel(CubeFace::PosX, 4, 1, 1), std::invalid_argument);
  EXPECT_THROW(cube_corner_texels(CubeFace::PosX, 4, -1, 2), std::invalid_argument);
}

// ---- (a, continued) whole samples against an exact filter on the oracle's texels ----

// A texel of the cube as the spec defines it for linear filtering: in the face, beyond one edge
// (the neighbour's), beyond a corner (the average of the three, rounded to nearest: the unit's
// documented choice, written here as a float64 round).
Texel oracle_texel(const CubeMap& cube, int level, int f, int n, std::int64_t i, std::int64_t j,
                   std::vector<OTexel>* reads) {
  const bool oi = i < 0 || i >= n, oj = j < 0 || j >= n;
  auto at = [&](const OTexel& t) { return cube.faces[std::size_t(t.face)].texel(level, t.x, t.y); };
  if (!oi && !oj) {
    if (reads) reads->push_back({f, int(i), int(j)});
    return at({f, int(i), int(j)});
  }
  if (oi != oj) {
    const OTexel t = oracle_edge(f, n, int(i), int(j));
    if (reads) reads->push_back(t);
    return at(t);
  }
  Texel out{};
  const std::set<OTexel> three = oracle_corner(f, n, int(i), int(j));
  for (std::size_t c = 0; c < 4; ++c) {
    double sum = 0;
    for (const OTexel& t : three)
      sum += at(t)[c];
    out[c] = std::uint8_t(std::lround(sum / 3.0));
  }
  return out;
}

// One level, exact: num / 2^den_log2 per channel (nearest: clamp to edge, as the spec has it).
test::Rational4 oracle_cube_level(const CubeMap& cube, int level, int f, Filter filt,
                                  std::int32_t s, std::int32_t t, const TexturePrecision& p,
                                  std::vector<OTexel>* reads) {
  const int n = cube.faces[0].level(level).width;
  const std::int64_t un = std::int64_t(s) * n, vn = std::int64_t(t) * n;
  test::Rational4 r;
  if (filt == Filter::Nearest) {
    const int x = test::oracle_wrap(Wrap::ClampToEdge,
                                    test::floor_div(un, std::int64_t(1) << p.coord_frac_bits), n);
    const int y = test::oracle_wrap(Wrap::ClampToEdge,
                                    test::floor_div(vn, std::int64_t(1) << p.coord_frac_bits), n);
    if (reads) reads->push_back({f, x, y});
    for (std::size_t c = 0; c < 4; ++c)
      r.num[c] = cube.faces[std::size_t(f)].texel(level, x, y)[c];
    return r;
  }
  std::int64_t i0, j0, a, b;
  test::oracle_linear_coord(un, p.coord_frac_bits, p.subtexel_bits, i0, a);
  test::oracle_linear_coord(vn, p.coord_frac_bits, p.subtexel_bits, j0, b);
  const std::int64_t one = std::int64_t(1) << p.subtexel_bits;
  std::array<Texel, 4> c{};
  for (int k = 0; k < 4; ++k) {
    const std::int64_t i = i0 + (k & 1), j = j0 + (k >> 1);
    const bool corner = (i < 0 || i >= n) && (j < 0 || j >= n);
    c[std::size_t(k)] = oracle_texel(cube, level, f, n, i, j, corner ? nullptr : reads);
  }
  for (std::size_t ch = 0; ch < 4; ++ch)
    r.num[ch] = (one - a) * (one - b) * c[0][ch] + a * (one - b) * c[1][ch] +
                (one - a) * b * c[2][ch] + a * b * c[3][ch];
  r.den_log2 = 2 * p.subtexel_bits;
  return r;
}

Texel oracle_cube_sample(const CubeMap& cube, const SamplerConfig& cfg, int f, std::int32_t s,
                         std::int32_t t, std::int32_t lod, std::vector<OTexel>* reads) {
  const TexturePrecision& p = cfg.precision;
  const std::int64_t one = std::int64_t(1) << p.lod_frac_bits;
  const int q = cube.faces[0].num_levels() - 1;
  auto lv = [&](int level, Filter filt) {
    return oracle_cube_level(cube, level, f, filt, s, t, p, reads);
  };
  Texel out{};
  auto round_out = [&](const test::Rational4& r) {
    for (std::size_t c = 0; c < 4; ++c)
      out[c] = std::uint8_t(test::oracle_round(r.num[c], r.den_log2));
    return out;
  };
  if (lod <= 0) return round_out(lv(0, cfg.mag));
  if (cfg.mip == MipFilter::None || q == 0) return round_out(lv(0, cfg.min));
  const std::int64_t lam = std::min<std::int64_t>(lod, std::int64_t(q) * one);
  if (cfg.mip == MipFilter::Nearest) {
    std::int64_t k = 0;
    while (2 * k * one < 2 * lam + one)
      ++k;
    return round_out(lv(int(k - 1), cfg.min));
  }
  const int d = int(test::floor_div(lam, one));
  const std::int64_t delta = lam - d * one;
  const test::Rational4 lo = lv(d, cfg.min);
  if (d >= q || delta == 0) return round_out(lo);
  const test::Rational4 hi = lv(d + 1, cfg.min);
  test::Rational4 r;
  for (std::size_t c = 0; c < 4; ++c)
    r.num[c] = (one - delta) * lo.num[c] + delta * hi.num[c];
  r.den_log2 = lo.den_log2 + p.lod_frac_bits;
  return round_out(r);
}

CubeMap random_cube(std::mt19937_64& rng, int n, bool mips) {
  std::array<Texture, 6> faces;
  for (auto& f : faces)
    f = random_texture(rng, n, n, mips);
  return CubeMap::from_faces(std::move(faces), "random cube");
}

// Samples within two texels of an edge or corner of every face, at every level (λ from −1 to
// past the last level, trilinear included), bilinear and nearest, several precisions: the value
// and every texel read equal the oracle's; the sink's count is texel_fetches.
TEST(CubeSeamless, SamplesAtEdgesAndCornersMatchTheOracle) {
  std::mt19937_64 rng(test::test_seed(0x5EA3));
  const std::array<CubeMap, 3> cubes{random_cube(rng, 16, true), random_cube(rng, 2, true),
                                     random_cube(rng, 5, false)};
  int corner_samples = 0, seam_reads = 0;
  for (int iter = 0; iter < 30000; ++iter) {
    const CubeMap& cube = cubes[std::size_t(iter) % cubes.size()];
    SamplerConfig cfg;
    cfg.seamless = true;
    cfg.precision.subtexel_bits = 1 + int(rng() % 8);
    cfg.precision.lod_frac_bits = int(rng() % 9);
    cfg.precision.coord_frac_bits = 6 + int(rng() % 11);
    cfg.mag = Filter(rng() % 4 == 0 ? 0 : 1);
    cfg.min = Filter(rng() % 4 == 0 ? 0 : 1);
    cfg.mip = MipFilter(rng() % 3);
    const int cf = cfg.precision.coord_frac_bits, lf = cfg.precision.lod_frac_bits;
    const int q = cube.faces[0].num_levels() - 1;
    const std::int32_t lod =
        std::int32_t(std::int64_t(rng() % std::uint64_t((q + 2) << lf)) - (1 << lf));
    // Near an edge: within 2 texels of level 0 of s or t = 0 or 1 (both: near a corner).
    const std::int32_t one = std::int32_t(1) << cf;
    const int n0 = cube.faces[0].width();
    auto near_edge = [&]() -> std::int32_t {
      const std::int32_t span =
          std::max<std::int32_t>(1, std::int32_t((2 * std::int64_t(one)) / n0));
      const std::int32_t d = std::int32_t(rng() % std::uint64_t(span + 1));
      return rng() % 2 ? d : one - d;
    };
    auto anywhere = [&]() { return std::int32_t(rng() % std::uint64_t(one + 1)); };
    CubeCoord c;
    c.face = CubeFace(rng() % 6);
    const int kind = int(rng() % 3);  // 0: s near an edge, 1: t, 2: both (a corner)
    c.s = kind != 1 ? near_edge() : anywhere();
    c.t = kind != 0 ? near_edge() : anywhere();
    std::vector<OTexel> want_reads;
    const Texel want = oracle_cube_sample(cube, cfg, int(c.face), c.s, c.t, lod, &want_reads);
    RecordingSink sink;
    TextureStats st, st2;
    const Texel got = sample_cube_lod(cube, cfg, c, lod, st, &sink);
    ASSERT_EQ(got, want) << "face " << name(c.face) << " s=" << c.s << " t=" << c.t
                         << " lod=" << lod << " CF " << cf << " SB " << cfg.precision.subtexel_bits
                         << " n " << n0 << " mip " << name(cfg.mip);
    EXPECT_EQ(sample_cube_lod(cube, cfg, c, lod, st2), got);  // no sink: the same
    ASSERT_EQ(sink.taps.size(), st.texel_fetches);
    ASSERT_EQ(st.texel_fetches, st2.texel_fetches);
    ASSERT_EQ(sink.taps.size(), want_reads.size());
    for (std::size_t k = 0; k < want_reads.size(); ++k) {
      const OTexel& w = want_reads[k];
      EXPECT_EQ(sink.taps[k].tex, &cube.faces[std::size_t(w.face)]) << k;
      EXPECT_EQ(sink.taps[k].x, w.x) << k;
      EXPECT_EQ(sink.taps[k].y, w.y) << k;
      seam_reads += w.face != int(c.face);
    }
    corner_samples += (st.texel_fetches % 4) != 0;
  }
  EXPECT_GT(corner_samples, 1000);
  EXPECT_GT(seam_reads, 10000);
}

// (c) Off (the default) is the per-face clamp-to-edge filter, and on equals off wherever the
// footprint stays inside the face (and always for nearest filtering: the spec clamps it).
TEST(CubeSeamless, OffIsPerFaceClampAndOnDiffersOnlyAtEdges) {
  std::mt19937_64 rng(test::test_seed(0x5EA4));
  const CubeMap cube = random_cube(rng, 8, true);
  SamplerConfig off;
  EXPECT_FALSE(off.seamless);
  SamplerConfig clamp = off;
  clamp.wrap_s = clamp.wrap_t = Wrap::ClampToEdge;
  const int cf = off.precision.coord_frac_bits;
  int differ = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    CubeCoord c;
    c.face = CubeFace(rng() % 6);
    c.s = std::int32_t(rng() % ((1u << cf) + 1));
    c.t = std::int32_t(rng() % ((1u << cf) + 1));
    const std::int32_t lod = std::int32_t(rng() % (5u << 8)) - 256;
    TextureStats a, b, d;
    const Texel o = sample_cube_lod(cube, off, c, lod, a);
    EXPECT_EQ(o, sample_lod(cube.faces[std::size_t(c.face)], clamp, c.s, c.t, lod, b));
    EXPECT_EQ(a.texel_fetches, b.texel_fetches);
    SamplerConfig on = off;
    on.seamless = true;
    const Texel x = sample_cube_lod(cube, on, c, lod, d);
    // Inside: the footprint at level 0 (the finest any λ here reads) is in the face when
    // u − 1/2 and v − 1/2 are in [0, n − 1].
    const std::int64_t u = std::int64_t(c.s) * 8 - (1 << (cf - 1)),
                       v = std::int64_t(c.t) * 8 - (1 << (cf - 1));
    const std::int64_t lim = std::int64_t(7) << cf;
    const bool inside = lod <= 0 && u >= 0 && v >= 0 && u <= lim && v <= lim;
    if (inside) {
      EXPECT_EQ(x, o);
    }
    differ += x != o;
    SamplerConfig near = on;
    near.mag = near.min = Filter::Nearest;
    SamplerConfig near_off = near;
    near_off.seamless = false;
    TextureStats e, g;
    EXPECT_EQ(sample_cube_lod(cube, near, c, lod, e), sample_cube_lod(cube, near_off, c, lod, g));
  }
  EXPECT_GT(differ, 1000);
}

// ---- (b) continuity across the 12 edges ----

// Each channel a linear function of the unit direction, clamped to 0..255 at the texel centre:
// continuous on the sphere, so across every edge of the cube.
constexpr std::array<D3, 3> kGrad{{{0.27, 0.53, 0.80}, {-0.70, 0.15, 0.45}, {0.35, -0.85, 0.2}}};

CubeMap painted_cube(int n) {
  std::array<Texture, 6> faces;
  for (int f = 0; f < 6; ++f) {
    std::vector<Texel> px(std::size_t(n) * std::size_t(n));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const D3 d = face_direction(f, 2.0 * (i + 0.5) / n - 1.0, 1.0 - 2.0 * (j + 0.5) / n);
        const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        Texel t{0, 0, 0, 255};
        for (std::size_t c = 0; c < 3; ++c) {
          const double v = (kGrad[c][0] * d[0] + kGrad[c][1] * d[1] + kGrad[c][2] * d[2]) / len;
          t[c] = std::uint8_t(std::clamp(std::lround(127.5 + 127.0 * v), 0L, 255L));
        }
        px[std::size_t(j) * std::size_t(n) + std::size_t(i)] = t;
      }
    faces[std::size_t(f)] = Texture::from_rgba8(n, n, std::move(px), true, "painted");
  }
  return CubeMap::from_faces(std::move(faces), "painted cube");
}

struct SeamSteps {
  int seam = 0;    // the largest step between neighbouring samples of a path across its edge
  int inside = 0;  // the largest step between neighbouring samples on one face
  double err = 0;  // the largest |sample − the painted function at its direction|, in LSB
};

// Paths across each of the 12 edges: d(θ) = cos θ·a + sin θ·b + h·c for the faces' axes a, b
// and the third axis c, θ through 45° in steps of `step` radians; sampled as quads of four equal
// directions (λ = −∞: level 0) or with an explicit λ through sample_cube_lod on the selected
// face. Returns the largest steps over all paths and channels.
SeamSteps seam_steps(const CubeMap& cube, const SamplerConfig& cfg, std::int32_t lod, double step) {
  SeamSteps out;
  const double pi = std::acos(-1.0);
  int edges = 0;
  for (int ax = 0; ax < 3; ++ax)
    for (int bx = ax + 1; bx < 3; ++bx)
      for (int sa : {-1, 1})
        for (int sb : {-1, 1}) {
          ++edges;
          const int cx = 3 - ax - bx;
          for (double h : {-0.41, 0.0, 0.23}) {
            Texel prev{};
            CubeFace prev_face{};
            bool first = true;
            for (double th = pi / 4 - 0.3; th <= pi / 4 + 0.3; th += step) {
              std::array<float, 3> d{};
              d[std::size_t(ax)] = float(sa * std::cos(th));
              d[std::size_t(bx)] = float(sb * std::sin(th));
              d[std::size_t(cx)] = float(h);
              TextureStats st;
              const CubeCoord c = cube_face_coords(d[0], d[1], d[2], cfg.precision);
              Texel v;
              if (lod == kLodMinusInfinity) {
                std::array<Texel, 4> q{};
                sample_cube_quad(cube, cfg, {d, d, d, d}, 0x1, q, st);
                v = q[0];
              } else {
                v = sample_cube_lod(cube, cfg, c, lod, st);
              }
              const double len =
                  std::sqrt(double(d[0]) * d[0] + double(d[1]) * d[1] + double(d[2]) * d[2]);
              for (std::size_t k = 0; k < 3; ++k) {
                const double f =
                    127.5 +
                    127.0 * (kGrad[k][0] * d[0] + kGrad[k][1] * d[1] + kGrad[k][2] * d[2]) / len;
                out.err = std::max(out.err, std::fabs(v[k] - f));
              }
              if (!first) {
                int m = 0;
                for (std::size_t k = 0; k < 3; ++k)
                  m = std::max(m, std::abs(int(v[k]) - int(prev[k])));
                int& slot = c.face != prev_face ? out.seam : out.inside;
                slot = std::max(slot, m);
              }
              prev = v;
              prev_face = c.face;
              first = false;
            }
          }
        }
  EXPECT_EQ(edges, 12);
  return out;
}

TEST(CubeSeamless, ContinuousAcrossEveryEdge) {
  const CubeMap cube = painted_cube(16);
  for (std::int32_t lod :
       {kLodMinusInfinity, std::int32_t(0), std::int32_t(256), std::int32_t(2 * 256 + 128)}) {
    SamplerConfig on;
    on.seamless = true;
    SamplerConfig off;
    const double step = 0.002;  // about 1/50 of a level-0 texel at the edge
    const SeamSteps a = seam_steps(cube, on, lod, step);
    const SeamSteps b = seam_steps(cube, off, lod, step);
    // err: against the painted function itself (meaningful at level 0; the coarser levels are
    // box-filtered averages of it).
    std::printf(
        "[figure] cube seams, 16x16 faces, lambda %s: seamless on: largest step across an "
        "edge %d LSB, inside a face %d, max |err| %.2f LSB; off: across %d, inside %d, "
        "max |err| %.2f LSB\n",
        lod == kLodMinusInfinity ? "-inf" : std::to_string(lod / 256.0).substr(0, 4).c_str(),
        a.seam, a.inside, a.err, b.seam, b.inside, b.err);
    EXPECT_LE(a.seam, a.inside) << "lod " << lod;
    EXPECT_GT(b.seam, 2 * b.inside) << "lod " << lod;
  }
}

}  // namespace
}  // namespace fxr
