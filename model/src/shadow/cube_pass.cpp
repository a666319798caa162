// The cube pass and the point light's cube shadow map (fxr/shadow/cube_pass.hpp,
// docs/shadows.md "Point lights: the cube shadow map").
#include "fxr/shadow/cube_pass.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace fxr {
void cube_face_fit_range(const Scene& scene, const glm::dvec3& centre, CubeFace f, int size,
                         int guard, double& near, double& far) {
  // Each triangle in the face's frame (x right, y up, z along the axis), clipped to the frustum's
  // four sides t z -+ x >= 0, t z -+ y >= 0 (Sutherland-Hodgman, float64); the clipped polygons'
  // depths bound what the face sees.
  const CubeFaceFrame fr = cube_face_frame(f);
  const glm::dvec3 right = glm::cross(fr.forward, fr.up);
  const double t = double(size) / double(size - 2 * guard);
  double zmin = std::numeric_limits<double>::infinity(), zmax = 0;
  std::vector<glm::dvec3> poly, next;
  for (const Object& ob : scene.objects) {
    std::vector<glm::dvec3> w;
    w.reserve(ob.mesh.positions.size());
    for (const glm::dvec3& p : ob.mesh.positions) {
      const glm::dvec3 q = glm::dvec3(ob.model * glm::dvec4(p, 1.0)) - centre;
      w.push_back({glm::dot(q, right), glm::dot(q, fr.up), glm::dot(q, fr.forward)});
    }
    for (const auto& tri : ob.mesh.triangles) {
      poly = {w[tri[0]], w[tri[1]], w[tri[2]]};
      for (int plane = 0; plane < 4 && !poly.empty(); ++plane) {
        const int axis = plane / 2;
        const double sgn = plane % 2 ? -1.0 : 1.0;
        auto dist = [&](const glm::dvec3& v) { return t * v.z - sgn * v[axis]; };
        next.clear();
        for (std::size_t i = 0; i < poly.size(); ++i) {
          const glm::dvec3& a = poly[i];
          const glm::dvec3& b = poly[(i + 1) % poly.size()];
          const double da = dist(a), db = dist(b);
          if (da >= 0) next.push_back(a);
          if ((da >= 0) != (db >= 0)) next.push_back(a + (da / (da - db)) * (b - a));
        }
        std::swap(poly, next);
      }
      for (const glm::dvec3& v : poly) {
        zmin = std::min(zmin, v.z);
        zmax = std::max(zmax, v.z);
      }
    }
  }
  if (!(zmax > 0)) {  // the face sees nothing
    near = 0.1;
    far = 100;
    return;
  }
  // far:near = 1000 (the seed's rule for a 24-bit buffer) unless something is nearer: the
  // receiver's world position is interpolated in s15.AF, so a tight near plane would turn its
  // 2^-(AF+1) rounding into many depth LSBs where the constant bias is a few (docs/shadows.md).
  far = 1.01 * zmax;
  near = std::max(std::min(0.9 * zmin, 1e-3 * far), 1e-6 * far);
}

CubeFaceFrame cube_face_frame(CubeFace f) {
  // Vulkan's table (§"Cube Map Face Selection"): face, major axis, and t's direction tc with
  // t = 0.5 − 0.5·tc/|ma| counted from the bottom row (cube.cpp); up is where t grows, −tc.
  //   +x: tc = −ry -> up +y    −x: tc = −ry -> up +y
  //   +y: tc = +rz -> up −z    −y: tc = −rz -> up +z
  //   +z: tc = −ry -> up +y    −z: tc = −ry -> up +y
  switch (f) {
    case CubeFace::PosX:
      return {{1, 0, 0}, {0, 1, 0}};
    case CubeFace::NegX:
      return {{-1, 0, 0}, {0, 1, 0}};
    case CubeFace::PosY:
      return {{0, 1, 0}, {0, 0, -1}};
    case CubeFace::NegY:
      return {{0, -1, 0}, {0, 0, 1}};
    case CubeFace::PosZ:
      return {{0, 0, 1}, {0, 1, 0}};
    case CubeFace::NegZ:
      break;
  }
  return {{0, 0, -1}, {0, 1, 0}};
}

void cube_face_view(const glm::dvec3& centre, CubeFace f, int size, int guard, double near,
                    double far, Camera& cam, Projection& proj) {
  const CubeFaceFrame fr = cube_face_frame(f);
  cam.eye = centre;
  cam.target = centre + fr.forward;
  cam.up = fr.up;
  proj.kind = Projection::Kind::Perspective;
  proj.aspect = 1.0;
  proj.fovy_deg = guard == 0 ? 90.0
                             : 2.0 * std::atan(double(size) / double(size - 2 * guard)) * 180.0 /
                                   3.14159265358979323846;
  proj.near = near;
  proj.far = far;
}

ShadowLight CubeShadowMap::face_light(const CubeShadowLight& l, CubeFace f, int size) {
  if (size < 2 * kCubeShadowGuard + 2)
    throw ConfigError("shadow.size", "a point light's cube faces need at least " +
                                         std::to_string(2 * kCubeShadowGuard + 2) +
                                         " texels (a guard band of " +
                                         std::to_string(kCubeShadowGuard) + " on each side)");
  Camera cam;
  Projection proj;
  cube_face_view(l.position, f, size, kCubeShadowGuard, l.near, l.far, cam, proj);
  ShadowLight sl;
  sl.kind = ShadowLight::Kind::Spot;
  sl.position = l.position;
  sl.direction = cam.target - cam.eye;
  sl.up = cam.up;
  sl.cone_deg = proj.fovy_deg;
  sl.near = l.near;
  sl.far = l.far;
  return sl;
}

CubeShadowMap CubeShadowMap::render(const Scene& scene, const CubeShadowLight& l,
                                    const ShadowConfig& cfg) {
  std::vector<ShadowMap> faces;
  faces.reserve(6);
  for (int f = 0; f < 6; ++f) {
    CubeShadowLight fitted = l;
    if (!(l.near > 0))
      cube_face_fit_range(scene, l.position, CubeFace(f),
                          std::max(cfg.size, 2 * kCubeShadowGuard + 2), kCubeShadowGuard,
                          fitted.near, fitted.far);
    faces.push_back(ShadowMap::render(scene, face_light(fitted, CubeFace(f), cfg.size), cfg));
  }
  return CubeShadowMap(std::move(faces), l.position);
}

CubeShadowMap::CubeShadowMap(std::vector<ShadowMap> faces, const glm::dvec3& position)
    : faces_(std::move(faces)), position_(position) {
  if (faces_.size() != 6) throw std::logic_error("CubeShadowMap: six faces expected");
}

CubeFace CubeShadowMap::face_of(const glm::vec3& world_pos) const {
  const glm::vec3 d = world_pos - position_;
  return cube_face_coords(d.x, d.y, d.z, TexturePrecision{}).face;
}

ShadowLookup CubeShadowMap::lookup(const glm::vec3& world_pos, const glm::vec3* world_normal,
                                   ShadowStats& stats, ShadowTexelSink* sink) const {
  return faces_[std::size_t(face_of(world_pos))].lookup(world_pos, world_normal, stats, sink);
}

}  // namespace fxr
