// Tests of the vertex-stage matrices (scene.hpp): the seed's camera frame against hand
// derivations, the seed's frustum matrix entry by entry, perspective / ortho / zero_to_one
// projections of known points, and the Euler order of object transforms. Expected values are
// worked out by hand in the comments, never taken from the code.
#include <gtest/gtest.h>

#include <cmath>

#include "fxr/scene/scene.hpp"

namespace fxr {
namespace {

constexpr double kTol = 1e-12;

// Row r, column c of a glm (column-major) matrix.
double at(const glm::dmat4& m, int r, int c) {
  return m[c][r];
}

void expect_point(const glm::dmat4& m, glm::dvec4 p, glm::dvec3 ndc, double tol = kTol) {
  const glm::dvec4 q = m * p;
  EXPECT_NEAR(q.x / q.w, ndc.x, tol);
  EXPECT_NEAR(q.y / q.w, ndc.y, tol);
  EXPECT_NEAR(q.z / q.w, ndc.z, tol);
}

TEST(ViewMatrix, DefaultCameraIsATranslation) {
  // eye (0,0,5), target 0, up y: w = (0,0,1), u = y x z = (1,0,0), v = w x u = (0,1,0).
  const glm::dmat4 v = view_matrix(Camera{});
  const double want[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, -5}, {0, 0, 0, 1}};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(at(v, r, c), want[r][c], kTol) << r << "," << c;
}

TEST(ViewMatrix, SeedFrameFromTheSide) {
  // eye (2,0,0), target 0, up y: w = (1,0,0); u = (0,1,0) x (1,0,0) = (0,0,-1);
  // v = w x u = (1,0,0) x (0,0,-1) = (0,1,0). Rows u, v, w; translation -(u.e, v.e, w.e) =
  // (0, 0, -2).
  const glm::dmat4 v = view_matrix(Camera{{2, 0, 0}, {0, 0, 0}, {0, 1, 0}});
  const double want[4][4] = {{0, 0, -1, 0}, {0, 1, 0, 0}, {1, 0, 0, -2}, {0, 0, 0, 1}};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(at(v, r, c), want[r][c], kTol) << r << "," << c;
  // The target lies straight ahead, 2 units down -z.
  const glm::dvec4 t = v * glm::dvec4(0, 0, 0, 1);
  EXPECT_NEAR(t.x, 0, kTol);
  EXPECT_NEAR(t.y, 0, kTol);
  EXPECT_NEAR(t.z, -2, kTol);
}

TEST(ViewMatrix, SeedFrameGeneral) {
  // eye (1,2,3), target (4,6,3), up z: eye - target = (-3,-4,0), |.| = 5, w = (-0.6,-0.8,0);
  // u = z x w = (0*0 - 1*(-0.8), 1*(-0.6) - 0*0, 0) = (0.8,-0.6,0) (unit);
  // v = w x u = (-0.8*0 - 0*(-0.6), 0*0.8 - (-0.6)*0, (-0.6)(-0.6) - (-0.8)(0.8)) = (0,0,1).
  // Translation: -u.e = -(0.8 - 1.2) = 0.4, -v.e = -3, -w.e = -(-0.6 - 1.6) = 2.2.
  const glm::dmat4 v = view_matrix(Camera{{1, 2, 3}, {4, 6, 3}, {0, 0, 1}});
  const double want[4][4] = {
      {0.8, -0.6, 0, 0.4}, {0, 0, 1, -3}, {-0.6, -0.8, 0, 2.2}, {0, 0, 0, 1}};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(at(v, r, c), want[r][c], kTol) << r << "," << c;
}

TEST(ProjectionMatrix, SeedFrustumEntries) {
  // l=-2, r=1, b=-1, t=3, n=1, f=10:
  // 2n/(r-l) = 2/3, (r+l)/(r-l) = -1/3, 2n/(t-b) = 1/2, (t+b)/(t-b) = 1/2,
  // -(f+n)/(f-n) = -11/9, -2fn/(f-n) = -20/9, row 3 = (0, 0, -1, 0).
  Projection p;
  p.kind = Projection::Kind::Frustum;
  p.left = -2, p.right = 1, p.bottom = -1, p.top = 3, p.near = 1, p.far = 10;
  const glm::dmat4 m = projection_matrix(p, 99.0);  // aspect is unused by a frustum
  const double want[4][4] = {
      {2.0 / 3, 0, -1.0 / 3, 0}, {0, 0.5, 0.5, 0}, {0, 0, -11.0 / 9, -20.0 / 9}, {0, 0, -1, 0}};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(at(m, r, c), want[r][c], kTol) << r << "," << c;
}

TEST(ProjectionMatrix, FrustumCornersMapToTheNdcCube) {
  Projection p;
  p.kind = Projection::Kind::Frustum;
  p.left = -2, p.right = 1, p.bottom = -1, p.top = 3, p.near = 1, p.far = 10;
  const glm::dmat4 gl = projection_matrix(p, 1.0);
  expect_point(gl, {1, 3, -1, 1}, {1, 1, -1});        // (r, t, -n)
  expect_point(gl, {-2, -1, -1, 1}, {-1, -1, -1});    // (l, b, -n)
  expect_point(gl, {-20, -10, -10, 1}, {-1, -1, 1});  // (l f/n, b f/n, -f)
  const glm::dmat4 zo = projection_matrix(p, 1.0, ClipDepth::ZeroToOne);
  expect_point(zo, {1, 3, -1, 1}, {1, 1, 0});
  expect_point(zo, {10, 30, -10, 1}, {1, 1, 1});
  // (0, 0, -2): x_c = (r+l)/(r-l) * z = 2/3, y_c = (t+b)/(t-b) * z = -1, w = 2, so x_n = 1/3,
  // y_n = -1/2; GL z_c = (-11/9)(-2) - 20/9 = 2/9, z_n = 1/9; Vulkan z_c = (-10/9)(-2) - 10/9 =
  // 10/9, z_n = 5/9.
  expect_point(gl, {0, 0, -2, 1}, {1.0 / 3, -0.5, 1.0 / 9});
  expect_point(zo, {0, 0, -2, 1}, {1.0 / 3, -0.5, 5.0 / 9});
}

TEST(ProjectionMatrix, PerspectiveByFieldOfView) {
  // fovy 90: cot(45) = 1; aspect 2. Clip x = x / 2, y = y, w = -z.
  Projection p;
  p.fovy_deg = 90, p.near = 1, p.far = 3;
  const glm::dmat4 m = projection_matrix(p, 2.0);
  EXPECT_NEAR(at(m, 0, 0), 0.5, kTol);
  EXPECT_NEAR(at(m, 1, 1), 1.0, kTol);
  EXPECT_NEAR(at(m, 0, 2), 0.0, kTol);
  EXPECT_NEAR(at(m, 2, 2), -2.0, kTol);  // -(3+1)/(3-1)
  EXPECT_NEAR(at(m, 2, 3), -3.0, kTol);  // -2*3*1/2
  EXPECT_NEAR(at(m, 3, 2), -1.0, kTol);
  expect_point(m, {2, 1, -1, 1}, {1, 1, -1});     // top-right corner of the near plane
  expect_point(m, {-6, -3, -3, 1}, {-1, -1, 1});  // bottom-left of the far plane
  // An explicit aspect overrides the viewport's.
  p.aspect = 1.0;
  expect_point(projection_matrix(p, 2.0), {1, 1, -1, 1}, {1, 1, -1});
}

TEST(ProjectionMatrix, Ortho) {
  // l=-4, r=2, b=-1, t=1, n=-1, f=5: x_n = (2x + 2)/6, y_n = y, z_n = (-2z - 4)/6 (GL),
  // z_n = (-z + 1)/6 (zero_to_one).
  Projection p;
  p.kind = Projection::Kind::Ortho;
  p.left = -4, p.right = 2, p.bottom = -1, p.top = 1, p.near = -1, p.far = 5;
  const glm::dmat4 gl = projection_matrix(p, 1.0);
  expect_point(gl, {-4, -1, 1, 1}, {-1, -1, -1});
  expect_point(gl, {2, 1, -5, 1}, {1, 1, 1});
  expect_point(gl, {0.5, 0.25, -2, 1}, {0.5, 0.25, 0});
  EXPECT_NEAR(at(gl, 3, 3), 1.0, kTol);
  const glm::dmat4 zo = projection_matrix(p, 1.0, ClipDepth::ZeroToOne);
  expect_point(zo, {-4, -1, 1, 1}, {-1, -1, 0});
  expect_point(zo, {2, 1, -5, 1}, {1, 1, 1});
  expect_point(zo, {0, 0, -2, 1}, {1.0 / 3, 0, 0.5});
}

TEST(ModelMatrix, EulerOrderIsZYX) {
  // rotate_deg (90, 90, 0): x first: (0,1,0) -> (0,0,1); then y by 90 ((x,y,z) -> (z,y,-x)):
  // (0,0,1) -> (1,0,0). Then translate (1,2,3): (2,2,3). Scale 2 first: the same point scaled.
  const glm::dmat4 m = model_matrix({1, 2, 3}, {90, 90, 0}, {2, 2, 2});
  const glm::dvec4 q = m * glm::dvec4(0, 0.5, 0, 1);
  EXPECT_NEAR(q.x, 2, kTol);
  EXPECT_NEAR(q.y, 2, kTol);
  EXPECT_NEAR(q.z, 3, kTol);
  // z by 90 maps x to y; with x by 90 before it: (1,0,0) is unchanged by x, then -> (0,1,0).
  const glm::dvec4 r = model_matrix({0, 0, 0}, {90, 0, 90}, {1, 1, 1}) * glm::dvec4(1, 0, 0, 1);
  EXPECT_NEAR(r.x, 0, kTol);
  EXPECT_NEAR(r.y, 1, kTol);
  EXPECT_NEAR(r.z, 0, kTol);
  // 30 degrees about z: (1,0,0) -> (cos 30, sin 30, 0) = (sqrt(3)/2, 1/2, 0).
  const glm::dvec4 s = model_matrix({0, 0, 0}, {0, 0, 30}, {1, 1, 1}) * glm::dvec4(1, 0, 0, 1);
  EXPECT_NEAR(s.x, std::sqrt(3.0) / 2, kTol);
  EXPECT_NEAR(s.y, 0.5, kTol);
  // Non-uniform scale is applied before rotation: (1,1,0) scaled (3,1,1) = (3,1,0), then z by
  // 90: (-1,3,0).
  const glm::dvec4 u = model_matrix({0, 0, 0}, {0, 0, 90}, {3, 1, 1}) * glm::dvec4(1, 1, 0, 1);
  EXPECT_EQ(u.x, -1.0);  // multiples of 90 degrees are exact
  EXPECT_EQ(u.y, 3.0);
}

}  // namespace
}  // namespace fxr
