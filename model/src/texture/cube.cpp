// Cube maps (fxr/texture/texture.hpp): faces from six images or a horizontal cross, face
// selection and (s, t) from an FP32 direction by the Vulkan table (§"Cube Map Face Selection"),
// then the same fixed-point filter as 2D textures with clamp-to-edge on the selected face.
#include <cmath>
#include <stdexcept>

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

std::int32_t to_fixed(float v, int cf) {
  // v * 2^CF is exact in binary32 (a power-of-two scale); round half to even.
  return std::int32_t(std::nearbyint(std::ldexp(v, cf)));
}

CubeCoord project(CubeFace face, const std::array<float, 3>& r, const TexturePrecision& p) {
  const FaceAxes& a = kAxes[std::size_t(face)];
  CubeCoord c;
  c.face = face;
  const float ma = r[std::size_t(a.ma)] * a.ma_sign;  // |ma| when the face is the right one
  if (!(ma > 0.0f) || !std::isfinite(ma)) {
    c.valid = false;
    c.s = c.t = std::int32_t(1) << (p.coord_frac_bits - 1);
    return c;
  }
  const float lim = 16384.0f;
  const float qs = std::fmin(std::fmax(a.sc_sign * r[std::size_t(a.sc)] / ma, -lim), lim);
  const float qt = std::fmin(std::fmax(a.tc_sign * r[std::size_t(a.tc)] / ma, -lim), lim);
  const float s = 0.5f * qs + 0.5f;
  const float t = 0.5f - 0.5f * qt;  // 1 − t_table: texel row 0 is the image's bottom row
  c.s = to_fixed(s, p.coord_frac_bits);
  c.t = to_fixed(t, p.coord_frac_bits);
  return c;
}

}  // namespace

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

CubeCoord cube_face_coords(float rx, float ry, float rz, const TexturePrecision& p) {
  const float ax = std::fabs(rx), ay = std::fabs(ry), az = std::fabs(rz);
  if (!std::isfinite(ax) || !std::isfinite(ay) || !std::isfinite(az) ||
      (ax == 0.0f && ay == 0.0f && az == 0.0f)) {
    CubeCoord c;
    c.face = CubeFace::PosZ;
    c.s = c.t = std::int32_t(1) << (p.coord_frac_bits - 1);
    return c;
  }
  CubeFace face;
  if (az >= ax && az >= ay)
    face = rz >= 0.0f ? CubeFace::PosZ : CubeFace::NegZ;
  else if (ay >= ax)
    face = ry >= 0.0f ? CubeFace::PosY : CubeFace::NegY;
  else
    face = rx >= 0.0f ? CubeFace::PosX : CubeFace::NegX;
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
  int ref = 0;
  while (!(live_mask & (1u << ref)))
    ++ref;
  const CubeCoord rc = cube_face_coords(dir[std::size_t(ref)][0], dir[std::size_t(ref)][1],
                                        dir[std::size_t(ref)][2], cfg.precision);
  std::array<std::int32_t, 4> ps{}, pt{};
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const CubeCoord c = cube_project(rc.face, dir[i][0], dir[i][1], dir[i][2], cfg.precision);
    ok = ok && c.valid;
    ps[i] = c.s;
    pt[i] = c.t;
  }
  const Texture& ref_tex = cube.faces[std::size_t(rc.face)];
  const std::int32_t lod =
      ok ? quad_lod(ref_tex, cfg.precision, ps, pt)
         : std::int32_t((ref_tex.num_levels() - 1) << cfg.precision.lod_frac_bits);
  SamplerConfig face_cfg = cfg;
  face_cfg.wrap_s = face_cfg.wrap_t = Wrap::ClampToEdge;
  for (std::size_t i = 0; i < 4; ++i) {
    if (!(live_mask & (1u << i))) continue;
    const CubeCoord c = cube_face_coords(dir[i][0], dir[i][1], dir[i][2], cfg.precision);
    ++stats.cube_faces[std::size_t(c.face)];
    rgba_out[i] = sample_lod(cube.faces[std::size_t(c.face)], face_cfg, c.s, c.t, lod, stats, sink);
  }
}

}  // namespace fxr
