// Shadow maps (fxr/shadow/shadow.hpp): comparisons on a floor with known occluders against the
// exact geometric shadow computed in float64 (ray from the floor point towards the light against
// the occluder), PCF against float64 bilinear weights, the bias sweep (acne and peter-panning),
// frustum edges, fixed-point limits and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "common/seed.hpp"
#include "fxr/displace/displace.hpp"
#include "fxr/shadow/shadow.hpp"
#include "fxr/timing/trace.hpp"

namespace fxr {
namespace {

Object make_object(Mesh mesh, const glm::dvec3& t, const glm::dvec3& r, const glm::dvec3& s) {
  Object o;
  o.name = "o";
  o.type = "grid";
  o.mesh = std::move(mesh);
  o.model = model_matrix(t, r, s);
  return o;
}

// Floor [-2, 2]^2 at y = 0 and a square [-0.5, 0.5]^2 at y = 1 above it (both facing +y).
Scene square_over_floor() {
  Scene s;
  s.objects.push_back(make_object(make_grid(4, 4), {0, 0, 0}, {0, 0, 0}, {2, 1, 2}));
  s.objects.push_back(make_object(make_grid(1, 1), {0, 1, 0}, {0, 0, 0}, {0.5, 1, 0.5}));
  return s;
}

// Floor [-2, 2]^2 and a wall in the plane x = 0, y in [0, 1], z in [-1, 1] standing on it.
Scene wall_on_floor() {
  Scene s;
  s.objects.push_back(make_object(make_grid(4, 4), {0, 0, 0}, {0, 0, 0}, {2, 1, 2}));
  s.objects.push_back(make_object(make_plane(1), {0, 0.5, 0}, {0, 90, 0}, {1, 0.5, 1}));
  return s;
}

// Float64 oracle: is the floor point p (y = 0) shadowed by the square |x|, |z| < 0.5 at y = 1?
// dir_to_light: unit vector from p towards the light (directional), or the light's position.
bool square_shadow_dir(const glm::dvec3& p, const glm::dvec3& to_light) {
  const double t = 1.0 / to_light.y;
  const glm::dvec3 h = p + t * to_light;
  return std::abs(h.x) < 0.5 && std::abs(h.z) < 0.5;
}
// Distance of the hit point from the square's boundary (for the stated border).
double square_edge_dist_dir(const glm::dvec3& p, const glm::dvec3& to_light) {
  const glm::dvec3 h = p + (1.0 / to_light.y) * to_light;
  return std::abs(std::max(std::abs(h.x), std::abs(h.z)) - 0.5);
}

double texel_world(const ShadowMap& m) {
  const Projection& p = m.light_projection();
  return (p.right - p.left) / m.config().size;
}

struct Count {
  int checked = 0, wrong = 0, skipped = 0;
};

Count check_square(const ShadowMap& map, const glm::dvec3& to_light, double border) {
  Count c;
  ShadowStats st;
  const int n = 121;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const glm::dvec3 p(-1.95 + 3.9 * i / (n - 1), 0.0, -1.95 + 3.9 * j / (n - 1));
      if (square_edge_dist_dir(p, to_light) < border) {
        ++c.skipped;
        continue;
      }
      const bool want_shadow = square_shadow_dir(p, to_light);
      const std::uint16_t v = map.visibility(glm::vec3(p), glm::vec3(0, 1, 0), st);
      ++c.checked;
      if (v != (want_shadow ? 0 : kShadowVisibilityOne)) ++c.wrong;
    }
  EXPECT_EQ(st.lookups, std::uint64_t(c.checked));
  EXPECT_EQ(st.lit + st.shadowed, st.lookups);
  return c;
}

class ShadowFormats : public ::testing::TestWithParam<DepthFormat> {};

TEST_P(ShadowFormats, SquareAboveFloorStraightDown) {
  const Scene s = square_over_floor();
  ShadowLight l;
  l.direction = {0, -1, 0};
  ShadowConfig cfg;
  cfg.size = 256;
  cfg.format = GetParam();
  const ShadowMap map = ShadowMap::render(s, l, cfg);
  EXPECT_EQ(map.depth().width(), 256);
  EXPECT_EQ(map.render_stats().texels_written, map.pass1_stats().depth.written);
  // The floor covers the whole map but the 1% padding; the square overwrites its texels.
  EXPECT_GT(map.render_stats().texels_written, std::uint64_t(0.97 * 256 * 256));
  const Count c = check_square(map, {0, 1, 0}, 2 * texel_world(map));
  EXPECT_EQ(c.wrong, 0) << "of " << c.checked << " (" << c.skipped << " within 2 texels)";
  EXPECT_GT(c.checked, 14000);
}

INSTANTIATE_TEST_SUITE_P(All, ShadowFormats,
                         ::testing::Values(DepthFormat::D16, DepthFormat::D24, DepthFormat::D32F));

TEST(Shadow, SquareAboveFloorObliqueDirectional) {
  const Scene s = square_over_floor();
  ShadowLight l;
  l.direction = {0.6, -1.0, 0.3};
  ShadowConfig cfg;
  cfg.size = 512;
  cfg.format = DepthFormat::D24;
  const ShadowMap map = ShadowMap::render(s, l, cfg);
  const glm::dvec3 to_light = -glm::normalize(l.direction);
  // Border: 2 map texels, seen on the floor through the oblique projection (<= 1/cos).
  const double border = 2 * texel_world(map) / to_light.y;
  const Count c = check_square(map, to_light, border);
  EXPECT_EQ(c.wrong, 0) << "of " << c.checked;
  EXPECT_GT(c.checked, 13000);
}

TEST(Shadow, SquareAboveFloorSpotLight) {
  const Scene s = square_over_floor();
  ShadowLight l;
  l.kind = ShadowLight::Kind::Spot;
  l.position = {0, 4, 0};
  l.direction = {0, -1, 0};
  l.cone_deg = 90;
  ShadowConfig cfg;
  cfg.size = 512;
  const ShadowMap map = ShadowMap::render(s, l, cfg);
  EXPECT_EQ(map.light_projection().kind, Projection::Kind::Perspective);
  // Oracle: the ray from p to the light at (0, 4, 0) crosses y = 1 at 0.75 p: shadowed iff
  // 0.75 max(|x|, |z|) < 0.5. Border: 3 texels of the map's footprint on the floor (8 / size).
  ShadowStats st;
  int wrong = 0, checked = 0;
  const double border = 3 * 8.0 / cfg.size;
  for (int i = 0; i < 101; ++i)
    for (int j = 0; j < 101; ++j) {
      const glm::dvec3 p(-1.95 + 3.9 * i / 100, 0, -1.95 + 3.9 * j / 100);
      const double r = std::max(std::abs(p.x), std::abs(p.z));
      if (std::abs(r - 2.0 / 3.0) < border) continue;
      const bool want = r < 2.0 / 3.0;
      ++checked;
      if (map.visibility(glm::vec3(p), glm::vec3(0, 1, 0), st) != (want ? 0 : kShadowVisibilityOne))
        ++wrong;
    }
  EXPECT_EQ(wrong, 0) << "of " << checked;
  EXPECT_EQ(st.outside, 0u);
  // Outside the cone is lit: a floor point far out.
  ShadowStats st2;
  const ShadowLookup far = map.lookup(glm::vec3(10, 0, 0), nullptr, st2);
  EXPECT_FALSE(far.inside);
  EXPECT_EQ(far.visibility, kShadowVisibilityOne);
  EXPECT_EQ(st2.outside, 1u);
  // Behind the light (w <= 0) is lit.
  EXPECT_EQ(map.visibility(glm::vec3(0, 6, 0), st2), kShadowVisibilityOne);
  EXPECT_EQ(st2.outside, 2u);
}

TEST(Shadow, OutsideDirectionalFrustumIsLit) {
  const Scene s = square_over_floor();
  ShadowLight l;
  ShadowConfig cfg;
  cfg.size = 64;
  const ShadowMap map = ShadowMap::render(s, l, cfg);
  ShadowStats st;
  // Below the floor, in the square's column: beyond the far plane (fitted, padded by 1%).
  EXPECT_EQ(map.visibility(glm::vec3(0, -0.5, 0), st), kShadowVisibilityOne);
  EXPECT_EQ(map.visibility(glm::vec3(3, 0, 0), st), kShadowVisibilityOne);
  EXPECT_EQ(st.outside, 2u);
  // Just inside: under the square, on the floor: shadowed.
  EXPECT_EQ(map.visibility(glm::vec3(0, 0, 0), st), 0);
  EXPECT_EQ(st.shadowed, 1u);
}

// PCF against float64 bilinear weights over the same per-texel comparisons: |vis - 256 *
// sum(w * lit)| <= 256 * 2^-F * 2 + 1/2 (the coordinate is quantized to 2^-F texel).
TEST(Shadow, PcfMatchesFloat64Bilinear) {
  const Scene s = square_over_floor();
  ShadowLight l;
  l.direction = {0.2, -1.0, 0.1};
  for (int F : {1, 4, 8, 12}) {
    ShadowConfig cfg;
    cfg.size = 128;
    cfg.pcf = true;
    cfg.pcf_subtexel_bits = F;
    const ShadowMap map = ShadowMap::render(s, l, cfg);
    ShadowStats st;
    int partial = 0;
    double max_err = 0;
    for (int i = 0; i < 200; ++i) {
      const glm::dvec3 p(-0.9 + 1.8 * i / 199.0, 0, 0.123);
      const ShadowLookup lk = map.lookup(glm::vec3(p), nullptr, st);
      ASSERT_TRUE(lk.inside);
      const double u = double(lk.window.x) - 0.5, v = double(lk.window.y) - 0.5;
      const double i0 = std::floor(u), j0 = std::floor(v);
      const double a = u - i0, b = v - j0;
      auto lit = [&](double x, double y) {
        const int xi = std::clamp(int(x), 0, cfg.size - 1),
                  yi = std::clamp(int(y), 0, cfg.size - 1);
        return lk.ref <= map.depth().at(xi, yi) ? 1.0 : 0.0;
      };
      const double want = 256.0 * ((1 - a) * (1 - b) * lit(i0, j0) + a * (1 - b) * lit(i0 + 1, j0) +
                                   (1 - a) * b * lit(i0, j0 + 1) + a * b * lit(i0 + 1, j0 + 1));
      const double err = std::abs(double(lk.visibility) - want);
      max_err = std::max(max_err, err);
      EXPECT_LE(err, 512.0 / (1 << F) + 0.5) << "F=" << F << " i=" << i;
      if (lk.visibility > 0 && lk.visibility < kShadowVisibilityOne) ++partial;
    }
    EXPECT_EQ(st.texel_compares, 4u * 200u);
    EXPECT_GT(partial, 0) << "F=" << F;  // the scan crosses two shadow edges
    std::printf("PCF F=%d: max |vis - float64| = %.3f (u1.8 units), %d partial\n", F, max_err,
                partial);
  }
}

// Fully lit and fully shadowed PCF queries give exactly 1 and 0 at the widest F (the weight sum
// 2^(2F) = 2^24 times 256 is the budget's maximum, 2^32 < 2^64).
TEST(Shadow, PcfExtremesAtWidestSubtexelBits) {
  const Scene s = square_over_floor();
  ShadowLight l;
  ShadowConfig cfg;
  cfg.size = 64;
  cfg.pcf = true;
  cfg.pcf_subtexel_bits = 12;
  const ShadowMap map = ShadowMap::render(s, l, cfg);
  ShadowStats st;
  EXPECT_EQ(map.visibility(glm::vec3(0.01f, 0, 0.02f), st), 0);
  EXPECT_EQ(map.visibility(glm::vec3(1.5f, 0, 1.5f), st), kShadowVisibilityOne);
  EXPECT_EQ(st.shadowed, 1u);
  EXPECT_EQ(st.lit, 1u);
  cfg.pcf_subtexel_bits = 13;
  EXPECT_THROW(ShadowMap::render(s, l, cfg), ConfigError);
  cfg.pcf_subtexel_bits = 0;
  EXPECT_THROW(ShadowMap::render(s, l, cfg), ConfigError);
}

// The reference depth uses the depth unit's encoding: with zero bias the floor's reference at a
// texel centre equals the stored texel exactly or within one LSB (both come from the same
// u0.ZF quantization of FP32 depth, pass 1 through the plane, pass 2 directly).
TEST(Shadow, ReferenceDepthEncodingMatchesMap) {
  Scene s;
  s.objects.push_back(make_object(make_grid(2, 2), {0, 0, 0}, {0, 0, 0}, {2, 1, 2}));
  for (DepthFormat f : {DepthFormat::D16, DepthFormat::D24, DepthFormat::D32F}) {
    ShadowLight l;
    l.direction = {0, -1, 0};
    ShadowConfig cfg;
    cfg.size = 32;
    cfg.format = f;
    cfg.bias_mode = ShadowConfig::Bias::Receiver;
    cfg.bias_constant = 0;
    cfg.bias_slope = 0;
    const ShadowMap map = ShadowMap::render(s, l, cfg);
    ShadowStats st;
    const ShadowLookup lk = map.lookup(glm::vec3(0.3f, 0, -0.7f), nullptr, st);
    ASSERT_TRUE(lk.inside);
    const std::uint32_t stored = map.depth().at(int(lk.tx), int(lk.ty));
    const double dz = std::abs(depth_to_double(f, lk.ref) - depth_to_double(f, stored));
    EXPECT_LE(dz, 1.0 / 65535) << name(f);
    // Window depth of the floor: the fitted ortho maps depth linearly; the floor is the far
    // vertex set, at 1 - pad/(far - near) * ... : check against the float64 projection.
    const glm::dvec4 c = map.projection() * map.view() * glm::dvec4(0.3, 0, -0.7, 1);
    const double zw = 0.5 * c.z / c.w + 0.5;
    EXPECT_NEAR(depth_to_double(f, stored), zw, 1e-4) << name(f);
  }
}

// PolygonOffset moves the map itself: a floor facing the light (slope 0) is stored
// bias_constant * r deeper, r = 2^-16 for D16 (precision.depth_bias_r = exact): 100 r is
// 100 * 65535 / 65536 = 99.998 LSB, so 100 LSB after rounding, within the plane's 1 LSB.
TEST(Shadow, PolygonOffsetShiftsTheMap) {
  Scene s;
  s.objects.push_back(make_object(make_grid(2, 2), {0, 0, 0}, {0, 0, 0}, {2, 1, 2}));
  ShadowLight l;
  ShadowConfig cfg;
  cfg.size = 16;
  cfg.format = DepthFormat::D16;
  cfg.bias_slope = 0;
  cfg.bias_constant = 0;
  const ShadowMap a = ShadowMap::render(s, l, cfg);
  cfg.bias_constant = 100;
  const ShadowMap b = ShadowMap::render(s, l, cfg);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const long d = long(b.depth().at(x, y)) - long(a.depth().at(x, y));
      EXPECT_NEAR(d, 100, 1) << x << "," << y;
    }
}

