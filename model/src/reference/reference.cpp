// The float64 reference renderer (fxr/reference/reference.hpp): vertex transform and lighting,
// homogeneous clipping (Vulkan `vertexpostproc`), viewport transform, and coverage at pixel
// centres with the scene's tie rule (Vulkan `primsrast`, D3D11 3.4.2.1), all in double and
// written independently of the fixed-point model. Definitions in docs/reference.md.
//
// Two choices keep the reference watertight in double, so that fragment counts can be compared
// with the model's exact integer coverage: an edge shared by two triangles is always evaluated
// from its lexicographically smaller endpoint (the two triangles get exactly negated values, so
// a sample is inside exactly one of them or on the edge of both, where the tie rule decides), and
// a clipped edge is always interpolated from its inside endpoint (two triangles sharing an edge
// get bit-identical clipped vertices).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "fxr/reference/reference.hpp"
#include "reference_effects.hpp"

namespace fxr {
namespace {

using Rgba = std::array<double, 4>;

// A vertex after the vertex stage: clip-space position and the attributes that are linear in
// clip space (colour and eye depth).
struct ClipVert {
  glm::dvec4 clip{0, 0, 0, 1};
  Rgba rgba{};
  double eye = 0;    // -z_eye
  refx::Attrs fx{};  // effects attributes (objects on the effects path)
};

// A vertex in window coordinates: x, y in pixels, z window depth, q = 1 / w_clip.
struct WinVert {
  double x = 0, y = 0, z = 0, q = 1;
  Rgba rgba{};
  double eye = 0;
  refx::Attrs fx{};
};

// The plane 1/w must stay behind: a vertex with w below it is clipped away. With a near plane at
// n > 0 in front of the eye it never removes anything the near plane keeps.
constexpr double kMinW = 0x1p-40;

ClipVert lerp(const ClipVert& a, const ClipVert& b, double t) {
  ClipVert r;
  r.clip = a.clip + t * (b.clip - a.clip);
  for (int i = 0; i < 4; ++i)
    r.rgba[i] = a.rgba[i] + t * (b.rgba[i] - a.rgba[i]);
  r.eye = a.eye + t * (b.eye - a.eye);
  for (int i = 0; i < refx::kSlots; ++i)
    r.fx[i] = a.fx[i] + t * (b.fx[i] - a.fx[i]);
  return r;
}

// Signed distances to the three clip planes (inside when >= 0).
double plane_distance(int plane, const glm::dvec4& c, ClipDepth cd) {
  switch (plane) {
    case 0:
      return c.w - kMinW;
    case 1:
      return cd == ClipDepth::NegOneToOne ? c.z + c.w : c.z;  // near
    default:
      return c.w - c.z;  // far
  }
}

// Sutherland-Hodgman against one plane; the intersection of an edge is computed from its inside
// endpoint towards its outside one, whatever the polygon's orientation.
std::vector<ClipVert> clip_polygon(const std::vector<ClipVert>& in, int plane, ClipDepth cd) {
  std::vector<ClipVert> out;
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    const ClipVert& a = in[i];
    const ClipVert& b = in[(i + 1) % n];
    const double da = plane_distance(plane, a.clip, cd);
    const double db = plane_distance(plane, b.clip, cd);
    const bool ia = da >= 0, ib = db >= 0;
    if (ia) out.push_back(a);
    if (ia != ib) {
      if (ia) {
        out.push_back(lerp(a, b, da / (da - db)));
      } else {
        out.push_back(lerp(b, a, db / (db - da)));
      }
    }
  }
  return out;
}

bool depth_passes(DepthFunc f, double z, double stored) {
  switch (f) {
    case DepthFunc::Never:
      return false;
    case DepthFunc::Less:
      return z < stored;
    case DepthFunc::Equal:
      return z == stored;
    case DepthFunc::LEqual:
      return z <= stored;
    case DepthFunc::Greater:
      return z > stored;
    case DepthFunc::NotEqual:
      return z != stored;
    case DepthFunc::GEqual:
      return z >= stored;
    case DepthFunc::Always:
      return true;
  }
  return false;
}

// Is the edge from a to b (counter-clockwise order, y up) inclusive under the tie rule?
bool edge_inclusive(TieRule rule, double dx, double dy) {
  switch (rule) {
    case TieRule::TopLeft:  // left and bottom edges
      return dy < 0 || (dy == 0 && dx > 0);
    case TieRule::TopLeftYUp:  // left and top edges
      return dy < 0 || (dy == 0 && dx < 0);
    case TieRule::BottomRight:  // right and top edges
      return dy > 0 || (dy == 0 && dx < 0);
    case TieRule::AllInclusive:
      return true;
    case TieRule::AllExclusive:
      return false;
  }
  return false;
}

// An edge function evaluated from the lexicographically smaller endpoint, so that the two
// triangles sharing an edge get exactly opposite values. Positive on the left of a -> b.
struct EdgeFn {
  double px = 0, py = 0, ex = 0, ey = 0;
  bool negate = false;
  bool inclusive = false;
  EdgeFn(const WinVert& a, const WinVert& b, TieRule rule) {
    const bool a_first = a.x < b.x || (a.x == b.x && a.y < b.y);
    const WinVert& p = a_first ? a : b;
    const WinVert& q = a_first ? b : a;
    px = p.x;
    py = p.y;
    ex = q.x - p.x;
    ey = q.y - p.y;
    negate = !a_first;
    inclusive = edge_inclusive(rule, b.x - a.x, b.y - a.y);
  }
  double eval(double sx, double sy) const {
    const double e = ex * (sy - py) - ey * (sx - px);
    return negate ? -e : e;
  }
  bool inside(double e) const { return e > 0 || (e == 0 && inclusive); }
};

Rgba clamp01(const Rgba& c) {
  Rgba r{};
  for (int i = 0; i < 4; ++i)
    r[i] = std::clamp(c[i], 0.0, 1.0);
  return r;
}

class Renderer {
 public:
  Renderer(const Scene& scene, const ReferenceMatrices& m) : s_(scene), m_(m) {
    img_.width = std::max(scene.width, 0);
    img_.height = std::max(scene.height, 0);
    img_.matrices = m;
    const std::size_t n = std::size_t(img_.width) * img_.height;
    const Rgba clear = clamp01(scene.clear_color);
    img_.rgba.assign(n, clear);
    img_.depth.assign(n, scene.clear_depth);
    img_.eye_depth.assign(n, std::numeric_limits<double>::quiet_NaN());
    img_.fragments.assign(n, 0);
    img_.written.assign(n, 0);
    // Pixels that may be covered: viewport ∩ scissor ∩ framebuffer.
    Rect r = scene.viewport;
    if (scene.scissor) {
      r.x0 = std::max(r.x0, scene.scissor->x0);
      r.y0 = std::max(r.y0, scene.scissor->y0);
      r.x1 = std::min(r.x1, scene.scissor->x1);
      r.y1 = std::min(r.y1, scene.scissor->y1);
    }
    r.x0 = std::max(r.x0, 0);
    r.y0 = std::max(r.y0, 0);
    r.x1 = std::min(r.x1, img_.width);
    r.y1 = std::min(r.y1, img_.height);
    region_ = r;
    env_ = refx::make_env(scene);
    if (scene.light) {
      light_dir_ = -glm::normalize(scene.light->direction);
    }
  }

