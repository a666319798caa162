// The seed's illumination equation (fxr/lighting/lighting.hpp) against a direct float64 evaluation
// written here from the equation, and the shading modes' structure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "common/seed.hpp"
#include "fxr/lighting/lighting.hpp"
#include "fxr/lighting/lighting_quad.hpp"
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

// illuminate_quad is illuminate() per pixel, bit for bit: random environments with every light
// type and attenuation, Phong and Blinn, k_s zero or not, shininess 0, visibilities (0, 1,
// partial), and the degenerate cases of the scalar form's branches (P on the eye or on a light,
// zero and non-finite normals, back-facing lights, spot cones), in random live masks.
TEST(Lighting, QuadFormIsTheScalarFormBitForBit) {
  std::mt19937_64 rng(test::test_seed(20261224));
  std::uniform_real_distribution<float> u(-1, 1), u01(0, 1);
  auto vec = [&](float s) { return glm::vec3(u(rng), u(rng), u(rng)) * s; };
  auto bits = [](float f) {
    std::uint32_t b;
    std::memcpy(&b, &f, 4);
    return b;
  };
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  int compared = 0, specular_pows = 0;
  for (int iter = 0; iter < 4000; ++iter) {
    LightingEnv env;
    env.ambient = glm::vec3(u01(rng), u01(rng), u01(rng)) * 0.3f;
    env.eye = vec(6);
    const int nl = int(rng() % 4);
    for (int i = 0; i < nl; ++i) {
      ShadeLight l;
      l.type = LightType(rng() % 3);
      l.position = vec(5);
      l.to_light = glm::normalize(vec(1) + glm::vec3(0, 0, 0.01f));
      l.spot_dir = glm::normalize(vec(1) + glm::vec3(0.01f, 0, 0));
      l.intensity = glm::vec3(u01(rng), u01(rng), u01(rng)) * (rng() % 2 ? 1.0f : 60.0f);
      l.attenuation = l.type == LightType::Directional ? Attenuation::None : Attenuation(rng() % 3);
      l.c0 = 1 + u01(rng);
      l.c1 = u01(rng);
      l.c2 = u01(rng);
      l.cos_cutoff = u(rng);
      l.spot_exponent = float(rng() % 3) * 4.0f;
      env.lights.push_back(l);
    }
    QuadMaterial qm;
    qm.ks = rng() % 4 == 0 ? glm::vec3(0) : glm::vec3(u01(rng), u01(rng), u01(rng));
    qm.shininess = rng() % 8 == 0 ? 0.0f : float(1 + rng() % 80);
    qm.blinn = rng() % 2 == 0;
    std::array<glm::vec3, 4> P{}, N{};
    std::vector<float> vis(4 * std::size_t(nl));
    for (int p = 0; p < 4; ++p) {
      qm.ka[std::size_t(p)] = glm::vec3(u01(rng), u01(rng), u01(rng));
      qm.kd[std::size_t(p)] = glm::vec3(u01(rng), u01(rng), u01(rng));
      P[std::size_t(p)] = vec(3);
      N[std::size_t(p)] = glm::normalize(vec(1) + glm::vec3(0, 0.01f, 0));
      switch (rng() % 12) {
        case 0:
          P[std::size_t(p)] = env.eye;
          break;  // V undefined: (0, 0, 1)
        case 1:
          if (nl > 0) P[std::size_t(p)] = env.lights[0].position;  // L undefined: (0, 0, 1)
          break;
        case 2:
          N[std::size_t(p)] = glm::vec3(0);
          break;
        case 3:
          N[std::size_t(p)] = glm::vec3(nan, 0, 1);
          break;
        case 4:
          N[std::size_t(p)] = glm::vec3(inf, 0, 0);
          break;
        default:
          break;
      }
      for (int i = 0; i < nl; ++i) {
        const int k = int(rng() % 4);
        vis[std::size_t(p * nl + i)] = k == 0 ? 0.0f : (k == 1 ? u01(rng) : 1.0f);
      }
    }
    const bool with_vis = nl > 0 && rng() % 2 == 0;
    const unsigned live = unsigned(rng() % 16);
    LightingStats sq, ss;
    std::array<glm::vec3, 4> out{};
    out.fill(glm::vec3(-7));
    illuminate_quad(env, qm, P, N, with_vis ? vis.data() : nullptr, live, out, sq);
    for (int p = 0; p < 4; ++p) {
      if (!(live & (1u << p))) {
        EXPECT_EQ(out[std::size_t(p)], glm::vec3(-7)) << "a pixel outside the mask written";
        continue;
      }
      ShadeMaterial m;
      m.ka = qm.ka[std::size_t(p)];
      m.kd = qm.kd[std::size_t(p)];
      m.ks = qm.ks;
      m.shininess = qm.shininess;
      m.blinn = qm.blinn;
      const glm::vec3 want = illuminate(env, m, P[std::size_t(p)], N[std::size_t(p)],
                                        with_vis ? vis.data() + std::size_t(p * nl) : nullptr, ss);
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(bits(out[std::size_t(p)][c]), bits(want[c]))
            << "iteration " << iter << " pixel " << p << " channel " << c << ": "
            << out[std::size_t(p)][c] << " against " << want[c];
      ++compared;
      if (qm.ks != glm::vec3(0) && want != env.ambient * m.ka) ++specular_pows;
    }
    EXPECT_EQ(sq.evaluations, ss.evaluations);
    EXPECT_EQ(sq.light_terms, ss.light_terms);
  }
  EXPECT_GT(compared, 6000);
  EXPECT_GT(specular_pows, 1000);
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
