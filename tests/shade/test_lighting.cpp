// The seed's illumination equation (fxr/lighting/lighting.hpp) against a direct float64 evaluation
// written here from the equation, and the shading modes' structure.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/seed.hpp"
#include "fxr/lighting/lighting.hpp"
#include "fxr/scene/effects.hpp"

namespace fxr {
namespace {

using glm::dvec3;

// I = I_a k_a + sum_p A_p I_p (k_d (N.L_p) + k_s (R_p.V)^n), per channel, in double.
struct OracleLight {
  bool directional;
  dvec3 pos_or_dir;  // position, or the direction the light travels
  dvec3 intensity;
  int att;  // 0 seed, 1 none, 2 polynomial
  double c0, c1, c2;
};

dvec3 oracle(const std::vector<OracleLight>& lights, dvec3 ia, dvec3 ka, dvec3 kd, dvec3 ks,
             double n, bool blinn, dvec3 P, dvec3 N, dvec3 eye) {
  dvec3 I = ia * ka;
  const double de = std::sqrt(glm::dot(eye - P, eye - P));
  const dvec3 V = (eye - P) / de;
  for (const OracleLight& l : lights) {
    dvec3 L;
    double A = 1;
    if (l.directional) {
      L = -l.pos_or_dir / std::sqrt(glm::dot(l.pos_or_dir, l.pos_or_dir));
    } else {
      const dvec3 d = l.pos_or_dir - P;
      const double dl = std::sqrt(glm::dot(d, d));
      L = d / dl;
      if (l.att == 0) A = 1 / ((dl + de) * (dl + de));  // seed: d_p = |P - light| + |P - eye|
      if (l.att == 2) A = 1 / (l.c0 + l.c1 * dl + l.c2 * dl * dl);
    }
    const double ndl = glm::dot(N, L);
    if (ndl <= 0) continue;
    double spec;
    if (blinn) {
      const dvec3 H = (L + V) / std::sqrt(glm::dot(L + V, L + V));
      spec = std::pow(std::max(glm::dot(N, H), 0.0), n);
    } else {
      const dvec3 R = 2 * ndl * N - L;
      spec = std::pow(std::max(glm::dot(R, V), 0.0), n);
    }
    I += A * l.intensity * (kd * ndl + ks * spec);
  }
  return I;
}

TEST(Lighting, MatchesFloat64EquationRandom) {
  std::mt19937_64 rng(test::test_seed(20261213));
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  auto rvec = [&] { return dvec3(u(rng), u(rng), u(rng)); };
  for (int iter = 0; iter < 3000; ++iter) {
    Scene s;
    s.camera.eye = rvec() * 6.0 + dvec3(0, 0, 8);
    s.ambient = {u01(rng), u01(rng), u01(rng)};
    std::vector<OracleLight> ol;
    const int nl = 1 + int(rng() % 3);
    for (int i = 0; i < nl; ++i) {
      SceneLight l;
      const int kind = int(rng() % 4);
      l.type = kind == 0 ? LightType::Directional : LightType::Point;
      l.position = rvec() * 5.0;
      l.direction = rvec() + dvec3(0, 0, -0.01);
      l.color = {u01(rng), u01(rng), u01(rng)};
      l.intensity = 1 + 30 * u01(rng);
      l.attenuation = kind == 1   ? Attenuation::Seed
                      : kind == 2 ? Attenuation::None
                                  : Attenuation::Polynomial;
      l.constant = 0.5 + u01(rng);
      l.linear = u01(rng);
      l.quadratic = u01(rng);
      if (l.type == LightType::Directional) l.attenuation = Attenuation::None;
      s.lights.push_back(l);
      ol.push_back({l.type == LightType::Directional,
                    l.type == LightType::Directional ? l.direction : l.position,
                    l.color * l.intensity,
                    l.attenuation == Attenuation::Seed   ? 0
                    : l.attenuation == Attenuation::None ? 1
                                                         : 2,
                    l.constant, l.linear, l.quadratic});
    }
    // Round the inputs to float first so that the oracle sees what the shader sees.
    auto f = [](dvec3 v) { return dvec3(glm::vec3(v)); };
    for (OracleLight& l : ol) {
      l.pos_or_dir = f(l.pos_or_dir);
      l.intensity = f(l.intensity);
    }
    const LightingEnv env = lighting_env(s);
    ShadeMaterial m;
    m.ka = glm::vec3(u01(rng), u01(rng), u01(rng));
    m.kd = glm::vec3(u01(rng), u01(rng), u01(rng));
    m.ks = glm::vec3(u01(rng), u01(rng), u01(rng));
    m.shininess = float(1 + 100 * u01(rng));
    m.blinn = rng() % 2;
    const glm::vec3 P(rvec() * 2.0);
    const glm::vec3 N = glm::normalize(glm::vec3(rvec()) + glm::vec3(0, 0, 0.01f));
    LightingStats st;
    const glm::vec3 got = illuminate(env, m, P, N, nullptr, st);
    const dvec3 want = oracle(ol, f(s.ambient), dvec3(m.ka), dvec3(m.kd), dvec3(m.ks), m.shininess,
                              m.blinn, dvec3(P), dvec3(N), f(s.camera.eye));
    for (int c = 0; c < 3; ++c) {
      // FP32 shader arithmetic: a few ulps per operation; (R.V)^n amplifies the error of R.V
      // by n, so the bound is relative to the magnitude with an n-scaled term.
      const double tol = 1e-5 * (1 + m.shininess) * (std::abs(want[c]) + 1e-3) + 1e-6;
      ASSERT_NEAR(got[c], want[c], tol) << "iteration " << iter << " channel " << c;
    }
    EXPECT_EQ(st.evaluations, 1u);
    EXPECT_EQ(st.light_terms, std::uint64_t(nl));
  }
}

TEST(Lighting, LegacyLightIsTheOldFormula) {
  // light {direction, colour, ambient a} with k_a = k_d = k: k (a + (1 - a) N.L) colour.
  Scene s;
  s.light = Light{};
  s.light->direction = {0, 0, -1};
  s.light->color = {1.0, 0.5, 0.25};
  s.light->ambient = 0.2;
  const LightingEnv env = lighting_env(s);
  ShadeMaterial m;
  m.ka = m.kd = glm::vec3(0.8f, 0.6f, 0.4f);
  LightingStats st;
  const glm::vec3 n = glm::normalize(glm::vec3(0.3f, 0.2f, 1.0f));
  const glm::vec3 got = illuminate(env, m, glm::vec3(0), n, nullptr, st);
  const double ndl = double(n.z);
  const dvec3 k(0.8, 0.6, 0.4), col(1.0, 0.5, 0.25);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(got[c], k[c] * (0.2 + 0.8 * ndl) * col[c], 1e-6);
}

TEST(Lighting, VisibilityScalesEachLight) {
  Scene s;
  s.ambient = {0, 0, 0};
  SceneLight a, b;
  a.type = b.type = LightType::Directional;
  a.direction = {0, 0, -1};
  b.direction = {0, -1, -1};
  s.lights = {a, b};
  const LightingEnv env = lighting_env(s);
  ShadeMaterial m;
  LightingStats st;
  const glm::vec3 N(0, 0, 1);
  const float v0[2] = {0, 1}, v1[2] = {1, 0};
  const glm::vec3 only_b = illuminate(env, m, glm::vec3(0), N, v0, st);
  const glm::vec3 only_a = illuminate(env, m, glm::vec3(0), N, v1, st);
  const glm::vec3 both = illuminate(env, m, glm::vec3(0), N, nullptr, st);
  EXPECT_NEAR(only_a.x, 1.0, 1e-6);
  EXPECT_NEAR(only_b.x, std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(both.x, only_a.x + only_b.x, 1e-6);
}

TEST(Lighting, SpotConeAndBackFacing) {
  Scene s;
  s.ambient = {0, 0, 0};
  SceneLight l;
  l.type = LightType::Spot;
  l.position = {0, 0, 5};
  l.direction = {0, 0, -1};
  l.spot_cutoff_deg = 10;
  l.attenuation = Attenuation::None;
  s.lights = {l};
  const LightingEnv env = lighting_env(s);
  ShadeMaterial m;
  LightingStats st;
  EXPECT_NEAR(illuminate(env, m, glm::vec3(0), glm::vec3(0, 0, 1), nullptr, st).x, 1.0, 1e-6);
  // 45 degrees off axis: outside the 10-degree cone.
  EXPECT_EQ(illuminate(env, m, glm::vec3(5, 0, 0), glm::vec3(0, 0, 1), nullptr, st).x, 0.0f);
  // Facing away: no diffuse, no specular.
  m.ks = glm::vec3(1);
  EXPECT_EQ(illuminate(env, m, glm::vec3(0), glm::vec3(0, 0, -1), nullptr, st).x, 0.0f);
}

TEST(Effects, AttributeLayoutPerMode) {
  ObjectEffects e;
  e.lit = true;
  e.shading = Shading::Flat;
  EXPECT_EQ(attribute_layout(e).count, 0);  // flat: one colour per triangle, no attributes
  e.shading = Shading::Gouraud;
  EXPECT_EQ(attribute_layout(e).count, 4);  // the lit colour
  EXPECT_EQ(attribute_layout(e).color, 0);
  e.shading = Shading::Phong;
  AttributeLayout l = attribute_layout(e);
  EXPECT_EQ(l.count, 6);  // normal + position
  EXPECT_EQ(l.color, -1);
  e.texture = e.bump = true;
  l = attribute_layout(e);
  EXPECT_EQ(l.count, 11);  // + uv + tangent
  e.vertex_colors = true;
  e.environment = true;
  EXPECT_LE(attribute_layout(e).count, kMaxAttributes);
}

}  // namespace
}  // namespace fxr