  ReferenceImage run() {
    for (const Object& obj : s_.objects)
      draw_object(obj);
    return std::move(img_);
  }

  // A raw triangle list (render_reference_triangles).
  ReferenceImage run_triangles(std::span<const ReferenceTriangle> tris, bool window) {
    for (const ReferenceTriangle& t : tris) {
      ++img_.stats.triangles_in;
      std::optional<Rgba> flat;
      if (t.flat) flat = clamp01({t.rgba[0].r, t.rgba[0].g, t.rgba[0].b, t.rgba[0].a});
      if (window) {
        std::array<WinVert, 3> win{};
        for (int j = 0; j < 3; ++j) {
          win[j].x = t.pos[j].x;
          win[j].y = t.pos[j].y;
          win[j].z = t.pos[j].z;
          win[j].q = 1;
          win[j].rgba = {t.rgba[j].r, t.rgba[j].g, t.rgba[j].b, t.rgba[j].a};
          win[j].eye = 1;
        }
        draw_window_triangle(win, flat);
        continue;
      }
      std::vector<ClipVert> poly(3);
      bool finite = true;
      for (int j = 0; j < 3; ++j) {
        poly[j].clip = t.pos[j];
        poly[j].rgba = {t.rgba[j].r, t.rgba[j].g, t.rgba[j].b, t.rgba[j].a};
        poly[j].eye = t.pos[j].w;
        for (int c = 0; c < 4; ++c)
          finite = finite && std::isfinite(poly[j].clip[c]);
      }
      if (!finite) {
        ++img_.stats.rejected_nonfinite;
        continue;
      }
      draw_clip_triangle(std::move(poly), flat);
    }
    return std::move(img_);
  }

