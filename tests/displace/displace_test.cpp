// Displacement mapping (fxr/displace/displace.hpp): exact displacement of a flat plane, the
// silhouette change from a step height map (projected bounding box against a float64
// projection), watertightness of a closed mesh, the vertex/edge/face count recurrences counted
// independently, interpolation at midpoints and bilinear height sampling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "common/seed.hpp"
#include "fxr/displace/displace.hpp"

namespace fxr {
namespace {

// A (n x n)-cell grid in z = 0, [-1, 1]^2, normal +z, uv in [0, 1]^2 (built here, not by the
// scene's meshes, so the test does not depend on them).
Mesh test_plane(int n) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      m.positions.emplace_back(-1.0 + 2.0 * i / n, -1.0 + 2.0 * j / n, 0.0);
      m.normals.emplace_back(0, 0, 1);
      m.uvs.emplace_back(double(i) / n, double(j) / n);
    }
  const std::uint32_t r = std::uint32_t(n + 1);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = std::uint32_t(j) * r + std::uint32_t(i);
      m.triangles.push_back({a, a + 1, a + r + 1});
      m.triangles.push_back({a, a + r + 1, a + r});
    }
  return m;
}

// The regular octahedron, closed, with shared vertices, outward ccw faces, spherical uvs.
Mesh octahedron() {
  Mesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const glm::dvec3& p : m.positions) {
    m.normals.push_back(p);
    m.uvs.emplace_back(0.5 + std::atan2(p.z, p.x) / (2 * M_PI), 0.5 + std::asin(p.y) / M_PI);
  }
  m.triangles = {{0, 2, 4}, {4, 2, 1}, {1, 2, 5}, {5, 2, 0},
                 {4, 3, 0}, {1, 3, 4}, {5, 3, 1}, {0, 3, 5}};
  return m;
}

using Edge = std::pair<std::uint32_t, std::uint32_t>;
// Directed edge -> count.
std::map<Edge, int> directed_edges(const Mesh& m) {
  std::map<Edge, int> e;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      ++e[{t[k], t[(k + 1) % 3]}];
  return e;
}
std::size_t undirected_edge_count(const Mesh& m) {
  std::set<Edge> e;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      e.insert(std::minmax(t[k], t[(k + 1) % 3]));
  return e.size();
}

TEST(Displace, FlatPlaneConstantHeightMovesByScaleTimesHeight) {
  const Mesh m = test_plane(3);
  for (int level : {0, 1, 2}) {
    DisplaceStats st;
    const Mesh d = displace(m, HeightMap::constant(0.25f), level, 2.0, &st);
    ASSERT_EQ(d.positions.size(), d.uvs.size());
    for (std::size_t v = 0; v < d.positions.size(); ++v) {
      EXPECT_EQ(d.positions[v].z, 0.5) << v;  // 0 + 2 * 0.25, exact in binary
      // x, y stay those of the uv (the plane maps uv linearly).
      EXPECT_NEAR(d.positions[v].x, -1 + 2 * d.uvs[v].x, 1e-15);
      EXPECT_NEAR(d.positions[v].y, -1 + 2 * d.uvs[v].y, 1e-15);
      EXPECT_NEAR(d.normals[v].z, 1.0, 1e-15);
    }
    EXPECT_EQ(st.vertices_out, d.positions.size());
    EXPECT_EQ(st.triangles_out, 18u << (2 * level));
    EXPECT_EQ(st.height_samples, d.positions.size());
  }
}

