// Tests of the built-in meshes and the OBJ loader: vertex and triangle counts from the closed
// formulas, documented vertex order, closedness (every edge used once in each direction),
// outward-facing counter-clockwise triangles and unit normals, and OBJ files written here.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

#include "fxr/scene/scene.hpp"
#include "scene_test_util.hpp"

namespace fxr {
namespace {

using test::TempDir;

glm::dvec3 geometric_normal(const Mesh& m, const std::array<std::uint32_t, 3>& t) {
  const glm::dvec3 p0 = m.positions[t[0]], p1 = m.positions[t[1]], p2 = m.positions[t[2]];
  return glm::cross(p1 - p0, p2 - p0);
}

// Every directed edge, keyed by its end positions rounded to 1e-9 (the cube repeats corners
// per face), must appear exactly once and its reverse exactly once.
void expect_closed(const Mesh& m) {
  using Key = std::tuple<long long, long long, long long>;
  auto key = [](const glm::dvec3& p) {
    return Key{std::llround(p.x * 1e9), std::llround(p.y * 1e9), std::llround(p.z * 1e9)};
  };
  std::map<std::pair<Key, Key>, int> edges;
  for (const auto& t : m.triangles)
    for (int i = 0; i < 3; ++i)
      ++edges[{key(m.positions[t[i]]), key(m.positions[t[(i + 1) % 3]])}];
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1) << "edge used twice in one direction";
    const auto rev = edges.find({e.second, e.first});
    EXPECT_TRUE(rev != edges.end() && rev->second == 1) << "open edge";
  }
}

// Closed meshes around the origin: each triangle's ccw normal points away from the origin and
// agrees with its vertex normals; normals are unit length; no triangle is degenerate.
void expect_outward(const Mesh& m) {
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (const auto& n : m.normals)
    EXPECT_NEAR(glm::length(n), 1.0, 1e-12);
  for (const auto& t : m.triangles) {
    const glm::dvec3 g = geometric_normal(m, t);
    ASSERT_GT(glm::length(g), 1e-9);
    const glm::dvec3 c = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0;
    EXPECT_GT(glm::dot(g, c), 0);
    for (std::uint32_t v : t)
      EXPECT_GT(glm::dot(g, m.normals[v]), 0);
  }
}

TEST(Meshes, PlaneCountsOrderAndFacing) {
  for (int n : {1, 2, 5}) {
    const Mesh m = make_plane(n);
    EXPECT_EQ(m.positions.size(), std::size_t((n + 1) * (n + 1)));
    EXPECT_EQ(m.triangles.size(), std::size_t(2 * n * n));
    for (const auto& t : m.triangles)
      EXPECT_GT(geometric_normal(m, t).z, 0);  // ccw from +z
    for (const auto& nn : m.normals)
      EXPECT_EQ(nn, glm::dvec3(0, 0, 1));
  }
  // Rows of increasing y, x increasing within a row.
  const Mesh m = make_plane(2);
  EXPECT_EQ(m.positions[0], glm::dvec3(-1, -1, 0));
  EXPECT_EQ(m.positions[2], glm::dvec3(1, -1, 0));
  EXPECT_EQ(m.positions[3], glm::dvec3(-1, 0, 0));
  EXPECT_EQ(m.positions[8], glm::dvec3(1, 1, 0));
}

TEST(Meshes, GridIsAFloorFacingUp) {
  const Mesh m = make_grid(3, 2);
  EXPECT_EQ(m.positions.size(), 12u);
  EXPECT_EQ(m.triangles.size(), 12u);
  for (const auto& t : m.triangles)
    EXPECT_GT(geometric_normal(m, t).y, 0);  // ccw from +y
  // Rows of increasing z, x increasing within a row.
  EXPECT_EQ(m.positions[0], glm::dvec3(-1, 0, -1));
  EXPECT_EQ(m.positions[3], glm::dvec3(1, 0, -1));
  EXPECT_EQ(m.positions[4], glm::dvec3(-1, 0, 0));
  EXPECT_EQ(m.positions[11], glm::dvec3(1, 0, 1));
  double area = 0;
  for (const auto& t : m.triangles)
    area += glm::length(geometric_normal(m, t)) / 2;
  EXPECT_NEAR(area, 4.0, 1e-12);
}

