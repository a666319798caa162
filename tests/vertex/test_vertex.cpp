// Tests of the FP32 vertex stage: clip positions against a hand derivation and against the
// double product P*V*M*p, the lighting formula c = k (a + (1 - a) max(N.L, 0)) * light with
// values worked out by hand (normal matrix under non-uniform and mirror scale, face normals),
// flat colour rounding (round half to even), unlit colours, ids and counters.
#include <gtest/gtest.h>

#include <cmath>

#include "fxr/vertex/vertex.hpp"

namespace fxr {
namespace {

Object make_object(Mesh mesh, Shading shading = Shading::Gouraud) {
  Object o;
  o.mesh = std::move(mesh);
  o.shading = shading;
  return o;
}

// One triangle in z = 0, counter-clockwise seen from +z.
Mesh one_triangle(bool with_normals = false) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  if (with_normals) m.normals.assign(3, {0, 0, 1});
  m.triangles = {{0, 1, 2}};
  return m;
}

Scene lit_scene(glm::dvec3 direction, double ambient, glm::dvec3 color = {1, 1, 1}) {
  Scene s;
  s.light = Light{direction, color, ambient};
  return s;
}

TEST(VertexStage, ClipPositionByHand) {
  // Camera at (0,0,5) looking at the origin; frustum l=b=-1, r=t=1, n=1, f=10. The quad is
  // scaled by 0.5 and moved to (0.5, 0.25, -1). Its corner (-1,-1,0) is at world
  // (0, -0.25, -1), eye (0, -0.25, -6); clip x = 0, y = -0.25, z = -11/9 * -6 - 20/9 = 46/9,
  // w = 6. Corner (1,1,0): world (1, 0.75, -1), eye (1, 0.75, -6), clip (1, 0.75, 46/9, 6).
  Scene s;
  s.projection.kind = Projection::Kind::Frustum;
  s.projection.left = -1, s.projection.right = 1, s.projection.bottom = -1, s.projection.top = 1;
  s.projection.near = 1, s.projection.far = 10;
  Object o = make_object(make_plane(1));
  o.model = model_matrix({0.5, 0.25, -1}, {0, 0, 0}, {0.5, 0.5, 0.5});
  s.objects.push_back(o);
  VertexStats st;
  const auto tris = run_vertex_stage(s, st);
  ASSERT_EQ(tris.size(), 2u);
  // make_plane(1): vertex 0 = (-1,-1), 3 = (1,1); triangle 0 = (0, 1, 3).
  const auto& v0 = tris[0].v[0].pos;
  EXPECT_NEAR(v0[0], 0.0f, 1e-6);
  EXPECT_NEAR(v0[1], -0.25f, 1e-6);
  EXPECT_NEAR(v0[2], 46.0f / 9, 1e-5);
  EXPECT_NEAR(v0[3], 6.0f, 1e-6);
  const auto& v2 = tris[0].v[2].pos;
  EXPECT_NEAR(v2[0], 1.0f, 1e-6);
  EXPECT_NEAR(v2[1], 0.75f, 1e-6);
  EXPECT_NEAR(v2[2], 46.0f / 9, 1e-5);
  EXPECT_NEAR(v2[3], 6.0f, 1e-6);
}

TEST(VertexStage, ClipPositionMatchesTheDoubleProduct) {
  Scene s;
  s.camera = Camera{{3, 2, 6}, {0, 0.5, 0}, {0, 1, 0}};
  s.projection.fovy_deg = 50, s.projection.near = 0.5, s.projection.far = 30;
  s.viewport = Rect{0, 0, 300, 200};
  Object o = make_object(make_uv_sphere(9, 5));
  o.model = model_matrix({0.3, -0.2, 0.1}, {10, 25, 40}, {1.5, 0.7, 1.1});
  s.objects.push_back(o);
  VertexStats st;
  const auto tris = run_vertex_stage(s, st);
  const glm::dmat4 mvp = projection_matrix(s.projection, 1.5) * view_matrix(s.camera) * o.model;
  std::size_t k = 0;
  for (const auto& t : o.mesh.triangles) {
    for (int c = 0; c < 3; ++c) {
      const glm::dvec4 want = mvp * glm::dvec4(o.mesh.positions[t[c]], 1.0);
      for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(tris[k].v[c].pos[i], want[i], 1e-5 * (1 + std::abs(want[i])));
    }
    ++k;
  }
}

TEST(VertexStage, GouraudLightingFormula) {
  // Normal +z. Light travelling along -z: L = +z, N.L = 1, c = k * light.
  // Light travelling along (0,-1,-1): L = (0,1,1)/sqrt2, N.L = 1/sqrt2,
  // c = k * (0.2 + 0.8/sqrt2) * light.
  const glm::dvec4 k{0.5, 0.25, 1.0, 0.75};
  for (auto [dir, f] : {std::pair{glm::dvec3(0, 0, -1), 1.0},
                        std::pair{glm::dvec3(0, -1, -1), 0.2 + 0.8 / std::sqrt(2.0)},
                        std::pair{glm::dvec3(0, 0, 1), 0.2}}) {  // from behind: ambient only
    Scene s = lit_scene(dir, 0.2, {1.0, 0.5, 0.8});
    Object o = make_object(one_triangle(true));
    o.color = k;
    s.objects.push_back(o);
    VertexStats st;
    const auto tris = run_vertex_stage(s, st);
    ASSERT_EQ(tris.size(), 1u);
    EXPECT_EQ(tris[0].num_attributes, 4);
    for (const auto& v : tris[0].v) {
      EXPECT_NEAR(v.attr[0], 0.5 * f * 1.0, 1e-6);
      EXPECT_NEAR(v.attr[1], 0.25 * f * 0.5, 1e-6);
      EXPECT_NEAR(v.attr[2], 1.0 * f * 0.8, 1e-6);
      EXPECT_EQ(v.attr[3], 0.75f);  // alpha = k.a, unlit
    }
  }
}

TEST(VertexStage, NormalMatrixIsTheInverseTranspose) {
  // Normal (1,1,0)/sqrt2 under scale (2,1,1): M^-T n ~ (1/2, 1, 0), i.e. (1,2,0)/sqrt5.
  // Light towards (1,2,0): N.L = 1, so c = k. (Transforming n by M would give (2,1,0)/sqrt5
  // and N.L = 4/5.)
  Scene s = lit_scene({-1, -2, 0}, 0.0);
  Mesh m = one_triangle();
  m.normals.assign(3, glm::normalize(glm::dvec3(1, 1, 0)));
  Object o = make_object(m);
  o.model = model_matrix({0, 0, 0}, {0, 0, 0}, {2, 1, 1});
  s.objects.push_back(o);
  VertexStats st;
  const auto tris = run_vertex_stage(s, st);
  for (const auto& v : tris[0].v)
    EXPECT_NEAR(v.attr[0], 1.0, 1e-6);
}

TEST(VertexStage, FaceNormalWhenTheMeshHasNone) {
  // Counter-clockwise in z = 0: face normal +z. Lit from +z: full; reversed winding: -z, dark.
  for (bool reversed : {false, true}) {
    Scene s = lit_scene({0, 0, -1}, 0.25);
    Mesh m = one_triangle();
    if (reversed) m.triangles = {{0, 2, 1}};
    s.objects.push_back(make_object(m));
    VertexStats st;
    const auto tris = run_vertex_stage(s, st);
    for (const auto& v : tris[0].v)
      EXPECT_NEAR(v.attr[1], reversed ? 0.25 : 1.0, 1e-6);
  }
}

TEST(VertexStage, FlatShadingOnceFromTheFaceNormal) {
  // Light travelling along +x over a +z face: N.L = 0, c = k * ambient = 0.5 -> 127.5 -> 128
  // (half to even). Vertex normals are ignored by flat shading.
  Scene s = lit_scene({1, 0, 0}, 0.5);
  Object o = make_object(one_triangle(true), Shading::Flat);
  o.mesh.normals.assign(3, {-1, 0, 0});  // would give N.L = 1
  s.objects.push_back(o);
  VertexStats st;
  const auto tris = run_vertex_stage(s, st);
  ASSERT_EQ(tris.size(), 1u);
  EXPECT_EQ(tris[0].num_attributes, 0);
  EXPECT_EQ(tris[0].flat_rgba, (std::array<std::uint8_t, 4>{128, 128, 128, 255}));
}

TEST(VertexStage, MirroredObjectKeepsOutwardNormals) {
  // Scale (-1,1,1) moves the cube's +x face to x = -1 with outward normal -x (the normal matrix
  // diag(-1,1,1) maps +x to -x). Light travelling along +x hits it: N.L = 1 -> 255.
  Scene s = lit_scene({1, 0, 0}, 0.0);
  Object o = make_object(make_cube(), Shading::Flat);
  o.model = model_matrix({0, 0, 0}, {0, 0, 0}, {-1, 1, 1});
  s.objects.push_back(o);
  VertexStats st;
  const auto tris = run_vertex_stage(s, st);
  ASSERT_EQ(tris.size(), 12u);
  // make_cube's first face is +x (triangles 0 and 1), its second -x (triangles 2 and 3).
  EXPECT_EQ(tris[0].flat_rgba[0], 255);
  EXPECT_EQ(tris[1].flat_rgba[0], 255);
  EXPECT_EQ(tris[2].flat_rgba[0], 0);
}

// A float a with a * 255 == target exactly in FP32 (searched near target / 255).
float float_with_product(float target) {
  float a = target / 255.0f;
  for (int i = 0; i < 64; ++i) {
    for (float c : {a, std::nextafter(a, 0.0f), std::nextafter(a, 1.0f)})
      if (c * 255.0f == target) return c;
    a = std::nextafter(a, (a * 255.0f < target) ? 1.0f : 0.0f);
  }
  return -1;
}

TEST(VertexStage, FlatColourRoundsHalfToEven) {
  // Alpha is k.a unlit; choose k.a so that k.a * 255 is exactly x.5 in FP32.
  struct Case {
    float product;
    int want;
  };
  for (const Case c : {Case{126.5f, 126}, Case{127.5f, 128}, Case{253.5f, 254}, Case{0.5f, 0},
                       Case{1.5f, 2}, Case{254.5f, 254}}) {
    const float a = float_with_product(c.product);
    ASSERT_GT(a, 0) << "no float with product " << c.product;
    Scene s;
    Object o = make_object(one_triangle(), Shading::Flat);
    o.color = {1.0, 0.0, 2.0, double(a)};  // red and blue also check the clamp to [0, 1]
    s.objects.push_back(o);
    VertexStats st;
    const auto tris = run_vertex_stage(s, st);
    EXPECT_EQ(tris[0].flat_rgba[3], c.want) << c.product;
    EXPECT_EQ(tris[0].flat_rgba[0], 255);
    EXPECT_EQ(tris[0].flat_rgba[1], 0);
    EXPECT_EQ(tris[0].flat_rgba[2], 255);
  }
}

TEST(VertexStage, UnlitColoursAreVertexOrObjectColours) {
  Scene s;
  Object g = make_object(one_triangle());
  g.mesh.colors = {{1, 0, 0, 1}, {0, 1, 0, 0.5}, {0, 0, 1, 0.25}};
  g.color = {0.3, 0.3, 0.3, 1};  // ignored: the mesh has vertex colours
  s.objects.push_back(g);
  Object f = make_object(one_triangle(), Shading::Flat);
  f.mesh.colors = {{0, 0, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}};  // the first vertex provokes
  s.objects.push_back(f);
  Object plain = make_object(one_triangle());
  plain.color = {0.25, 0.5, 0.75, 1};
  s.objects.push_back(plain);
  VertexStats st;
  const auto tris = run_vertex_stage(s, st);
  ASSERT_EQ(tris.size(), 3u);
  EXPECT_EQ(tris[0].v[1].attr[1], 1.0f);
  EXPECT_EQ(tris[0].v[1].attr[3], 0.5f);
  EXPECT_EQ(tris[0].v[2].attr[2], 1.0f);
  EXPECT_EQ(tris[0].v[2].attr[3], 0.25f);
  EXPECT_EQ(tris[1].flat_rgba, (std::array<std::uint8_t, 4>{0, 0, 255, 255}));
  for (const auto& v : tris[2].v) {
    EXPECT_EQ(v.attr[0], 0.25f);
    EXPECT_EQ(v.attr[1], 0.5f);
    EXPECT_EQ(v.attr[2], 0.75f);
  }
}

TEST(VertexStage, DegenerateFaceGetsAmbientOnly) {
  Scene s = lit_scene({0, 0, -1}, 0.3);
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};  // collinear: zero face normal
  m.triangles = {{0, 1, 2}};
  s.objects.push_back(make_object(m));
  VertexStats st;
  const auto tris = run_vertex_stage(s, st);
  for (const auto& v : tris[0].v)
    EXPECT_NEAR(v.attr[0], 0.3, 1e-7);
}

TEST(VertexStage, IdsAndCounters) {
  Scene s;
  s.objects.push_back(make_object(make_cube()));
  s.objects.push_back(make_object(make_uv_sphere(6, 4)));
  VertexStats st;
  const auto tris = run_vertex_stage(s, st);
  ASSERT_EQ(tris.size(), 12u + 2 * 6 * 3);
  for (std::size_t i = 0; i < tris.size(); ++i)
    EXPECT_EQ(tris[i].id, i);
  EXPECT_EQ(st.vertices, 24u + 2 + 6 * 3);
  EXPECT_EQ(st.triangles, tris.size());
  VertexStats sum = st;
  sum += st;
  EXPECT_EQ(sum.vertices, 2 * st.vertices);
  EXPECT_EQ(sum.triangles, 2 * st.triangles);
}

TEST(VertexStage, BadMeshIndexIsAnError) {
  Scene s;
  Mesh m = one_triangle();
  m.triangles = {{0, 1, 7}};
  s.objects.push_back(make_object(m));
  VertexStats st;
  EXPECT_THROW(run_vertex_stage(s, st), ConfigError);
}

}  // namespace
}  // namespace fxr