// Height 0 on the left half of the map (u < 1/2), 1 on the right half: seen from the side by
// an orthographic camera, the projected bounding box of the plane grows from a line to scale
// in height; the oracle projects the expected displaced vertices in float64.
TEST(Displace, StepHeightChangesSilhouette) {
  HeightMap h;
  h.width = 8;
  h.height = 1;
  h.wrap = HeightMap::Wrap::Clamp;
  h.texels = {0, 0, 0, 0, 1, 1, 1, 1};
  const Mesh m = test_plane(4);
  const double scale = 0.5;
  const Mesh d = displace(m, h, 3, scale);
  Camera cam;
  cam.eye = {0, -5, 0};
  cam.target = {0, 0, 0};
  cam.up = {0, 0, 1};
  Projection p;
  p.kind = Projection::Kind::Ortho;
  p.left = -2;
  p.right = 2;
  p.bottom = -2;
  p.top = 2;
  p.near = 1;
  p.far = 10;
  const glm::dmat4 pv = projection_matrix(p, 1.0) * view_matrix(cam);
  auto bbox_y = [&](const Mesh& mesh) {
    double lo = 1e9, hi = -1e9;
    for (const glm::dvec3& q : mesh.positions) {
      const glm::dvec4 c = pv * glm::dvec4(q, 1);
      lo = std::min(lo, c.y / c.w);
      hi = std::max(hi, c.y / c.w);
    }
    return std::make_pair(lo, hi);
  };
  const auto before = bbox_y(m), after = bbox_y(d);
  EXPECT_NEAR(before.second - before.first, 0.0, 1e-12);
  // NDC height of the raised part: scale / ((top - bottom) / 2).
  EXPECT_NEAR(after.second - after.first, scale / 2.0, 1e-12);
  // Vertices wholly in the zero half (u <= 3.5/8: all bilinear taps 0) are not moved; those at
  // u >= 4.5/8 are moved by exactly scale.
  for (std::size_t v = 0; v < d.positions.size(); ++v) {
    if (d.uvs[v].x <= 3.5 / 8) {
      EXPECT_EQ(d.positions[v].z, 0.0);
    }
    if (d.uvs[v].x >= 4.5 / 8) {
      EXPECT_EQ(d.positions[v].z, scale);
    }
  }
  // The step tilts the normals in the ramp between them (towards -x, the low side).
  bool tilted = false;
  for (const glm::dvec3& n : d.normals)
    tilted |= n.x < -0.1;
  EXPECT_TRUE(tilted);
}

TEST(Displace, ClosedMeshStaysWatertight) {
  std::mt19937_64 rng(test::test_seed(0x5eed5));
  HeightMap h;
  h.width = 16;
  h.height = 8;
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < h.width * h.height; ++i)
    h.texels.push_back(u(rng));
  for (int level = 0; level <= 4; ++level) {
    const Mesh d = displace(octahedron(), h, level, 0.2);
    const auto e = directed_edges(d);
    // Every directed edge once, and its reverse once: each undirected edge is shared by exactly
    // two triangles of consistent winding.
    for (const auto& [edge, n] : e) {
      EXPECT_EQ(n, 1) << "level " << level;
      auto it = e.find({edge.second, edge.first});
      ASSERT_NE(it, e.end()) << "level " << level << ": open edge " << edge.first << "-"
                             << edge.second;
    }
    // Euler characteristic of a sphere.
    const long V = long(d.positions.size()), E = long(undirected_edge_count(d)),
               F = long(d.triangles.size());
    EXPECT_EQ(V - E + F, 2) << "level " << level;
  }
}

// Counts per level against the recurrence V' = V + E, E' = 2E + 3F, F' = 4F, with E counted
// from the triangles here; and the octahedron's closed forms F = 8 * 4^L, V = 2 + 4 * 4^L.
TEST(Displace, VertexCountFormulaPerLevel) {
  for (const Mesh& base : {octahedron(), test_plane(3)}) {
    std::size_t V = base.positions.size(), E = undirected_edge_count(base),
                F = base.triangles.size();
    for (int level = 1; level <= 4; ++level) {
      const std::size_t V1 = V + E, E1 = 2 * E + 3 * F, F1 = 4 * F;
      const Mesh s = subdivide(base, level);
      EXPECT_EQ(s.positions.size(), V1) << "level " << level;
      EXPECT_EQ(undirected_edge_count(s), E1) << "level " << level;
      EXPECT_EQ(s.triangles.size(), F1) << "level " << level;
      EXPECT_EQ(s.normals.size(), V1);
      EXPECT_EQ(s.uvs.size(), V1);
      V = V1;
      E = E1;
      F = F1;
    }
  }
  for (int level = 0; level <= 5; ++level) {
    const Mesh s = subdivide(octahedron(), level);
    EXPECT_EQ(s.triangles.size(), std::size_t(8) << (2 * level));
    EXPECT_EQ(s.positions.size(), 2 + (std::size_t(4) << (2 * level)));
  }
}