struct Sweep {
  double acne = 0;  // fraction of the floor outside the geometric shadow that is shadowed
  double leak = 0;  // mean light-leak width at the wall's contact edge, in world units
};

// Floor + wall at x = 0; the light travels along (1, -1, 0)/sqrt 2, so the geometric shadow on
// the floor is 0 < x < 1, |z| < 1 (the ray from (x, 0, z) back to the light meets the wall at
// height x).
Sweep measure_sweep(const ShadowMap& map) {
  ShadowStats st;
  Sweep r;
  int lit_region = 0, acne = 0;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) {
      const double x = -1.95 + 3.9 * i / 99, z = -1.95 + 3.9 * j / 99;
      const bool in_shadow_band = x > -0.1 && x < 1.1 && std::abs(z) < 1.1;
      if (in_shadow_band) continue;
      ++lit_region;
      if (map.visibility(glm::vec3(float(x), 0, float(z)), glm::vec3(0, 1, 0), st) == 0) ++acne;
    }
  r.acne = double(acne) / lit_region;
  const int lines = 16;
  double total = 0;
  for (int k = 0; k < lines; ++k) {
    const double z = -0.8 + 1.6 * k / (lines - 1);
    double leak = 1.0;
    for (int i = 0; i <= 2000; ++i) {
      const double x = 1e-4 + 0.5 * i / 2000;
      if (map.visibility(glm::vec3(float(x), 0, float(z)), glm::vec3(0, 1, 0), st) == 0) {
        leak = x;
        break;
      }
    }
    total += leak;
  }
  r.leak = total / lines;
  return r;
}

