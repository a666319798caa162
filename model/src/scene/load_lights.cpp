// The scene loader's light sections (docs/scene-format.md "light" (legacy) and "lights[i]"): the
// single directional light of the vertex stage, and one point, directional or spot light of the
// `lights` array with its attenuation and shadow map (a cube shadow map for a point light). Keys
// that do not apply to a light's type are refused. Whether a scene has `light` or `lights` (not
// both) is checked at the top level (scene_loader.cpp).
#include <string>
#include <utility>

#include "loader_sections.hpp"

namespace fxr::scene_detail {

void parse_light(const Ctx& c, const json& j, Light& l) {
  Obj o(c, j, "light");
  if (const json* v = o.opt("direction")) {
    l.direction = vec3(c, *v, o.at("direction"));
    if (!(glm::length(l.direction) > 0)) c.fail(o.at("direction"), "must not be the zero vector");
  }
  if (const json* v = o.opt("color")) {
    const std::string path = o.at("color");
    if (!v->is_array() || v->size() != 3)
      c.fail(path, "expected an array of 3 numbers in [0, 1], got " + show(*v));
    for (int i = 0; i < 3; ++i)
      l.color[i] = number_in(c, (*v)[i], index_path(path, i), 0, 1);
  }
  if (const json* v = o.opt("ambient")) l.ambient = number_in(c, *v, o.at("ambient"), 0, 1);
  o.finish("the light");
}

SceneLight parse_scene_light(const Ctx& c, const json& j, const std::string& path) {
  Obj o(c, j, path);
  SceneLight l;
  const int type = choice(c, o.req("type"), o.at("type"), {"point", "directional", "spot"});
  l.type = type == 0 ? LightType::Point : (type == 1 ? LightType::Directional : LightType::Spot);
  const char* what =
      type == 0 ? "a point light" : (type == 1 ? "a directional light" : "a spot light");
  if (l.type != LightType::Directional) {
    if (const json* v = o.opt("position")) l.position = vec3(c, *v, o.at("position"));
  }
  if (l.type != LightType::Point) {
    if (const json* v = o.opt("direction")) {
      l.direction = vec3(c, *v, o.at("direction"));
      if (!(glm::length(l.direction) > 0)) c.fail(o.at("direction"), "must not be the zero vector");
    }
  }
  if (const json* v = o.opt("color")) l.color = rgb(c, *v, o.at("color"));
  if (const json* v = o.opt("intensity")) l.intensity = number_in(c, *v, o.at("intensity"), 0, 1e6);
  if (l.type != LightType::Directional) {
    if (const json* v = o.opt("attenuation")) {
      const int a = choice(c, *v, o.at("attenuation"), {"seed", "none", "polynomial"});
      l.attenuation =
          a == 0 ? Attenuation::Seed : (a == 1 ? Attenuation::None : Attenuation::Polynomial);
    }
    const bool poly = l.attenuation == Attenuation::Polynomial;
    for (auto [key, field] :
         {std::pair{"constant", &SceneLight::constant}, std::pair{"linear", &SceneLight::linear},
          std::pair{"quadratic", &SceneLight::quadratic}}) {
      if (const json* v = o.opt(key)) {
        if (!poly)
          c.fail(o.at(key), std::string("'") + key + "' needs \"attenuation\": \"polynomial\"");
        l.*field = number_in(c, *v, o.at(key), 0, 1e6);
      }
    }
    if (poly && !(l.constant > 0 || l.linear > 0 || l.quadratic > 0))
      c.fail(o.at("constant"), "constant, linear and quadratic must not all be 0");
  } else {
    l.attenuation = Attenuation::None;
  }
  if (l.type == LightType::Spot) {
    if (const json* v = o.opt("spot_cutoff_deg"))
      l.spot_cutoff_deg = number_in(c, *v, o.at("spot_cutoff_deg"), 0, 90, true, true);
    if (const json* v = o.opt("spot_exponent"))
      l.spot_exponent = number_in(c, *v, o.at("spot_exponent"), 0, 1000);
  }
  if (const json* v = o.opt("casts_shadows"))
    l.casts_shadows = boolean(c, *v, o.at("casts_shadows"));
  if (const json* v = o.opt("shadow")) {
    const std::string sp = o.at("shadow");
    if (!l.casts_shadows) c.fail(sp, "needs \"casts_shadows\": true");
    Obj so(c, *v, sp);
    SceneLight::Shadow& sh = l.shadow;
    if (const json* x = so.opt("size")) sh.size = integer(c, *x, so.at("size"), 1, 4096);
    if (const json* x = so.opt("depth_format"))
      sh.format = enumeration<DepthFormat>(c, *x, so.at("depth_format"));
    if (const json* x = so.opt("bias_constant"))
      sh.bias_constant = number_in(c, *x, so.at("bias_constant"), -1e9, 1e9);
    if (const json* x = so.opt("bias_slope"))
      sh.bias_slope = number_in(c, *x, so.at("bias_slope"), -1e9, 1e9);
    if (const json* x = so.opt("bias_clamp"))
      sh.bias_clamp = number_in(c, *x, so.at("bias_clamp"), 0, 1);
    if (const json* x = so.opt("pcf")) sh.pcf = boolean(c, *x, so.at("pcf"));
    if (const json* x = so.opt("cull")) sh.cull = enumeration<CullMode>(c, *x, so.at("cull"));
    if (l.type == LightType::Point) {
      // The cube shadow map: six faces of size x size with a guard band (cube_pass.hpp).
      if (sh.size < 4) c.fail(so.at("size"), "a point light's cube faces need at least 4 texels");
      const json* n = so.opt("near");
      const json* f = so.opt("far");
      if ((n == nullptr) != (f == nullptr))
        c.fail(n ? so.at("near") : so.at("far"), "give both 'near' and 'far', or neither (fitted)");
      if (n) {
        sh.near = number_in(c, *n, so.at("near"), 0, 1e6, true, false);
        sh.far = number_in(c, *f, so.at("far"), 0, 1e6, true, false);
        if (!(sh.far > sh.near)) c.fail(so.at("far"), "must be greater than near");
      }
    }
    so.finish(l.type == LightType::Point ? "a point light's cube shadow map" : "a shadow map");
  }
  o.finish(what);
  return l;
}

}  // namespace fxr::scene_detail
