// The vertex stage in FP32, as a shader core computes it (docs/vertex-clip.md, "Vertex stage").
//
// Per object, P * V * M is formed in double from the scene and rounded once to glm::mat4; so is
// the normal matrix (M^-1)^T. Everything per vertex and per triangle is float: the clip-space
// position MVP * (x, y, z, 1), and the directional light
//   c.rgb = k.rgb * (ambient + (1 - ambient) * max(N.L, 0)) * light.rgb,   c.a = k.a,
// with L = -normalize(light direction) and N the normalized world-space normal. k is the vertex
// colour when the mesh has them, else the object colour; without a light c = k. Gouraud objects
// light every vertex (its normal, or the face normal when the mesh has none) and carry c in
// attributes 0..3; flat objects light once per triangle with the face normal and the colour of
// the triangle's first vertex (the provoking vertex) and carry c as RGBA8 in flat_rgba.
#include <cmath>

#include "fxr/vertex/vertex.hpp"

namespace fxr {

VertexStats& VertexStats::operator+=(const VertexStats& o) {
  vertices += o.vertices;
  triangles += o.triangles;
  return *this;
}

namespace {

struct LightF {          // the scene's light, rounded once to float
  glm::vec3 l{0, 0, 1};  // unit vector toward the light
  glm::vec3 color{1, 1, 1};
  float ambient = 0;
};

// k lit by the light with the (unnormalized) world-space normal n. A zero or non-finite normal
// (a degenerate face) gets the ambient term only.
glm::vec4 shade(const glm::vec4& k, const glm::vec3& n, const LightF& light) {
  float ndotl = 0;
  const float len2 = glm::dot(n, n);
  if (len2 > 0 && std::isfinite(len2)) ndotl = std::max(glm::dot(glm::normalize(n), light.l), 0.0f);
  const float f = light.ambient + (1.0f - light.ambient) * ndotl;
  const glm::vec3 c = glm::vec3(k) * f * light.color;
  return {c, k.a};
}

// round-half-even(clamp(c, 0, 1) * 255), exact in float (the product is below 2^8).
std::uint8_t to_unorm8(float c) {
  if (!(c > 0)) return 0;  // NaN too
  if (c >= 1) return 255;
  const float x = c * 255.0f;
  const float fl = std::floor(x);
  const float rem = x - fl;  // exact
  float r = fl;
  if (rem > 0.5f || (rem == 0.5f && std::fmod(fl, 2.0f) != 0)) r = fl + 1;
  return std::uint8_t(r);
}

}  // namespace

std::vector<ClipTriangle> run_vertex_stage(const Scene& scene, VertexStats& stats) {
  const double aspect = double(scene.viewport.width()) / double(scene.viewport.height());
  const glm::dmat4 pv =
      projection_matrix(scene.projection, aspect, scene.clip_depth) * view_matrix(scene.camera);
  LightF light;
  if (scene.light) {
    light.l = glm::vec3(-glm::normalize(scene.light->direction));
    light.color = glm::vec3(scene.light->color);
    light.ambient = float(scene.light->ambient);
  }
  std::vector<ClipTriangle> out;
  std::uint32_t next_id = 0;
  std::vector<glm::vec4> clip, lit;
  for (std::size_t oi = 0; oi < scene.objects.size(); ++oi) {
    const Object& ob = scene.objects[oi];
    const Mesh& m = ob.mesh;
    const std::string where = "objects[" + std::to_string(oi) + "] (" + ob.name + ")";
    const std::size_t nv = m.positions.size();
    if (!m.normals.empty() && m.normals.size() != nv)
      throw ConfigError(where, "mesh has " + std::to_string(m.normals.size()) + " normals for " +
                                   std::to_string(nv) + " vertices");
    if (!m.colors.empty() && m.colors.size() != nv)
      throw ConfigError(where, "mesh has " + std::to_string(m.colors.size()) + " colours for " +
                                   std::to_string(nv) + " vertices");

    const glm::mat4 mvp(pv * ob.model);
    const glm::mat3 nmat(glm::transpose(glm::inverse(glm::dmat3(ob.model))));
    const glm::vec4 object_color(ob.color);
    auto k_of = [&](std::uint32_t v) {
      return m.colors.empty() ? object_color : glm::vec4(m.colors[v]);
    };

    clip.resize(nv);
    for (std::size_t v = 0; v < nv; ++v)
      clip[v] = mvp * glm::vec4(glm::vec3(m.positions[v]), 1.0f);
    stats.vertices += nv;
    const bool gouraud = ob.shading == Shading::Gouraud;
    const bool vertex_normals = !m.normals.empty();
    if (gouraud && scene.light && vertex_normals) {  // once per vertex, as a post-transform cache
      lit.resize(nv);
      for (std::size_t v = 0; v < nv; ++v)
        lit[v] = shade(k_of(std::uint32_t(v)), nmat * glm::vec3(m.normals[v]), light);
    }

    for (const auto& t : m.triangles) {
      for (std::uint32_t idx : t)
        if (idx >= nv)
          throw ConfigError(where, "triangle index " + std::to_string(idx) + " out of range (" +
                                       std::to_string(nv) + " vertices)");
      ClipTriangle ct;
      ct.id = next_id++;
      for (int c = 0; c < 3; ++c)
        for (int i = 0; i < 4; ++i)
          ct.v[c].pos[i] = clip[t[c]][i];
      // Face normal in object space from the FP32 positions, to world space by the normal matrix.
      auto face_normal = [&] {
        const glm::vec3 p0(m.positions[t[0]]), p1(m.positions[t[1]]), p2(m.positions[t[2]]);
        return nmat * glm::cross(p1 - p0, p2 - p0);
      };
      if (gouraud) {
        ct.num_attributes = 4;
        const glm::vec3 fn = (scene.light && !vertex_normals) ? face_normal() : glm::vec3(0);
        for (int c = 0; c < 3; ++c) {
          glm::vec4 col = k_of(t[c]);
          if (scene.light) col = vertex_normals ? lit[t[c]] : shade(col, fn, light);
          for (int i = 0; i < 4; ++i)
            ct.v[c].attr[i] = col[i];
        }
      } else {
        ct.num_attributes = 0;
        glm::vec4 col = k_of(t[0]);
        if (scene.light) col = shade(col, face_normal(), light);
        for (int i = 0; i < 4; ++i)
          ct.flat_rgba[i] = to_unorm8(col[i]);
      }
      out.push_back(ct);
    }
    stats.triangles += m.triangles.size();
  }
  return out;
}

}  // namespace fxr
