// Shadow maps in two passes (fxr/shadow/shadow.hpp, docs/shadows.md).
#include "fxr/shadow/shadow.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fxr/clip/clip.hpp"
#include "fxr/common/float_lanes.hpp"
#include "fxr/vertex/vertex.hpp"

namespace fxr {

namespace {

// An up vector for the light's lookAt frame that is not parallel to the direction.
glm::dvec3 light_up(const glm::dvec3& d) {
  return std::abs(d.y) > 0.99 ? glm::dvec3(0, 0, -1) : glm::dvec3(0, 1, 0);
}

std::vector<glm::dvec3> world_vertices(const Scene& scene) {
  std::vector<glm::dvec3> out;
  for (const Object& ob : scene.objects)
    for (const glm::dvec3& p : ob.mesh.positions)
      out.push_back(glm::dvec3(ob.model * glm::dvec4(p, 1.0)));
  return out;
}

// Reference depth (u0.ZF) in the map's stored encoding, as the depth unit encodes a vertex
// depth: UNORM round(q * (2^n - 1) / 2^ZF), D32F the float nearest to q / 2^ZF.
std::uint32_t encode_ref(const DepthConfig& c, std::int64_t q) {
  if (c.format == DepthFormat::D32F) return depth_encode(c, fxp::i128(q), 0);
  return depth_encode(c, fxp::i128(depth_max_value(c.format)) * q, c.vertex_frac_bits);
}

// Minimum resolvable difference r of the format at window depth z.
float min_resolvable(DepthFormat f, float z) {
  switch (f) {
    case DepthFormat::D16:
      return 1.0f / 65535.0f;
    case DepthFormat::D24:
      return 1.0f / 16777215.0f;
    case DepthFormat::D32F: {
      int e = 0;
      std::frexp(std::max(z, std::numeric_limits<float>::min()), &e);  // z = f * 2^e, f in [.5, 1)
      return std::ldexp(1.0f, (e - 1) - 23);
    }
  }
  return 0;
}

}  // namespace

void shadow_light_frustum(const Scene& scene, const ShadowLight& light, Camera& cam,
                          Projection& proj) {
  const double len = glm::length(light.direction);
  if (!(len > 0) || !std::isfinite(len))
    throw ConfigError("shadow.light.direction", "must be a finite non-zero vector");
  const glm::dvec3 d = light.direction / len;
  const std::vector<glm::dvec3> verts = world_vertices(scene);
  if (light.kind == ShadowLight::Kind::Directional) {
    if (verts.empty())
      throw ConfigError("shadow.light", "the scene has no vertices to fit the light frustum");
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (const glm::dvec3& p : verts) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const glm::dvec3 centre = 0.5 * (lo + hi);
    const double radius = 0.5 * glm::length(hi - lo);
    cam.eye = centre - d * (radius + 1.0);
    cam.target = centre;
    cam.up = light_up(d);
    const glm::dmat4 view = view_matrix(cam);
    glm::dvec3 vlo(std::numeric_limits<double>::infinity()), vhi(-vlo);
    for (const glm::dvec3& p : verts) {
      const glm::dvec3 q(view * glm::dvec4(p, 1.0));
      vlo = glm::min(vlo, q);
      vhi = glm::max(vhi, q);
    }
    // Square in x, y around the vertices' extent, padded by 1% (+1e-6) so that nothing lies on
    // the frustum's sides; depth padded by 1% (+1e-6) of its extent at both ends.
    const double half = 0.5 * std::max(vhi.x - vlo.x, vhi.y - vlo.y) * 1.01 + 1e-6 * (1.0 + radius);
    const double cx = 0.5 * (vlo.x + vhi.x), cy = 0.5 * (vlo.y + vhi.y);
    const double zn = -vhi.z, zf = -vlo.z;
    const double pad = 0.01 * (zf - zn) + 1e-6 * (1.0 + radius);
    proj.kind = Projection::Kind::Ortho;
    proj.left = cx - half;
    proj.right = cx + half;
    proj.bottom = cy - half;
    proj.top = cy + half;
    proj.near = zn - pad;
    proj.far = zf + pad;
    return;
  }
  if (!(light.cone_deg > 0 && light.cone_deg < 180))
    throw ConfigError("shadow.light.cone_deg", "must be in (0, 180)");
  cam.eye = light.position;
  cam.target = light.position + d;
  cam.up = light.up == glm::dvec3(0) ? light_up(d) : light.up;
  proj.kind = Projection::Kind::Perspective;
  proj.fovy_deg = light.cone_deg;
  proj.aspect = 1.0;
  if (light.near > 0) {
    if (!(light.far > light.near))
      throw ConfigError("shadow.light.far", "must be greater than near");
    proj.near = light.near;
    proj.far = light.far;
    return;
  }
  // Fitted: the vertices in front of the light give [dmin, dmax]; near = max(0.9 dmin,
  // 1e-3 dmax), far = 1.01 dmax (a scene with nothing in front gets [0.1, 100]).
  const glm::dmat4 view = view_matrix(cam);
  double dmin = std::numeric_limits<double>::infinity(), dmax = 0;
  for (const glm::dvec3& p : verts) {
    const double depth = -(view * glm::dvec4(p, 1.0)).z;
    if (depth > 0) {
      dmin = std::min(dmin, depth);
      dmax = std::max(dmax, depth);
    }
  }
  if (!(dmax > 0)) {
    proj.near = 0.1;
    proj.far = 100;
    return;
  }
  proj.near = std::max(0.9 * dmin, 1e-3 * dmax);
  proj.far = 1.01 * dmax;
}

ShadowMap ShadowMap::render(const Scene& scene, const ShadowLight& light, const ShadowConfig& cfg,
                            timing::WorkRecorder* rec) {
  const int vmax = 1 << cfg.precision.max_viewport_bits;
  if (cfg.size < 1 || cfg.size > vmax)
    throw ConfigError("shadow.size", "must be within [1, " + std::to_string(vmax) +
                                         "] (the map's precision.max_viewport_bits)");
  if (cfg.pcf_subtexel_bits < 1 || cfg.pcf_subtexel_bits > 12)
    throw ConfigError("shadow.pcf_subtexel_bits", "must be within [1, 12]");
  if (!(cfg.bias_constant >= 0) || !(cfg.bias_slope >= 0) || !(cfg.bias_clamp >= 0) ||
      !(cfg.max_slope > 0))
    throw ConfigError("shadow.bias",
                      "bias_constant, bias_slope, bias_clamp must be >= 0 and "
                      "max_slope > 0");
  ShadowMap m;
  m.cfg_ = cfg;
  m.light_ = light;
  shadow_light_frustum(scene, light, m.lcam_, m.lproj_);

  // Pass 1: the scene as seen from the light, depth only (flat, unlit, materials dropped: no
  // attributes). Meshes are taken as they are: a displaced object must have its displaced mesh
  // in `scene` (fxr::displace) for its shadow to change.
  Scene ls;
  ls.source = scene.source;
  ls.camera = m.lcam_;
  ls.projection = m.lproj_;
  ls.width = ls.height = cfg.size;
  ls.viewport = Rect{0, 0, cfg.size, cfg.size};
  ls.clear_depth = 1.0;
  ls.depth_near = 0.0;
  ls.depth_far = 1.0;
  ls.depth_func = DepthFunc::Less;
  ls.depth_write = true;
  ls.cull = cfg.cull;
  ls.front_ccw = scene.front_ccw;
  ls.viewport_convention = ViewportConvention::GL;
  ls.clip_depth = ClipDepth::NegOneToOne;
  ls.precision = cfg.precision;
  ls.precision.depth_format = cfg.format;
  if (cfg.bias_mode == ShadowConfig::Bias::PolygonOffset) {
    ls.depth_bias.constant = cfg.bias_constant;
    ls.depth_bias.slope = cfg.bias_slope;
    ls.depth_bias.clamp = cfg.bias_clamp;
  }
  ls.objects = scene.objects;
  for (Object& ob : ls.objects) {  // depth only: no lights, no material, no attributes
    ob.shading = Shading::Flat;
    ob.material.reset();
  }

  // The map's pass through the scene's front end (FP32, or FP64 by precision.vertex_arithmetic);
  // the lookups below are the fragment program's FP32 arithmetic in both.
  VertexStats vs;
  RenderResult r;
  if (ls.precision.vertex_arithmetic == VertexArithmetic::FP64) {
    const std::vector<ClipTriangle64> tris = run_vertex_stage64(ls, vs);
    if (rec) record_front_end(*rec, ls, vs);
    r = render_clip_triangles(tris, raster_config_for(ls), clip_config_for(ls), rec);
  } else {
    const std::vector<ClipTriangle> tris = run_vertex_stage(ls, vs);
    if (rec) record_front_end(*rec, ls, vs);
    r = render_clip_triangles(tris, raster_config_for(ls), clip_config_for(ls), rec);
  }
  m.pass1_ = r.stats;
  m.pass1_.vertex = vs;
  m.depth_ = std::move(r.fb.depth);  // moved: the storage pass 1 registered (depth())
  m.render_stats_.texels_written = r.stats.depth.written;

  // The map's format, rounding and ZF (ls.precision.depth_format is cfg.format); looked up with
  // lequal, no writes.
  m.depth_cfg_.emplace(make_depth_config(ls.precision, DepthFunc::LEqual, false, 1.0));
  m.clip_cfg_ = clip_config_for(ls);
  m.view_ = view_matrix(m.lcam_);
  m.proj_ = projection_matrix(m.lproj_, 1.0, ClipDepth::NegOneToOne);
  m.vp_f_ = glm::mat4(m.proj_ * m.view_);
  return m;
}

std::uint16_t ShadowMap::visibility(const glm::vec3& world_pos, ShadowStats& stats) const {
  return lookup_impl(world_pos, nullptr, stats, nullptr, false).visibility;
}

std::uint16_t ShadowMap::visibility(const glm::vec3& world_pos, const glm::vec3& world_normal,
                                    ShadowStats& stats, ShadowTexelSink* sink) const {
  return lookup_impl(world_pos, &world_normal, stats, sink, false).visibility;
}

ShadowLookup ShadowMap::lookup(const glm::vec3& world_pos, const glm::vec3* world_normal,
                               ShadowStats& stats, ShadowTexelSink* sink) const {
  return lookup_impl(world_pos, world_normal, stats, sink, true);
}

ShadowLookup ShadowMap::lookup_impl(const glm::vec3& world_pos, const glm::vec3* world_normal,
                                    ShadowStats& stats, ShadowTexelSink* sink, bool detail) const {
  ShadowLookup out;
  light_window(world_pos, out);
  finish(out, world_normal, stats, sink, detail);
  return out;
}

void ShadowMap::light_window(const glm::vec3& world_pos, ShadowLookup& out) const {
  // Light clip space, FP32 (P*V rounded once, as the vertex stage rounds its matrices).
  const glm::vec4 c = vp_f_ * glm::vec4(world_pos, 1.0f);
  out.clip = c;
  out.inside = std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) &&
               std::isfinite(c.w) && c.w > 0 && std::abs(c.x) <= c.w && std::abs(c.y) <= c.w &&
               std::abs(c.z) <= c.w;
  if (out.inside) {
    ClipVertex cv;
    for (int i = 0; i < 4; ++i)
      cv.pos[i] = c[i];
    const WindowVertex wv = to_window(clip_cfg_, cv, 0);
    out.window = glm::vec3(wv.x, wv.y, wv.z);
  }
}