 private:
  Rgba shade(const glm::dvec4& k, const glm::dvec3& n_obj, const glm::dmat3& normal_mat) const {
    if (!s_.light) return {k.r, k.g, k.b, k.a};
    const Light& l = *s_.light;
    const glm::dvec3 nw = normal_mat * n_obj;
    const double len = glm::length(nw);
    double ndl = 0;
    if (len > 0 && std::isfinite(len)) ndl = std::max(glm::dot(nw / len, light_dir_), 0.0);
    const double f = l.ambient + (1 - l.ambient) * ndl;
    return {k.r * f * l.color.r, k.g * f * l.color.g, k.b * f * l.color.b, k.a};
  }

  void draw_object(const Object& obj) {
    fx_ = refx::object_fx(s_, obj, res_);
    const Mesh& mesh = obj.mesh;
    const std::size_t nv = mesh.positions.size();
    if (!mesh.normals.empty() && mesh.normals.size() != nv)
      throw std::invalid_argument("object '" + obj.name +
                                  "': " + std::to_string(mesh.normals.size()) + " normals for " +
                                  std::to_string(nv) + " positions");
    if (!mesh.colors.empty() && mesh.colors.size() != nv)
      throw std::invalid_argument("object '" + obj.name +
                                  "': " + std::to_string(mesh.colors.size()) + " colours for " +
                                  std::to_string(nv) + " positions");
    const glm::dmat4 mv = m_.view * obj.model;
    const glm::dmat3 normal_mat = glm::transpose(glm::inverse(glm::dmat3(obj.model)));
    std::vector<glm::dvec4> clip(nv);
    std::vector<double> eye(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const glm::dvec4 e = mv * glm::dvec4(mesh.positions[i], 1.0);
      clip[i] = m_.projection * e;
      eye[i] = -e.z;
    }
    // Effects path: world position, normal, uv, tangent and the base colour per vertex.
    std::vector<refx::Attrs> vfx;
    std::vector<glm::dvec3> wpos, wnorm;
    if (fx_.active) {
      vfx.resize(nv);
      wpos.resize(nv);
      wnorm.resize(nv);
      const std::vector<glm::dvec3> tan = fx_.texture || fx_.bump || fx_.normal_map
                                              ? refx::tangents(mesh)
                                              : std::vector<glm::dvec3>(nv);
      const glm::dvec2 uvs = obj.material ? obj.material->uv_scale : glm::dvec2(1);
      for (std::size_t i = 0; i < nv; ++i) {
        refx::Attrs& a = vfx[i];
        wpos[i] = glm::dvec3(obj.model * glm::dvec4(mesh.positions[i], 1.0));
        wnorm[i] = mesh.normals.empty() ? glm::dvec3(0) : normal_mat * mesh.normals[i];
        const double ln = glm::length(wnorm[i]);
        if (ln > 0) wnorm[i] /= ln;
        const glm::dvec3 t = glm::dvec3(obj.model * glm::dvec4(tan[i], 0.0));
        for (int k = 0; k < 3; ++k) {
          a[refx::kPx + k] = wpos[i][k];
          a[refx::kNx + k] = wnorm[i][k];
          a[refx::kTx + k] = t[k];
        }
        if (!mesh.uvs.empty()) {
          a[refx::kU] = mesh.uvs[i].x * uvs.x;
          a[refx::kV] = mesh.uvs[i].y * uvs.y;
        }
        const glm::dvec4 k = mesh.colors.empty() ? obj.color : mesh.colors[i];
        glm::dvec4 c = k;
        if (obj.shading == Shading::Gouraud && fx_.lit && !mesh.normals.empty()) {
          const glm::dvec3 kk(k);
          c = glm::dvec4(refx::illuminate(env_, fx_.ka_set ? fx_.ka : kk, fx_.kd_set ? fx_.kd : kk,
                                          fx_.ks, fx_.shininess, fx_.blinn, wpos[i], wnorm[i]),
                         k.a);
        }
        for (int q = 0; q < 4; ++q)
          a[refx::kR + q] = c[q];
      }
    }
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& idx = mesh.triangles[t];
      for (std::uint32_t i : idx) {
        if (i >= nv)
          throw std::invalid_argument("object '" + obj.name + "': triangle " + std::to_string(t) +
                                      " uses vertex " + std::to_string(i) + " of " +
                                      std::to_string(nv));
      }
      ++img_.stats.triangles_in;
      const glm::dvec3 face = glm::cross(mesh.positions[idx[1]] - mesh.positions[idx[0]],
                                         mesh.positions[idx[2]] - mesh.positions[idx[0]]);
      auto k_of = [&](std::uint32_t i) { return mesh.colors.empty() ? obj.color : mesh.colors[i]; };
      std::vector<ClipVert> poly(3);
      bool finite = true;
      for (int j = 0; j < 3; ++j) {
        poly[j].clip = clip[idx[j]];
        poly[j].eye = eye[idx[j]];
        for (int c = 0; c < 4; ++c)
          finite = finite && std::isfinite(poly[j].clip[c]);
      }
      if (!finite) {
        ++img_.stats.rejected_nonfinite;
        continue;
      }
      std::optional<Rgba> flat;
      if (fx_.active) {
        for (int j = 0; j < 3; ++j)
          poly[j].fx = vfx[idx[j]];
        const glm::dvec3 fw = normal_mat * face;
        const double lf = glm::length(fw);
        const glm::dvec3 fn = lf > 0 ? fw / lf : glm::dvec3(0);
        if (mesh.normals.empty())
          for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
              poly[j].fx[refx::kNx + k] = fn[k];
        const bool lit_here = fx_.lit && !fx_.phong && !fx_.skybox;
        if (obj.shading == Shading::Flat && lit_here) {  // once, at the centroid
          const glm::dvec4 k = k_of(idx[0]);
          const glm::dvec3 kk(k);
          const glm::dvec3 cen = (wpos[idx[0]] + wpos[idx[1]] + wpos[idx[2]]) / 3.0;
          const glm::dvec3 I =
              refx::illuminate(env_, fx_.ka_set ? fx_.ka : kk, fx_.kd_set ? fx_.kd : kk, fx_.ks,
                               fx_.shininess, fx_.blinn, cen, fn);
          for (int j = 0; j < 3; ++j) {
            poly[j].fx[refx::kR] = I.x;
            poly[j].fx[refx::kG] = I.y;
            poly[j].fx[refx::kB] = I.z;
            poly[j].fx[refx::kA] = k.a;
          }
        } else if (obj.shading == Shading::Flat) {
          for (int j = 0; j < 3; ++j)
            for (int q = 0; q < 4; ++q)
              poly[j].fx[refx::kR + q] = vfx[idx[0]][refx::kR + q];
        } else if (obj.shading == Shading::Gouraud && lit_here && mesh.normals.empty()) {
          for (int j = 0; j < 3; ++j) {
            const glm::dvec4 k = k_of(idx[j]);
            const glm::dvec3 kk(k);
            const glm::dvec3 I =
                refx::illuminate(env_, fx_.ka_set ? fx_.ka : kk, fx_.kd_set ? fx_.kd : kk, fx_.ks,
                                 fx_.shininess, fx_.blinn, wpos[idx[j]], fn);
            poly[j].fx[refx::kR] = I.x;
            poly[j].fx[refx::kG] = I.y;
            poly[j].fx[refx::kB] = I.z;
          }
        }
      } else if (obj.shading == Shading::Flat) {
        // One colour per triangle from the face normal; k of the first (provoking) vertex.
        flat = clamp01(shade(k_of(idx[0]), face, normal_mat));
      } else {
        for (int j = 0; j < 3; ++j) {
          const glm::dvec3 n = mesh.normals.empty() ? face : mesh.normals[idx[j]];
          poly[j].rgba = shade(k_of(idx[j]), n, normal_mat);
        }
      }
      draw_clip_triangle(std::move(poly), flat);
    }
  }