class ShadowBiasModes : public ::testing::TestWithParam<ShadowConfig::Bias> {};

TEST_P(ShadowBiasModes, BiasSweepAcneFallsPeterPanningGrows) {
  const Scene s = wall_on_floor();
  ShadowLight l;
  l.direction = {1, -1, 0};
  const std::vector<double> biases{0, 64, 256, 1024, 4096};
  std::vector<Sweep> res;
  double depth_range = 0, texel = 0;
  for (double b : biases) {
    ShadowConfig cfg;
    cfg.size = 256;
    cfg.format = DepthFormat::D16;
    cfg.bias_mode = GetParam();
    cfg.bias_constant = b;
    cfg.bias_slope = 0;
    const ShadowMap map = ShadowMap::render(s, l, cfg);
    depth_range = map.light_projection().far - map.light_projection().near;
    texel = texel_world(map);
    res.push_back(measure_sweep(map));
    std::printf("bias %6.0f LSB: acne %.4f, leak %.4f world (%.2f floor texels)\n", b,
                res.back().acne, res.back().leak, res.back().leak / (texel * std::sqrt(2.0)));
  }
  EXPECT_GT(res.front().acne, 0.2);  // no bias: acne over a large part of the lit floor
  EXPECT_EQ(res.back().acne, 0.0);
  for (std::size_t i = 1; i < res.size(); ++i) {
    EXPECT_LE(res[i].acne, res[i - 1].acne) << "bias " << biases[i];
    EXPECT_GE(res[i].leak, res[i - 1].leak - 1e-9) << "bias " << biases[i];
  }
  // Peter-panning of the largest bias against the analytic width: the floor point at x is
  // x sqrt 2 further from the light than the wall point that hides it, i.e.
  // x sqrt2 / (far - near) in window depth; it is lit while that is below the bias, so
  // leak = bias (far - near) / sqrt 2, up to the map's sampling (a few texels).
  const double want = biases.back() / 65535.0 * depth_range / std::sqrt(2.0);
  EXPECT_NEAR(res.back().leak, want, 4 * texel * std::sqrt(2.0));
  EXPECT_GT(res.back().leak, 5 * res[1].leak);
}

