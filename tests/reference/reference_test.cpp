// The float64 reference renderer on scenes whose result is known by hand: coverage of a triangle
// under every tie rule (pixel sets derived as integer inequalities), depth against the plane
// formula, a perspective quad whose colour and depth are known in closed form, lighting by the
// formula, near/far clipping, the depth test, scissor and culling; and random perspective
// triangles against an independent ray-casting oracle in eye space; raw triangle lists
// (render_reference_triangles) in window and clip space.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>

#include "common/seed.hpp"
#include "fxr/reference/reference.hpp"

namespace fxr {
namespace {

Scene base_scene(int w, int h) {
  Scene s;
  s.width = w;
  s.height = h;
  s.viewport = {0, 0, w, h};
  s.clear_color = {0, 0, 0, 1};
  s.clear_depth = 1.0;
  s.light.reset();
  s.objects.clear();
  return s;
}

// With identity view and projection, clip space is world space (w = 1): a point at window
// (wx, wy) in a W x H viewport at the origin has x = 2 wx / W - 1.
glm::dvec3 at_window(double wx, double wy, double z, int W, int H) {
  return {2 * wx / W - 1, 2 * wy / H - 1, z};
}

Object triangle_object(const std::array<glm::dvec3, 3>& p, glm::dvec4 color = {1, 1, 1, 1}) {
  Object o;
  o.name = "tri";
  o.mesh.positions = {p[0], p[1], p[2]};
  o.mesh.triangles = {{0, 1, 2}};
  o.color = color;
  return o;
}

const ReferenceMatrices kIdentity{};

// The hand-made frustum matrix (OpenGL glFrustum, NDC z in [-1, 1]).
glm::dmat4 frustum(double l, double r, double b, double t, double n, double f) {
  glm::dmat4 m(0.0);
  m[0][0] = 2 * n / (r - l);
  m[2][0] = (r + l) / (r - l);
  m[1][1] = 2 * n / (t - b);
  m[2][1] = (t + b) / (t - b);
  m[2][2] = -(f + n) / (f - n);
  m[3][2] = -2 * f * n / (f - n);
  m[2][3] = -1;
  return m;
}

using PixelSet = std::function<bool(int, int)>;

void expect_coverage(const ReferenceImage& img, const PixelSet& expected, int expected_count,
                     const char* what) {
  int count = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const bool e = expected(x, y);
      count += e;
      EXPECT_EQ(img.fragments[img.index(x, y)], e ? 1u : 0u) << what << " pixel " << x << "," << y;
      EXPECT_EQ(img.written[img.index(x, y)], e ? 1 : 0) << what << " pixel " << x << "," << y;
    }
  }
  EXPECT_EQ(count, expected_count) << what << ": the hand count and the inequalities disagree";
}

// The triangle with window vertices (1.5, 1.5), (6.5, 1.5), (1.5, 6.5) in an 8x8 viewport: pixel
// centres (i + 1/2, j + 1/2) lie on its left edge for i = 1, on its bottom edge for j = 1 and on
// its hypotenuse for i + j = 7. The pixel sets under each rule follow by hand.
struct TieCase {
  TieRule rule;
  PixelSet set;
  int count;
};

TEST(ReferenceCoverage, TieRulesOnATriangleWithCentresOnEveryEdge) {
  const std::vector<TieCase> cases = {
      // left + bottom inclusive, hypotenuse (a right/top edge) exclusive: 5+4+3+2+1
      {TieRule::TopLeft, [](int i, int j) { return i >= 1 && j >= 1 && i + j <= 6; }, 15},
      {TieRule::AllInclusive, [](int i, int j) { return i >= 1 && j >= 1 && i + j <= 7; }, 21},
      {TieRule::AllExclusive, [](int i, int j) { return i >= 2 && j >= 2 && i + j <= 6; }, 6},
      // right (the hypotenuse) + top inclusive: 4+3+2+1
      {TieRule::BottomRight, [](int i, int j) { return i >= 2 && j >= 2 && i + j <= 7; }, 10},
      // left + top inclusive: the bottom edge is exclusive, the hypotenuse is not a top edge
      {TieRule::TopLeftYUp, [](int i, int j) { return i >= 1 && j >= 2 && i + j <= 6; }, 10},
  };
  for (const TieCase& c : cases) {
    for (bool reversed : {false, true}) {
      Scene s = base_scene(8, 8);
      s.precision.tie_rule = c.rule;
      std::array<glm::dvec3, 3> p{at_window(1.5, 1.5, 0, 8, 8), at_window(6.5, 1.5, 0, 8, 8),
                                  at_window(1.5, 6.5, 0, 8, 8)};
      if (reversed) std::swap(p[1], p[2]);  // clockwise: drawn the same with cull none
      s.objects.push_back(triangle_object(p));
      const ReferenceImage img = render_reference(s, kIdentity);
      expect_coverage(img, c.set, c.count, name(c.rule));
      EXPECT_EQ(img.stats.fragments, std::uint64_t(c.count));
    }
  }
}

