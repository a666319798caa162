// The fragment program of one object (fxr/shade/render.hpp, docs/effects.md): FP32 shader
// arithmetic around the fixed-function texture unit. Per live pixel of a quad, in this order:
//   inputs      attributes s15.AF -> float (exact scaling by 2^-AF); N, T normalized
//   texture     sample_quad on (s, t) (shifted from AF to the texture unit's CF fraction bits)
//   bump        height h at (u, v), (u + 1/W, v), (u, v + 1/H) at the quad's LOD (sample_lod);
//               N' = normalize(N - scale ((h_u - h) T + (h_v - h) B)), B = N x T, h in [0, 1]
//   normal map  n = 2 rgb/255 - 1 (sample_quad), N' = normalize(n.x T + n.y B + n.z N)
//   lighting    Phong: illuminate() with k_a, k_d multiplied by the texture colour and each
//               shadow-casting light's term by its visibility (ShadowMap, u1.8 / 256);
//               flat / Gouraud: the interpolated colour times the texture colour
//   environment R = 2 (N.V) N - V, V = normalize(eye - P); c = (1 - r) c + r env(R)
//   skybox      c = env(P - eye)
//   output      round half to even of clamp(c, 0, 1) * 255 per channel.
#include <algorithm>
#include <cmath>

#include "fxr/common/float_lanes.hpp"
#include "fxr/common/unorm8.hpp"
#include "fxr/lighting/lighting_quad.hpp"
#include "program.hpp"

