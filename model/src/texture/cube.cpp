// Cube maps (fxr/texture/texture.hpp): faces from six images or a horizontal cross, face
// selection and (s, t) from an FP32 direction by the Vulkan table (§"Cube Map Face Selection"),
// then the same fixed-point filter as 2D textures (filter.hpp) on the selected face: clamp-to-
// edge within the face, or, with SamplerConfig::seamless, Vulkan's §"Cube Map Edge Handling"
// (a bilinear footprint's texels beyond an edge from the neighbouring face, beyond a corner the
// average of the three texels that meet there). Integer only after the FP32 front end.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "filter.hpp"
#include "fixedpoint/core.hpp"
#include "fxr/texture/texture.hpp"

namespace fxr {
namespace {

std::runtime_error cube_error(const std::string& name, const std::string& why) {
  return std::runtime_error("texture '" + name + "': " + why);
}

// Vulkan's table: for each face, the signed components giving sc and tc, and the major axis.
// Components are indices 0 = x, 1 = y, 2 = z.
struct FaceAxes {
  int ma;         // major axis component
  float ma_sign;  // +1 for the positive face
  int sc;
  float sc_sign;
  int tc;
  float tc_sign;
};
constexpr std::array<FaceAxes, 6> kAxes{{
    {0, +1, 2, -1, 1, -1},  // +X: sc = −rz, tc = −ry
    {0, -1, 2, +1, 1, -1},  // −X: sc = +rz, tc = −ry
    {1, +1, 0, +1, 2, +1},  // +Y: sc = +rx, tc = +rz
    {1, -1, 0, +1, 2, -1},  // −Y: sc = +rx, tc = −rz
    {2, +1, 0, +1, 1, -1},  // +Z: sc = +rx, tc = −ry
    {2, -1, 0, -1, 1, -1},  // −Z: sc = −rx, tc = −ry
}};

// The FP32 steps below without library calls (on baseline x86-64 fminf, fmaxf, ldexpf and
// nearbyintf are each a call), each giving the very value of the call it replaces.
// fmin(fmax(x, -lim), lim): x within [-lim, lim] (either zero kept), beyond it the bound, NaN
// -lim (fmax returns its other operand).
float clamp_lim(float x, float lim) {
  return x > lim ? lim : (x >= -lim ? x : -lim);
}
// nearbyint(ldexp(v, CF)): v * 2^CF is exact in binary32 (a power-of-two scale, CF <= 24,
// |v| <= 2^13 + 1/2: no overflow) as in double, so this is the round half to even of v's exact
// value that fxp::from_double forms (int64: project() bounds it to int32's range).
std::int64_t to_fixed(float v, int cf) {
  return fxp::from_double(double(v), cf, fxp::Quant::RndConv);
}

[[gnu::always_inline]] inline CubeCoord project(CubeFace face, const std::array<float, 3>& r,
                                                const TexturePrecision& p) {
  const FaceAxes& a = kAxes[std::size_t(face)];
  CubeCoord c;
  c.face = face;
  const float ma = r[std::size_t(a.ma)] * a.ma_sign;  // |ma| when the face is the right one
  if (!(ma > 0.0f) || !std::isfinite(ma)) {
    c.valid = false;
    c.s = c.t = std::int32_t(1) << (p.coord_frac_bits - 1);
    return c;
  }
  // |sc / ma|, |tc / ma| at most L = 2^14, or 2^(31 - CF) where CF > 17: |s|, |t| <= L / 2 + 1/2,
  // so (s, t) * 2^CF stays within int32's s15.CF (a direction that far off the face selects
  // the coarsest level whatever the bound). Where CF > 17 the smaller bound is applied to the
  // fixed-point results: clamping q to [-L, L] and clamping (1/2 ± q/2) * 2^CF, rounded, to
  // (1 ± L) * 2^(CF-1) give the same integers (the rounding is monotone and the bounds are
  // integers), and the common case keeps its constant bound.
  const float lim = 16384.0f;
  const float qs = clamp_lim(a.sc_sign * r[std::size_t(a.sc)] / ma, lim);
  const float qt = clamp_lim(a.tc_sign * r[std::size_t(a.tc)] / ma, lim);
  const float s = 0.5f * qs + 0.5f;
  const float t = 0.5f - 0.5f * qt;  // 1 − t_table: texel row 0 is the image's bottom row
  std::int64_t fs = to_fixed(s, p.coord_frac_bits), ft = to_fixed(t, p.coord_frac_bits);
  if (p.coord_frac_bits > 17) {
    const int cf = p.coord_frac_bits;
    const std::int64_t half = std::int64_t(1) << (cf - 1), l_half = std::int64_t(1) << 30;
    fs = std::clamp(fs, half - l_half, half + l_half);
    ft = std::clamp(ft, half - l_half, half + l_half);
  }
  c.s = std::int32_t(fs);
  c.t = std::int32_t(ft);
  return c;
}

// Seamless edge rule, integer only. The texel centres of an n x n level, in units of half a
// texel with the cube's centre at the origin, are the points with one component ±n (the face's
// axis) and the other two odd in (−n, n): texel (i, j) of face f is
//   r[ma] = ma_sign·n, r[sc] = sc_sign·(2i + 1 − n), r[tc] = tc_sign·(n − 2j − 1)
// (sc = 2s − 1 and tc = 1 − 2t, t measured from the bottom row). One texel beyond an edge the
// sc (or tc) component has magnitude n + 1; folding it over the edge onto the neighbouring face
// sets that component to ±n (it is now the neighbour's axis) and pulls the old axis in by one
// texel, ±(n − 1); the neighbour's (i, j) then follow from its own row of the table. Components
// stay within ±(n + 1) <= 2^15 + 1; the result is exact (every sum is even).
CubeTexel fold(CubeFace f, int n, int i, int j) {
  const FaceAxes& a = kAxes[std::size_t(f)];
  std::array<int, 3> r{};
  r[std::size_t(a.ma)] = int(a.ma_sign) * n;
  r[std::size_t(a.sc)] = int(a.sc_sign) * (2 * i + 1 - n);
  r[std::size_t(a.tc)] = int(a.tc_sign) * (n - 2 * j - 1);
  const int e = (i < 0 || i >= n) ? a.sc : a.tc;  // the component beyond the edge
  const bool negative = r[std::size_t(e)] < 0;
  r[std::size_t(e)] = negative ? -n : n;
  r[std::size_t(a.ma)] = int(a.ma_sign) * (n - 1);
  const CubeFace g = CubeFace(2 * e + (negative ? 1 : 0));  // +X, −X, +Y, −Y, +Z, −Z
  const FaceAxes& b = kAxes[std::size_t(g)];
  const int sc = int(b.sc_sign) * r[std::size_t(b.sc)], tc = int(b.tc_sign) * r[std::size_t(b.tc)];
  return {g, (sc + n - 1) / 2, (n - 1 - tc) / 2};
}

// A cube face's texels for the filter (filter.hpp's Texels policy). Nearest filtering clamps to
// the face's edge (Vulkan: cube maps ignore the wrap modes, and nearest within a level is
// clamp-to-edge, seamless or not). Bilinear clamps too unless `seamless`; then a tap beyond one
// edge reads the neighbour's texel (fold), and a tap beyond a corner is not read: it is the
// average of the other three taps, which are exactly the three texels meeting at that cube
// corner (the face's own corner texel and its two neighbours'), rounded to nearest,
// (a + b + c + 1) / 3 per channel (no ties: the fraction is 0, 1/3 or 2/3). The texels read are
// reported to the sink in the filter's order, the corner skipped.
class CubeTexels {
 public:
  CubeTexels(const CubeMap& cube, CubeFace face, bool seamless, TexelSink* sink)
      : cube_(cube), face_(face), seamless_(seamless), sink_(sink) {}
  int num_levels() const { return cube_.faces[0].num_levels(); }
  const MipLevel& level(int k) const { return cube_.faces[0].level(k); }
  Texel nearest(int k, std::int64_t i, std::int64_t j) const {
    const int n = level(k).width;
    return read({face_, clamp(i, 0, n - 1), clamp(j, 0, n - 1)}, k);
  }
  int bilinear(int k, std::int64_t i0, std::int64_t j0, std::array<Texel, 4>& c) const {
    const int n = level(k).width;
    if (!seamless_) {
      const int x0 = clamp(i0, 0, n - 1), x1 = clamp(i0 + 1, 0, n - 1);
      const int y0 = clamp(j0, 0, n - 1), y1 = clamp(j0 + 1, 0, n - 1);
      const Texture& tex = cube_.faces[std::size_t(face_)];
      c = {tex.texel(k, x0, y0), tex.texel(k, x1, y0), tex.texel(k, x0, y1), tex.texel(k, x1, y1)};
      if (sink_) sink_->footprint(tex, k, x0, x1, y0, y1);
      return 4;
    }
    // From a selected face's (s, t) in [0, 1], i0 and j0 are in [−1, n − 1]: at most one tap
    // column and one tap row lie beyond the face. Clamping keeps that for any (s, t).
    const int x0 = clamp(i0, -1, n - 1), y0 = clamp(j0, -1, n - 1);
    int corner = -1, reads = 0;
    for (int q = 0; q < 4; ++q) {
      const int x = x0 + (q & 1), y = y0 + (q >> 1);
      const bool out_x = x < 0 || x >= n, out_y = y < 0 || y >= n;
      if (out_x && out_y) {
        corner = q;
        continue;
      }
      c[std::size_t(q)] = read(out_x || out_y ? fold(face_, n, x, y) : CubeTexel{face_, x, y}, k);
      ++reads;
    }
    if (corner >= 0) {
      // The taps beside it: q^1 (across the row's edge), q^2 (across the column's), q^3 (own).
      const Texel& a = c[std::size_t(corner ^ 1)];
      const Texel& b = c[std::size_t(corner ^ 2)];
      const Texel& d = c[std::size_t(corner ^ 3)];
      Texel& avg = c[std::size_t(corner)];
      for (std::size_t ch = 0; ch < 4; ++ch)
        avg[ch] = std::uint8_t((int(a[ch]) + int(b[ch]) + int(d[ch]) + 1) / 3);
    }
    return reads;
  }

