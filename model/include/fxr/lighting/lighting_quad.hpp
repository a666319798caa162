// fxr/lighting/lighting_quad.hpp — illuminate() (lighting.hpp) on the four pixels of a quad at
// once, pixel p in lane p of four-wide float vectors (GCC vector extensions: SSE on x86-64).
// Every lane takes the same IEEE single-precision operations in the same order as the scalar
// illuminate() — glm::dot as (x*x' + y*y') + z*z', glm::length as the square root of it, each
// `a ? b : c` as a per-lane select, std::max(x, 0) as x < 0 ? 0 : x — so each lane's result is
// illuminate()'s bit for bit (fxr/common/float_lanes.hpp); only spec_pow()'s std::pow is called
// per lane, for the lanes whose scalar evaluation calls it.
#pragma once

#include <array>
#include <cstdint>

#include "fxr/common/float_lanes.hpp"
#include "fxr/lighting/lighting.hpp"

namespace fxr {
namespace lighting_lanes {

using lanes::F4;
using lanes::I4;
using lanes::select;
using lanes::splat;
using lanes::sqrt4;

struct V3 {
  F4 x, y, z;
};
inline V3 splat(const glm::vec3& v) {
  return {splat(v.x), splat(v.y), splat(v.z)};
}
inline F4 dot(const V3& a, const V3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;  // (x + y) + z, as glm's compute_dot
}

}  // namespace lighting_lanes

// k_a and k_d per pixel; k_s, the shininess and Blinn's choice are the quad's (one material).
struct QuadMaterial {
  std::array<glm::vec3, 4> ka{}, kd{};
  glm::vec3 ks{0};
  float shininess = 32;
  bool blinn = false;
};

// out[p] = illuminate(env, {m.ka[p], m.kd[p], m.ks, m.shininess, m.blinn}, P[p], N[p],
// visibility ? visibility + p * env.lights.size() : nullptr, stats) for every pixel p of `live`
// (bit p); the others are left as they are. The counters as those four calls.
inline void illuminate_quad(const LightingEnv& env, const QuadMaterial& m,
                            const std::array<glm::vec3, 4>& P, const std::array<glm::vec3, 4>& N,
                            const float* visibility, unsigned live, std::array<glm::vec3, 4>& out,
                            LightingStats& stats) {
  using namespace lighting_lanes;
  // Live pixels (without -mpopcnt __builtin_popcount is a libgcc call).
  const int n_live =
      int((live & 1u) + ((live >> 1) & 1u) + ((live >> 2) & 1u) + ((live >> 3) & 1u));
  if (n_live == 0) return;
  stats.evaluations += std::uint64_t(n_live);
  stats.light_terms += std::uint64_t(n_live) * env.lights.size();
  const I4 lanes = {live & 1u ? -1 : 0, live & 2u ? -1 : 0, live & 4u ? -1 : 0, live & 8u ? -1 : 0};
  const V3 p{F4{P[0].x, P[1].x, P[2].x, P[3].x}, F4{P[0].y, P[1].y, P[2].y, P[3].y},
             F4{P[0].z, P[1].z, P[2].z, P[3].z}};
  const V3 n{F4{N[0].x, N[1].x, N[2].x, N[3].x}, F4{N[0].y, N[1].y, N[2].y, N[3].y},
             F4{N[0].z, N[1].z, N[2].z, N[3].z}};
  const V3 ka{F4{m.ka[0].x, m.ka[1].x, m.ka[2].x, m.ka[3].x},
              F4{m.ka[0].y, m.ka[1].y, m.ka[2].y, m.ka[3].y},
              F4{m.ka[0].z, m.ka[1].z, m.ka[2].z, m.ka[3].z}};
  const V3 kd{F4{m.kd[0].x, m.kd[1].x, m.kd[2].x, m.kd[3].x},
              F4{m.kd[0].y, m.kd[1].y, m.kd[2].y, m.kd[3].y},
              F4{m.kd[0].z, m.kd[1].z, m.kd[2].z, m.kd[3].z}};
  const F4 zero = splat(0.0f), one = splat(1.0f);
  // I = I_a k_a; V = (eye - P) / |eye - P|, or (0, 0, 1).
  V3 I{splat(env.ambient.x) * ka.x, splat(env.ambient.y) * ka.y, splat(env.ambient.z) * ka.z};
  const V3 to_eye{splat(env.eye.x) - p.x, splat(env.eye.y) - p.y, splat(env.eye.z) - p.z};
  const F4 eye_dist = sqrt4(dot(to_eye, to_eye));
  const I4 eye_ok = eye_dist > zero;
  const V3 V{select(eye_ok, to_eye.x / eye_dist, zero), select(eye_ok, to_eye.y / eye_dist, zero),
             select(eye_ok, to_eye.z / eye_dist, one)};
  // spec_pow per lane, for the lanes of `need` only (the others: 0, not used).
  auto spec_pow4 = [](F4 x, float e, I4 need) {
    F4 r = splat(0.0f);
    for (int i = 0; i < 4; ++i)
      if (need[i]) r[i] = spec_pow(x[i], e);
    return r;
  };
  const bool specular = m.ks != glm::vec3(0);
  const std::size_t nl = env.lights.size();
  for (std::size_t li = 0; li < nl; ++li) {
    const ShadeLight& l = env.lights[li];
    V3 L = splat(l.to_light);
    F4 att = one;
    if (l.type != LightType::Directional) {
      const V3 d{splat(l.position.x) - p.x, splat(l.position.y) - p.y, splat(l.position.z) - p.z};
      const F4 dist = sqrt4(dot(d, d));
      const I4 ok = dist > zero;
      L = {select(ok, d.x / dist, zero), select(ok, d.y / dist, zero), select(ok, d.z / dist, one)};
      if (l.attenuation == Attenuation::Seed) {
        const F4 dp = dist + eye_dist;
        att = select(dp > zero, one / (dp * dp), one);
      } else if (l.attenuation == Attenuation::Polynomial) {
        att = one / (splat(l.c0) + splat(l.c1) * dist + splat(l.c2) * dist * dist);
      }
      if (l.type == LightType::Spot) {
        const F4 c = -dot(L, splat(l.spot_dir));
        const I4 in = c >= splat(l.cos_cutoff);
        att *= select(in, spec_pow4(c, l.spot_exponent, in & lanes), zero);
      }
    }
    if (visibility)
      att *=
          F4{visibility[li], visibility[nl + li], visibility[2 * nl + li], visibility[3 * nl + li]};
    // The scalar form goes on unless att == 0 or ndl <= 0 (a NaN goes on).
    const F4 ndl = dot(n, L);
    const I4 active = lanes & (att != zero) & ~(ndl <= zero);
    if (!(active[0] | active[1] | active[2] | active[3])) continue;
    F4 spec = zero;
    if (specular) {
      if (m.blinn) {
        const V3 h{L.x + V.x, L.y + V.y, L.z + V.z};
        const F4 hl = sqrt4(dot(h, h));
        const I4 h_ok = hl > zero;
        const F4 x = dot(n, V3{h.x / hl, h.y / hl, h.z / hl});
        spec = select(h_ok, spec_pow4(select(x < zero, zero, x), m.shininess, active & h_ok), zero);
      } else {
        const F4 t = splat(2.0f) * ndl;
        const V3 R{t * n.x - L.x, t * n.y - L.y, t * n.z - L.z};
        const F4 x = dot(R, V);
        spec = spec_pow4(select(x < zero, zero, x), m.shininess, active);
      }
    }
    // I += (att I_p) (k_d ndl + k_s spec), per channel.
    const F4 ax = att * splat(l.intensity.x), ay = att * splat(l.intensity.y),
             az = att * splat(l.intensity.z);
    I.x = select(active, I.x + ax * (kd.x * ndl + splat(m.ks.x) * spec), I.x);
    I.y = select(active, I.y + ay * (kd.y * ndl + splat(m.ks.y) * spec), I.y);
    I.z = select(active, I.z + az * (kd.z * ndl + splat(m.ks.z) * spec), I.z);
  }
  for (int i = 0; i < 4; ++i)
    if (live & (1u << i)) out[std::size_t(i)] = glm::vec3(I.x[i], I.y[i], I.z[i]);
}

}  // namespace fxr
