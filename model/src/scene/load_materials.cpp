// The scene loader's materials (docs/scene-format.md "materials.NAME and objects[i].material"):
// the Phong coefficients and specular model, and the maps (texture, bump or normal map,
// environment map and skybox, displacement map) with their scales; the maps are read by
// load_textures.cpp. A material is named in `materials` (scene_loader.cpp) or given inline in an
// object (load_objects.cpp).
#include <string>
#include <utility>

#include "loader_sections.hpp"

namespace fxr::scene_detail {

Material parse_material(const Ctx& c, const json& j, const std::string& path, std::string name) {
  Obj o(c, j, path);
  Material m;
  m.name = std::move(name);
  if (const json* v = o.opt("ka")) m.ka = rgb(c, *v, o.at("ka"));
  if (const json* v = o.opt("kd")) m.kd = rgb(c, *v, o.at("kd"));
  if (const json* v = o.opt("ks")) m.ks = rgb(c, *v, o.at("ks"));
  if (const json* v = o.opt("shininess")) {
    const std::string sp = o.at("shininess");
    const double n = number(c, *v, sp);
    if (n < 0) c.fail(sp, "must not be negative, got " + fmt_num(n));
    if (n > 10000) c.fail(sp, "value " + fmt_num(n) + " is out of range [0, 10000]");
    m.shininess = n;
  }
  if (const json* v = o.opt("specular"))
    m.specular = choice(c, *v, o.at("specular"), {"phong", "blinn"}) == 0 ? SpecularModel::Phong
                                                                          : SpecularModel::Blinn;
  if (const json* v = o.opt("texture")) m.texture = parse_texture(c, *v, o.at("texture"));
  if (const json* v = o.opt("uv_scale")) {
    const std::string up = o.at("uv_scale");
    if (!v->is_array() || v->size() != 2)
      c.fail(up, "expected [su, sv], two numbers, got " + show(*v));
    m.uv_scale = {number_in(c, (*v)[0], index_path(up, 0), -4096, 4096),
                  number_in(c, (*v)[1], index_path(up, 1), -4096, 4096)};
  }
  if (const json* v = o.opt("bump_map")) m.bump_map = parse_texture(c, *v, o.at("bump_map"));
  if (const json* v = o.opt("bump_scale"))
    m.bump_scale = number_in(c, *v, o.at("bump_scale"), -1000, 1000);
  if (const json* v = o.opt("normal_map")) m.normal_map = parse_texture(c, *v, o.at("normal_map"));
  if (m.bump_map && m.normal_map)
    c.fail(o.at("normal_map"), "a material has either a bump_map or a normal_map, not both");
  if (const json* v = o.opt("environment_map"))
    m.environment_map = parse_cube(c, *v, o.at("environment_map"));
  if (const json* v = o.opt("reflectivity"))
    m.reflectivity = number_in(c, *v, o.at("reflectivity"), 0, 1);
  if (const json* v = o.opt("skybox")) m.skybox = boolean(c, *v, o.at("skybox"));
  if (m.skybox && !m.environment_map) c.fail(o.at("skybox"), "a skybox needs an environment_map");
  if (m.skybox && m.environment_map->source == CubeDesc::Source::Dynamic)
    c.fail(o.at("skybox"), "a skybox samples a static cube map, not a dynamic one");
  if (const json* v = o.opt("displacement_map"))
    m.displacement_map = parse_texture(c, *v, o.at("displacement_map"));
  if (const json* v = o.opt("displacement_level"))
    m.displacement_level = integer(c, *v, o.at("displacement_level"), 0, 8);
  if (const json* v = o.opt("displacement_scale"))
    m.displacement_scale = number_in(c, *v, o.at("displacement_scale"), -100, 100);
  o.finish("a material");
  return m;
}

}  // namespace fxr::scene_detail
