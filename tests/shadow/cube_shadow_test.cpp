// The cube pass and the point light's cube shadow map (fxr/shadow/cube_pass.hpp). Oracles: the
// texture unit's own face table (cube_face_coords) for the face frames, and the exact geometric
// visibility computed in float64 (the segment from a wall point to the light against the
// occluder quad) for the shadow, in a closed room around the light so that every face, every
// seam and every corner of the cube is looked up.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fxr/shadow/cube_pass.hpp"

namespace fxr {
namespace {

constexpr glm::dvec3 kLight{0.13, 0.21, -0.17};

Object make_object(Mesh mesh, const glm::dmat4& model) {
  Object o;
  o.name = "o";
  o.type = "mesh";
  o.mesh = std::move(mesh);
  o.model = model;
  return o;
}

// The room [-2, 2]^3 (a cube seen from inside) and, optionally, a quad of half side 0.3 at
// distance 1 from the light, facing it, centred on the direction (1, 0.2, 1): on the seam
// between faces +x and +z.
struct Room {
  Scene scene;
  bool occluder = false;
  glm::dvec3 c{0}, n{0}, u{0}, v{0};
  double half = 0.3;
};

Room make_room(bool occluder) {
  Room r;
  r.scene.objects.push_back(
      make_object(make_cube(), model_matrix({0, 0, 0}, {0, 0, 0}, {2, 2, 2})));
  r.occluder = occluder;
  if (occluder) {
    // make_plane: [-1, 1]^2 in z = 0 facing +z; turned about y by 225° it faces −(1, 0, 1).
    const glm::dvec3 d = glm::normalize(glm::dvec3(1, 0.2, 1));
    r.c = kLight + d;
    const glm::dmat4 m = model_matrix(r.c, {0, 225, 0}, {r.half, r.half, 1});
    r.scene.objects.push_back(make_object(make_plane(1), m));
    r.u = glm::normalize(glm::dvec3(m * glm::dvec4(1, 0, 0, 0)));
    r.v = glm::normalize(glm::dvec3(m * glm::dvec4(0, 1, 0, 0)));
    r.n = glm::cross(r.u, r.v);
  }
  return r;
}

// Float64 oracle: the segment p -> light crosses the occluder; `edge` is the hit's distance
// from the quad's boundary (infinite when the segment misses its plane).
bool occluded(const Room& r, const glm::dvec3& p, double& edge) {
  edge = 1e9;
  if (!r.occluder) return false;
  const glm::dvec3 d = kLight - p;
  const double den = glm::dot(d, r.n);
  if (den == 0) return false;
  const double t = glm::dot(r.c - p, r.n) / den;
  if (!(t > 0 && t < 1)) return false;
  const glm::dvec3 h = p + t * d - r.c;
  const double a = std::max(std::abs(glm::dot(h, r.u)), std::abs(glm::dot(h, r.v)));
  edge = std::abs(a - r.half);
  return a < r.half;
}

// Where the ray from the light along dir leaves the room, and the wall's inward normal.
glm::dvec3 wall_hit(const glm::dvec3& dir, glm::dvec3& normal) {
  double t = 1e9;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] == 0) continue;
    const double ta = ((dir[a] > 0 ? 2.0 : -2.0) - kLight[a]) / dir[a];
    if (ta < t) {
      t = ta;
      normal = glm::dvec3(0);
      normal[a] = dir[a] > 0 ? -1 : 1;
    }
  }
  return kLight + t * dir;
}

CubeShadowMap render_room(const Room& r, int size, bool pcf) {
  ShadowConfig cfg;
  cfg.size = size;
  cfg.pcf = pcf;
  CubeShadowLight l;
  l.position = kLight;
  return CubeShadowMap::render(r.scene, l, cfg);
}

// Every wall point on a 41 x 41 grid per wall; points whose segment to the light passes within
// `border` of the occluder's boundary are skipped (the map's resolution).
struct Count {
  int checked = 0, wrong = 0, skipped = 0, clamped = 0;
};

void check_lookup(const CubeShadowMap& m, const Room& r, const glm::dvec3& p, const glm::dvec3& n,
                  double border_texels, Count& c, ShadowStats& st) {
  double edge = 0;
  const bool want = occluded(r, p, edge);
  const int size = m.face(CubeFace::PosX).config().size;
  // A texel subtends at most 2 / (size - 2) of the distance along the face axis (face centre).
  const double texel = 2.0 / (size - 2) * glm::length(r.c - kLight);
  if (edge < border_texels * texel) {
    ++c.skipped;
    return;
  }
  const glm::vec3 nf(n);
  const ShadowLookup q = m.lookup(glm::vec3(p), &nf, st);
  ++c.checked;
  if (!q.inside) ++c.wrong;
  // The footprint lies inside the face's rendered texels: never clamped at a face edge.
  const bool pcf = m.face(CubeFace::PosX).config().pcf;
  const std::int64_t hi = size - 1 - (pcf ? 1 : 0);
  if (q.tx < 0 || q.ty < 0 || q.tx > hi || q.ty > hi) ++c.clamped;
  if (q.visibility != (want ? 0 : kShadowVisibilityOne)) ++c.wrong;
}