TEST(Displace, MidpointsInterpolateAttributes) {
  Mesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};
  m.normals = {{0, 0, 1}, {1, 0, 0}, {0, 0, 1}};
  m.uvs = {{0, 0}, {1, 0}, {0, 1}};
  m.colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
  m.triangles = {{0, 1, 2}};
  const Mesh s = subdivide(m, 1);
  ASSERT_EQ(s.positions.size(), 6u);
  ASSERT_EQ(s.triangles.size(), 4u);
  // New vertices in the order the edges are met: (0,1), (1,2), (2,0).
  EXPECT_EQ(s.positions[3], glm::dvec3(1, 0, 0));
  EXPECT_EQ(s.positions[4], glm::dvec3(1, 1, 0));
  EXPECT_EQ(s.positions[5], glm::dvec3(0, 1, 0));
  EXPECT_EQ(s.uvs[3], glm::dvec2(0.5, 0));
  EXPECT_EQ(s.uvs[4], glm::dvec2(0.5, 0.5));
  EXPECT_EQ(s.colors[3], glm::dvec4(0.5, 0.5, 0, 1));
  EXPECT_NEAR(s.normals[3].x, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(s.normals[3].z, std::sqrt(0.5), 1e-15);
  EXPECT_EQ(s.normals[5], glm::dvec3(0, 0, 1));
  // Winding kept: every child's geometric normal points to +z like the parent's.
  for (const auto& t : s.triangles) {
    const glm::dvec3 n =
        glm::cross(s.positions[t[1]] - s.positions[t[0]], s.positions[t[2]] - s.positions[t[0]]);
    EXPECT_GT(n.z, 0);
  }
}

TEST(Displace, BilinearHeightSampling) {
  HeightMap h;
  h.width = 2;
  h.height = 2;
  h.texels = {0, 1, 2, 4};  // (0,0) (1,0) / (0,1) (1,1)
  // Texel centres.
  EXPECT_EQ(h.sample({0.25, 0.25}), 0.0);
  EXPECT_EQ(h.sample({0.75, 0.25}), 1.0);
  EXPECT_EQ(h.sample({0.25, 0.75}), 2.0);
  EXPECT_EQ(h.sample({0.75, 0.75}), 4.0);
  // Centre of the four: their mean; an edge midpoint: the mean of two.
  EXPECT_EQ(h.sample({0.5, 0.5}), 7.0 / 4);
  EXPECT_EQ(h.sample({0.5, 0.25}), 0.5);
  // Repeat wraps by the period; at u = 0 the taps are texel 1 (wrapped) and texel 0.
  EXPECT_EQ(h.sample({1.25, -0.75}), 0.0);
  EXPECT_EQ(h.sample({0.0, 0.25}), 0.5);
  h.wrap = HeightMap::Wrap::Clamp;
  EXPECT_EQ(h.sample({0.0, 0.25}), 0.0);
  EXPECT_EQ(h.sample({5.0, 5.0}), 4.0);
}