void ShadowMap::light_window_quad(const std::array<glm::vec3, 4>& world_pos,
                                  std::array<ShadowLookup, 4>& out) const {
  using namespace lanes;
  // The map's viewport transform is render()'s: GL convention, clip depth in [-w, w]; any other
  // is taken point by point.
  if (clip_cfg_.convention != ViewportConvention::GL ||
      clip_cfg_.clip_depth != ClipDepth::NegOneToOne) {
    for (int p = 0; p < 4; ++p) {
      out[std::size_t(p)] = ShadowLookup{};
      light_window(world_pos[std::size_t(p)], out[std::size_t(p)]);
    }
    return;
  }
  // light_window's FP32 arithmetic with pixel p in lane p, operation for operation (each lane
  // an IEEE single operation as the scalar one: glm's mat4 * vec4 is (m0 x + m1 y) + (m2 z +
  // m3 w) column by column, m3 w = m3 exactly for w = 1; to_window's viewport and depth maps as
  // written in clip.cpp).
  const std::array<glm::vec3, 4>& q = world_pos;
  const F4 px{q[0].x, q[1].x, q[2].x, q[3].x}, py{q[0].y, q[1].y, q[2].y, q[3].y},
      pz{q[0].z, q[1].z, q[2].z, q[3].z};  // built in registers (lane stores would stall)
  const glm::mat4& m = vp_f_;
  F4 c[4];
  for (int r = 0; r < 4; ++r)
    c[r] = (splat(m[0][r]) * px + splat(m[1][r]) * py) + (splat(m[2][r]) * pz + splat(m[3][r]));
  const F4 w = c[3];
  const I4 inside = finite4(c[0]) & finite4(c[1]) & finite4(c[2]) & finite4(w) & (w > 0) &
                    (abs4(c[0]) <= w) & (abs4(c[1]) <= w) & (abs4(c[2]) <= w);
  const F4 xn = c[0] / w, yn = c[1] / w, zn = c[2] / w;
  const Rect& vp = clip_cfg_.viewport;
  const float half = 0.5f, one = 1.0f;
  const float half_w = float(vp.width()) * half, half_h = float(vp.height()) * half;
  const F4 wx = (xn + one) * half_w + float(vp.x0);
  const F4 wy = (yn + one) * half_h + float(vp.y0);
  const float n = float(clip_cfg_.depth_near), f = float(clip_cfg_.depth_far);
  const F4 wz = n + (f - n) * ((zn + one) * half);
  for (int p = 0; p < 4; ++p) {
    ShadowLookup& o = out[std::size_t(p)];
    o = ShadowLookup{};
    o.clip = glm::vec4(c[0][p], c[1][p], c[2][p], c[3][p]);
    o.inside = inside[p] != 0;
    if (o.inside) o.window = glm::vec3(wx[p], wy[p], wz[p]);
  }
}