TEST_P(ShadowBiasModes, SlopeScaledBiasRemovesAcneWithLittleLeak) {
  const Scene s = wall_on_floor();
  ShadowLight l;
  l.direction = {1, -1, 0};
  ShadowConfig cfg;
  cfg.size = 256;
  cfg.format = DepthFormat::D16;
  cfg.bias_mode = GetParam();
  cfg.bias_constant = 2;
  cfg.bias_slope = 1.0;
  const ShadowMap map = ShadowMap::render(s, l, cfg);
  // The floor's slope: one texel across the light's x moves texel * tan 45 deg along the light,
  // texel / (far - near) in window depth.
  ShadowStats st;
  const glm::vec3 up(0, 1, 0);
  const ShadowLookup lk = map.lookup(glm::vec3(-1, 0, 0.5f), &up, st);
  const double want_m =
      texel_world(map) / (map.light_projection().far - map.light_projection().near);
  EXPECT_NEAR(lk.slope, want_m, 1e-3 * want_m);
  const Sweep r = measure_sweep(map);
  EXPECT_EQ(r.acne, 0.0);
  EXPECT_LT(r.leak, 3 * texel_world(map) * std::sqrt(2.0));
}

INSTANTIATE_TEST_SUITE_P(All, ShadowBiasModes,
                         ::testing::Values(ShadowConfig::Bias::PolygonOffset,
                                           ShadowConfig::Bias::Receiver));

