// The matrices of the vertex stage, in double: the seed's camera frame (lookAt), the seed's
// frustum matrix, perspective by vertical field of view, orthographic projection (GL
// conventions: the camera looks down -z, NDC z in [-1, 1]; with ClipDepth::ZeroToOne the z row
// maps near to 0 and far to 1, as Vulkan's `vertexpostproc` expects), and object transforms.
// glm matrices are column-major: m[column][row].
#include <cmath>
#include <numbers>

#include "fxr/scene/scene.hpp"

namespace fxr {

glm::dmat4 view_matrix(const Camera& c) {
  // The seed: w = (eye - ref)/|eye - ref|, u = (up x w)/|up x w|, v = w x u. The view matrix has
  // rows u, v, w and moves the eye to the origin.
  const glm::dvec3 w = glm::normalize(c.eye - c.target);
  const glm::dvec3 u = glm::normalize(glm::cross(c.up, w));
  const glm::dvec3 v = glm::cross(w, u);
  glm::dmat4 m(1.0);
  for (int i = 0; i < 3; ++i) {
    m[i][0] = u[i];
    m[i][1] = v[i];
    m[i][2] = w[i];
  }
  m[3][0] = -glm::dot(u, c.eye);
  m[3][1] = -glm::dot(v, c.eye);
  m[3][2] = -glm::dot(w, c.eye);
  return m;
}

glm::dmat4 projection_matrix(const Projection& p, double viewport_aspect, ClipDepth clip_depth) {
  const double n = p.near, f = p.far;
  glm::dmat4 m(0.0);
  if (p.kind == Projection::Kind::Ortho) {
    const double l = p.left, r = p.right, b = p.bottom, t = p.top;
    m[0][0] = 2 / (r - l);
    m[1][1] = 2 / (t - b);
    m[3][0] = -(r + l) / (r - l);
    m[3][1] = -(t + b) / (t - b);
    if (clip_depth == ClipDepth::NegOneToOne) {  // z_n = -1 at z = -n, +1 at z = -f
      m[2][2] = -2 / (f - n);
      m[3][2] = -(f + n) / (f - n);
    } else {  // z_n = 0 at z = -n, 1 at z = -f
      m[2][2] = -1 / (f - n);
      m[3][2] = -n / (f - n);
    }
    m[3][3] = 1;
    return m;
  }
  double l = p.left, r = p.right, b = p.bottom, t = p.top;
  if (p.kind == Projection::Kind::Perspective) {
    // The symmetric frustum of gluPerspective: t = n * tan(fovy / 2), r = t * aspect.
    const double aspect = p.aspect > 0 ? p.aspect : viewport_aspect;
    t = n * std::tan(p.fovy_deg * std::numbers::pi / 360.0);
    b = -t;
    r = t * aspect;
    l = -r;
  }
  // The seed's frustum matrix.
  m[0][0] = 2 * n / (r - l);
  m[2][0] = (r + l) / (r - l);
  m[1][1] = 2 * n / (t - b);
  m[2][1] = (t + b) / (t - b);
  if (clip_depth == ClipDepth::NegOneToOne) {
    m[2][2] = -(f + n) / (f - n);
    m[3][2] = -2 * f * n / (f - n);
  } else {  // z_c = A z + B with z_c / -z = 0 at z = -n and 1 at z = -f
    m[2][2] = -f / (f - n);
    m[3][2] = -f * n / (f - n);
  }
  m[2][3] = -1;
  return m;
}

glm::dmat4 model_matrix(const glm::dvec3& translate, const glm::dvec3& rotate_deg,
                        const glm::dvec3& scale) {
  auto rot = [](double deg, int axis) {
    double c, s;
    const double quarter = deg / 90.0;
    if (quarter == std::round(quarter) && std::abs(quarter) < 1e9) {
      // Multiples of 90 degrees exactly, so that axis-aligned objects stay axis-aligned.
      static constexpr double kCos[4] = {1, 0, -1, 0}, kSin[4] = {0, 1, 0, -1};
      const int k = int(((long long)quarter % 4 + 4) % 4);
      c = kCos[k];
      s = kSin[k];
    } else {
      const double a = deg * std::numbers::pi / 180.0;
      c = std::cos(a);
      s = std::sin(a);
    }
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;  // the rotated plane (i -> j)
    glm::dmat4 m(1.0);
    m[i][i] = c;
    m[i][j] = s;
    m[j][i] = -s;
    m[j][j] = c;
    return m;
  };
  glm::dmat4 s(1.0);
  s[0][0] = scale.x;
  s[1][1] = scale.y;
  s[2][2] = scale.z;
  glm::dmat4 t(1.0);
  t[3] = glm::dvec4(translate, 1.0);
  return t * rot(rotate_deg.z, 2) * rot(rotate_deg.y, 1) * rot(rotate_deg.x, 0) * s;
}

}  // namespace fxr
