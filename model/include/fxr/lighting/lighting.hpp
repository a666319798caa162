// fxr/lighting/lighting.hpp — the seed's illumination equation in FP32 (shader arithmetic, GLM),
// shared by the vertex stage (flat, Gouraud) and the fragment programs (Phong):
//
//   I = I_a k_a + sum_p  A_p I_p (k_d max(N.L_p, 0) + k_s max(R_p.V, 0)^n)     per channel,
//
// R_p = 2 (N.L_p) N - L_p (Blinn-Phong: N.H_p, H_p = normalize(L_p + V)); the specular term is 0
// where N.L_p <= 0. A_p, the attenuation: seed 1/d_p^2 with d_p = |P - light| + |P - eye| (the
// seed's heuristic atmospheric attenuation), none 1, polynomial 1/(c + l d + q d^2) with
// d = |P - light|; directional lights are never attenuated; a spot light multiplies by
// max(-L.D, 0)^e inside its cone and 0 outside. I_p = light colour * intensity. A visibility
// factor per light (shadow maps) multiplies its term. Everything is float and in world space.
// Header-only so that the vertex stage uses the same code without linking the fragment units.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "fxr/common/fields.hpp"
#include "fxr/scene/scene.hpp"

namespace fxr {

struct ShadeLight {
  LightType type = LightType::Directional;
  glm::vec3 position{0};
  glm::vec3 to_light{0, 0, 1};   // directional: -normalize(direction)
  glm::vec3 spot_dir{0, 0, -1};  // spot: normalize(direction), the way light travels
  glm::vec3 intensity{1};        // colour * intensity
  Attenuation attenuation = Attenuation::None;
  float c0 = 1, c1 = 0, c2 = 0;
  float cos_cutoff = 0, spot_exponent = 0;
  bool casts_shadows = false;
};

struct LightingEnv {
  std::vector<ShadeLight> lights;
  glm::vec3 ambient{0};  // I_a
  glm::vec3 eye{0, 0, 5};
  bool any() const { return !lights.empty() || ambient != glm::vec3(0); }
};

struct ShadeMaterial {
  glm::vec3 ka{1}, kd{1}, ks{0};
  float shininess = 32;
  bool blinn = false;
};

struct LightingStats {
  std::uint64_t evaluations = 0, light_terms = 0;
  LightingStats& operator+=(const LightingStats& o) { return add_counters(*this, o); }
};
inline constexpr CounterField<LightingStats> kLightingStatsFields[] = {
    {"evaluations", &LightingStats::evaluations, "evaluations",
     "illuminate() calls (vertices or faces; fragments for Phong)"},
    {"light_terms", &LightingStats::light_terms, "terms", "per-light terms evaluated"},
};
constexpr std::span<const CounterField<LightingStats>> stat_fields(const LightingStats*) {
  return kLightingStatsFields;
}
static_assert(table_complete(kLightingStatsFields),
              "LightingStats: a member is missing from its field table");

// The scene's lights rounded once to float. The legacy single `light` {direction, colour,
// ambient a} becomes one directional light of intensity (1 - a) * colour and I_a = a * colour,
// which with k_a = k_d = k and k_s = 0 is the legacy formula k (a + (1 - a) N.L) colour.
inline LightingEnv lighting_env(const Scene& s) {
  LightingEnv env;
  env.eye = glm::vec3(s.camera.eye);
  if (s.light) {
    ShadeLight l;
    l.type = LightType::Directional;
    l.to_light = glm::vec3(-glm::normalize(s.light->direction));
    l.intensity = glm::vec3(s.light->color * (1.0 - s.light->ambient));
    env.lights.push_back(l);
    env.ambient = glm::vec3(s.light->color * s.light->ambient);
    return env;
  }
  if (s.lights.empty()) return env;  // unlit scene: no ambient either
  env.ambient = glm::vec3(s.ambient);
  for (const SceneLight& sl : s.lights) {
    ShadeLight l;
    l.type = sl.type;
    l.position = glm::vec3(sl.position);
    l.to_light = glm::vec3(-glm::normalize(sl.direction));
    l.spot_dir = glm::vec3(glm::normalize(sl.direction));
    l.intensity = glm::vec3(sl.color * sl.intensity);
    l.attenuation = sl.type == LightType::Directional ? Attenuation::None : sl.attenuation;
    l.c0 = float(sl.constant);
    l.c1 = float(sl.linear);
    l.c2 = float(sl.quadratic);
    l.cos_cutoff = float(std::cos(glm::radians(sl.spot_cutoff_deg)));
    l.spot_exponent = float(sl.spot_exponent);
    l.casts_shadows = sl.casts_shadows;
    env.lights.push_back(l);
  }
  return env;
}

// k_a, k_d default to the base colour (the object colour or the vertex colour).
inline ShadeMaterial shade_material(const Object& o, const glm::vec3& base) {
  ShadeMaterial m;
  m.ka = m.kd = base;
  if (o.material) {
    if (o.material->ka) m.ka = glm::vec3(*o.material->ka);
    if (o.material->kd) m.kd = glm::vec3(*o.material->kd);
    m.ks = glm::vec3(o.material->ks);
    m.shininess = float(o.material->shininess);
    m.blinn = o.material->specular == SpecularModel::Blinn;
  }
  return m;
}

// x^n for x in [0, 1], n >= 0 (0^0 = 1).
inline float spec_pow(float x, float n) {
  return n == 0 ? 1.0f : (x > 0 ? std::pow(x, n) : 0.0f);
}

// I at world point P with unit normal N; visibility[p] multiplies light p's term when given.
inline glm::vec3 illuminate(const LightingEnv& env, const ShadeMaterial& m, const glm::vec3& P,
                            const glm::vec3& N, const float* visibility, LightingStats& stats) {
  ++stats.evaluations;
  glm::vec3 I = env.ambient * m.ka;
  const glm::vec3 to_eye = env.eye - P;
  const float eye_dist = glm::length(to_eye);
  const glm::vec3 V = eye_dist > 0 ? to_eye / eye_dist : glm::vec3(0, 0, 1);
  for (std::size_t p = 0; p < env.lights.size(); ++p) {
    const ShadeLight& l = env.lights[p];
    ++stats.light_terms;
    glm::vec3 L = l.to_light;
    float att = 1;
    if (l.type != LightType::Directional) {
      const glm::vec3 d = l.position - P;
      const float dist = glm::length(d);
      L = dist > 0 ? d / dist : glm::vec3(0, 0, 1);
      if (l.attenuation == Attenuation::Seed) {
        const float dp = dist + eye_dist;
        att = dp > 0 ? 1.0f / (dp * dp) : 1.0f;
      } else if (l.attenuation == Attenuation::Polynomial) {
        att = 1.0f / (l.c0 + l.c1 * dist + l.c2 * dist * dist);
      }
      if (l.type == LightType::Spot) {
        const float c = -glm::dot(L, l.spot_dir);
        att *= c >= l.cos_cutoff ? spec_pow(c, l.spot_exponent) : 0.0f;
      }
    }
    if (visibility) att *= visibility[p];
    if (att == 0) continue;
    const float ndl = glm::dot(N, L);
    if (ndl <= 0) continue;
    float spec = 0;
    if (m.ks != glm::vec3(0)) {
      if (m.blinn) {
        const glm::vec3 h = L + V;
        const float hl = glm::length(h);
        spec = hl > 0 ? spec_pow(std::max(glm::dot(N, h / hl), 0.0f), m.shininess) : 0.0f;
      } else {
        const glm::vec3 R = 2.0f * ndl * N - L;
        spec = spec_pow(std::max(glm::dot(R, V), 0.0f), m.shininess);
      }
    }
    I += att * l.intensity * (m.kd * ndl + m.ks * spec);
  }
  return I;
}

// Normalize, or (0, 0, 0) for a zero or non-finite vector (then only ambient light reaches it).
inline glm::vec3 safe_normalize(const glm::vec3& n) {
  const float len2 = glm::dot(n, n);
  return (len2 > 0 && std::isfinite(len2)) ? n / std::sqrt(len2) : glm::vec3(0);
}

}  // namespace fxr