TEST(Shadow, Deterministic) {
  const Scene s = wall_on_floor();
  ShadowLight l;
  l.direction = {1, -1, 0.2};
  ShadowConfig cfg;
  cfg.size = 128;
  cfg.pcf = true;
  const ShadowMap a = ShadowMap::render(s, l, cfg), b = ShadowMap::render(s, l, cfg);
  EXPECT_EQ(a.depth().data(), b.depth().data());
  ShadowStats sa, sb;
  for (int i = 0; i < 500; ++i) {
    const glm::vec3 p(-1.9f + 0.0076f * i, 0, 0.3f);
    ASSERT_EQ(a.visibility(p, glm::vec3(0, 1, 0), sa), b.visibility(p, glm::vec3(0, 1, 0), sb));
  }
  EXPECT_EQ(sa.partial, sb.partial);
}

// Displacement changes shadows (the seed): a flat floor never shadows itself; the same floor
// displaced (fxr::displace, level 2) by a bilinear plateau (height 1 for |x|, |z| <= 0.25,
// ramping to 0 at 0.75) shadows itself under a light travelling +x at 45 degrees: the top edge
// (x = 0.25, height >= 0.9 on the lines |z| <= 0.3) reaches the ground at x >= 1.15, beyond the
// ramp's foot at 0.75, so the flat floor at x in [0.8, 1.1] is in its shadow; nothing on the
// light's side of the plateau is.
TEST(Shadow, DisplacedGeometryCastsShadows) {
  Scene s;
  s.objects.push_back(make_object(make_grid(8, 8), {0, 0, 0}, {0, 0, 0}, {2, 1, 2}));
  ShadowLight l;
  l.direction = {1, -1, 0};
  ShadowConfig cfg;
  cfg.size = 512;
  auto shadowed_between = [&](const ShadowMap& map, double x0, double x1) {
    ShadowStats st;
    int n = 0;
    for (int i = 0; i < 100; ++i)
      for (int k = 0; k < 11; ++k) {
        const glm::vec3 p(float(x0 + (x1 - x0) * i / 99), 0, float(-0.3 + 0.06 * k));
        n += map.visibility(p, glm::vec3(0, 1, 0), st) == 0;
      }
    return n;
  };
  const ShadowMap flat = ShadowMap::render(s, l, cfg);
  EXPECT_EQ(shadowed_between(flat, -1.9, 1.9), 0);
  // Height map over the floor's uv [0, 1]^2: 1 inside the middle quarter, 0 outside.
  HeightMap h;
  h.width = h.height = 8;
  h.wrap = HeightMap::Wrap::Clamp;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i)
      h.texels.push_back((i >= 3 && i <= 4 && j >= 3 && j <= 4) ? 1.0f : 0.0f);
  s.objects[0].mesh = displace(s.objects[0].mesh, h, 2, 1.0);
  const ShadowMap bumped = ShadowMap::render(s, l, cfg);
  EXPECT_GT(shadowed_between(bumped, 0.8, 1.1), 1050);
  EXPECT_EQ(shadowed_between(bumped, -1.9, -0.9), 0);
}

