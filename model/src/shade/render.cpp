// The composed pipeline (fxr/shade/render.hpp, docs/effects.md).
#include "fxr/shade/render.hpp"

#include <chrono>
#include <limits>
#include <map>
#include <stdexcept>

#include "fxr/pipeline/stats_json.hpp"
#include "program.hpp"

namespace fxr {
namespace {

Wrap wrap_of(TexWrap w) {
  switch (w) {
    case TexWrap::Repeat:
      return Wrap::Repeat;
    case TexWrap::ClampToEdge:
      return Wrap::ClampToEdge;
    default:
      return Wrap::MirroredRepeat;
  }
}
Filter filter_of(TexFilter f) {
  return f == TexFilter::Nearest ? Filter::Nearest : Filter::Linear;
}
MipFilter mip_of(MipMode m) {
  return m == MipMode::None ? MipFilter::None
                            : (m == MipMode::Nearest ? MipFilter::Nearest : MipFilter::Linear);
}
Texel texel_of(const glm::dvec4& c) {
  Texel t{};
  for (int i = 0; i < 4; ++i)
    t[std::size_t(i)] = std::uint8_t(std::lround(std::clamp(c[i], 0.0, 1.0) * 255.0));
  return t;
}

// The procedural sky: face f is a vertical gradient from a horizon colour to a zenith colour,
// with a 4 x 4 checker of the face's own tint so that reflections show which face they hit.
CubeMap sky_cube(int size) {
  static constexpr std::array<std::array<int, 3>, 6> kTint = {{{230, 90, 80},
                                                               {90, 200, 110},
                                                               {120, 170, 255},
                                                               {120, 100, 80},
                                                               {240, 220, 120},
                                                               {200, 120, 230}}};
  std::array<Texture, 6> faces;
  for (int f = 0; f < 6; ++f) {
    std::vector<Texel> px(std::size_t(size) * std::size_t(size));
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const bool check = ((x * 4 / size) + (y * 4 / size)) % 2 == 0;
        const int g = 60 + 150 * y / std::max(size - 1, 1);
        Texel t{};
        for (int i = 0; i < 3; ++i) {
          const int tint = kTint[std::size_t(f)][std::size_t(i)];
          t[std::size_t(i)] = std::uint8_t(check ? (tint * 3 + g) / 4 : (tint + g * 3) / 4);
        }
        t[3] = 255;
        px[std::size_t(y) * std::size_t(size) + std::size_t(x)] = t;
      }
    }
    faces[std::size_t(f)] =
        Texture::from_rgba8(size, size, std::move(px), true, "sky face " + std::to_string(f));
  }
  return CubeMap::from_faces(std::move(faces), "procedural sky");
}

using Clock = std::chrono::steady_clock;

// The centre of an object's world-space bounding box (a dynamic cube's default point).
glm::dvec3 object_centre(const Object& o) {
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const glm::dvec3& p : o.mesh.positions) {
    const glm::dvec3 w(o.model * glm::dvec4(p, 1.0));
    lo = glm::min(lo, w);
    hi = glm::max(hi, w);
  }
  return o.mesh.positions.empty() ? glm::dvec3(o.model[3]) : 0.5 * (lo + hi);
}

}  // namespace

SamplerConfig sampler_for(const TextureDesc& d, const PrecisionConfig& p) {
  SamplerConfig s;
  s.wrap_s = wrap_of(d.wrap_s);
  s.wrap_t = wrap_of(d.wrap_t);
  s.mag = filter_of(d.mag);
  s.min = filter_of(d.min);
  s.mip = mip_of(d.mip);
  s.precision = p.texture;
  return s;
}

Texture build_texture(const TextureDesc& d) {
  const bool mips = d.mip != MipMode::None;
  try {
    switch (d.source) {
      case TextureDesc::Source::File:
        return Texture::from_file(d.file, mips);
      case TextureDesc::Source::Checker:
        return Texture::checkerboard(d.size, d.cells, texel_of(d.color0), texel_of(d.color1), mips);
      default: {
        int cells = d.cells;
        while (cells > 1 && d.size % cells != 0)
          --cells;
        return Texture::grid(d.size, cells, std::max(1, d.size / cells / 16), texel_of(d.color0),
                             texel_of(d.color1), mips);
      }
    }
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError(d.key_path, e.what());
  }
}