 private:
  static int clamp(std::int64_t v, int lo, int hi) { return int(v < lo ? lo : (v > hi ? hi : v)); }
  Texel read(const CubeTexel& t, int k) const {
    const Texture& tex = cube_.faces[std::size_t(t.face)];
    if (sink_) sink_->texel(tex, k, t.x, t.y);
    return tex.texel(k, t.x, t.y);
  }
  const CubeMap& cube_;
  CubeFace face_;
  bool seamless_;
  TexelSink* sink_;
};

}  // namespace

CubeTexel cube_edge_texel(CubeFace f, int n, int i, int j) {
  const bool out_i = i == -1 || i == n, out_j = j == -1 || j == n;
  const bool in_i = i >= 0 && i < n, in_j = j >= 0 && j < n;
  if (n < 1 || !((out_i && in_j) || (out_j && in_i)))
    throw std::invalid_argument("cube_edge_texel: (" + std::to_string(i) + ", " +
                                std::to_string(j) + ") is not one texel beyond one edge of a " +
                                std::to_string(n) + "x" + std::to_string(n) + " face");
  return fold(f, n, i, j);
}

std::array<CubeTexel, 3> cube_corner_texels(CubeFace f, int n, int i, int j) {
  if (n < 1 || !((i == -1 || i == n) && (j == -1 || j == n)))
    throw std::invalid_argument("cube_corner_texels: (" + std::to_string(i) + ", " +
                                std::to_string(j) + ") is not one texel beyond a corner of a " +
                                std::to_string(n) + "x" + std::to_string(n) + " face");
  const int ci = i < 0 ? 0 : n - 1, cj = j < 0 ? 0 : n - 1;
  return {CubeTexel{f, ci, cj}, fold(f, n, i, cj), fold(f, n, ci, j)};
}

CubeMap CubeMap::from_faces(std::array<Texture, 6> faces, const std::string& name) {
  for (std::size_t i = 0; i < 6; ++i) {
    const Texture& f = faces[i];
    const std::string fname = f.name().empty() ? name : f.name();
    if (f.empty())
      throw cube_error(fname, std::string("cube face ") + fxr::name(CubeFace(i)) + " is empty");
    if (f.width() != f.height())
      throw cube_error(fname, std::string("cube face ") + fxr::name(CubeFace(i)) + " is " +
                                  std::to_string(f.width()) + "x" + std::to_string(f.height()) +
                                  "; faces must be square");
    if (f.width() != faces[0].width() || f.num_levels() != faces[0].num_levels())
      throw cube_error(fname, std::string("cube face ") + fxr::name(CubeFace(i)) + " is " +
                                  std::to_string(f.width()) + " texels with " +
                                  std::to_string(f.num_levels()) + " levels; face +x is " +
                                  std::to_string(faces[0].width()) + " with " +
                                  std::to_string(faces[0].num_levels()));
  }
  return CubeMap{std::move(faces), name};
}

CubeMap CubeMap::from_cross_rgba8(int width, int height, const std::vector<Texel>& texels,
                                  bool mipmaps, const std::string& name) {
  if (width < 4 || height < 3 || width % 4 != 0 || height % 3 != 0 || width / 4 != height / 3)
    throw cube_error(name, "is " + std::to_string(width) + "x" + std::to_string(height) +
                               "; a horizontal cross is 4 square faces wide and 3 high (4F x 3F)");
  if (texels.size() != std::size_t(width) * std::size_t(height))
    throw cube_error(name, "texel count does not match its size");
  const int f = width / 4;
  // (column, band) of each face, band 0 = the bottom band of rows in memory (row 0 = bottom):
  // the file's top band (+Y) is memory band 2, its bottom band (−Y) memory band 0.
  constexpr std::array<std::array<int, 2>, 6> kCell{{
      {2, 1},  // +X
      {0, 1},  // −X
      {1, 2},  // +Y
      {1, 0},  // −Y
      {1, 1},  // +Z
      {3, 1},  // −Z
  }};
  std::array<Texture, 6> faces;
  for (std::size_t i = 0; i < 6; ++i) {
    std::vector<Texel> px(std::size_t(f) * std::size_t(f));
    const int x0 = kCell[i][0] * f, y0 = kCell[i][1] * f;
    for (int y = 0; y < f; ++y)
      for (int x = 0; x < f; ++x)
        px[std::size_t(y) * std::size_t(f) + std::size_t(x)] =
            texels[std::size_t(y0 + y) * std::size_t(width) + std::size_t(x0 + x)];
    faces[i] =
        Texture::from_rgba8(f, f, std::move(px), mipmaps, name + " face " + fxr::name(CubeFace(i)));
  }
  return from_faces(std::move(faces), name);
}

namespace {

// The face of a direction's major axis (cube_face_coords' rule), false for a zero or non-finite
// direction.
bool major_face(float rx, float ry, float rz, CubeFace& face) {
  const float ax = std::fabs(rx), ay = std::fabs(ry), az = std::fabs(rz);
  if (!std::isfinite(ax) || !std::isfinite(ay) || !std::isfinite(az) ||
      (ax == 0.0f && ay == 0.0f && az == 0.0f))
    return false;
  if (az >= ax && az >= ay)
    face = rz >= 0.0f ? CubeFace::PosZ : CubeFace::NegZ;
  else if (ay >= ax)
    face = ry >= 0.0f ? CubeFace::PosY : CubeFace::NegY;
  else
    face = rx >= 0.0f ? CubeFace::PosX : CubeFace::NegX;
  return true;
}

}  // namespace

CubeCoord cube_face_coords(float rx, float ry, float rz, const TexturePrecision& p) {
  CubeFace face;
  if (!major_face(rx, ry, rz, face)) {
    CubeCoord c;
    c.face = CubeFace::PosZ;
    c.s = c.t = std::int32_t(1) << (p.coord_frac_bits - 1);
    return c;
  }
  return project(face, {rx, ry, rz}, p);
}

CubeCoord cube_project(CubeFace face, float rx, float ry, float rz, const TexturePrecision& p) {
  return project(face, {rx, ry, rz}, p);
}

void sample_cube_quad(const CubeMap& cube, const SamplerConfig& cfg,
                      const std::array<std::array<float, 3>, 4>& dir, std::uint8_t live_mask,
                      std::array<Texel, 4>& rgba_out, TextureStats& stats, TexelSink* sink) {
  rgba_out = {};
  if ((live_mask & 0xF) == 0 || cube.faces[0].empty()) return;
  ++stats.quads;
  // Each live pixel's own face and coordinates (cube_face_coords), formed once: where one of
  // pixels 0..2 has the reference pixel's face, its projection for the LOD is the same call.
  std::array<CubeCoord, 4> own{};
  unsigned projected = 0;  // bit i: own[i] is project(own[i].face, dir[i]) (not the default)
  for (std::size_t i = 0; i < 4; ++i) {
    if (!(live_mask & (1u << i))) continue;
    CubeFace f;
    if (major_face(dir[i][0], dir[i][1], dir[i][2], f)) {
      own[i] = project(f, dir[i], cfg.precision);
      projected |= 1u << i;
    } else {
      own[i] = cube_face_coords(dir[i][0], dir[i][1], dir[i][2], cfg.precision);
    }
  }
  int ref = 0;
  while (!(live_mask & (1u << ref)))
    ++ref;
  const CubeCoord& rc = own[std::size_t(ref)];
  std::array<std::int32_t, 4> ps{}, pt{};
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const CubeCoord c = (projected & (1u << i)) && own[i].face == rc.face
                            ? own[i]
                            : cube_project(rc.face, dir[i][0], dir[i][1], dir[i][2], cfg.precision);
    ok = ok && c.valid;
    ps[i] = c.s;
    pt[i] = c.t;
  }
  const Texture& ref_tex = cube.faces[std::size_t(rc.face)];
  const std::int32_t lod =
      ok ? quad_plan_lod(ref_tex, cfg.precision, ps, pt)
         : std::int32_t((ref_tex.num_levels() - 1) << cfg.precision.lod_frac_bits);
  // The faces' pyramids are alike (from_faces): one plan of levels for the quad.
  const texture_detail::LevelPlan pl =
      texture_detail::plan_levels(CubeTexels(cube, rc.face, cfg.seamless, sink), cfg, lod);
  // Every live pixel on the reference face, clamped to its edge (not seamless): the face is a
  // 2D texture with clamp-to-edge wrapping (CubeTexels' own clamps, reads and reports), so the
  // 2D filter's lanes can take the quad.
  if (!cfg.seamless) {
    bool one_face = true;
    std::array<std::int32_t, 4> fs{}, ft{};
    for (std::size_t i = 0; i < 4; ++i) {
      if (!(live_mask & (1u << i))) continue;
      one_face = one_face && own[i].face == rc.face;
      fs[i] = own[i].s;
      ft[i] = own[i].t;
    }
    if (one_face) {
      SamplerConfig clamped = cfg;
      clamped.wrap_s = clamped.wrap_t = Wrap::ClampToEdge;
      if (texture_detail::sample_planned_lanes(ref_tex, clamped, pl, fs, ft, live_mask, rgba_out,
                                               stats, sink)) {
        stats.cube_faces[std::size_t(rc.face)] +=
            std::uint64_t(__builtin_popcount(live_mask & 0xF));
        return;
      }
    }
  }
  for (std::size_t i = 0; i < 4; ++i) {
    if (!(live_mask & (1u << i))) continue;
    const CubeCoord& c = own[i];
    ++stats.cube_faces[std::size_t(c.face)];
    rgba_out[i] = texture_detail::sample_planned(CubeTexels(cube, c.face, cfg.seamless, sink), cfg,
                                                 pl, c.s, c.t, stats);
  }
}

Texel sample_cube_lod(const CubeMap& cube, const SamplerConfig& cfg, const CubeCoord& c,
                      std::int32_t lod, TextureStats& stats, TexelSink* sink) {
  if (cube.faces[0].empty()) return Texel{};
  ++stats.cube_faces[std::size_t(c.face)];
  return texture_detail::sample_one(CubeTexels(cube, c.face, cfg.seamless, sink), cfg, c.s, c.t,
                                    lod, stats);
}

}  // namespace fxr