class RecordingSink final : public ShadowTexelSink {
 public:
  void texel(const ShadowMap& m, int x, int y) override {
    EXPECT_EQ(&m, map);
    taps.push_back({x, y});
  }
  const ShadowMap* map = nullptr;
  std::vector<std::array<int, 2>> taps;
};

// A lookup reports each texel it compares: the nearest texel, or PCF's 2 x 2 from (tx, ty), in
// that order, clamped to the map's edge; nothing outside the light frustum; the visibility and
// counters are the same without a sink.
TEST(Shadow, LookupReportsTheTexelsItCompares) {
  const Scene s = square_over_floor();
  ShadowLight l;
  l.direction = {0.2, -1.0, 0.1};
  for (const bool pcf : {false, true}) {
    ShadowConfig cfg;
    cfg.size = 64;
    cfg.pcf = pcf;
    const ShadowMap map = ShadowMap::render(s, l, cfg);
    ShadowStats with, without;
    int edge = 0;
    for (int i = 0; i < 400; ++i) {
      // Across the floor and beyond it (outside the frustum), and onto the map's edges.
      const glm::vec3 p(-2.6f + 5.2f * float(i % 20) / 19.0f, 0,
                        -2.6f + 5.2f * float(i / 20) / 19.0f);
      RecordingSink sink;
      sink.map = &map;
      const std::uint64_t before = with.texel_compares;
      const ShadowLookup a = map.lookup(p, nullptr, with, &sink);
      const ShadowLookup b = map.lookup(p, nullptr, without);
      ASSERT_EQ(a.visibility, b.visibility);
      ASSERT_EQ(sink.taps.size(), with.texel_compares - before);
      if (!a.inside) {
        EXPECT_TRUE(sink.taps.empty());
        continue;
      }
      auto clamp = [&](std::int64_t v) {
        return int(std::clamp<std::int64_t>(v, 0, cfg.size - 1));
      };
      std::vector<std::array<int, 2>> want;
      if (!pcf)
        want = {{clamp(a.tx), clamp(a.ty)}};
      else
        want = {{clamp(a.tx), clamp(a.ty)},
                {clamp(a.tx + 1), clamp(a.ty)},
                {clamp(a.tx), clamp(a.ty + 1)},
                {clamp(a.tx + 1), clamp(a.ty + 1)}};
      EXPECT_EQ(sink.taps, want) << i;
      // The texel under the sample (nearest): floor of the window position.
      if (!pcf) {
        EXPECT_EQ(sink.taps[0][0], clamp(std::int64_t(std::floor(a.window.x)))) << i;
        EXPECT_EQ(sink.taps[0][1], clamp(std::int64_t(std::floor(a.window.y)))) << i;
      }
      edge += want.front()[0] == 0 || want.back()[0] == cfg.size - 1;
    }
    EXPECT_EQ(with.texel_compares, without.texel_compares);
    EXPECT_GT(with.texel_compares, 0u);
    std::printf("pcf=%d: %llu compares reported, %d lookups at the map's edge\n", int(pcf),
                (unsigned long long)with.texel_compares, edge);
  }
}

// The quad form (light_window_quad, then visibility_of per pixel) against the point form
// (visibility() per pixel): for random points in and around the frustum and beyond it, special
// values (NaN, infinities, huge coordinates, a point behind a spot light) and random normals
// (zero and NaN among them), the same light clip and window coordinates bit for bit, the same
// visibility, counters and reported texels, for both light kinds, D16/D24/D32F, with and without
// PCF, both bias forms.
bool same_bits(float a, float b) {
  return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b) ||
         (std::isnan(a) && std::isnan(b));
}

// A point on a side of the light frustum: clip coordinate i equal to sign * w exactly, found by
// bisecting world coordinate k for the crossing and then trying the floats around it.
std::optional<glm::vec3> on_frustum_side(const ShadowMap& map, glm::vec3 p, int i, float sign,
                                         int k) {
  ShadowStats st;
  auto g = [&](float v) {
    glm::vec3 q = p;
    q[k] = v;
    const glm::vec4 c = map.lookup(q, nullptr, st).clip;
    return double(c[i]) - double(sign) * double(c[3]);
  };
  float lo = -50.0f, hi = 50.0f;
  if ((g(lo) < 0) == (g(hi) < 0)) return std::nullopt;
  for (int it = 0; it < 100 && std::nextafter(lo, hi) != hi; ++it) {
    const float mid = 0.5f * (lo + hi);
    ((g(mid) < 0) == (g(lo) < 0) ? lo : hi) = mid;
  }
  float v = lo;
  for (int step = 0; step < 64; ++step, v = std::nextafter(v, -1e30f))
    ;
  for (int step = 0; step < 128; ++step, v = std::nextafter(v, 1e30f))
    if (g(v) == 0) {
      p[k] = v;
      return p;
    }
  return std::nullopt;
}