// The seam room's walls on an 81 x 81 grid each (points within 4 texels of the shadow's edge
// skipped); counts the shadowed points checked per face.
void seam_room_grid(const CubeShadowMap& m, const Room& r, Count& c, ShadowStats& st,
                    std::array<int, 6>& shadowed_on) {
  for (int a = 0; a < 3; ++a)
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      glm::dvec3 nrm(0);
      nrm[a] = -sgn;
      for (int i = 0; i < 81; ++i)
        for (int j = 0; j < 81; ++j) {
          glm::dvec3 p(0);
          p[a] = 2.0 * sgn;
          p[(a + 1) % 3] = -1.99 + 3.98 * i / 80;
          p[(a + 2) % 3] = -1.99 + 3.98 * j / 80;
          double edge = 0;
          const int before = c.checked;
          check_lookup(m, r, p, nrm, 4, c, st);
          if (c.checked > before && occluded(r, p, edge))
            ++shadowed_on[std::size_t(m.face_of(glm::vec3(p)))];
        }
    }
}

TEST(CubePass, FaceFramesFollowTheTextureUnitsTable) {
  // The direction through window pixel (x, y) of face f's 90° view must select face f and land
  // on texel (cube_face_texel_x(x), y) of the texture unit's table.
  const int n = 16;
  TexturePrecision tp;
  for (int f = 0; f < 6; ++f) {
    Camera cam;
    Projection proj;
    cube_face_view({1, 2, 3}, CubeFace(f), n, 0, 0.1, 10, cam, proj);
    EXPECT_DOUBLE_EQ(proj.fovy_deg, 90.0);
    const glm::dvec3 fw = glm::normalize(cam.target - cam.eye);
    const glm::dvec3 right = glm::normalize(glm::cross(fw, cam.up));
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double xn = (x + 0.5) / n * 2 - 1, yn = (y + 0.5) / n * 2 - 1;
        const glm::dvec3 d = fw + xn * right + yn * cam.up;
        const CubeCoord c = cube_face_coords(float(d.x), float(d.y), float(d.z), tp);
        ASSERT_EQ(int(c.face), f) << x << "," << y;
        const double s = std::ldexp(double(c.s), -tp.coord_frac_bits) * n;
        const double t = std::ldexp(double(c.t), -tp.coord_frac_bits) * n;
        EXPECT_NEAR(s, cube_face_texel_x(n, x) + 0.5, 1e-4) << "face " << f;
        EXPECT_NEAR(t, y + 0.5, 1e-4) << "face " << f;
      }
  }
}

TEST(CubePass, ShadowFacesAreWiderThan90DegreesByTheGuardBand) {
  CubeShadowLight l;
  const ShadowLight sl = CubeShadowMap::face_light(l, CubeFace::PosX, 64);
  // tan(fovy / 2) = 64 / 62: the 90° square spans window [1, 63].
  EXPECT_NEAR(std::tan(sl.cone_deg * 3.14159265358979323846 / 360), 64.0 / 62.0, 1e-12);
  EXPECT_THROW(CubeShadowMap::face_light(l, CubeFace::PosX, 3), ConfigError);
}

class CubeShadowRoom : public ::testing::TestWithParam<bool> {};

TEST_P(CubeShadowRoom, LitRoomHasNoAcneOnAnyFaceSeamOrCorner) {
  const bool pcf = GetParam();
  const Room r = make_room(false);
  const CubeShadowMap m = render_room(r, 128, pcf);
  Count c;
  ShadowStats st;
  // A grid over each wall, then the seams and corners of the cube (directions with two or three
  // equal components), which the major-axis rule assigns to one face by its tie order.
  std::vector<glm::dvec3> dirs;
  for (int a = 0; a < 3; ++a)
    for (int sgn = -1; sgn <= 1; sgn += 2)
      for (int i = 0; i < 41; ++i)
        for (int j = 0; j < 41; ++j) {
          glm::dvec3 d(0);
          d[a] = sgn;
          d[(a + 1) % 3] = -0.999 + 1.998 * i / 40;
          d[(a + 2) % 3] = -0.999 + 1.998 * j / 40;
          dirs.push_back(d);
        }
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2)
      for (int sz = -1; sz <= 1; sz += 2) {
        dirs.push_back({sx, sy, sz});
        for (double k = -0.9; k <= 0.9; k += 0.3) {
          dirs.push_back({sx, sy, k});
          dirs.push_back({sx, k, sz});
          dirs.push_back({k, sy, sz});
        }
      }
  for (const glm::dvec3& d : dirs) {
    glm::dvec3 nrm;
    const glm::dvec3 p = wall_hit(d, nrm);
    check_lookup(m, r, p, nrm, 0, c, st);
  }
  EXPECT_EQ(c.wrong, 0) << "of " << c.checked;
  EXPECT_EQ(c.clamped, 0);
  EXPECT_EQ(st.outside, 0u);
  EXPECT_EQ(st.lookups, std::uint64_t(c.checked));
}

