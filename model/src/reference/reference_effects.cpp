// The float64 reference of the fragment effects (reference_effects.hpp).
#include "reference_effects.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fxr/scene/effects.hpp"
#include "fxr/shade/render.hpp"  // build_texture / build_cube: the texel data only

namespace fxr::refx {
namespace {

using glm::dvec3;

dvec3 unit(const dvec3& v) {
  const double l = glm::length(v);
  return (l > 0 && std::isfinite(l)) ? v / l : dvec3(0);
}

int wrap_index(int i, int n, TexWrap w) {
  switch (w) {
    case TexWrap::Repeat: {
      const int m = i % n;
      return m < 0 ? m + n : m;
    }
    case TexWrap::ClampToEdge:
      return std::clamp(i, 0, n - 1);
    default: {  // mirrored repeat
      const int period = 2 * n;
      int m = i % period;
      if (m < 0) m += period;
      return m < n ? m : period - 1 - m;
    }
  }
}

std::array<double, 4> texel(const Texture& t, int level, int x, int y) {
  const Texel& v = t.texel(level, x, y);
  return {v[0] / 255.0, v[1] / 255.0, v[2] / 255.0, v[3] / 255.0};
}

std::array<double, 4> filter_level(const Texture& t, int level, double u, double v, TexFilter f,
                                   TexWrap ws, TexWrap wt) {
  const MipLevel& L = t.level(level);
  const double x = u * L.width, y = v * L.height;
  if (f == TexFilter::Nearest)
    return texel(t, level, wrap_index(int(std::floor(x)), L.width, ws),
                 wrap_index(int(std::floor(y)), L.height, wt));
  const double xs = x - 0.5, ys = y - 0.5;
  const int i0 = int(std::floor(xs)), j0 = int(std::floor(ys));
  const double a = xs - i0, b = ys - j0;
  std::array<double, 4> r{};
  for (int dj = 0; dj < 2; ++dj) {
    for (int di = 0; di < 2; ++di) {
      const double w = (di ? a : 1 - a) * (dj ? b : 1 - b);
      const auto c =
          texel(t, level, wrap_index(i0 + di, L.width, ws), wrap_index(j0 + dj, L.height, wt));
      for (int k = 0; k < 4; ++k)
        r[k] += w * c[k];
    }
  }
  return r;
}

// lambda = log2(rho_max) from the level-0 texel-space derivatives (W x H); the Vulkan level
// selection over `levels` levels, each filtered by level(d, filter).
template <class Level>
std::array<double, 4> sample_levels(int levels, double W, double H, TexFilter mag, TexFilter min,
                                    MipMode mip, double dudx, double dvdx, double dudy, double dvdy,
                                    const Level& level) {
  const double rx = std::hypot(dudx * W, dvdx * H), ry = std::hypot(dudy * W, dvdy * H);
  const double rho = std::max(rx, ry);
  const double lambda = rho > 0 ? std::log2(rho) : -1e9;
  if (lambda <= 0 || mip == MipMode::None) return level(0, lambda <= 0 ? mag : min);
  const int qmax = levels - 1;
  if (mip == MipMode::Nearest) {
    const int d = std::clamp(int(std::ceil(lambda + 0.5)) - 1, 0, qmax);
    return level(d, min);
  }
  const double lc = std::min(lambda, double(qmax));
  const int d0 = int(std::floor(lc));
  const double frac = lc - d0;
  const auto c0 = level(d0, min);
  if (d0 >= qmax || frac == 0) return c0;
  const auto c1 = level(d0 + 1, min);
  std::array<double, 4> r{};
  for (int k = 0; k < 4; ++k)
    r[k] = c0[k] + frac * (c1[k] - c0[k]);
  return r;
}

std::array<double, 4> sample2d(const Texture& t, TexFilter mag, TexFilter min, MipMode mip,
                               TexWrap ws, TexWrap wt, double u, double v, double dudx, double dvdx,
                               double dudy, double dvdy) {
  return sample_levels(t.num_levels(), t.width(), t.height(), mag, min, mip, dudx, dvdx, dudy, dvdy,
                       [&](int d, TexFilter f) { return filter_level(t, d, u, v, f, ws, wt); });
}

// The Vulkan major-axis table (ties: z, then y, then x), s and t in [0, 1], t measured from
// the bottom row (Texture rows start at the bottom).
struct Face {
  int face;
  double s, t;
};
Face cube_face(const dvec3& r, int force = -1) {
  const double ax = std::abs(r.x), ay = std::abs(r.y), az = std::abs(r.z);
  int f = force;
  if (f < 0) {
    if (az >= ax && az >= ay)
      f = r.z >= 0 ? 4 : 5;
    else if (ay >= ax)
      f = r.y >= 0 ? 2 : 3;
    else
      f = r.x >= 0 ? 0 : 1;
  }
  double sc = 0, tc = 0, ma = 1;
  switch (f) {
    case 0:
      sc = -r.z;
      tc = -r.y;
      ma = r.x;
      break;
    case 1:
      sc = r.z;
      tc = -r.y;
      ma = -r.x;
      break;
    case 2:
      sc = r.x;
      tc = r.z;
      ma = r.y;
      break;
    case 3:
      sc = r.x;
      tc = -r.z;
      ma = -r.y;
      break;
    case 4:
      sc = r.x;
      tc = -r.y;
      ma = r.z;
      break;
    default:
      sc = -r.x;
      tc = -r.y;
      ma = -r.z;
      break;
  }
  if (!(ma > 0)) return {f, 0.5, 0.5};
  return {f, 0.5 * (sc / ma + 1), 1 - 0.5 * (tc / ma + 1)};
}

// The direction of face f's coordinates (sc, tc), |ma| = 1: the table above solved for r.
dvec3 face_dir(int f, double sc, double tc) {
  switch (f) {
    case 0:
      return {1, -tc, -sc};
    case 1:
      return {-1, -tc, sc};
    case 2:
      return {sc, 1, tc};
    case 3:
      return {sc, -1, -tc};
    case 4:
      return {sc, -tc, 1};
    default:
      return {-sc, -tc, -1};
  }
}

// Seamless cube filtering in double (Vulkan §"Cube Map Edge Handling"), written from the
// geometry rather than the model's integer fold: a texel beyond one edge is the texel of the
// face its centre's direction selects; beyond a corner, the average of the three texels that
// meet there (unrounded).
std::array<double, 4> cube_texel(const CubeMap& c, int face, int level, int i, int j) {
  const int n = c.faces[0].level(level).width;
  const bool oi = i < 0 || i >= n, oj = j < 0 || j >= n;
  auto across = [&](int ti, int tj) {
    const Face g = cube_face(face_dir(face, 2.0 * (ti + 0.5) / n - 1, 1 - 2.0 * (tj + 0.5) / n));
    return texel(c.faces[std::size_t(g.face)], level,
                 std::clamp(int(std::floor(g.s * n)), 0, n - 1),
                 std::clamp(int(std::floor(g.t * n)), 0, n - 1));
  };
  if (!oi && !oj) return texel(c.faces[std::size_t(face)], level, i, j);
  if (oi != oj) return across(i, j);
  const int ci = std::clamp(i, 0, n - 1), cj = std::clamp(j, 0, n - 1);
  const auto a = texel(c.faces[std::size_t(face)], level, ci, cj), b = across(i, cj),
             d = across(ci, j);
  std::array<double, 4> r{};
  for (int k = 0; k < 4; ++k)
    r[k] = (a[k] + b[k] + d[k]) / 3;
  return r;
}

std::array<double, 4> cube_bilinear_seamless(const CubeMap& c, int face, int level, double s,
                                             double t) {
  const int n = c.faces[0].level(level).width;
  const double xs = s * n - 0.5, ys = t * n - 0.5;
  const int i0 = int(std::floor(xs)), j0 = int(std::floor(ys));
  const double a = xs - i0, b = ys - j0;
  std::array<double, 4> r{};
  for (int dj = 0; dj < 2; ++dj)
    for (int di = 0; di < 2; ++di) {
      const double w = (di ? a : 1 - a) * (dj ? b : 1 - b);
      const auto v = cube_texel(c, face, level, i0 + di, j0 + dj);
      for (int k = 0; k < 4; ++k)
        r[k] += w * v[k];
    }
  return r;
}

std::array<double, 4> sample_cube(const CubeMap& c, bool seamless, const dvec3& r, const dvec3& rx,
                                  const dvec3& ry) {
  const Face f = cube_face(r);
  const Face fx = cube_face(rx, f.face), fy = cube_face(ry, f.face);
  const Texture& t = c.faces[std::size_t(f.face)];
  if (!seamless)
    return sample2d(t, TexFilter::Linear, TexFilter::Linear, MipMode::Linear, TexWrap::ClampToEdge,
                    TexWrap::ClampToEdge, f.s, f.t, fx.s - f.s, fx.t - f.t, fy.s - f.s, fy.t - f.t);
  return sample_levels(
      t.num_levels(), t.width(), t.height(), TexFilter::Linear, TexFilter::Linear, MipMode::Linear,
      fx.s - f.s, fx.t - f.t, fy.s - f.s, fy.t - f.t,
      [&](int d, TexFilter) { return cube_bilinear_seamless(c, f.face, d, f.s, f.t); });
}

// Moller-Trumbore ray/triangle distance, or a negative value for a miss.
double ray_triangle(const dvec3& P, const dvec3& D, const std::array<dvec3, 3>& t) {
  const dvec3 e1 = t[1] - t[0], e2 = t[2] - t[0];
  const dvec3 h = glm::cross(D, e2);
  const double det = glm::dot(e1, h);
  if (std::abs(det) < 1e-300) return -1;  // parallel (or degenerate)
  const double inv = 1 / det;
  const dvec3 s = P - t[0];
  const double u = inv * glm::dot(s, h);
  if (u < 0 || u > 1) return -1;
  const dvec3 q = glm::cross(s, e1);
  const double v = inv * glm::dot(D, q);
  if (v < 0 || u + v > 1) return -1;
  return inv * glm::dot(e2, q);
}

// Does the segment P + t*D, t in (t0, t1), meet the box [lo, hi]? (slab test)
bool ray_box(const dvec3& P, const dvec3& D, double t0, double t1, const dvec3& lo,
             const dvec3& hi) {
  for (int k = 0; k < 3; ++k) {
    if (D[k] == 0) {
      if (P[k] < lo[k] || P[k] > hi[k]) return false;
      continue;
    }
    double a = (lo[k] - P[k]) / D[k], b = (hi[k] - P[k]) / D[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

Occluders make_occluders(const Scene& s) {
  Occluders occ;
  dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const Object& o : s.objects) {
    Occluders::Object ob;
    ob.lo = dvec3(std::numeric_limits<double>::max());
    ob.hi = -ob.lo;
    for (const auto& tri : o.mesh.triangles) {
      std::array<dvec3, 3> w;
      for (int i = 0; i < 3; ++i) {
        w[i] = dvec3(o.model * glm::dvec4(o.mesh.positions[tri[i]], 1.0));
        ob.lo = glm::min(ob.lo, w[i]);
        ob.hi = glm::max(ob.hi, w[i]);
      }
      ob.tris.push_back(w);
    }
    if (ob.tris.empty()) continue;
    lo = glm::min(lo, ob.lo);
    hi = glm::max(hi, ob.hi);
    occ.objects.push_back(std::move(ob));
  }
  if (!occ.objects.empty()) occ.eps = 1e-7 * std::max(glm::length(hi - lo), 1e-300);
  return occ;
}

}  // namespace

bool Occluders::occluded(const dvec3& P, const dvec3& D, double tmax) const {
  for (const Object& o : objects) {
    if (!ray_box(P, D, eps, tmax, o.lo - dvec3(eps), o.hi + dvec3(eps))) continue;
    for (const auto& t : o.tris) {
      const double d = ray_triangle(P, D, t);
      if (d > eps && d < tmax) return true;
    }
  }
  return false;
}

Env make_env(const Scene& s) {
  Env e;
  e.eye = s.camera.eye;
  for (const SceneLight& l : s.lights)
    if (l.casts_shadows) {
      e.occluders = make_occluders(s);
      break;
    }
  if (s.light) {
    SceneLight l;
    l.type = LightType::Directional;
    l.direction = s.light->direction;
    l.color = s.light->color * (1 - s.light->ambient);
    l.attenuation = Attenuation::None;
    e.lights.push_back(l);
    e.ambient = s.light->color * s.light->ambient;
  } else if (!s.lights.empty()) {
    e.lights = s.lights;
    e.ambient = s.ambient;
  }
  return e;
}

dvec3 illuminate(const Env& env, const dvec3& ka, const dvec3& kd, const dvec3& ks, double n,
                 bool blinn, const dvec3& P, const dvec3& N, bool shadowed) {
  dvec3 I = env.ambient * ka;
  const double de = glm::length(env.eye - P);
  const dvec3 V = de > 0 ? (env.eye - P) / de : dvec3(0, 0, 1);
  for (const SceneLight& l : env.lights) {
    dvec3 L = -unit(l.direction);
    double A = 1;
    if (l.type != LightType::Directional) {
      const dvec3 d = l.position - P;
      const double dl = glm::length(d);
      L = dl > 0 ? d / dl : dvec3(0, 0, 1);
      if (l.attenuation == Attenuation::Seed) A = 1 / ((dl + de) * (dl + de));
      if (l.attenuation == Attenuation::Polynomial)
        A = 1 / (l.constant + l.linear * dl + l.quadratic * dl * dl);
      if (l.type == LightType::Spot) {
        const double c = -glm::dot(L, unit(l.direction));
        A *= c >= std::cos(l.spot_cutoff_deg * M_PI / 180)
                 ? (l.spot_exponent == 0 ? 1.0 : std::pow(c, l.spot_exponent))
                 : 0.0;
      }
    }
    const double ndl = glm::dot(N, L);
    if (ndl <= 0 || A == 0) continue;
    if (shadowed && l.casts_shadows) {
      const double tmax = l.type == LightType::Directional ? std::numeric_limits<double>::infinity()
                                                           : glm::length(l.position - P);
      if (env.occluders.occluded(P, L, tmax)) continue;
    }
    double spec = 0;
    if (ks != dvec3(0)) {
      const double x = blinn ? glm::dot(N, unit(L + V)) : glm::dot(2 * ndl * N - L, V);
      spec = n == 0 ? 1.0 : (x > 0 ? std::pow(x, n) : 0.0);
    }
    I += A * (l.color * l.intensity) * (kd * ndl + ks * spec);
  }
  return I;
}

const Texture* Resources::texture(const TextureDesc& d) {
  for (auto& [k, t] : tex_)
    if (k == d.key_path) return t.get();
  tex_.emplace_back(d.key_path, std::make_unique<Texture>(build_texture(d)));
  return tex_.back().second.get();
}

const CubeMap* Resources::cube(const CubeDesc& d) {
  for (auto& [k, c] : cube_)
    if (k == d.key_path) return c.get();
  cube_.emplace_back(d.key_path, std::make_unique<CubeMap>(build_cube(d)));
  return cube_.back().second.get();
}

namespace {

// The surface of object `o` with effects `e` (its material over the object colour, its texture).
void fill_surface(Surface& sf, const Object& o, const ObjectEffects& e, Resources& res) {
  sf.lit = e.lit;
  sf.phong = e.fragment_lighting();
  sf.vertex_colors = e.vertex_colors;
  sf.ka = sf.kd = dvec3(o.color);
  if (!o.material) return;
  const Material& m = *o.material;
  sf.ka_set = m.ka.has_value();
  sf.kd_set = m.kd.has_value();
  if (m.ka) sf.ka = *m.ka;
  if (m.kd) sf.kd = *m.kd;
  sf.ks = m.ks;
  sf.shininess = m.shininess;
  sf.blinn = m.specular == SpecularModel::Blinn;
  if (e.texture) {
    sf.texture = res.texture(*m.texture);
    sf.texture_desc = *m.texture;
  }
}

}  // namespace

const Tracer* Resources::tracer(const Scene& s) {
  if (tracer_) return tracer_.get();
  tracer_ = std::make_unique<Tracer>();
  Tracer& t = *tracer_;
  t.clear = {s.clear_color[0], s.clear_color[1], s.clear_color[2], s.clear_color[3]};
  dvec3 lo(std::numeric_limits<double>::max()), hi(-lo);
  for (const Object& o : s.objects) {
    Tracer::Object ob;
    const ObjectEffects e = object_effects(s, o);
    const glm::dmat3 nm = glm::transpose(glm::inverse(glm::dmat3(o.model)));
    const Mesh& m = o.mesh;
    ob.lo = dvec3(std::numeric_limits<double>::max());
    ob.hi = -ob.lo;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      ob.pos.push_back(dvec3(o.model * glm::dvec4(m.positions[i], 1.0)));
      ob.lo = glm::min(ob.lo, ob.pos.back());
      ob.hi = glm::max(ob.hi, ob.pos.back());
      ob.nrm.push_back(m.normals.empty() ? dvec3(0) : unit(nm * m.normals[i]));
      ob.col.push_back(m.colors.empty() ? o.color : m.colors[i]);
      ob.uv.push_back(m.uvs.empty()
                          ? glm::dvec2(0)
                          : m.uvs[i] * (o.material ? o.material->uv_scale : glm::dvec2(1)));
    }
    ob.tris = m.triangles;
    ob.flat = o.shading == Shading::Flat;
    ob.legacy = e.legacy;
    fill_surface(ob.surface, o, e, *this);
    if (!ob.tris.empty()) {
      lo = glm::min(lo, ob.lo);
      hi = glm::max(hi, ob.hi);
    }
    t.objects.push_back(std::move(ob));
  }
  t.eps = 1e-7 * std::max(glm::length(hi - lo), 1e-300);
  return tracer_.get();
}

std::array<double, 4> Tracer::trace(const Env& env, std::size_t self, const dvec3& P,
                                    const dvec3& Rin) const {
  const dvec3 R = unit(Rin);
  double best = std::numeric_limits<double>::infinity();
  const Object* hit = nullptr;
  std::size_t hit_tri = 0;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    if (k == self) continue;
    const Object& o = objects[k];
    if (o.tris.empty() || !ray_box(P, R, eps, best, o.lo - dvec3(eps), o.hi + dvec3(eps))) continue;
    for (std::size_t i = 0; i < o.tris.size(); ++i) {
      const auto& tr = o.tris[i];
      const double d = ray_triangle(P, R, {o.pos[tr[0]], o.pos[tr[1]], o.pos[tr[2]]});
      if (d > eps && d < best) {
        best = d;
        hit = &o;
        hit_tri = i;
      }
    }
  }
  if (!hit) return clear;
  const auto& tr = hit->tris[hit_tri];
  const dvec3 a = hit->pos[tr[0]], b = hit->pos[tr[1]], c = hit->pos[tr[2]];
  const dvec3 X = P + best * R;
  // Barycentrics of X in the triangle (areas against the face normal).
  const dvec3 fn = glm::cross(b - a, c - a);
  const double den = glm::dot(fn, fn);
  const double w1 = glm::dot(glm::cross(X - a, c - a), fn) / den;
  const double w2 = glm::dot(glm::cross(b - a, X - a), fn) / den;
  const double w0 = 1 - w1 - w2;
  auto lerp3 = [&](const auto& v) { return w0 * v[tr[0]] + w1 * v[tr[1]] + w2 * v[tr[2]]; };
  dvec3 N = unit(fn);
  const dvec3 ni = lerp3(hit->nrm);
  if (!hit->flat && glm::length(ni) > 0) N = unit(ni);
  if (glm::dot(N, -R) < 0 && hit->flat) N = -N;
  const glm::dvec4 base = lerp3(hit->col);
  std::array<double, 4> tc{1, 1, 1, 1};
  if (hit->surface.texture) {
    const glm::dvec2 uv = lerp3(hit->uv);
    const TextureDesc& d = hit->surface.texture_desc;
    tc = sample2d(*hit->surface.texture, d.mag, d.min, MipMode::None, d.wrap_s, d.wrap_t, uv.x,
                  uv.y, 0, 0, 0, 0);
  }
  if (!hit->surface.lit) return {base.r * tc[0], base.g * tc[1], base.b * tc[2], base.a * tc[3]};
  Env at = env;
  at.eye = P;  // the viewer of the reflected point is the reflecting point
  dvec3 ka = hit->surface.ka, kd = hit->surface.kd;
  if (hit->legacy || hit->surface.vertex_colors) {
    if (!hit->surface.ka_set) ka = dvec3(base);
    if (!hit->surface.kd_set) kd = dvec3(base);
  }
  const dvec3 t3(tc[0], tc[1], tc[2]);
  const dvec3 I = illuminate(at, ka * t3, kd * t3, hit->legacy ? dvec3(0) : hit->surface.ks,
                             hit->surface.shininess, hit->surface.blinn, X, N, hit->surface.phong);
  return {std::clamp(I.x, 0.0, 1.0), std::clamp(I.y, 0.0, 1.0), std::clamp(I.z, 0.0, 1.0),
          base.a * tc[3]};
}

ObjectFx object_fx(const Scene& s, const Object& o, Resources& res) {
  const ObjectEffects e = object_effects(s, o);
  ObjectFx fx;
  fx.active = e.fragment_program() || (e.lit && !e.legacy);
  if (!fx.active) return fx;
  fill_surface(fx, o, e, res);
  fx.skybox = e.skybox;
  if (o.material) {
    const Material& m = *o.material;
    if (e.bump) {
      fx.bump = res.texture(*m.bump_map);
      fx.bump_desc = *m.bump_map;
      fx.bump_scale = m.bump_scale;
    }
    if (e.normal_map) {
      fx.normal_map = res.texture(*m.normal_map);
      fx.normal_desc = *m.normal_map;
    }
    if (e.environment) {
      if (m.environment_map->source == CubeDesc::Source::Dynamic) {
        fx.tracer = res.tracer(s);
        fx.self = std::size_t(&o - s.objects.data());
      } else {
        fx.cube = res.cube(*m.environment_map);
        fx.cube_seamless = m.environment_map->seamless;
      }
      fx.reflectivity = m.reflectivity;
    }
  }
  return fx;
}

std::vector<dvec3> tangents(const Mesh& m) {
  std::vector<dvec3> t(m.positions.size(), dvec3(0));
  if (m.uvs.size() != m.positions.size()) return t;
  for (const auto& tri : m.triangles) {
    const dvec3 e1 = m.positions[tri[1]] - m.positions[tri[0]];
    const dvec3 e2 = m.positions[tri[2]] - m.positions[tri[0]];
    const glm::dvec2 d1 = m.uvs[tri[1]] - m.uvs[tri[0]], d2 = m.uvs[tri[2]] - m.uvs[tri[0]];
    const double det = d1.x * d2.y - d2.x * d1.y;
    if (det == 0) continue;
    for (std::uint32_t v : tri)
      t[v] += (e1 * d2.y - e2 * d1.y) / det;
  }
  for (std::size_t v = 0; v < t.size(); ++v) {
    const dvec3 n = m.normals.empty() ? dvec3(0, 0, 1) : unit(m.normals[v]);
    dvec3 x = t[v] - n * glm::dot(n, t[v]);
    if (!(glm::length(x) > 1e-12))
      x = std::abs(n.x) < 0.9 ? glm::cross(n, dvec3(1, 0, 0)) : glm::cross(n, dvec3(0, 1, 0));
    t[v] = unit(x);
  }
  return t;
}

std::array<double, 4> shade(const Env& env, const ObjectFx& fx, const Attrs& a, const Attrs& ax,
                            const Attrs& ay) {
  const dvec3 P(a[kPx], a[kPy], a[kPz]);
  dvec3 N = unit({a[kNx], a[kNy], a[kNz]});
  const dvec3 T = unit({a[kTx], a[kTy], a[kTz]});
  std::array<double, 4> base{a[kR], a[kG], a[kB], a[kA]};
  const double u = a[kU], v = a[kV];
  const double dudx = ax[kU] - u, dvdx = ax[kV] - v, dudy = ay[kU] - u, dvdy = ay[kV] - v;
  if (fx.skybox) {
    auto dir = [&](const Attrs& q) { return dvec3(q[kPx], q[kPy], q[kPz]) - env.eye; };
    return sample_cube(*fx.cube, fx.cube_seamless, dir(a), dir(ax), dir(ay));
  }
  std::array<double, 4> tc{1, 1, 1, 1};
  if (fx.texture) {
    const TextureDesc& d = fx.texture_desc;
    tc = sample2d(*fx.texture, d.mag, d.min, d.mip, d.wrap_s, d.wrap_t, u, v, dudx, dvdx, dudy,
                  dvdy);
  }
  if (fx.bump) {
    const TextureDesc& d = fx.bump_desc;
    auto h = [&](double du, double dv) {
      return sample2d(*fx.bump, d.mag, d.min, d.mip, d.wrap_s, d.wrap_t, u + du, v + dv, dudx, dvdx,
                      dudy, dvdy)[0];
    };
    const double h0 = h(0, 0), hu = h(1.0 / fx.bump->width(), 0),
                 hv = h(0, 1.0 / fx.bump->height());
    const dvec3 B = glm::cross(N, T);
    N = unit(N - fx.bump_scale * ((hu - h0) * T + (hv - h0) * B));
  }
  if (fx.normal_map) {
    const TextureDesc& d = fx.normal_desc;
    const auto c = sample2d(*fx.normal_map, d.mag, d.min, d.mip, d.wrap_s, d.wrap_t, u, v, dudx,
                            dvdx, dudy, dvdy);
    const dvec3 n(2 * c[0] - 1, 2 * c[1] - 1, 2 * c[2] - 1);
    const dvec3 B = glm::cross(N, T);
    N = unit(n.x * T + n.y * B + n.z * N);
  }
  std::array<double, 4> c{};
  if (fx.phong) {
    dvec3 ka = fx.ka, kd = fx.kd;
    if (fx.vertex_colors) {
      if (!fx.ka_set) ka = dvec3(base[0], base[1], base[2]);
      if (!fx.kd_set) kd = dvec3(base[0], base[1], base[2]);
    }
    const dvec3 t3(tc[0], tc[1], tc[2]);
    const dvec3 I = illuminate(env, ka * t3, kd * t3, fx.ks, fx.shininess, fx.blinn, P, N, true);
    c = {I.x, I.y, I.z, base[3] * tc[3]};
  } else {
    for (int k = 0; k < 4; ++k)
      c[k] = base[k] * tc[k];
  }
  if (fx.tracer) {
    const dvec3 V = unit(env.eye - P);
    const auto e = fx.tracer->trace(env, fx.self, P, 2 * glm::dot(N, V) * N - V);
    for (int k = 0; k < 3; ++k)
      c[k] = (1 - fx.reflectivity) * c[k] + fx.reflectivity * e[k];
  }
  if (fx.cube) {
    auto refl = [&](const Attrs& q, const dvec3& n) {
      const dvec3 p(q[kPx], q[kPy], q[kPz]);
      const dvec3 V = unit(env.eye - p);
      return 2 * glm::dot(n, V) * n - V;
    };
    auto nrm = [](const Attrs& q) { return unit({q[kNx], q[kNy], q[kNz]}); };
    const auto e =
        sample_cube(*fx.cube, fx.cube_seamless, refl(a, N), refl(ax, nrm(ax)), refl(ay, nrm(ay)));
    for (int k = 0; k < 3; ++k)
      c[k] = (1 - fx.reflectivity) * c[k] + fx.reflectivity * e[k];
  }
  return c;
}

}  // namespace fxr::refx