TEST(ReferenceCoverage, SeedViewportConventionShiftsHalfAPixel) {
  // x_w = x_n W/2 + (W-1)/2: the same clip vertices land at (1, 1), (6, 1), (1, 6). Centres
  // inside: i >= 1, j >= 1 and i + j + 1 <= 7 with the hypotenuse exclusive: 4+3+2+1.
  Scene s = base_scene(8, 8);
  s.viewport_convention = ViewportConvention::SeedMinus1;
  s.objects.push_back(triangle_object(
      {at_window(1.5, 1.5, 0, 8, 8), at_window(6.5, 1.5, 0, 8, 8), at_window(1.5, 6.5, 0, 8, 8)}));
  const ReferenceImage img = render_reference(s, kIdentity);
  expect_coverage(
      img, [](int i, int j) { return i >= 1 && j >= 1 && i + j <= 5; }, 10, "seed");
}

TEST(ReferenceCoverage, ViewportOffsetMovesTheSet) {
  Scene s = base_scene(12, 12);
  s.viewport = {2, 3, 10, 11};  // 8x8 at (2, 3)
  s.objects.push_back(triangle_object(
      {at_window(1.5, 1.5, 0, 8, 8), at_window(6.5, 1.5, 0, 8, 8), at_window(1.5, 6.5, 0, 8, 8)}));
  const ReferenceImage img = render_reference(s, kIdentity);
  expect_coverage(
      img,
      [](int x, int y) {
        const int i = x - 2, j = y - 3;
        return i >= 1 && j >= 1 && i + j <= 6;
      },
      15, "offset viewport");
}

TEST(ReferenceCoverage, ScissorAndCulling) {
  const std::array<glm::dvec3, 3> ccw{at_window(1.5, 1.5, 0, 8, 8), at_window(6.5, 1.5, 0, 8, 8),
                                      at_window(1.5, 6.5, 0, 8, 8)};
  const std::array<glm::dvec3, 3> cw{ccw[0], ccw[2], ccw[1]};
  auto tri_set = [](int i, int j) { return i >= 1 && j >= 1 && i + j <= 6; };
  {
    Scene s = base_scene(8, 8);
    s.scissor = Rect{0, 0, 3, 8};  // columns 0..2
    s.objects.push_back(triangle_object(ccw));
    const ReferenceImage img = render_reference(s, kIdentity);
    // Columns 1 and 2 of the triangle: j = 1..5 and j = 1..4.
    expect_coverage(
        img, [&](int i, int j) { return i < 3 && tri_set(i, j); }, 9, "scissor");
  }
  for (CullMode cull : {CullMode::Back, CullMode::Front}) {
    for (bool front_ccw : {true, false}) {
      Scene s = base_scene(8, 8);
      s.cull = cull;
      s.front_ccw = front_ccw;
      s.objects.push_back(triangle_object(ccw));
      s.objects.push_back(triangle_object(cw));
      const ReferenceImage img = render_reference(s, kIdentity);
      // Exactly one of the two windings survives, and it covers the set once.
      expect_coverage(img, tri_set, 15, name(cull));
      EXPECT_EQ(img.stats.culled_face, 1u);
    }
  }
}