TEST(Shadow, QuadLookupEqualsThePointLookup) {
  const Scene s = square_over_floor();
  std::mt19937_64 rng(test::test_seed(20261225));
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const float specials[] = {std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            3.0e38f,
                            -3.0e38f,
                            1.0e-40f,
                            0.0f,
                            -0.0f};
  int quads = 0, inside = 0, outside = 0, shadowed = 0, partial = 0, on_side = 0;
  for (const bool spot : {false, true})
    for (const DepthFormat f : {DepthFormat::D16, DepthFormat::D24, DepthFormat::D32F})
      for (const bool pcf : {false, true})
        for (const ShadowConfig::Bias bias :
             {ShadowConfig::Bias::PolygonOffset, ShadowConfig::Bias::Receiver}) {
          ShadowLight l;
          if (spot) {
            l.kind = ShadowLight::Kind::Spot;
            l.position = {0.3, 4, -0.2};
            l.direction = {-0.1, -1, 0.05};
            l.cone_deg = 80;
          } else {
            l.direction = {0.3, -1.0, 0.2};
          }
          ShadowConfig cfg;
          cfg.size = 96;
          cfg.format = f;
          cfg.pcf = pcf;
          cfg.bias_mode = bias;
          const ShadowMap map = ShadowMap::render(s, l, cfg);
          // Points exactly on the frustum's sides (|x|, |y| or |z| = w), where <= and < differ.
          std::vector<glm::vec3> sides;
          for (int i = 0; i < 3; ++i)
            for (const float sign : {-1.0f, 1.0f})
              for (int k = 0; k < 3; ++k)
                for (int b = 0; b < 3; ++b) {
                  const glm::vec3 base(0.7f * u(rng), 0.5f + 0.5f * u(rng), 0.7f * u(rng));
                  if (const auto q = on_frustum_side(map, base, i, sign, k)) sides.push_back(*q);
                }
          on_side += int(sides.size());
          ShadowStats quad_stats, point_stats;
          RecordingSink quad_sink, point_sink;
          quad_sink.map = point_sink.map = &map;
          for (int k = 0; k < 400; ++k) {
            std::array<glm::vec3, 4> P{}, N{};
            for (int p = 0; p < 4; ++p) {
              // Over the floor, under the square (shadowed), and far beyond (outside).
              const float r = (k % 5 == 0) ? 40.0f : (k % 2 ? 2.6f : 0.7f);
              P[std::size_t(p)] = {r * u(rng), 0.6f + 0.8f * u(rng), r * u(rng)};
              N[std::size_t(p)] = {u(rng), u(rng), u(rng)};
              if (k % 7 == 0) {  // a special value in one coordinate, or a zero / NaN normal
                const std::size_t w = std::size_t(rng() % 3);
                P[std::size_t(p)][int(w)] = specials[rng() % std::size(specials)];
                N[std::size_t(p)] = rng() % 2 ? glm::vec3(0) : glm::vec3(specials[0]);
              }
              if (spot && k % 11 == 0) P[std::size_t(p)] = {0.3f, 6.0f, -0.2f};  // w <= 0
              const std::size_t side = std::size_t(4 * k + p);
              if (side < sides.size()) P[std::size_t(p)] = sides[side];
            }
            std::array<ShadowLookup, 4> q;
            map.light_window_quad(P, q);
            ++quads;
            for (int p = 0; p < 4; ++p) {
              const ShadowLookup want =
                  map.lookup(P[std::size_t(p)], &N[std::size_t(p)], point_stats, nullptr);
              ShadowLookup& got = q[std::size_t(p)];
              ASSERT_EQ(got.inside, want.inside) << k << " " << p;
              for (int i = 0; i < 4; ++i)
                ASSERT_TRUE(same_bits(got.clip[i], want.clip[i])) << k << " " << p << " " << i;
              for (int i = 0; i < 3; ++i)
                ASSERT_TRUE(same_bits(got.window[i], want.window[i])) << k << " " << p;
              const std::uint16_t v =
                  map.visibility_of(got, N[std::size_t(p)], quad_stats, &quad_sink);
              ASSERT_EQ(
                  v, map.visibility(P[std::size_t(p)], N[std::size_t(p)], point_stats, &point_sink))
                  << k << " " << p;
              ASSERT_EQ(v, want.visibility);
              // The receiver bias, the reference and the texel: the point form's.
              ASSERT_TRUE(same_bits(got.bias, want.bias));
              ASSERT_EQ(got.ref, want.ref);
              ASSERT_EQ(got.tx, want.tx);
              ASSERT_EQ(got.ty, want.ty);
              inside += want.inside;
              outside += !want.inside;
              shadowed += want.visibility == 0;
              partial += want.visibility != 0 && want.visibility != kShadowVisibilityOne;
            }
          }
          ASSERT_EQ(quad_sink.taps, point_sink.taps);
          // point_stats counted each point twice (lookup and visibility).
          ShadowStats twice = quad_stats;
          twice += quad_stats;
          for (const auto& fld : kShadowStatsFields)
            EXPECT_EQ(twice.*fld.member, point_stats.*fld.member) << fld.name;
        }
  std::printf(
      "%d quads: %d points inside the light frustum (%d shadowed, %d partly lit), %d outside, "
      "%d exactly on its sides\n",
      quads, inside, shadowed, partial, outside, on_side);
  EXPECT_GT(on_side, 300);
  EXPECT_GT(inside, 20000);
  EXPECT_GT(shadowed, 2000);
  EXPECT_GT(partial, 100);
  EXPECT_GT(outside, 5000);
}