std::uint16_t ShadowMap::visibility_of(ShadowLookup& l, const glm::vec3& world_normal,
                                       ShadowStats& stats, ShadowTexelSink* sink) const {
  finish(l, &world_normal, stats, sink, false);
  return l.visibility;
}

void ShadowMap::finish(ShadowLookup& out, const glm::vec3* world_normal, ShadowStats& stats,
                       ShadowTexelSink* sink, bool detail) const {
  ++stats.lookups;
  if (!out.inside) {  // outside the light frustum: lit
    ++stats.outside;
    ++stats.lit;
    return;
  }
  const glm::vec4 c = out.clip;
  const glm::vec3 wv = out.window;

  // Slope of the receiver's plane in light window space (depth per texel), FP32: two tangents
  // of the plane through the point are mapped by the Jacobian of clip -> window, and the plane
  // z = z0 + a x + b y through them is solved for a, b; m = max(|a|, |b|), clamped. Only the
  // receiver bias uses m: a visibility query with the polygon-offset bias skips it.
  float m = 0;
  if (world_normal && (detail || cfg_.bias_mode == ShadowConfig::Bias::Receiver)) {
    const glm::vec3 n = *world_normal;
    const glm::vec3 an(std::abs(n.x), std::abs(n.y), std::abs(n.z));
    const glm::vec3 axis = (an.x <= an.y && an.x <= an.z) ? glm::vec3(1, 0, 0)
                           : (an.y <= an.z)               ? glm::vec3(0, 1, 0)
                                                          : glm::vec3(0, 0, 1);
    const glm::vec3 t1 = glm::cross(n, axis), t2 = glm::cross(n, t1);
    const float half = 0.5f * float(cfg_.size);
    auto dwin = [&](const glm::vec3& t) {
      const glm::vec4 dc = vp_f_ * glm::vec4(t, 0.0f);
      const float w2 = c.w * c.w;
      return glm::vec3(half * (dc.x * c.w - c.x * dc.w) / w2, half * (dc.y * c.w - c.y * dc.w) / w2,
                       0.5f * (dc.z * c.w - c.z * dc.w) / w2);
    };
    const glm::vec3 d1 = dwin(t1), d2 = dwin(t2);
    const float det = d1.x * d2.y - d2.x * d1.y;
    const float ms = float(cfg_.max_slope);
    m = ms;
    if (std::isfinite(det) && det != 0) {
      const float a = (d1.z * d2.y - d2.z * d1.y) / det;
      const float b = (d1.x * d2.z - d2.x * d1.z) / det;
      const float mm = std::max(std::abs(a), std::abs(b));
      if (std::isfinite(mm)) m = std::min(mm, ms);
    }
  }
  out.slope = m;
  float bias = 0;  // PolygonOffset: the bias is in the map already
  if (cfg_.bias_mode == ShadowConfig::Bias::Receiver) {
    bias =
        float(cfg_.bias_constant) * min_resolvable(cfg_.format, wv.z) + float(cfg_.bias_slope) * m;
    if (cfg_.bias_clamp > 0) bias = std::min(bias, float(cfg_.bias_clamp));
  }
  out.bias = bias;
  const std::int64_t q = quantize_vertex_depth(wv.z - bias, depth_cfg_->vertex_frac_bits);
  out.ref = encode_ref(*depth_cfg_, q);

  // Fixed-point texel addressing: window x, y as s.F (F = pcf_subtexel_bits, round to nearest
  // even); texels clamped to the map's edge.
  const int F = cfg_.pcf_subtexel_bits;
  const std::int64_t X = std::int64_t(fxp::from_double(double(wv.x), F, fxp::Quant::RndConv));
  const std::int64_t Y = std::int64_t(fxp::from_double(double(wv.y), F, fxp::Quant::RndConv));
  const int size = cfg_.size;
  auto texel_lit = [&](std::int64_t tx, std::int64_t ty) {
    const int x = int(std::clamp<std::int64_t>(tx, 0, size - 1));
    const int y = int(std::clamp<std::int64_t>(ty, 0, size - 1));
    ++stats.texel_compares;
    if (sink) sink->texel(*this, x, y);
    return depth_test(DepthFunc::LEqual, out.ref, depth_.at(x, y));
  };
  std::uint16_t vis = 0;
  if (!cfg_.pcf) {
    out.tx = X >> F;
    out.ty = Y >> F;
    vis = texel_lit(out.tx, out.ty) ? kShadowVisibilityOne : 0;
  } else {
    // 2x2 PCF: the four texels around the sample (texel centres at i + 1/2), bilinear weights
    // in u0.2F, the lit weight rounded (half up) to u1.8.
    const std::int64_t one = std::int64_t(1) << F;
    const std::int64_t U = X - one / 2, V = Y - one / 2;
    const std::int64_t i0 = U >> F, j0 = V >> F;
    const std::int64_t fu = U & (one - 1), fv = V & (one - 1);
    out.tx = i0;
    out.ty = j0;
    std::uint64_t sum = 0;
    if (texel_lit(i0, j0)) sum += std::uint64_t((one - fu) * (one - fv));
    if (texel_lit(i0 + 1, j0)) sum += std::uint64_t(fu * (one - fv));
    if (texel_lit(i0, j0 + 1)) sum += std::uint64_t((one - fu) * fv);
    if (texel_lit(i0 + 1, j0 + 1)) sum += std::uint64_t(fu * fv);
    const int shift = 2 * F;
    vis = std::uint16_t((sum * kShadowVisibilityOne + (std::uint64_t(1) << (shift - 1))) >> shift);
  }
  out.visibility = vis;
  if (vis == kShadowVisibilityOne)
    ++stats.lit;
  else if (vis == 0)
    ++stats.shadowed;
  else
    ++stats.partial;
}

}  // namespace fxr