TEST(ReferenceDepth, DepthAtCentresIsThePlaneFormula) {
  // Window depths a, b, c at (1.5, 1.5), (6.5, 1.5), (1.5, 6.5): the plane is
  // z(x, y) = a + (b - a)(x - 1.5)/5 + (c - a)(y - 1.5)/5.
  const double a = 0.2, b = 0.7, c = 0.45;
  struct Mode {
    ClipDepth cd;
    double dn, df;
  };
  for (const Mode m :
       {Mode{ClipDepth::NegOneToOne, 0.0, 1.0}, Mode{ClipDepth::NegOneToOne, 0.25, 0.75},
        Mode{ClipDepth::ZeroToOne, 0.0, 1.0}, Mode{ClipDepth::ZeroToOne, 0.1, 0.6}}) {
    Scene s = base_scene(8, 8);
    s.clip_depth = m.cd;
    s.depth_near = m.dn;
    s.depth_far = m.df;
    // Clip z that maps to window depth zw: invert z_w = dn + (df - dn) * z01.
    auto clip_z = [&](double zw) {
      const double z01 = (zw - m.dn) / (m.df - m.dn);
      return m.cd == ClipDepth::NegOneToOne ? 2 * z01 - 1 : z01;
    };
    const double za = m.dn + (m.df - m.dn) * a, zb = m.dn + (m.df - m.dn) * b,
                 zc = m.dn + (m.df - m.dn) * c;
    s.objects.push_back(triangle_object({at_window(1.5, 1.5, clip_z(za), 8, 8),
                                         at_window(6.5, 1.5, clip_z(zb), 8, 8),
                                         at_window(1.5, 6.5, clip_z(zc), 8, 8)}));
    const ReferenceImage img = render_reference(s, kIdentity);
    int n = 0;
    for (int j = 0; j < 8; ++j) {
      for (int i = 0; i < 8; ++i) {
        const std::size_t k = img.index(i, j);
        if (!img.written[k]) {
          EXPECT_EQ(img.depth[k], 1.0);
          EXPECT_TRUE(std::isnan(img.eye_depth[k]));
          continue;
        }
        ++n;
        const double x = i + 0.5, y = j + 0.5;
        const double plane = za + (zb - za) * (x - 1.5) / 5 + (zc - za) * (y - 1.5) / 5;
        EXPECT_NEAR(img.depth[k], plane, 1e-14) << i << "," << j;
        // Identity projection: eye depth is -z_clip, affine too.
        const double zcl = clip_z(za) + (clip_z(zb) - clip_z(za)) * (x - 1.5) / 5 +
                           (clip_z(zc) - clip_z(za)) * (y - 1.5) / 5;
        EXPECT_NEAR(img.eye_depth[k], -zcl, 1e-13);
      }
    }
    EXPECT_EQ(n, 15);
  }
}

// A floor y_e = -1 from z_e = -1 to -3, x_e in [-1, 1], seen through the frustum l = b = -1,
// r = t = 1, n = 1, f = 10 from the origin. For the centre of pixel (px, py) of a 16x16
// viewport, y_n = (py + 1/2)/8 - 1 = y_e / d with d = -z_e, so d = -1 / y_n and
// x_e = x_n * d. Colours are linear in eye space: r = (d - 1)/2, g = 1/2, b = (x_e + 1)/2.
TEST(ReferencePerspective, QuadColourAndDepthInClosedForm) {
  const double n = 1, f = 10;
  Scene s = base_scene(16, 16);
  Object o;
  o.mesh.positions = {{-1, -1, -1}, {1, -1, -1}, {1, -1, -3}, {-1, -1, -3}};
  for (const auto& p : o.mesh.positions)
    o.mesh.colors.push_back({(-p.z - 1) / 2, 0.5, (p.x + 1) / 2, 1});
  o.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  s.objects.push_back(o);
  const ReferenceImage img = render_reference(s, {glm::dmat4(1.0), frustum(-1, 1, -1, 1, n, f)});
  int covered = 0;
  for (int py = 0; py < 16; ++py) {
    for (int px = 0; px < 16; ++px) {
      const double yn = (py + 0.5) / 8 - 1, xn = (px + 0.5) / 8 - 1;
      const double d = yn < 0 ? -1 / yn : INFINITY;
      const double xe = xn * d;
      const std::size_t k = img.index(px, py);
      const bool inside = d >= 1 && d <= 3 && std::fabs(xe) <= 1;
      const bool near_boundary = std::fabs(d - 3) < 1e-9 || std::fabs(std::fabs(xe) - 1) < 1e-9;
      if (near_boundary) continue;
      ASSERT_EQ(img.fragments[k], inside ? 1u : 0u) << px << "," << py;
      if (!inside) continue;
      ++covered;
      EXPECT_NEAR(img.rgba[k][0], (d - 1) / 2, 1e-12) << px << "," << py;
      EXPECT_NEAR(img.rgba[k][1], 0.5, 1e-12);
      EXPECT_NEAR(img.rgba[k][2], (xe + 1) / 2, 1e-12) << px << "," << py;
      EXPECT_NEAR(img.rgba[k][3], 1.0, 1e-12);
      EXPECT_NEAR(img.eye_depth[k], d, 1e-12);
      const double zn = (f + n) / (f - n) - 2 * f * n / ((f - n) * d);
      EXPECT_NEAR(img.depth[k], (zn + 1) / 2, 1e-14);
    }
  }
  EXPECT_GT(covered, 40);
  // Row 0 (d = 16/15) spans |x_e| <= 1 -> |x_n| <= 15/16: the centres of columns 0 and 15 lie
  // exactly on the slanted sides x_n = +-y_n. The left side is inclusive and the right side
  // exclusive under top_left, so columns 0..14 are covered.
  for (int px = 0; px < 16; ++px)
    EXPECT_EQ(img.fragments[img.index(px, 0)], px < 15 ? 1u : 0u);
}

