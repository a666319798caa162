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
//
// Objects that call for the seed's illumination equation (a `lights` array, a material, Phong
// shading, or a fragment program) take the effects path instead (docs/effects.md): attributes
// laid out by attribute_layout() (fxr/scene/effects.hpp), lighting by illuminate()
// (fxr/lighting/lighting.hpp) per vertex (Gouraud) or once per triangle at its centroid with the
// face normal (flat).
#include <cmath>

#include "fxr/common/unorm8.hpp"
#include "fxr/lighting/lighting.hpp"
#include "fxr/scene/effects.hpp"
#include "fxr/vertex/vertex.hpp"

namespace fxr {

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

// Per-vertex tangents along +u (object space, double): for each triangle the solution T of
// dP = T du + B dv, accumulated over the triangles of a vertex and made orthogonal to its normal
// (Gram-Schmidt). A vertex without a usable uv gradient gets any unit vector orthogonal to N.
std::vector<glm::dvec3> vertex_tangents(const Mesh& m) {
  std::vector<glm::dvec3> t(m.positions.size(), glm::dvec3(0));
  for (const auto& tri : m.triangles) {
    const glm::dvec3 e1 = m.positions[tri[1]] - m.positions[tri[0]];
    const glm::dvec3 e2 = m.positions[tri[2]] - m.positions[tri[0]];
    const glm::dvec2 d1 = m.uvs[tri[1]] - m.uvs[tri[0]];
    const glm::dvec2 d2 = m.uvs[tri[2]] - m.uvs[tri[0]];
    const double det = d1.x * d2.y - d2.x * d1.y;
    if (det == 0 || !std::isfinite(det)) continue;
    const glm::dvec3 tu = (e1 * d2.y - e2 * d1.y) / det;
    for (std::uint32_t v : tri)
      t[v] += tu;
  }
  for (std::size_t v = 0; v < t.size(); ++v) {
    const glm::dvec3 n = m.normals.empty() ? glm::dvec3(0, 0, 1) : glm::normalize(m.normals[v]);
    glm::dvec3 x = t[v] - n * glm::dot(n, t[v]);
    if (!(glm::length(x) > 1e-12)) {
      x = std::abs(n.x) < 0.9 ? glm::cross(n, glm::dvec3(1, 0, 0))
                              : glm::cross(n, glm::dvec3(0, 1, 0));
    }
    t[v] = glm::normalize(x);
  }
  return t;
}

void check_indices(const Mesh& m, const std::string& where) {
  for (const auto& t : m.triangles)
    for (std::uint32_t idx : t)
      if (idx >= m.positions.size())
        throw ConfigError(where, "triangle index " + std::to_string(idx) + " out of range (" +
                                     std::to_string(m.positions.size()) + " vertices)");
}

// The effects path of one object (see the file comment).
template <class Real>
void effects_object(const Scene& scene, const Object& ob, const ObjectEffects& fx,
                    const glm::mat3& nmat, const std::vector<glm::vec<4, Real>>& clip,
                    std::uint32_t& next_id, std::vector<ClipTriangleT<Real>>& out,
                    VertexStats& stats) {
  const Mesh& m = ob.mesh;
  const std::size_t nv = m.positions.size();
  check_indices(m, "objects (" + ob.name + ")");
  const AttributeLayout L = attribute_layout(fx);
  const LightingEnv env = lighting_env(scene);
  const glm::mat4 model(ob.model);
  const glm::mat3 m3(model);
  const glm::vec4 object_color(ob.color);
  auto k_of = [&](std::uint32_t v) {
    return m.colors.empty() ? object_color : glm::vec4(m.colors[v]);
  };
  std::vector<glm::vec3> pw(nv), nw(nv), tw;
  for (std::size_t v = 0; v < nv; ++v) {
    pw[v] = glm::vec3(model * glm::vec4(glm::vec3(m.positions[v]), 1.0f));
    nw[v] = m.normals.empty() ? glm::vec3(0) : safe_normalize(nmat * glm::vec3(m.normals[v]));
  }
  if (L.tangent >= 0) {
    const std::vector<glm::dvec3> t = vertex_tangents(m);
    tw.resize(nv);
    for (std::size_t v = 0; v < nv; ++v)
      tw[v] = safe_normalize(m3 * glm::vec3(t[v]));
  }
  const glm::vec2 uv_scale = ob.material ? glm::vec2(ob.material->uv_scale) : glm::vec2(1);
  LightingStats ls;
  std::vector<glm::vec4> gouraud;
  if (fx.shading == Shading::Gouraud && !m.normals.empty()) {  // once per vertex
    gouraud.resize(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      const glm::vec4 k = k_of(std::uint32_t(v));
      gouraud[v] = fx.lit ? glm::vec4(illuminate(env, shade_material(ob, glm::vec3(k)), pw[v],
                                                 nw[v], nullptr, ls),
                                      k.a)
                          : k;
    }
  }
  for (const auto& t : m.triangles) {
    ClipTriangleT<Real> ct;
    ct.id = next_id++;
    ct.num_attributes = L.count;
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 4; ++i)
        ct.v[c].pos[i] = clip[t[c]][i];
    const glm::vec3 fn =
        safe_normalize(nmat * glm::cross(glm::vec3(m.positions[t[1]] - m.positions[t[0]]),
                                         glm::vec3(m.positions[t[2]] - m.positions[t[0]])));
    glm::vec4 face_color(0);
    if (fx.shading == Shading::Flat) {
      const glm::vec4 k = k_of(t[0]);
      const glm::vec3 centroid = (pw[t[0]] + pw[t[1]] + pw[t[2]]) / 3.0f;
      face_color = fx.lit ? glm::vec4(illuminate(env, shade_material(ob, glm::vec3(k)), centroid,
                                                 fn, nullptr, ls),
                                      k.a)
                          : k;
      if (L.color < 0) {
        for (int i = 0; i < 4; ++i)
          ct.flat_rgba[i] = unorm8(face_color[i]);
      }
    }
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = t[c];
      auto& a = ct.v[c].attr;
      if (L.color >= 0) {
        glm::vec4 col;
        if (fx.shading == Shading::Flat) {
          col = face_color;
        } else if (fx.shading == Shading::Gouraud) {
          if (!gouraud.empty()) {
            col = gouraud[v];
          } else {  // no vertex normals: the face normal at the vertex
            const glm::vec4 k = k_of(v);
            col = fx.lit ? glm::vec4(illuminate(env, shade_material(ob, glm::vec3(k)), pw[v], fn,
                                                nullptr, ls),
                                     k.a)
                         : k;
          }
        } else {
          col = k_of(v);
        }
        for (int i = 0; i < 4; ++i)
          a[std::size_t(L.color + i)] = col[i];
      }
      const glm::vec3 n = m.normals.empty() ? fn : nw[v];
      for (int i = 0; i < 3; ++i) {
        if (L.normal >= 0) a[std::size_t(L.normal + i)] = n[i];
        if (L.position >= 0) a[std::size_t(L.position + i)] = pw[v][i];
        if (L.tangent >= 0) a[std::size_t(L.tangent + i)] = tw[v][i];
      }
      if (L.uv >= 0) {
        a[std::size_t(L.uv)] = float(m.uvs[v].x) * uv_scale.x;
        a[std::size_t(L.uv + 1)] = float(m.uvs[v].y) * uv_scale.y;
      }
    }
    out.push_back(ct);
  }
  stats.triangles += m.triangles.size();
  stats.lighting += ls;
}