  void draw_clip_triangle(std::vector<ClipVert> poly, const std::optional<Rgba>& flat) {
    bool crosses = false;
    for (int p = 0; p < 3; ++p) {
      for (const ClipVert& v : poly)
        crosses = crosses || plane_distance(p, v.clip, s_.clip_depth) < 0;
    }
    if (crosses) {
      ++img_.stats.clipped;
      for (int p = 0; p < 3 && poly.size() >= 3; ++p)
        poly = clip_polygon(poly, p, s_.clip_depth);
      if (poly.size() < 3) {
        ++img_.stats.culled_volume;
        return;
      }
    }
    std::vector<WinVert> win(poly.size());
    for (std::size_t i = 0; i < poly.size(); ++i)
      win[i] = to_window(poly[i]);
    for (std::size_t i = 1; i + 1 < win.size(); ++i) {
      draw_window_triangle({win[0], win[i], win[i + 1]}, flat);
    }
  }

  WinVert to_window(const ClipVert& v) const {
    const Rect& vp = s_.viewport;
    const double W = vp.width(), H = vp.height();
    const double xn = v.clip.x / v.clip.w, yn = v.clip.y / v.clip.w, zn = v.clip.z / v.clip.w;
    WinVert w;
    if (s_.viewport_convention == ViewportConvention::GL) {
      w.x = (xn + 1) * (W / 2) + vp.x0;
      w.y = (yn + 1) * (H / 2) + vp.y0;
    } else {
      w.x = xn * (W / 2) + (W - 1) / 2 + vp.x0;
      w.y = yn * (H / 2) + (H - 1) / 2 + vp.y0;
    }
    const double z01 = s_.clip_depth == ClipDepth::NegOneToOne ? (zn + 1) / 2 : zn;
    w.z = s_.depth_near + (s_.depth_far - s_.depth_near) * z01;
    w.q = 1 / v.clip.w;
    w.rgba = v.rgba;
    w.eye = v.eye;
    w.fx = v.fx;
    return w;
  }

