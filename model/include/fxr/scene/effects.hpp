// fxr/scene/effects.hpp — what each object of a scene calls for, the attribute channels its
// vertices carry, and the units and passes the scene composes (docs/effects.md). Header-only:
// the vertex stage fills the layout that the fragment programs read.
#pragma once

#include <string>
#include <vector>

#include "fxr/common/records.hpp"
#include "fxr/scene/scene.hpp"

namespace fxr {

// Lit: the scene has the legacy `light` or a non-empty `lights` array.
inline bool scene_lit(const Scene& s) {
  return s.light.has_value() || !s.lights.empty();
}
inline bool scene_casts_shadows(const Scene& s) {
  for (const SceneLight& l : s.lights)
    if (l.casts_shadows) return true;
  return false;
}

struct ObjectEffects {
  Shading shading = Shading::Gouraud;
  bool lit = false;
  bool legacy = false;  // the legacy light and no material: the legacy vertex formula
  bool texture = false, bump = false, normal_map = false;
  bool environment = false, skybox = false;
  bool shadows = false;  // receives shadows (Phong objects in a scene with a shadow caster)
  bool displacement = false;
  bool vertex_colors = false;
  // Per-fragment lighting (Phong in a lit scene).
  bool fragment_lighting() const { return lit && shading == Shading::Phong && !skybox; }
  // A fragment program runs for this object's quads.
  bool fragment_program() const {
    return fragment_lighting() || texture || bump || normal_map || environment || skybox;
  }
  // Attributes of all four pixels of a quad (helper pixels) are needed: derivatives for the
  // texture LOD and the cube-map LOD.
  bool needs_quad() const { return texture || bump || normal_map || environment || skybox; }
};

inline ObjectEffects object_effects(const Scene& s, const Object& o) {
  ObjectEffects e;
  e.shading = o.shading;
  e.lit = scene_lit(s);
  e.legacy = s.light.has_value() && !o.material && o.shading != Shading::Phong;
  e.vertex_colors = !o.mesh.colors.empty();
  if (o.material) {
    const Material& m = *o.material;
    e.skybox = m.skybox;
    e.texture = m.texture.has_value() && !e.skybox;
    e.bump = m.bump_map.has_value() && !e.skybox;
    e.normal_map = m.normal_map.has_value() && !e.skybox;
    e.environment = m.environment_map.has_value();
    e.displacement = m.displacement_map.has_value();
  }
  e.shadows = scene_casts_shadows(s) && e.fragment_lighting();
  return e;
}

// Attribute channels of an object's vertices; -1 = not carried. colour RGBA (Gouraud: the lit
// colour; flat with a fragment program: the face colour on all three vertices; Phong: the
// vertex colours when the mesh has them), world normal (3), world position (3), texture
// coordinates (2, mesh uv * uv_scale), world tangent (3, along +u).
struct AttributeLayout {
  int color = -1, normal = -1, position = -1, uv = -1, tangent = -1;
  int count = 0;
};

inline AttributeLayout attribute_layout(const ObjectEffects& e) {
  AttributeLayout l;
  auto take = [&](int& slot, int n) {
    slot = l.count;
    l.count += n;
  };
  const bool program = e.fragment_program();
  if (e.shading == Shading::Gouraud || (e.shading == Shading::Flat && program) ||
      (e.shading == Shading::Phong && e.vertex_colors && !e.skybox))
    take(l.color, 4);
  if (e.fragment_lighting() || e.environment) take(l.normal, 3);
  if (e.fragment_lighting() || e.environment || e.skybox) take(l.position, 3);
  if (e.texture || e.bump || e.normal_map) take(l.uv, 2);
  if (e.bump || e.normal_map) take(l.tangent, 3);
  return l;  // at most 15 <= kMaxAttributes
}

// Cube faces in the texture unit's order (fxr/texture/texture.hpp CubeFace), as pass names end.
inline constexpr const char* kCubeFaceNames[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};

// The units and passes a scene instantiates (fxraster info; stats.json has a section for each
// unit that ran).
struct Composition {
  bool vertex_lighting = false;    // flat / Gouraud lighting in the vertex stage
  bool interp = false;             // some triangle carries attributes
  bool fragment_lighting = false;  // Phong
  bool texture = false, bump = false, normal_map = false, environment = false, skybox = false;
  bool shadow_lookup = false;
  int shadow_passes = 0;      // one depth pass per shadow-casting directional or spot light
  int shadow_cubes = 0;       // six depth passes (a cube) per shadow-casting point light
  int environment_cubes = 0;  // six colour passes per object with a dynamic environment map
  bool displacement = false;
  std::vector<std::string> units() const {
    std::vector<std::string> u;
    if (displacement) u.push_back("displacement");
    u.push_back("vertex");
    if (vertex_lighting) u.push_back("vertex_lighting");
    for (const char* c : {"clip", "setup", "raster", "depth"})
      u.push_back(c);
    if (interp) u.push_back("interp");
    if (texture) u.push_back("texture");
    if (bump) u.push_back("bump");
    if (normal_map) u.push_back("normal_map");
    if (fragment_lighting) u.push_back("fragment_lighting");
    if (shadow_lookup) u.push_back("shadow_lookup");
    if (environment) u.push_back("environment");
    if (skybox) u.push_back("skybox");
    u.push_back("rop");
    return u;
  }
  std::vector<std::string> passes() const {
    std::vector<std::string> p;
    for (int i = 0; i < shadow_passes; ++i)
      p.push_back("shadow_depth[" + std::to_string(i) + "]");
    for (int i = 0; i < shadow_cubes; ++i)
      for (const char* f : kCubeFaceNames)
        p.push_back("shadow_cube[" + std::to_string(i) + "]" + f);
    for (int i = 0; i < environment_cubes; ++i)
      for (const char* f : kCubeFaceNames)
        p.push_back("environment_cube[" + std::to_string(i) + "]" + f);
    p.push_back("main");
    return p;
  }
};

inline Composition compose(const Scene& s) {
  Composition c;
  for (const Object& o : s.objects) {
    const ObjectEffects e = object_effects(s, o);
    c.vertex_lighting |= e.lit && e.shading != Shading::Phong && !e.skybox;
    c.interp |= attribute_layout(e).count > 0;
    c.fragment_lighting |= e.fragment_lighting();
    c.texture |= e.texture;
    c.bump |= e.bump;
    c.normal_map |= e.normal_map;
    c.environment |= e.environment && !e.skybox;
    c.skybox |= e.skybox;
    c.shadow_lookup |= e.shadows;
    c.displacement |= e.displacement;
    if (e.environment && !e.skybox &&
        o.material->environment_map->source == CubeDesc::Source::Dynamic)
      ++c.environment_cubes;  // rendered from the scene around the object
  }
  // A shadow pass runs only when some light casts shadows and some object receives them.
  if (c.shadow_lookup)
    for (const SceneLight& l : s.lights) {
      if (!l.casts_shadows) continue;
      ++(l.type == LightType::Point ? c.shadow_cubes : c.shadow_passes);
    }
  return c;
}

}  // namespace fxr