TEST_P(CubeShadowRoom, OccluderOnASeamMatchesFloat64Visibility) {
  const bool pcf = GetParam();
  const Room r = make_room(true);
  const CubeShadowMap m = render_room(r, 256, pcf);
  Count c;
  ShadowStats st;
  std::array<int, 6> shadowed_on{};
  seam_room_grid(m, r, c, st, shadowed_on);
  EXPECT_EQ(c.wrong, 0) << "of " << c.checked << " (skipped " << c.skipped << ")";
  EXPECT_EQ(c.clamped, 0);
  // The shadow straddles the seam: both faces hold part of it, the others none.
  EXPECT_GT(shadowed_on[std::size_t(CubeFace::PosX)], 20);
  EXPECT_GT(shadowed_on[std::size_t(CubeFace::PosZ)], 20);
  // On the seam itself (|x| = |z| from the light), deep inside the shadow: fully shadowed, the PCF
  // footprint included; beside the occluder on the same seam: fully lit.
  for (double y : {-0.1, 0.0, 0.1}) {
    glm::dvec3 nrm;
    const glm::dvec3 p = wall_hit({1, 0.2 + y, 1}, nrm);
    double edge = 0;
    ASSERT_TRUE(occluded(r, p, edge));
    EXPECT_EQ(m.visibility(glm::vec3(p), glm::vec3(nrm), st), 0) << y;
    const glm::dvec3 q = wall_hit({1, 0.8 + y, 1}, nrm);
    ASSERT_FALSE(occluded(r, q, edge));
    EXPECT_EQ(m.visibility(glm::vec3(q), glm::vec3(nrm), st), kShadowVisibilityOne) << y;
  }
}

INSTANTIATE_TEST_SUITE_P(Pcf, CubeShadowRoom, ::testing::Bool());

// Why the guard band (docs/shadows.md "Seams"): the seam room's lookups on six exact 90° faces
// (no band, built here from the same 2D maps) do reach past a face's edge, where the texel
// address is clamped to a texel that does not lie where the lookup asked; with the band
// (OccluderOnASeamMatchesFloat64Visibility) none does.
TEST(CubeShadow, WithoutTheGuardBandPcfFootprintsClampAtFaceEdges) {
  const Room r = make_room(true);
  const int size = 256;
  ShadowConfig cfg;
  cfg.size = size;
  cfg.pcf = true;
  std::vector<ShadowMap> faces;
  for (int f = 0; f < 6; ++f) {
    CubeShadowLight l;
    l.position = kLight;
    cube_face_fit_range(r.scene, kLight, CubeFace(f), size, 0, l.near, l.far);
    ShadowLight sl = CubeShadowMap::face_light(l, CubeFace(f), size);
    sl.cone_deg = 90;
    faces.push_back(ShadowMap::render(r.scene, sl, cfg));
  }
  const CubeShadowMap m(std::move(faces), kLight);
  Count c;
  ShadowStats st;
  std::array<int, 6> shadowed_on{};
  seam_room_grid(m, r, c, st, shadowed_on);
  std::printf("90-degree faces, no guard band: %d of %d PCF lookups clamped at a face edge\n",
              c.clamped, c.checked);
  EXPECT_GT(c.clamped, 0) << "of " << c.checked;
}

TEST(CubeShadow, FaceOfFollowsTheMajorAxis) {
  const Room r = make_room(false);
  const CubeShadowMap m = render_room(r, 8, false);
  const glm::vec3 L(kLight);
  EXPECT_EQ(m.face_of(L + glm::vec3(1, 0.5f, -0.5f)), CubeFace::PosX);
  EXPECT_EQ(m.face_of(L + glm::vec3(-1, 0.5f, -0.5f)), CubeFace::NegX);
  EXPECT_EQ(m.face_of(L + glm::vec3(0.2f, 1, 0)), CubeFace::PosY);
  EXPECT_EQ(m.face_of(L + glm::vec3(0.2f, -1, 0)), CubeFace::NegY);
  EXPECT_EQ(m.face_of(L + glm::vec3(0.2f, 0, 1)), CubeFace::PosZ);
  EXPECT_EQ(m.face_of(L + glm::vec3(0.2f, 0, -1)), CubeFace::NegZ);
  EXPECT_EQ(m.face_of(L + glm::vec3(1, 1, 1)), CubeFace::PosZ);  // ties: z, then y
  EXPECT_EQ(m.face_of(L + glm::vec3(1, 1, 0)), CubeFace::PosY);
}

TEST(CubeShadow, Deterministic) {
  const Room r = make_room(true);
  const CubeShadowMap a = render_room(r, 64, true), b = render_room(r, 64, true);
  for (int f = 0; f < 6; ++f)
    EXPECT_EQ(a.face(CubeFace(f)).depth().data(), b.face(CubeFace(f)).depth().data());
}

}  // namespace
}  // namespace fxr