  void draw_window_triangle(std::array<WinVert, 3> v, const std::optional<Rgba>& flat) {
    for (const WinVert& p : v) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        ++img_.stats.rejected_nonfinite;
        return;
      }
    }
    const double area =
        (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (v[1].y - v[0].y);
    if (area == 0) {
      ++img_.stats.zero_area;
      return;
    }
    const bool front = (area > 0) == s_.front_ccw;
    if ((s_.cull == CullMode::Back && !front) || (s_.cull == CullMode::Front && front)) {
      ++img_.stats.culled_face;
      return;
    }
    if (area < 0) std::swap(v[1], v[2]);  // counter-clockwise from here on
    ++img_.stats.triangles_drawn;
    const TieRule rule = s_.precision.tie_rule;
    const std::array<EdgeFn, 3> edge{EdgeFn(v[1], v[2], rule), EdgeFn(v[2], v[0], rule),
                                     EdgeFn(v[0], v[1], rule)};
    // Pixels whose centre can lie in the triangle's bounds, clamped to the region first so that
    // huge window coordinates convert to int safely.
    const auto [xmin, xmax] = std::minmax({v[0].x, v[1].x, v[2].x});
    const auto [ymin, ymax] = std::minmax({v[0].y, v[1].y, v[2].y});
    if (region_.empty()) return;
    auto first = [](double lo, int r0, int r1) {
      return int(std::clamp(std::ceil(lo - 0.5), double(r0), double(r1)));
    };
    auto last = [](double hi, int r0, int r1) {
      return int(std::clamp(std::floor(hi - 0.5), double(r0) - 1, double(r1 - 1)));
    };
    const int x0 = first(xmin, region_.x0, region_.x1), x1 = last(xmax, region_.x0, region_.x1);
    const int y0 = first(ymin, region_.y0, region_.y1), y1 = last(ymax, region_.y0, region_.y1);
    const double zlo = std::min(s_.depth_near, s_.depth_far);
    const double zhi = std::max(s_.depth_near, s_.depth_far);
    for (int py = y0; py <= y1; ++py) {
      for (int px = x0; px <= x1; ++px) {
        const double sx = px + 0.5, sy = py + 0.5;
        std::array<double, 3> e{};
        bool in = true;
        for (int i = 0; i < 3 && in; ++i) {
          e[i] = edge[i].eval(sx, sy);
          in = edge[i].inside(e[i]);
        }
        if (!in) continue;
        const double sum = e[0] + e[1] + e[2];
        if (!(sum > 0)) continue;  // only a degenerate sliver in double; never a real sample
        shade_sample(px, py, v, {e[0] / sum, e[1] / sum, e[2] / sum}, flat, zlo, zhi, edge);
      }
    }
  }

  // Perspective-correct effects attributes at (sx, sy), extrapolated outside the triangle.
  refx::Attrs fx_at(const std::array<WinVert, 3>& v, const std::array<EdgeFn, 3>& edge, double sx,
                    double sy) const {
    std::array<double, 3> lq{};
    double qs = 0;
    for (int i = 0; i < 3; ++i) {
      lq[i] = edge[i].eval(sx, sy) * v[i].q;
      qs += lq[i];
    }
    refx::Attrs a{};
    for (int k = 0; k < refx::kSlots; ++k)
      a[k] = (lq[0] * v[0].fx[k] + lq[1] * v[1].fx[k] + lq[2] * v[2].fx[k]) / qs;
    return a;
  }

  void shade_sample(int px, int py, const std::array<WinVert, 3>& v, const std::array<double, 3>& l,
                    const std::optional<Rgba>& flat, double zlo, double zhi,
                    const std::array<EdgeFn, 3>& edge) {
    const std::size_t i = img_.index(px, py);
    ++img_.fragments[i];
    ++img_.stats.fragments;
    const double z = std::clamp(l[0] * v[0].z + l[1] * v[1].z + l[2] * v[2].z, zlo, zhi);
    if (!depth_passes(s_.depth_func, z, img_.depth[i])) return;
    ++img_.stats.depth_passed;
    if (s_.depth_write) img_.depth[i] = z;
    // Perspective-correct weights: attribute/w is affine in screen space.
    const std::array<double, 3> lq{l[0] * v[0].q, l[1] * v[1].q, l[2] * v[2].q};
    const double qs = lq[0] + lq[1] + lq[2];
    Rgba c{};
    if (fx_.active) {
      const double sx = px + 0.5, sy = py + 0.5;
      c = clamp01(refx::shade(env_, fx_, fx_at(v, edge, sx, sy), fx_at(v, edge, sx + 1, sy),
                              fx_at(v, edge, sx, sy + 1)));
    } else if (flat) {
      c = *flat;
    } else {
      for (int ch = 0; ch < 4; ++ch)
        c[ch] = (lq[0] * v[0].rgba[ch] + lq[1] * v[1].rgba[ch] + lq[2] * v[2].rgba[ch]) / qs;
      c = clamp01(c);
    }
    img_.rgba[i] = c;
    img_.eye_depth[i] = (lq[0] * v[0].eye + lq[1] * v[1].eye + lq[2] * v[2].eye) / qs;
    img_.written[i] = 1;
  }

  const Scene& s_;
  ReferenceMatrices m_;
  ReferenceImage img_;
  Rect region_;
  glm::dvec3 light_dir_{0, 0, 1};
  refx::Env env_;
  refx::Resources res_;
  refx::ObjectFx fx_;
};

}  // namespace