TEST(ReferenceLighting, FlatAndGouraudFollowTheFormula) {
  // Object-space triangle (0,0,0), (0,0.8,0), (-0.5,0,0.5): face normal ∝ (1, 0, 1). The model
  // matrix scales x by 2, so the normal transforms by the inverse transpose diag(1/2, 1, 1) to
  // ∝ (0.5, 0, 1); with L = (0, 0, 1), N.L = 1 / sqrt(1.25). (Transforming by M itself would
  // give (2, 0, 1), N.L = 1 / sqrt(5): the test tells them apart.)
  const double ambient = 0.25;
  const glm::dvec4 k{1, 0.8, 0.6, 0.5};
  const glm::dvec3 lc{0.9, 0.5, 1.0};
  const double fct = ambient + (1 - ambient) / std::sqrt(1.25);
  for (Shading shading : {Shading::Flat, Shading::Gouraud}) {
    Scene s = base_scene(8, 8);
    s.light = Light{{0, 0, -1}, lc, ambient};
    Object o = triangle_object({glm::dvec3{0, 0, 0}, {0, 0.8, 0}, {-0.5, 0, 0.5}}, k);
    o.model = glm::dmat4(1.0);
    o.model[0][0] = 2;
    o.shading = shading;
    if (shading == Shading::Gouraud) o.mesh.normals.assign(3, glm::dvec3{1, 0, 1});
    s.objects.push_back(o);
    const ReferenceImage img = render_reference(s, kIdentity);
    ASSERT_EQ(img.written[img.index(2, 4)], 1);
    int n = 0;
    for (std::size_t i = 0; i < img.written.size(); ++i) {
      if (!img.written[i]) continue;
      ++n;
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(img.rgba[i][c], k[c] * fct * lc[c], 1e-12);
      EXPECT_NEAR(img.rgba[i][3], k.a, 1e-12);
    }
    EXPECT_GT(n, 5);
  }
}

TEST(ReferenceLighting, GouraudInterpolatesPerVertexLighting) {
  // Window triangle (0,0), (8,0), (0,8) in 8x8; at the centre (1.5, 2.5) of pixel (1, 2) the
  // barycentrics are (1/2, 3/16, 5/16). Normals (0,0,1), (1,0,0), (0,1,1) against L = (0,0,1)
  // give N.L = 1, 0, 1/sqrt(2).
  const double ambient = 0.2;
  const glm::dvec4 k{1, 0.5, 0.25, 0.8};
  Scene s = base_scene(8, 8);
  s.light = Light{{0, 0, -1}, {1, 1, 1}, ambient};
  Object o = triangle_object(
      {at_window(0, 0, 0, 8, 8), at_window(8, 0, 0, 8, 8), at_window(0, 8, 0, 8, 8)}, k);
  o.mesh.normals = {{0, 0, 1}, {1, 0, 0}, {0, 1, 1}};
  s.objects.push_back(o);
  const ReferenceImage img = render_reference(s, kIdentity);
  const double f0 = 1, f1 = ambient, f2 = ambient + (1 - ambient) / std::sqrt(2.0);
  const double f = 0.5 * f0 + 3.0 / 16 * f1 + 5.0 / 16 * f2;
  const auto& px = img.rgba[img.index(1, 2)];
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(px[c], k[c] * f, 1e-12);
  EXPECT_NEAR(px[3], k.a, 1e-12);
}