// Through the texture unit: a constant texture moves the plane by scale * value / 255.
TEST(Displace, TextureConstantHeight) {
  const Texture tex =
      Texture::from_rgba8(4, 4, std::vector<Texel>(16, Texel{128, 7, 7, 255}), false, "constant");
  SamplerConfig sc;
  TextureStats ts;
  DisplaceStats ds;
  const Mesh d = displace(test_plane(2), tex, sc, 0, 2, 0.5, &ds, &ts);
  for (const glm::dvec3& p : d.positions)
    EXPECT_DOUBLE_EQ(p.z, 0.5 * (128.0 / 255.0));
  EXPECT_EQ(ts.samples, ds.height_samples);
  const Mesh g = displace(test_plane(1), tex, sc, 1, 0, 1.0);  // channel g
  for (const glm::dvec3& p : g.positions)
    EXPECT_DOUBLE_EQ(p.z, 7.0 / 255.0);
  EXPECT_THROW(displace(test_plane(1), tex, sc, 4, 0, 1.0), ConfigError);
  EXPECT_THROW(displace(test_plane(1), Texture{}, sc, 0, 0, 1.0), ConfigError);
}

// The texture unit's fixed-point bilinear filter against the double HeightMap on the same
// texels / 255: within the RGBA8 output rounding (1/2 LSB) plus the u0.8 weight quantization
// (2^-9 per weight, on differences <= 1 in two directions), bounded by 1/255 + 1/128.
TEST(Displace, TextureBilinearMatchesFloatHeightMap) {
  std::mt19937_64 rng(test::test_seed(0xd15c));
  std::uniform_int_distribution<int> u8(0, 255);
  std::vector<Texel> tx;
  HeightMap h;
  h.width = h.height = 16;
  h.wrap = HeightMap::Wrap::Clamp;
  for (int i = 0; i < 256; ++i) {
    const int v = u8(rng);
    tx.push_back(Texel{std::uint8_t(v), 0, 0, 255});
    h.texels.push_back(float(v) / 255.0f);
  }
  // float(v)/255 is v/255 rounded to float: off by < 2^-25, far inside the bound.
  const Texture tex = Texture::from_rgba8(16, 16, tx, false, "random");
  SamplerConfig sc;
  sc.wrap_s = sc.wrap_t = Wrap::ClampToEdge;
  sc.mag = Filter::Linear;
  const Mesh a = displace(test_plane(5), tex, sc, 0, 3, 1.0);
  const Mesh b = displace(test_plane(5), h, 3, 1.0);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  double worst = 0;
  for (std::size_t v = 0; v < a.positions.size(); ++v)
    worst = std::max(worst, std::abs(a.positions[v].z - b.positions[v].z));
  EXPECT_LE(worst, 1.0 / 255 + 1.0 / 128);
  std::printf("texture vs double bilinear: max |dz| = %.5f\n", worst);
}

TEST(Displace, BadInput) {
  Mesh m = test_plane(1);
  EXPECT_THROW(displace(m, HeightMap::constant(1), -1, 1.0), ConfigError);
  EXPECT_THROW(displace(m, HeightMap::constant(1), kMaxDisplaceLevel + 1, 1.0), ConfigError);
  EXPECT_THROW(displace(m, HeightMap{}, 1, 1.0), ConfigError);
  EXPECT_THROW(displace(m, HeightMap::constant(1), 1, NAN), ConfigError);
  Mesh no_uv = m;
  no_uv.uvs.clear();
  EXPECT_THROW(displace(no_uv, HeightMap::constant(1), 1, 1.0), ConfigError);
  Mesh bad = m;
  bad.triangles.push_back({0, 1, 99});
  EXPECT_THROW(subdivide(bad, 1), ConfigError);
  // Without normals the direction comes from the area-weighted vertex normals.
  Mesh nonormal = m;
  nonormal.normals.clear();
  const Mesh d = displace(nonormal, HeightMap::constant(1), 1, 0.5);
  for (const glm::dvec3& p : d.positions)
    EXPECT_NEAR(p.z, 0.5, 1e-15);
}

}  // namespace
}  // namespace fxr