CubeMap build_cube(const CubeDesc& d) {
  try {
    switch (d.source) {
      case CubeDesc::Source::Faces:
        return CubeMap::from_files(d.faces, true);
      case CubeDesc::Source::Cross:
        return CubeMap::from_cross_file(d.cross, true);
      case CubeDesc::Source::Dynamic:  // rendered by render_effects, never built from a file
        throw std::logic_error("build_cube: a dynamic cube map is rendered, not built");
      default:
        return sky_cube(d.size);
    }
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError(d.key_path, e.what());
  }
}

Scene prepare_scene(const Scene& scene, DisplaceStats* stats) {
  Scene s = scene;
  for (Object& o : s.objects) {
    if (!o.material || !o.material->displacement_map) continue;
    const TextureDesc& d = *o.material->displacement_map;
    TextureDesc flat = d;
    flat.mip = MipMode::None;
    const Texture t = build_texture(flat);
    HeightMap h;
    h.width = t.width();
    h.height = t.height();
    h.wrap = d.wrap_s == TexWrap::ClampToEdge ? HeightMap::Wrap::Clamp : HeightMap::Wrap::Repeat;
    h.texels.resize(std::size_t(h.width) * std::size_t(h.height));
    for (int y = 0; y < h.height; ++y)
      for (int x = 0; x < h.width; ++x)
        h.texels[std::size_t(y) * std::size_t(h.width) + std::size_t(x)] =
            float(t.texel(0, x, y)[0]) / 255.0f;
    Mesh m = o.mesh;
    if (o.material->uv_scale != glm::dvec2(1))  // the height map repeats like the texture
      for (glm::dvec2& uv : m.uvs)
        uv *= o.material->uv_scale;
    try {
      Mesh out =
          displace(m, h, o.material->displacement_level, o.material->displacement_scale, stats);
      if (o.material->uv_scale != glm::dvec2(1))
        for (glm::dvec2& uv : out.uvs)
          uv /= o.material->uv_scale;
      o.mesh = std::move(out);
    } catch (const ConfigError& e) {
      throw ConfigError(d.key_path, e.what());
    }
    o.mesh.colors.clear();  // vertex colours do not survive subdivision order
  }
  return s;
}