namespace fxr {
namespace {

glm::vec4 texel_f(const Texel& t) {
  return glm::vec4(t[0], t[1], t[2], t[3]) * (1.0f / 255.0f);
}

// Whether an RGBA8 texel through texel_f and unorm8_x4 is itself again, for every value (so a
// skybox pixel, the texel as its colour, can take the texel); checked once per process.
bool texel_round_trip() {
  static const bool ok = [] {
    for (int v = 0; v < 256; ++v) {
      const std::uint8_t b = std::uint8_t(v);
      const glm::vec4 c = texel_f({b, b, b, b});
      if (unorm8_x4({c.x, c.y, c.z, c.w}) != Texel{b, b, b, b}) return false;
    }
    return true;
  }();
  return ok;
}

}  // namespace

TextureTaps::TextureTaps(timing::WorkRecorder* rec, const Texture* tex) : rec_(rec), first_(tex) {}

TextureTaps::TextureTaps(timing::WorkRecorder* rec, const CubeMap* cube)
    : rec_(rec), first_(cube->faces.data()), cube_(cube) {}

std::uint32_t TextureTaps::register_surface(std::size_t i) {
  const Texture& tex = first_[i];
  timing::Surface s;
  s.name =
      cube_ ? "cube '" + cube_->name + "' " + name(CubeFace(i)) : "texture '" + tex.name() + "'";
  s.kind = timing::SurfaceKind::Texture;
  s.bytes_per_element = int(sizeof(Texel));  // RGBA8
  for (const MipLevel& l : tex.levels())
    s.levels.push_back({l.width, l.height});
  return rec_->surface(tex.texels().data(), std::move(s));
}

std::uint32_t ShadowTaps::register_surface(const ShadowMap& map) {
  const DepthBuffer& d = map.depth();
  return rec_->surface(d.data().data(),
                       timing::Surface{"shadow map",
                                       timing::SurfaceKind::Depth,
                                       map.config().format == DepthFormat::D16 ? 2 : 4,
                                       {{d.width(), d.height()}}});
}

ObjectProgram::ObjectProgram(const ProgramSetup& s) : s_(s) {
  af_ = s_.precision.attr_frac_bits;
  inv_scale_ = std::ldexp(1.0f, -af_);
  // A skybox reads only the position, unless a bump or normal map runs before it.
  use_normals_ = !s_.effects.skybox || s_.bump || s_.normal_map;
  // A program whose colour is base * texel and nothing else (shade_plain_texture).
  plain_texture_ = s_.texture && s_.layout.uv >= 0 && !s_.bump && !s_.normal_map &&
                   !s_.effects.skybox && !s_.effects.environment && !s_.effects.fragment_lighting();
  if (timing::WorkRecorder* rec = s_.recorder) {
    if (s_.texture) texture_taps_ = TextureTaps(rec, s_.texture);
    if (s_.bump) bump_taps_ = TextureTaps(rec, s_.bump);
    if (s_.normal_map) normal_taps_ = TextureTaps(rec, s_.normal_map);
    if (s_.cube) cube_taps_ = TextureTaps(rec, s_.cube);
    shadow_taps_.assign(s_.shadows.size(), ShadowTaps(rec));
  }
}

std::int32_t ObjectProgram::to_coord(std::int32_t a) const {
  const int cf = s_.precision.texture.coord_frac_bits;
  if (cf >= af_) {
    const std::int64_t v = std::int64_t(a) * (std::int64_t(1) << (cf - af_));
    return std::int32_t(std::clamp<std::int64_t>(v, INT32_MIN, INT32_MAX));
  }
  return a >> (af_ - cf);  // floor
}

glm::vec3 ObjectProgram::vec3_at(const std::array<std::int32_t, kMaxAttributes>& a,
                                 int slot) const {
  return {float(a[std::size_t(slot)]) * inv_scale_, float(a[std::size_t(slot + 1)]) * inv_scale_,
          float(a[std::size_t(slot + 2)]) * inv_scale_};
}

namespace {

// The units' counters that make a quad's FragmentWork, as sums (the recorder only reads them).
struct WorkCounters {
  std::uint64_t texture_samples, texture_taps, cube_samples, cube_taps, shadow_lookups, shadow_taps,
      light_terms, perturbations, reflections;
};

WorkCounters work_counters(const EffectStats& e) {
  return {e.texture.samples + e.normal_map.samples + e.bump.samples,
          e.texture.texel_fetches + e.normal_map.texel_fetches + e.bump.texel_fetches,
          e.environment.samples + e.skybox.samples,
          e.environment.texel_fetches + e.skybox.texel_fetches,
          e.shadow.lookups,
          e.shadow.texel_compares,
          e.fragment_lighting.light_terms,
          e.bump_fragments + e.normal_map.samples,
          e.environment_fragments + e.skybox_fragments};
}

// The program's work on one quad, from the counters before and after it.
timing::FragmentWork fragment_work(const WorkCounters& a, const WorkCounters& b) {
  timing::FragmentWork w;
  auto d = [](std::uint64_t x, std::uint64_t y) { return std::uint32_t(y - x); };
  w.texture_samples = d(a.texture_samples, b.texture_samples);
  w.texture_taps = d(a.texture_taps, b.texture_taps);
  w.cube_samples = d(a.cube_samples, b.cube_samples);
  w.cube_taps = d(a.cube_taps, b.cube_taps);
  w.shadow_lookups = d(a.shadow_lookups, b.shadow_lookups);
  w.shadow_taps = d(a.shadow_taps, b.shadow_taps);
  w.light_terms = d(a.light_terms, b.light_terms);
  w.perturbations = d(a.perturbations, b.perturbations);
  w.reflections = d(a.reflections, b.reflections);
  return w;
}

}  // namespace

void ObjectProgram::shade_quad(const QuadAttributes& attr, std::uint8_t live, QuadColors& out) {
  if (!s_.recorder) {
    shade(attr, live, out);
    return;
  }
  const WorkCounters before = work_counters(*s_.stats);
  shade(attr, live, out);
  s_.recorder->fragment(fragment_work(before, work_counters(*s_.stats)));
}

void ObjectProgram::shade_plain_texture(const QuadAttributes& attr, std::uint8_t live,
                                        QuadColors& out) {
  // shade()'s steps for a program that only textures: base * texel_f(texel), then unorm8_x4,
  // each pixel's four channels in four float lanes (each lane the scalar product: float(a_i) *
  // 2^-AF, t_i * (1/255), their product; the integers convert exactly as one float each).
  const AttributeLayout& L = s_.layout;
  std::array<std::int32_t, 4> s{}, t{};
  for (int p = 0; p < 4; ++p) {
    s[p] = to_coord(attr[std::size_t(p)][std::size_t(L.uv)]);
    t[p] = to_coord(attr[std::size_t(p)][std::size_t(L.uv + 1)]);
  }
  std::array<Texel, 4> tx{};
  sample_quad(*s_.texture, s_.texture_sampler, s, t, live, tx, s_.stats->texture,
              s_.recorder ? &texture_taps_ : nullptr);
  using lanes::F4;
  using lanes::I4;
  using lanes::splat;
  const F4 object = {s_.object_color.r, s_.object_color.g, s_.object_color.b, s_.object_color.a};
  for (int p = 0; p < 4; ++p) {
    if (!(live & (1u << p))) continue;
    F4 base = object;
    if (L.color >= 0) {
      const std::int32_t* a = attr[std::size_t(p)].data() + L.color;
      base = __builtin_convertvector((I4{a[0], a[1], a[2], a[3]}), F4) * splat(inv_scale_);
    }
    const Texel& x = tx[std::size_t(p)];
    const F4 texc =
        __builtin_convertvector((I4{x[0], x[1], x[2], x[3]}), F4) * splat(1.0f / 255.0f);
    out[std::size_t(p)] = unorm8_f4(base * texc);
  }
}

void ObjectProgram::shade(const QuadAttributes& attr, std::uint8_t live, QuadColors& out) {
  if (plain_texture_) {
    shade_plain_texture(attr, live, out);
    return;
  }
  const AttributeLayout& L = s_.layout;
  const std::uint8_t need = s_.effects.needs_quad() ? 0xF : live;
  EffectStats& st = *s_.stats;
  std::array<glm::vec3, 4> P{}, N{}, T{};
  std::array<glm::vec4, 4> base{};
  for (int p = 0; p < 4; ++p) {
    if (!(need & (1u << p))) continue;
    const auto& a = attr[std::size_t(p)];
    if (L.position >= 0) P[p] = vec3_at(a, L.position);
    if (L.normal >= 0 && use_normals_) N[p] = safe_normalize(vec3_at(a, L.normal));
    if (L.tangent >= 0 && use_normals_) T[p] = safe_normalize(vec3_at(a, L.tangent));
    if (L.color >= 0) {
      base[p] = glm::vec4(vec3_at(a, L.color), float(a[std::size_t(L.color + 3)]) * inv_scale_);
    } else {
      base[p] = s_.object_color;
    }
  }
  std::array<std::int32_t, 4> s{}, t{};
  if (L.uv >= 0) {
    for (int p = 0; p < 4; ++p) {
      s[p] = to_coord(attr[std::size_t(p)][std::size_t(L.uv)]);
      t[p] = to_coord(attr[std::size_t(p)][std::size_t(L.uv + 1)]);
    }
  }
  // The taps' sinks when recording (null: the units report nothing).
  const bool rec = s_.recorder != nullptr;
  std::array<glm::vec4, 4> texc;
  texc.fill(glm::vec4(1));
  if (s_.texture) {
    std::array<Texel, 4> tx{};
    sample_quad(*s_.texture, s_.texture_sampler, s, t, live, tx, st.texture,
                rec ? &texture_taps_ : nullptr);
    for (int p = 0; p < 4; ++p)
      if (live & (1u << p)) texc[p] = texel_f(tx[std::size_t(p)]);
  }
  if (s_.bump) {
    const Texture& h = *s_.bump;
    const std::int32_t lod = quad_plan_lod(h, s_.bump_sampler.precision, s, t);  // for sample_lod
    const int cf = s_.bump_sampler.precision.coord_frac_bits;
    const std::int32_t du = std::int32_t((std::int64_t(1) << cf) / h.width());
    const std::int32_t dv = std::int32_t((std::int64_t(1) << cf) / h.height());
    TexelSink* const sink = rec ? &bump_taps_ : nullptr;
    // The three heights of each live pixel, h at (s, t), (s + du, t), (s, t + dv) (sample_lod
    // of each, in that order per pixel; the sums wrap as int32 additions do on this target).
    std::array<std::array<std::int32_t, 4>, 3> ss{s, s, s}, ts{t, t, t};
    for (std::size_t p = 0; p < 4; ++p) {
      ss[1][p] = std::int32_t(std::uint32_t(s[p]) + std::uint32_t(du));
      ts[2][p] = std::int32_t(std::uint32_t(t[p]) + std::uint32_t(dv));
    }
    std::array<std::array<Texel, 4>, 3> hts;
    sample_lod_sets(h, s_.bump_sampler, ss.data(), ts.data(), 3, lod, live, hts.data(), st.bump,
                    sink);
    for (int p = 0; p < 4; ++p) {
      if (!(live & (1u << p))) continue;
      const float h0 = hts[0][std::size_t(p)][0] / 255.0f;
      const float hu = hts[1][std::size_t(p)][0] / 255.0f;
      const float hv = hts[2][std::size_t(p)][0] / 255.0f;
      const glm::vec3 B = glm::cross(N[p], T[p]);
      N[p] = safe_normalize(N[p] - s_.bump_scale * ((hu - h0) * T[p] + (hv - h0) * B));
      ++st.bump_fragments;
    }
  }
  if (s_.normal_map) {
    std::array<Texel, 4> tx{};
    sample_quad(*s_.normal_map, s_.normal_sampler, s, t, live, tx, st.normal_map,
                rec ? &normal_taps_ : nullptr);
    for (int p = 0; p < 4; ++p) {
      if (!(live & (1u << p))) continue;
      const glm::vec3 n = glm::vec3(texel_f(tx[std::size_t(p)])) * 2.0f - 1.0f;
      const glm::vec3 B = glm::cross(N[p], T[p]);
      N[p] = safe_normalize(n.x * T[p] + n.y * B + n.z * N[p]);
    }
  }
  std::array<glm::vec4, 4> c{};
  if (s_.effects.skybox) {
    std::array<std::array<float, 3>, 4> dir{};
    for (int p = 0; p < 4; ++p) {
      const glm::vec3 d = P[p] - s_.env.eye;
      dir[std::size_t(p)] = {d.x, d.y, d.z};
    }
    std::array<Texel, 4> tx{};
    sample_cube_quad(*s_.cube, s_.cube_sampler, dir, live, tx, st.skybox,
                     rec ? &cube_taps_ : nullptr);
    st.skybox_fragments += std::uint64_t(__builtin_popcount(live));
    if (texel_round_trip()) {  // unorm8_x4(texel_f(t)) == t: the texel itself
      for (int p = 0; p < 4; ++p)
        if (live & (1u << p)) out[std::size_t(p)] = tx[std::size_t(p)];
      return;
    }
    for (int p = 0; p < 4; ++p)
      if (live & (1u << p)) c[p] = texel_f(tx[std::size_t(p)]);
  } else {
    if (s_.effects.fragment_lighting()) {
      // Per pixel its material and its lights' visibility (the shadow look-ups in pixel order,
      // then light order, as one illuminate() per pixel made them), then the four pixels'
      // lighting at once (illuminate_quad: illuminate()'s results).
      QuadMaterial qm;
      qm.ks = s_.material.ks;
      qm.shininess = s_.material.shininess;
      qm.blinn = s_.material.blinn;
      // One visibility per light (s_.shadows has an entry per light, null where it casts
      // none), pixel p's at vis[p * lights + i].
      const std::size_t nl = s_.env.lights.size(), ns = std::min(s_.shadows.size(), nl);
      std::vector<float>& vis = vis_;
      vis.assign(4 * nl, 1.0f);
      // The 2D maps' light coordinates for the quad's four pixels at once (no side effects;
      // the look-ups complete below in their order).
      shadow_windows_.resize(ns);
      for (std::size_t i = 0; i < ns; ++i)
        if (s_.shadows[i]) s_.shadows[i]->light_window_quad(P, shadow_windows_[i]);
      for (int p = 0; p < 4; ++p) {
        if (!(live & (1u << p))) continue;
        glm::vec3 ka = s_.material.ka, kd = s_.material.kd;
        if (L.color >= 0) ka = kd = glm::vec3(base[p]);  // vertex colours
        if (s_.material_ka_set) ka = s_.material.ka;
        if (s_.material_kd_set) kd = s_.material.kd;
        qm.ka[std::size_t(p)] = ka * glm::vec3(texc[p]);
        qm.kd[std::size_t(p)] = kd * glm::vec3(texc[p]);
        float* v = vis.data() + std::size_t(p) * nl;
        for (std::size_t i = 0; i < ns; ++i) {
          if (s_.shadows[i])
            v[i] =
                float(s_.shadows[i]->visibility_of(shadow_windows_[i][std::size_t(p)], N[p],
                                                   st.shadow, rec ? &shadow_taps_[i] : nullptr)) /
                float(kShadowVisibilityOne);
          else if (!s_.cube_shadows.empty() && s_.cube_shadows[i])
            v[i] = float(s_.cube_shadows[i]->visibility(P[p], N[p], st.shadow,
                                                        rec ? &shadow_taps_[i] : nullptr)) /
                   float(kShadowVisibilityOne);
        }
      }
      std::array<glm::vec3, 4> I{};
      illuminate_quad(s_.env, qm, P, N, s_.shadows.empty() ? nullptr : vis.data(), live, I,
                      st.fragment_lighting);
      for (int p = 0; p < 4; ++p)
        if (live & (1u << p)) c[p] = glm::vec4(I[std::size_t(p)], base[p].a * texc[p].a);
    } else {
      for (int p = 0; p < 4; ++p)
        if (live & (1u << p)) c[p] = base[p] * texc[p];
    }
    if (s_.effects.environment) {
      std::array<std::array<float, 3>, 4> dir{};
      for (int p = 0; p < 4; ++p) {
        const glm::vec3 V = safe_normalize(s_.env.eye - P[p]);
        const glm::vec3 R = 2.0f * glm::dot(N[p], V) * N[p] - V;
        dir[std::size_t(p)] = {R.x, R.y, R.z};
      }
      std::array<Texel, 4> tx{};
      sample_cube_quad(*s_.cube, s_.cube_sampler, dir, live, tx, st.environment,
                       rec ? &cube_taps_ : nullptr);
      const float r = s_.reflectivity;
      for (int p = 0; p < 4; ++p) {
        if (!(live & (1u << p))) continue;
        const glm::vec4 e = texel_f(tx[std::size_t(p)]);
        c[p] = glm::vec4((1.0f - r) * glm::vec3(c[p]) + r * glm::vec3(e), c[p].a);
      }
      st.environment_fragments += std::uint64_t(__builtin_popcount(live));
    }
  }
  for (int p = 0; p < 4; ++p)
    if (live & (1u << p)) out[std::size_t(p)] = unorm8_x4({c[p].x, c[p].y, c[p].z, c[p].w});
}

}  // namespace fxr