ReferenceImage render_reference(const Scene& scene, const ReferenceMatrices& matrices) {
  return Renderer(scene, matrices).run();
}

ReferenceImage render_reference_triangles(const Scene& settings,
                                          std::span<const ReferenceTriangle> tris, bool window) {
  ReferenceMatrices none;
  none.projection = glm::dmat4(0.0);  // no projection: no eye space (EyeDepthMap::make fails)
  Scene s = settings;
  s.objects.clear();
  s.light.reset();
  s.lights.clear();
  return Renderer(s, none).run_triangles(tris, window);
}

std::optional<EyeDepthMap> EyeDepthMap::make(const glm::dmat4& p, double depth_near,
                                             double depth_far, ClipDepth clip_depth) {
  // glm is column-major: p[column][row]. The z row is row 2, the w row is row 3.
  if (p[0][2] != 0 || p[1][2] != 0 || p[0][3] != 0 || p[1][3] != 0) return std::nullopt;
  if (!(depth_far != depth_near)) return std::nullopt;
  EyeDepthMap m;
  m.a_ = p[2][2];
  m.b_ = p[3][2];
  m.c_ = p[2][3];
  m.d_ = p[3][3];
  if (m.a_ * m.d_ - m.b_ * m.c_ == 0) return std::nullopt;  // z_n would not depend on z_e
  m.n_ = depth_near;
  m.f_ = depth_far;
  m.clip_depth_ = clip_depth;
  return m;
}

double EyeDepthMap::operator()(double window_z) const {
  const double z01 = (window_z - n_) / (f_ - n_);
  const double zn = clip_depth_ == ClipDepth::NegOneToOne ? 2 * z01 - 1 : z01;
  return -(b_ - zn * d_) / (zn * c_ - a_);
}

}  // namespace fxr