EffectsResult render_effects(const Scene& scene, timing::WorkRecorder* rec) {
  EffectsResult r;
  const auto t0 = Clock::now();
  r.composition = compose(scene);
  r.prepared = r.composition.displacement ? prepare_scene(scene, &r.effects.displacement) : scene;
  const Scene& s = r.prepared;

  // Shadow passes, only when some object receives shadows: one per shadow-casting directional or
  // spot light ("shadow_depth[k]"), then six per shadow-casting point light (its cube,
  // "shadow_cube[j]+x" ... "-z").
  std::vector<ShadowMap> maps;
  std::vector<CubeShadowMap> cube_maps;
  std::vector<const ShadowMap*> per_light;
  std::vector<const CubeShadowMap*> cube_per_light;
  if (r.composition.shadow_lookup) {
    maps.reserve(s.lights.size());
    cube_maps.reserve(s.lights.size());
    auto shadow_config = [&](const SceneLight& l) {
      ShadowConfig sc;
      sc.size = l.shadow.size;
      sc.precision = s.precision;
      sc.format = l.shadow.format.value_or(s.precision.depth_format);
      sc.precision.depth_format = sc.format;
      sc.bias_constant = l.shadow.bias_constant;
      sc.bias_slope = l.shadow.bias_slope;
      sc.bias_clamp = l.shadow.bias_clamp;
      sc.pcf = l.shadow.pcf;
      sc.cull = l.shadow.cull;
      return sc;
    };
    auto pass_done = [&](const ShadowMap& m) {
      r.effects.shadow_pass_stats.push_back(m.render_stats());
      r.effects.shadow_pass_pipeline.push_back(m.pass1_stats());
    };
    for (std::size_t i = 0; i < s.lights.size(); ++i) {
      const SceneLight& l = s.lights[i];
      if (!l.casts_shadows || l.type == LightType::Point) continue;
      ShadowLight sl;
      sl.kind =
          l.type == LightType::Spot ? ShadowLight::Kind::Spot : ShadowLight::Kind::Directional;
      sl.direction = l.direction;
      sl.position = l.position;
      sl.cone_deg = 2 * l.spot_cutoff_deg;
      if (rec) rec->begin_pass("shadow_depth[" + std::to_string(maps.size()) + "]", true);
      try {
        maps.push_back(ShadowMap::render(s, sl, shadow_config(l), rec));
      } catch (const ConfigError& e) {
        throw ConfigError("lights[" + std::to_string(i) + "].shadow", e.what());
      }
      pass_done(maps.back());
    }
    for (std::size_t i = 0; i < s.lights.size(); ++i) {
      const SceneLight& l = s.lights[i];
      if (!l.casts_shadows || l.type != LightType::Point) continue;
      const ShadowConfig sc = shadow_config(l);
      CubeShadowLight cl;
      cl.position = l.position;
      cl.near = l.shadow.near;
      cl.far = l.shadow.far;
      const std::string name = "shadow_cube[" + std::to_string(cube_maps.size()) + "]";
      std::vector<ShadowMap> faces;
      faces.reserve(6);
      try {
        for (int f = 0; f < 6; ++f) {
          CubeShadowLight fl = cl;
          if (!(cl.near > 0))
            cube_face_fit_range(s, cl.position, CubeFace(f), std::max(sc.size, 4), kCubeShadowGuard,
                                fl.near, fl.far);
          if (rec) rec->begin_pass(name + kCubeFaceNames[f], true);
          faces.push_back(
              ShadowMap::render(s, CubeShadowMap::face_light(fl, CubeFace(f), sc.size), sc, rec));
          pass_done(faces.back());
        }
      } catch (const ConfigError& e) {
        throw ConfigError("lights[" + std::to_string(i) + "].shadow", e.what());
      }
      cube_maps.emplace_back(std::move(faces), cl.position);
    }
    std::size_t k = 0, j = 0;
    for (const SceneLight& l : s.lights) {
      const bool cube = l.casts_shadows && l.type == LightType::Point;
      per_light.push_back(l.casts_shadows && !cube ? &maps[k++] : nullptr);
      cube_per_light.push_back(cube ? &cube_maps[j++] : nullptr);
    }
    if (j == 0) cube_per_light.clear();
  }

  // Resources, built once per description that some object uses.
  std::map<std::string, std::unique_ptr<Texture>> textures;
  std::map<std::string, std::unique_ptr<CubeMap>> cubes;
  auto texture = [&](const TextureDesc& d) -> const Texture* {
    auto& slot = textures[d.key_path];
    if (!slot) {
      slot = std::make_unique<Texture>(build_texture(d));
      ++r.effects.textures_loaded;
    }
    return slot.get();
  };
  auto cube = [&](const CubeDesc& d) -> const CubeMap* {
    auto& slot = cubes[d.key_path];
    if (!slot) {
      slot = std::make_unique<CubeMap>(build_cube(d));
      ++r.effects.cube_maps_loaded;
    }
    return slot.get();
  };

  // The fragment programs of a scene's objects (the main pass, or a dynamic cube's passes with
  // their own scene), counting into `stats`; `dynamic[i]` is object i's rendered cube.
  std::map<std::size_t, std::shared_ptr<const CubeMap>> dynamic;
  auto make_programs = [&](const Scene& sc, EffectStats* stats,
                           std::vector<std::unique_ptr<ObjectProgram>>& programs,
                           std::vector<FragmentShader*>& shaders) {
    const LightingEnv scene_env = lighting_env(sc);
    shaders.assign(sc.objects.size(), nullptr);
    for (std::size_t i = 0; i < sc.objects.size(); ++i) {
      const Object& o = sc.objects[i];
      const ObjectEffects e = object_effects(sc, o);
      if (!e.fragment_program()) continue;
      ProgramSetup ps;
      ps.effects = e;
      ps.layout = attribute_layout(e);
      ps.precision = sc.precision;
      ps.env = scene_env;
      if (!e.lit) ps.effects.lit = false;
      ps.object_color = glm::vec4(o.color);
      ps.material = shade_material(o, glm::vec3(o.color));
      ps.stats = stats;
      ps.recorder = rec;
      if (o.material) {
        const Material& m = *o.material;
        ps.material_ka_set = m.ka.has_value();
        ps.material_kd_set = m.kd.has_value();
        if (e.texture) {
          ps.texture = texture(*m.texture);
          ps.texture_sampler = sampler_for(*m.texture, sc.precision);
        }
        if (e.bump) {
          ps.bump = texture(*m.bump_map);
          ps.bump_sampler = sampler_for(*m.bump_map, sc.precision);
          ps.bump_scale = float(m.bump_scale);
        }
        if (e.normal_map) {
          ps.normal_map = texture(*m.normal_map);
          ps.normal_sampler = sampler_for(*m.normal_map, sc.precision);
        }
        if (e.environment) {
          ps.cube = m.environment_map->source == CubeDesc::Source::Dynamic
                        ? dynamic.at(i).get()
                        : cube(*m.environment_map);
          ps.cube_sampler.mag = ps.cube_sampler.min = filter_of(m.environment_map->filter);
          ps.cube_sampler.mip = MipFilter::Linear;
          ps.cube_sampler.seamless = m.environment_map->seamless;
          ps.cube_sampler.precision = sc.precision.texture;
          ps.reflectivity = float(m.reflectivity);
        }
      }
      if (e.shadows) {
        ps.shadows = per_light;
        ps.cube_shadows = cube_per_light;
      }
      programs.push_back(std::make_unique<ObjectProgram>(ps));
      shaders[i] = programs.back().get();
    }
  };

  // Dynamic environment maps: for each object that reflects one, six 90° colour passes from its
  // centre (or the given point) of the scene without the object ("environment_cube[j]+x" ...),
  // the faces copied into a CubeMap in the texture unit's orientation (cube_face_texel_x). In
  // those passes another object's dynamic map is not rendered (one bounce: it shows its lit
  // colour, its material's environment_map dropped).
  int env_index = 0;
  EffectStats cube_effects;  // the cube passes' fragment counters (kept apart from the main's)
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const Object& o = s.objects[i];
    const ObjectEffects e = object_effects(s, o);
    if (!e.environment || e.skybox ||
        o.material->environment_map->source != CubeDesc::Source::Dynamic)
      continue;
    const CubeDesc& d = *o.material->environment_map;
    Scene cs = s;
    cs.objects.clear();
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
      if (k == i) continue;
      cs.objects.push_back(s.objects[k]);
      Object& ob = cs.objects.back();
      if (ob.material && ob.material->environment_map &&
          ob.material->environment_map->source == CubeDesc::Source::Dynamic) {
        ob.material->environment_map.reset();
        ob.material->skybox = false;
      }
    }
    const glm::dvec3 centre = d.dynamic.center.value_or(object_centre(o));
    cs.width = cs.height = d.size;
    cs.viewport = Rect{0, 0, d.size, d.size};
    cs.scissor.reset();
    cs.viewport_convention = ViewportConvention::GL;
    cs.precision.depth_format = d.dynamic.format.value_or(s.precision.depth_format);
    std::vector<std::unique_ptr<ObjectProgram>> cube_programs;
    std::vector<FragmentShader*> cube_shaders;
    std::array<Texture, 6> faces;
    const std::string name = "environment_cube[" + std::to_string(env_index++) + "]";
    for (int f = 0; f < 6; ++f) {
      double near = d.dynamic.near, far = d.dynamic.far;
      if (!(near > 0)) cube_face_fit_range(cs, centre, CubeFace(f), d.size, 0, near, far);
      cube_face_view(centre, CubeFace(f), d.size, 0, near, far, cs.camera, cs.projection);
      cube_programs.clear();
      make_programs(cs, &cube_effects, cube_programs, cube_shaders);
      if (rec) rec->begin_pass(name + kCubeFaceNames[f], false);
      RenderResult fr;
      try {
        fr = render_scene(cs, cube_shaders, rec);
      } catch (const ConfigError& e) {
        throw ConfigError(d.key_path, e.what());
      }
      r.effects.environment_pass_pipeline.push_back(fr.stats);
      std::vector<Texel> px(std::size_t(d.size) * std::size_t(d.size));
      for (int y = 0; y < d.size; ++y)
        for (int x = 0; x < d.size; ++x)
          px[std::size_t(y) * std::size_t(d.size) + std::size_t(cube_face_texel_x(d.size, x))] =
              fr.fb.color[std::size_t(y) * std::size_t(d.size) + std::size_t(x)];
      faces[std::size_t(f)] =
          Texture::from_rgba8(d.size, d.size, std::move(px), true, name + " " + kCubeFaceNames[f]);
    }
    dynamic[i] = std::make_shared<const CubeMap>(CubeMap::from_faces(std::move(faces), name));
    r.environment_cubes.push_back(dynamic[i]);
  }

  std::vector<std::unique_ptr<ObjectProgram>> programs;
  std::vector<FragmentShader*> shaders;
  make_programs(s, &r.effects, programs, shaders);
  r.effects.programs = programs.size();
  if (rec) rec->begin_pass("main", false);
  r.main = render_scene(s, shaders, rec);
  r.main.stats.host.total = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