TEST(ReferenceLighting, NoLightAndFlatVertexColours) {
  Scene s = base_scene(8, 8);
  Object o = triangle_object(
      {at_window(0, 0, 0, 8, 8), at_window(8, 0, 0, 8, 8), at_window(0, 8, 0, 8, 8)});
  o.mesh.colors = {{0.1, 0.2, 0.3, 0.4}, {0.9, 0.9, 0.9, 0.9}, {0.5, 0.5, 0.5, 0.5}};
  o.shading = Shading::Flat;  // one colour per triangle: the first (provoking) vertex's k
  s.objects.push_back(o);
  const ReferenceImage img = render_reference(s, kIdentity);
  const auto& px = img.rgba[img.index(3, 1)];
  EXPECT_DOUBLE_EQ(px[0], 0.1);
  EXPECT_DOUBLE_EQ(px[1], 0.2);
  EXPECT_DOUBLE_EQ(px[2], 0.3);
  EXPECT_DOUBLE_EQ(px[3], 0.4);
}

TEST(ReferenceClip, NearAndFarPlanesCutAQuad) {
  // A full-viewport quad with z = 2x (identity projection): near z >= -w keeps x_n >= -1/2, far
  // z <= w keeps x_n <= 1/2, so window x in [4, 12] of 16: columns 4..11, every row, once each,
  // including the centres on the quad's diagonal (shared by the two clipped fans).
  for (ClipDepth cd : {ClipDepth::NegOneToOne, ClipDepth::ZeroToOne}) {
    Scene s = base_scene(16, 16);
    s.clip_depth = cd;
    Object o;
    o.mesh.positions = {{-1, -1, -2}, {1, -1, 2}, {1, 1, 2}, {-1, 1, -2}};
    o.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    s.objects.push_back(o);
    const ReferenceImage img = render_reference(s, kIdentity);
    // Zero-to-one: near z >= 0 keeps x_n >= 0: window x in [8, 12].
    const int first = cd == ClipDepth::NegOneToOne ? 4 : 8;
    expect_coverage(
        img, [&](int x, int) { return x >= first && x <= 11; }, (12 - first) * 16, name(cd));
    EXPECT_EQ(img.stats.clipped, 2u);
  }
}

TEST(ReferenceDepthTest, OrderFunctionAndWriteMask) {
  const std::array<glm::dvec3, 3> tri{at_window(0, 0, 0, 8, 8), at_window(8, 0, 0, 8, 8),
                                      at_window(0, 8, 0, 8, 8)};
  auto at_z = [&](double z_w) {  // GL: clip z = 2 z_w - 1
    std::array<glm::dvec3, 3> p = tri;
    for (auto& v : p)
      v.z = 2 * z_w - 1;
    return p;
  };
  const glm::dvec4 near_col{1, 0, 0, 1}, far_col{0, 0, 1, 1};
  struct Case {
    DepthFunc func;
    bool near_first, write;
    glm::dvec4 expect_col;
    double expect_depth;
  };
  const std::vector<Case> cases = {
      {DepthFunc::Less, true, true, near_col, 0.3},
      {DepthFunc::Less, false, true, near_col, 0.3},
      // greater against a clear of 0: the farther triangle wins in either order
      {DepthFunc::Greater, false, true, far_col, 0.6},
      {DepthFunc::Greater, true, true, far_col, 0.6},
      {DepthFunc::Always, true, true, far_col, 0.6},
      {DepthFunc::Less, true, false, far_col, 1.0},  // no depth write: both pass, last wins
  };
  for (const Case& c : cases) {
    Scene s = base_scene(8, 8);
    s.depth_func = c.func;
    s.depth_write = c.write;
    if (c.func == DepthFunc::Greater) s.clear_depth = 0.0;  // greater: the farther one wins
    const Object a = triangle_object(at_z(0.3), near_col), b = triangle_object(at_z(0.6), far_col);
    if (c.near_first) {
      s.objects = {a, b};
    } else {
      s.objects = {b, a};
    }
    const ReferenceImage img = render_reference(s, kIdentity);
    const std::size_t k = img.index(2, 2);
    EXPECT_EQ(img.fragments[k], 2u);
    for (int ch = 0; ch < 4; ++ch)
      EXPECT_DOUBLE_EQ(img.rgba[k][ch], c.expect_col[ch]) << name(c.func);
    EXPECT_NEAR(img.depth[k], c.expect_depth, 1e-15) << name(c.func);
  }
}