// The map is pass 1's depth buffer itself (moved, not copied): its storage is the key pass 1
// registered its depth surface under, so the lookups' taps (which register the map as the
// shadow-tap sink does: a depth surface of the map's format and size) name that surface; a key
// registered with another shape is a new surface (the storage of a freed buffer reused).
TEST(Shadow, MapStorageIsThePassDepthSurface) {
  const Scene s = square_over_floor();
  ShadowLight l;
  ShadowConfig cfg;
  cfg.size = 64;
  cfg.format = DepthFormat::D16;
  timing::WorkRecorder rec;
  rec.begin_pass("shadow_depth[0]", true);
  const ShadowMap map = ShadowMap::render(s, l, cfg, &rec);
  ASSERT_EQ(rec.trace().passes.size(), 1u);
  const timing::PassTrace& p = rec.trace().passes[0];
  ASSERT_GE(p.depth_surface, 0);
  const std::size_t surfaces = rec.trace().surfaces.size();
  const std::uint32_t id =
      rec.surface(map.depth().data().data(),
                  timing::Surface{"shadow map", timing::SurfaceKind::Depth, 2, {{64, 64}}});
  EXPECT_EQ(id, std::uint32_t(p.depth_surface));
  EXPECT_EQ(rec.trace().surfaces.size(), surfaces);  // found, not added
  const timing::Surface& d = rec.trace().surfaces[id];
  EXPECT_EQ(d.name, "shadow_depth[0] depth");
  EXPECT_EQ(d.kind, timing::SurfaceKind::Depth);
  EXPECT_EQ(d.bytes_per_element, 2);
  ASSERT_EQ(d.levels.size(), 1u);
  EXPECT_EQ(d.levels[0].width, 64);
  EXPECT_EQ(d.levels[0].height, 64);
  // The same key as a texture (another kind) is another surface.
  const std::uint32_t other = rec.surface(
      map.depth().data().data(), timing::Surface{"t", timing::SurfaceKind::Texture, 2, {{64, 64}}});
  EXPECT_NE(other, id);
  EXPECT_EQ(rec.trace().surfaces.size(), surfaces + 1);
  // A copy has storage of its own: it would be a different surface.
  const ShadowMap copy = map;
  EXPECT_NE(copy.depth().data().data(), map.depth().data().data());
}

TEST(Shadow, BadConfigurations) {
  const Scene s = square_over_floor();
  ShadowLight l;
  ShadowConfig cfg;
  cfg.size = 0;
  EXPECT_THROW(ShadowMap::render(s, l, cfg), ConfigError);
  cfg.size = 8192;  // > 2^max_viewport_bits
  EXPECT_THROW(ShadowMap::render(s, l, cfg), ConfigError);
  cfg.size = 64;
  l.direction = {0, 0, 0};
  EXPECT_THROW(ShadowMap::render(s, l, cfg), ConfigError);
  l.direction = {0, -1, 0};
  l.kind = ShadowLight::Kind::Spot;
  l.cone_deg = 180;
  EXPECT_THROW(ShadowMap::render(s, l, cfg), ConfigError);
  l.kind = ShadowLight::Kind::Directional;
  EXPECT_THROW(ShadowMap::render(Scene{}, l, cfg), ConfigError);
  cfg.bias_constant = -1;
  EXPECT_THROW(ShadowMap::render(s, l, cfg), ConfigError);
}

}  // namespace
}  // namespace fxr
