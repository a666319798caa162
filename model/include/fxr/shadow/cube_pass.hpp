// fxr/shadow/cube_pass.hpp — the cube pass: six 90° perspective views from one point, one per
// cube-map face in the texture unit's order and orientation (Vulkan §"Cube Map Face Selection",
// the table of model/src/texture/cube.cpp), and the point light's cube shadow map built from six
// of them (docs/shadows.md "Point lights: the cube shadow map", docs/effects.md "Cube passes").
//
// Face f looks along its major axis from the point; its camera's up is the direction in which the
// face's t (texel row, row 0 at the bottom) grows. Vulkan's faces are mirror images of what a
// right-handed lookAt camera sees (every face: the camera's right is −s), so a colour face is
// copied into its Texture with its columns reversed (cube_face_texel_x); a shadow face is never
// sampled through the texture unit's table (its lookup uses the face's own matrices) and needs
// no copy.
//
// A point light's shadow is six ShadowMaps (the 2D block unchanged: its pass 1, polygon offset,
// precision and PCF), each a perspective frustum a little wider than 90°: the face's 90° square
// covers window x, y in [g, size − g] and a guard band of g = kCubeShadowGuard texels around it is
// rendered too, so that the nearest texel and the whole 2×2 PCF footprint of any point the
// major-axis rule assigns to the face are real depths of that face (no clamp at a face edge or
// corner). The comparison is per-face depth (window z of the face's projection, the depth unit's
// integer encoding), not distance: the depth path stays integer and the same as the 2D maps'.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "fxr/shadow/shadow.hpp"
#include "fxr/texture/texture.hpp"

namespace fxr {

// The frame of face f: the direction it looks along (its major axis) and its camera's up.
struct CubeFaceFrame {
  glm::dvec3 forward{0, 0, 1}, up{0, 1, 0};
};
CubeFaceFrame cube_face_frame(CubeFace f);

// The camera and projection of face f of a cube pass from `centre`: perspective, aspect 1,
// fovy = 2·atan(size / (size − 2·guard)) (exactly 90° for guard 0), near/far as given.
void cube_face_view(const glm::dvec3& centre, CubeFace f, int size, int guard, double near,
                    double far, Camera& cam, Projection& proj);

// near/far of face f of a cube pass fitted to the scene (docs/shadows.md "Point lights"): every
// triangle is clipped (float64) to the face's frustum sides; over the clipped polygons (z the
// depth along the face's axis) far = 1.01 z_max and near = min(0.9 z_min, far / 1000) (at least
// far / 10^6): far:near = 1000, the seed's rule for a 24-bit buffer, unless geometry is nearer.
// A face that sees nothing gets [0.1, 100].
void cube_face_fit_range(const Scene& scene, const glm::dvec3& centre, CubeFace f, int size,
                         int guard, double& near, double& far);

// Column of a face's Texture that window column x (0 .. size − 1) of its rendered image fills
// (the mirror above); rows are the same (both count from the bottom).
inline int cube_face_texel_x(int size, int x) {
  return size - 1 - x;
}

inline constexpr int kCubeShadowGuard = 1;  // texels of guard band around each shadow face

// A point light's six depth faces: near/far as given for all six, or (near <= 0) fitted per face
// (cube_face_fit_range).
struct CubeShadowLight {
  glm::dvec3 position{0, 5, 0};
  double near = 0, far = 0;
};

class CubeShadowMap {
 public:
  CubeShadowMap() = default;
  // Six rendered faces (face_light(l, f, size) each, in CubeFace order) of a light at position.
  // (A vector: a ShadowMap is move-constructible, not assignable.)
  CubeShadowMap(std::vector<ShadowMap> faces, const glm::dvec3& position);
  // The ShadowLight of face f (a spot light with the face's frame, the widened cone and l's
  // near/far as given). Throws ConfigError when size < 2·kCubeShadowGuard + 2.
  static ShadowLight face_light(const CubeShadowLight& l, CubeFace f, int size);
  // Pass 1 of all six faces (ShadowMap::render of face_light(l, f, cfg.size) each; the composed
  // pipeline renders the faces itself, one recorded pass each).
  static CubeShadowMap render(const Scene& scene, const CubeShadowLight& l,
                              const ShadowConfig& cfg);

  // The face that holds the point: the texture unit's major-axis rule (cube_face_coords) on the
  // FP32 vector from the light to the point.
  CubeFace face_of(const glm::vec3& world_pos) const;
  // Pass 2 on that face (ShadowMap::lookup); visibility is u1.8 as for the 2D maps.
  ShadowLookup lookup(const glm::vec3& world_pos, const glm::vec3* world_normal, ShadowStats& stats,
                      ShadowTexelSink* sink = nullptr) const;
  std::uint16_t visibility(const glm::vec3& world_pos, const glm::vec3& world_normal,
                           ShadowStats& stats, ShadowTexelSink* sink = nullptr) const {
    return face(face_of(world_pos)).visibility(world_pos, world_normal, stats, sink);
  }
  const ShadowMap& face(CubeFace f) const { return faces_[std::size_t(f)]; }
  glm::vec3 position() const { return position_; }

 private:
  std::vector<ShadowMap> faces_;  // six, in CubeFace order
  glm::vec3 position_{0};         // FP32, as the fragment program computes P − light
};

}  // namespace fxr