TEST(ReferenceEyeDepth, MapInvertsTheProjection) {
  const double n = 0.5, f = 40;
  for (ClipDepth cd : {ClipDepth::NegOneToOne, ClipDepth::ZeroToOne}) {
    glm::dmat4 p = frustum(-1, 1, -1, 1, n, f);
    if (cd == ClipDepth::ZeroToOne) {  // z_c = -f/(f-n) z - f n/(f-n)
      p[2][2] = -f / (f - n);
      p[3][2] = -f * n / (f - n);
    }
    const auto map = EyeDepthMap::make(p, 0.0, 1.0, cd);
    ASSERT_TRUE(map.has_value());
    for (double d : {0.5, 1.0, 3.0, 17.0, 40.0}) {
      const glm::dvec4 c = p * glm::dvec4(0.3, -0.2, -d, 1);
      const double zn = c.z / c.w;
      const double zw = cd == ClipDepth::NegOneToOne ? (zn + 1) / 2 : zn;
      EXPECT_NEAR((*map)(zw), d, 1e-12 * d);
    }
  }
  // A matrix whose z row depends on x cannot be inverted from z alone.
  glm::dmat4 q(1.0);
  q[0][2] = 0.5;
  EXPECT_FALSE(EyeDepthMap::make(q, 0, 1, ClipDepth::NegOneToOne).has_value());
  EXPECT_FALSE(EyeDepthMap::make(glm::dmat4(1.0), 0.5, 0.5, ClipDepth::NegOneToOne).has_value());
}

// Oracle: cast the ray through each pixel centre from the eye (eye space, view = identity),
// intersect it with the triangle (Moller-Trumbore), and keep the hit if its distance d is in
// [n, f]. Colour is the eye-space barycentric blend; depth follows from d. Pixels within 1e-7
// of an edge or of the near/far planes are skipped (their owner is the tie rule's business).
TEST(ReferencePerspective, RandomTrianglesMatchARayCaster) {
  std::mt19937 rng(test::test_seed(20240611));
  std::uniform_real_distribution<double> xy(-3, 3), zd(-12, 1), col(0, 1);
  const double l = -0.8, r = 1.1, b = -0.7, t = 0.9, n = 1, f = 10;
  const int W = 48, H = 40;
  const ReferenceMatrices m{glm::dmat4(1.0), frustum(l, r, b, t, n, f)};
  long checked = 0, covered = 0, clipped = 0;
  for (int iter = 0; iter < 200; ++iter) {
    Scene s = base_scene(W, H);
    Object o;
    for (int i = 0; i < 3; ++i) {
      o.mesh.positions.push_back({xy(rng), xy(rng), zd(rng)});
      o.mesh.colors.push_back({col(rng), col(rng), col(rng), 1});
    }
    o.mesh.triangles = {{0, 1, 2}};
    s.objects.push_back(o);
    const ReferenceImage img = render_reference(s, m);
    clipped += long(img.stats.clipped);
    const glm::dvec3 p0 = o.mesh.positions[0], e1 = o.mesh.positions[1] - p0,
                     e2 = o.mesh.positions[2] - p0;
    for (int py = 0; py < H; ++py) {
      for (int px = 0; px < W; ++px) {
        const double xn = 2 * (px + 0.5) / W - 1, yn = 2 * (py + 0.5) / H - 1;
        // The point of the near plane that projects to (x_n, y_n), by the frustum's definition.
        const glm::dvec3 dir{l + (xn + 1) / 2 * (r - l), b + (yn + 1) / 2 * (t - b), -n};
        const glm::dvec3 pv = glm::cross(dir, e2);
        const double det = glm::dot(e1, pv);
        bool hit = false, skip = false;
        double u = 0, v = 0, d = 0;
        if (std::fabs(det) > 1e-12) {
          const glm::dvec3 tv = -p0;
          u = glm::dot(tv, pv) / det;
          const glm::dvec3 qv = glm::cross(tv, e1);
          v = glm::dot(dir, qv) / det;
          const double tt = glm::dot(e2, qv) / det;
          d = tt * n;  // -z of the hit point (dir.z = -n)
          const double margin = std::min({u, v, 1 - u - v});
          hit = tt > 0 && margin >= 0 && d >= n && d <= f;
          skip = tt > 0 &&
                 (std::fabs(margin) < 1e-7 || std::fabs(d - n) < 1e-7 || std::fabs(d - f) < 1e-7);
        } else {
          skip = true;
        }
        if (skip) continue;
        ++checked;
        const std::size_t k = img.index(px, py);
        ASSERT_EQ(img.fragments[k], hit ? 1u : 0u)
            << "triangle " << iter << " pixel " << px << "," << py;
        if (!hit) continue;
        ++covered;
        const double w0 = 1 - u - v;
        for (int c = 0; c < 3; ++c) {
          const double e =
              w0 * o.mesh.colors[0][c] + u * o.mesh.colors[1][c] + v * o.mesh.colors[2][c];
          EXPECT_NEAR(img.rgba[k][c], e, 1e-9);
        }
        EXPECT_NEAR(img.eye_depth[k], d, 1e-9 * d);
        const double zn = (f + n) / (f - n) - 2 * f * n / ((f - n) * d);
        EXPECT_NEAR(img.depth[k], (zn + 1) / 2, 1e-12);
      }
    }
  }
  EXPECT_GT(covered, 3000) << "the random triangles should cover a good part of the image";
  EXPECT_GT(clipped, 50) << "many of the random triangles should cross the near or far plane";
  EXPECT_GT(checked, 200L * W * H * 9 / 10);
}