TEST(Meshes, CubeIsClosedAndOutward) {
  const Mesh m = make_cube();
  EXPECT_EQ(m.positions.size(), 24u);
  EXPECT_EQ(m.triangles.size(), 12u);
  for (const auto& p : m.positions)
    for (int i = 0; i < 3; ++i)
      EXPECT_EQ(std::abs(p[i]), 1.0);
  expect_closed(m);
  expect_outward(m);
  // Each face normal is axis-aligned and every axis direction is used twice (two triangles).
  std::map<std::tuple<int, int, int>, int> dirs;
  for (const auto& t : m.triangles) {
    const glm::dvec3 g = glm::normalize(geometric_normal(m, t));
    ++dirs[{int(std::lround(g.x)), int(std::lround(g.y)), int(std::lround(g.z))}];
  }
  EXPECT_EQ(dirs.size(), 6u);
  for (const auto& [d, n] : dirs)
    EXPECT_EQ(n, 2);
}

TEST(Meshes, UvSphereCountsClosedOutward) {
  for (auto [slices, stacks] : {std::pair{3, 2}, std::pair{8, 5}, std::pair{32, 16}}) {
    SCOPED_TRACE(std::to_string(slices) + "x" + std::to_string(stacks));
    const Mesh m = make_uv_sphere(slices, stacks);
    EXPECT_EQ(m.positions.size(), std::size_t(2 + slices * (stacks - 1)));
    EXPECT_EQ(m.triangles.size(), std::size_t(2 * slices * (stacks - 1)));
    for (const auto& p : m.positions)
      EXPECT_NEAR(glm::length(p), 1.0, 1e-12);
    EXPECT_EQ(m.positions.front(), glm::dvec3(0, 1, 0));
    EXPECT_EQ(m.positions.back(), glm::dvec3(0, -1, 0));
    expect_closed(m);
    expect_outward(m);
  }
}

TEST(Meshes, ObjWithNormalsAndAQuad) {
  TempDir d;
  const std::string path = d.write("square.obj", R"(# a quad (split in two) and a triangle
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
vn 0 0 1
vn 0 -1 0
f 1//1 2//1 3//1 4//1
f 1//2 2//2 5//2
)");
  const Mesh m = load_obj(path);
  EXPECT_EQ(m.triangles.size(), 3u);
  // (position, normal) pairs: 1/1 2/1 3/1 4/1 1/2 2/2 5/2.
  EXPECT_EQ(m.positions.size(), 7u);
  ASSERT_EQ(m.normals.size(), 7u);
  EXPECT_EQ(m.positions[m.triangles[2][2]], glm::dvec3(0, 0, 1));
  EXPECT_EQ(m.normals[m.triangles[2][0]], glm::dvec3(0, -1, 0));
  for (int t = 0; t < 2; ++t)
    EXPECT_GT(geometric_normal(m, m.triangles[t]).z, 0);
}

TEST(Meshes, ObjWithoutNormalsUsesFaceNormals) {
  TempDir d;
  const Mesh m =
      load_obj(d.write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n"));
  EXPECT_EQ(m.positions.size(), 4u);  // shared vertices stay shared
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_TRUE(m.normals.empty());
  // Some corners without normals: all normals dropped.
  const Mesh mixed = load_obj(
      d.write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1 3 2\n"));
  EXPECT_TRUE(mixed.normals.empty());
  EXPECT_EQ(mixed.positions.size(), 3u);
}

TEST(Meshes, ObjErrorsNameTheFile) {
  TempDir d;
  const std::string missing = (d.path() / "nope.obj").string();
  try {
    load_obj(missing);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string bad = d.write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  try {
    load_obj(bad);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  const std::string empty = d.write("empty.obj", "v 0 0 0\n");
  try {
    load_obj(empty);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("has no faces"), std::string::npos) << e.what();
  }
}

TEST(Meshes, ObjThroughASceneIsRelativeToTheSceneFile) {
  TempDir d;
  std::filesystem::create_directories(d.path() / "sub" / "meshes");
  d.write("sub/meshes/t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string scene = d.write("sub/s.json", R"({"objects": [
  {"type": "obj", "file": "meshes/t.obj", "vertex_colors": [[1,0,0],[0,1,0],[0,0,1,0.5]]}]})");
  const Scene s = load_scene(scene);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].mesh.triangles.size(), 1u);
  ASSERT_EQ(s.objects[0].mesh.colors.size(), 3u);
  EXPECT_EQ(s.objects[0].mesh.colors[2], glm::dvec4(0, 0, 1, 0.5));
  EXPECT_EQ(s.objects[0].mesh.colors[0], glm::dvec4(1, 0, 0, 1));
}

}  // namespace
}  // namespace fxr