// The stage with the front end's position arithmetic Real (float, or double for
// precision.vertex_arithmetic = fp64: P * V * M is then not rounded to float, nor are the object
// positions, and the clip-space position is a double product). Everything else (lighting,
// attributes) is FP32 in both.
template <class Real>
std::vector<ClipTriangleT<Real>> run_vertex_stage_t(const Scene& scene, VertexStats& stats) {
  using Vec3 = glm::vec<3, Real>;
  using Vec4 = glm::vec<4, Real>;
  using Mat4 = glm::mat<4, 4, Real>;
  const double aspect = double(scene.viewport.width()) / double(scene.viewport.height());
  const glm::dmat4 pv =
      projection_matrix(scene.projection, aspect, scene.clip_depth) * view_matrix(scene.camera);
  LightF light;
  if (scene.light) {
    light.l = glm::vec3(-glm::normalize(scene.light->direction));
    light.color = glm::vec3(scene.light->color);
    light.ambient = float(scene.light->ambient);
  }
  std::vector<ClipTriangleT<Real>> out;
  std::size_t total = 0;  // one clip triangle per mesh triangle: allocated once
  for (const Object& o : scene.objects)
    total += o.mesh.triangles.size();
  out.reserve(total);
  std::uint32_t next_id = 0;
  std::vector<Vec4> clip;
  std::vector<glm::vec4> lit;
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

    const Mat4 mvp(pv * ob.model);
    const glm::mat3 nmat(glm::transpose(glm::inverse(glm::dmat3(ob.model))));
    const glm::vec4 object_color(ob.color);
    auto k_of = [&](std::uint32_t v) {
      return m.colors.empty() ? object_color : glm::vec4(m.colors[v]);
    };

    clip.resize(nv);
    for (std::size_t v = 0; v < nv; ++v)
      clip[v] = mvp * Vec4(Vec3(m.positions[v]), Real(1));
    stats.vertices += nv;

    const ObjectEffects fx = object_effects(scene, ob);
    if (fx.fragment_program() || (fx.lit && !fx.legacy)) {
      effects_object(scene, ob, fx, nmat, clip, next_id, out, stats);
      continue;
    }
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
      ClipTriangleT<Real> ct;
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
          ct.flat_rgba[i] = unorm8(col[i]);
      }
      out.push_back(ct);
    }
    stats.triangles += m.triangles.size();
  }
  return out;
}

}  // namespace

std::vector<ClipTriangle> run_vertex_stage(const Scene& scene, VertexStats& stats) {
  return run_vertex_stage_t<float>(scene, stats);
}

std::vector<ClipTriangle64> run_vertex_stage64(const Scene& scene, VertexStats& stats) {
  return run_vertex_stage_t<double>(scene, stats);
}

}  // namespace fxr