TEST(ReferenceMesh, MalformedMeshesAreRefused) {
  Scene s = base_scene(4, 4);
  Object o = triangle_object({glm::dvec3{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  o.mesh.triangles = {{0, 1, 3}};
  s.objects = {o};
  EXPECT_THROW(render_reference(s, kIdentity), std::invalid_argument);
  o.mesh.triangles = {{0, 1, 2}};
  o.mesh.normals = {{0, 0, 1}};
  s.objects = {o};
  EXPECT_THROW(render_reference(s, kIdentity), std::invalid_argument);
}

// The scene's own matrices (view_matrix, projection_matrix of fxr_scene): a camera at (0, 0, 5)
// looking at the origin with fovy 90 degrees, aspect 1, n = 1, f = 10 sees the plane z = 0 at
// d = 5 with x_n = x / 5, y_n = y / 5; window depth z_n = 11/9 - 20/45 = 7/9, z_w = 8/9.
TEST(ReferenceScene, SceneMatricesInClosedForm) {
  Scene s = base_scene(8, 8);
  s.camera = Camera{{0, 0, 5}, {0, 0, 0}, {0, 1, 0}};
  s.projection.kind = Projection::Kind::Perspective;
  s.projection.fovy_deg = 90;
  s.projection.aspect = 0;
  s.projection.near = 1;
  s.projection.far = 10;
  // Window vertices (1.25, 1.25), (6.5, 1.25), (1.25, 6.5): no centre within 1/4 pixel of an
  // edge; centres inside: i >= 1, j >= 1, i + j + 1 <= 7.75.
  auto world = [](double wx, double wy) {
    return glm::dvec3{(wx / 4 - 1) * 5, (wy / 4 - 1) * 5, 0};
  };
  s.objects.push_back(triangle_object({world(1.25, 1.25), world(6.5, 1.25), world(1.25, 6.5)}));
  const ReferenceImage img = render_reference(s);
  expect_coverage(
      img, [](int i, int j) { return i >= 1 && j >= 1 && i + j <= 6; }, 15, "scene");
  for (std::size_t k = 0; k < img.written.size(); ++k) {
    if (!img.written[k]) continue;
    EXPECT_NEAR(img.depth[k], 8.0 / 9.0, 1e-12);
    EXPECT_NEAR(img.eye_depth[k], 5.0, 1e-12);
  }
}

// A window-space right triangle (0,0) (4,0) (0,4) with z = 0.25 + x / 8 + y / 16: the centres
// (px + 1/2, py + 1/2) with px + py <= 2 are inside (6 pixels), those with px + py = 3 lie on the
// hypotenuse, a right edge under top_left (dy > 0: excluded) and included by all_inclusive (10).
TEST(ReferenceTriangles, WindowRightTriangleCoverageAndDepthByHand) {
  ReferenceTriangle t;
  t.pos = {glm::dvec4(0, 0, 0.25, 1), glm::dvec4(4, 0, 0.75, 1), glm::dvec4(0, 4, 0.5, 1)};
  t.rgba.fill(glm::dvec4(0.2, 0.4, 0.6, 1));
  for (const auto& [rule, want] : {std::pair{TieRule::TopLeft, 6}, {TieRule::AllInclusive, 10}}) {
    Scene s = base_scene(8, 8);
    s.precision.tie_rule = rule;
    const ReferenceImage img = render_reference_triangles(s, {&t, 1}, true);
    int covered = 0;
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) {
        const std::size_t i = img.index(x, y);
        const bool in = rule == TieRule::TopLeft ? x + y <= 2 : x + y <= 3;
        EXPECT_EQ(img.written[i], in) << x << "," << y;
        EXPECT_EQ(img.fragments[i], in ? 1u : 0u);
        covered += img.written[i];
        if (!in) continue;
        EXPECT_EQ(img.depth[i], 0.25 + (x + 0.5) / 8 + (y + 0.5) / 16);
        EXPECT_EQ(img.rgba[i][0], 0.2);
        EXPECT_EQ(img.rgba[i][2], 0.6);
        EXPECT_EQ(img.rgba[i][3], 1.0);
      }
    EXPECT_EQ(covered, want);
    EXPECT_EQ(img.stats.triangles_drawn, 1u);
    // No projection: no eye space.
    EXPECT_FALSE(
        EyeDepthMap::make(img.matrices.projection, s.depth_near, s.depth_far, s.clip_depth));
  }
  // Pixel (1, 0) by hand: z = 0.25 + 1.5 / 8 + 0.5 / 16.
  const ReferenceImage img = render_reference_triangles(base_scene(8, 8), {&t, 1}, true);
  EXPECT_EQ(img.depth[img.index(1, 0)], 0.46875);
}

// A clip-space triangle (w = 1) with NDC z = x + y, from -2 at (-1, -1) to 0: the near plane
// z = -w keeps x + y >= -1, in window space (8 x 8) 4 <= wx + wy < 8 (the hypotenuse excluded,
// the clipped edge wx + wy = 4 a left edge: included). Its centres: px + py in 3 .. 6, 4 + 5 + 6 +
// 7 = 22 pixels; window z = (z + 1) / 2.
TEST(ReferenceTriangles, ClipTriangleCrossingTheNearPlane) {
  ReferenceTriangle t;
  t.pos = {glm::dvec4(-1, -1, -2, 1), glm::dvec4(1, -1, 0, 1), glm::dvec4(-1, 1, 0, 1)};
  t.rgba = {glm::dvec4(1, 0, 0, 1), glm::dvec4(0, 1, 0, 1), glm::dvec4(0, 0, 1, 1)};
  t.flat = false;
  const ReferenceImage img = render_reference_triangles(base_scene(8, 8), {&t, 1}, false);
  EXPECT_EQ(img.stats.clipped, 1u);
  int covered = 0;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const std::size_t i = img.index(x, y);
      const bool in = x + y >= 3 && x + y <= 6;
      EXPECT_EQ(img.written[i], in) << x << "," << y;
      EXPECT_EQ(img.fragments[i], in ? 1u : 0u) << x << "," << y;
      covered += img.written[i];
      if (!in) continue;
      const double nx = (x + 0.5) / 4 - 1, ny = (y + 0.5) / 4 - 1;
      EXPECT_NEAR(img.depth[i], (nx + ny + 1) / 2, 1e-15);
      // Per-vertex colours, affine (w = 1): barycentrics of (nx, ny) in the unclipped triangle.
      EXPECT_NEAR(img.rgba[i][1], (nx + 1) / 2, 1e-15);
      EXPECT_NEAR(img.rgba[i][2], (ny + 1) / 2, 1e-15);
      EXPECT_NEAR(img.eye_depth[i], 1.0, 1e-15);  // the interpolated w
    }
  EXPECT_EQ(covered, 22);
  EXPECT_EQ(img.depth[img.index(2, 2)], 0.125);
  // A non-finite position is rejected.
  ReferenceTriangle bad = t;
  bad.pos[1].x = std::nan("");
  const ReferenceImage none = render_reference_triangles(base_scene(8, 8), {&bad, 1}, false);
  EXPECT_EQ(none.stats.rejected_nonfinite, 1u);
  EXPECT_EQ(none.stats.fragments, 0u);
}

}  // namespace
}  // namespace fxr