namespace {

nlohmann::ordered_json texture_json(const TextureStats& t) {
  nlohmann::ordered_json levels = nlohmann::ordered_json::array();
  int last = 0;
  for (int i = 0; i < kMaxMipLevels; ++i)
    if (t.level_samples[std::size_t(i)]) last = i + 1;
  for (int i = 0; i < last; ++i)
    levels.push_back(t.level_samples[std::size_t(i)]);
  nlohmann::ordered_json j = counters_to_json(t);
  j["level_samples"] = levels;
  std::uint64_t cube = 0;
  for (auto f : t.cube_faces)
    cube += f;
  if (cube) j["cube_faces"] = t.cube_faces;
  return j;
}

}  // namespace

nlohmann::ordered_json effects_stats_to_json(const Composition& c, const EffectStats& s) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  if (c.displacement) j["displacement"] = counters_to_json(s.displacement);
  if (c.texture) j["texture"] = texture_json(s.texture);
  if (c.bump) {
    j["bump"] = texture_json(s.bump);
    j["bump"]["fragments"] = s.bump_fragments;
  }
  if (c.normal_map) j["normal_map"] = texture_json(s.normal_map);
  if (c.fragment_lighting) j["fragment_lighting"] = counters_to_json(s.fragment_lighting);
  if (c.shadow_lookup) {
    j["shadow_lookup"] = counters_to_json(s.shadow);
    nlohmann::ordered_json passes = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < s.shadow_pass_stats.size(); ++i) {
      const PipelineStats& p = s.shadow_pass_pipeline[i];
      passes.push_back({{"texels_written", s.shadow_pass_stats[i].texels_written},
                        {"triangles_in", p.setup.triangles_in},
                        {"fragments", p.raster.fragments},
                        {"depth_passed", p.depth.passed}});
    }
    j["shadow_passes"] = passes;
  }
  if (!s.environment_pass_pipeline.empty()) {
    nlohmann::ordered_json passes = nlohmann::ordered_json::array();
    for (const PipelineStats& p : s.environment_pass_pipeline)
      passes.push_back({{"triangles_in", p.setup.triangles_in},
                        {"fragments", p.raster.fragments},
                        {"depth_passed", p.depth.passed}});
    j["environment_passes"] = passes;
  }
  if (c.environment) {
    j["environment"] = texture_json(s.environment);
    j["environment"]["fragments"] = s.environment_fragments;
  }
  if (c.skybox) {
    j["skybox"] = texture_json(s.skybox);
    j["skybox"]["fragments"] = s.skybox_fragments;
  }
  j["programs"] = {{"fragment_programs", s.programs},
                   {"textures_loaded", s.textures_loaded},
                   {"cube_maps_loaded", s.cube_maps_loaded}};
  return j;
}

}  // namespace fxr
