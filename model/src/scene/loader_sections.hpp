// The scene loader's section parsers, private to the scene block: scene_loader.cpp reads the
// file and the top level and hands each section to its parser here, one source file per section
// (load_precision.cpp, load_camera.cpp, load_lights.cpp, load_textures.cpp, load_materials.cpp,
// load_objects.cpp), with the value readers they share (load_values.cpp). All of them read
// through the strict JSON reader (fxr/json/reader.hpp), so every message names the key path and
// the file and line of the key, or the `--set` override the value came from. The keys, defaults
// and ranges are listed in docs/scene-format.md.
#pragma once

#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fxr/json/reader.hpp"
#include "fxr/scene/scene.hpp"

namespace fxr::scene_detail {

using jsonr::boolean;
using jsonr::child_path;
using jsonr::Ctx;
using jsonr::fmt_num;
using jsonr::index_path;
using jsonr::integer;
using jsonr::number;
using jsonr::number_in;
using jsonr::Obj;
using jsonr::show;
using jsonr::string;
using nlohmann::json;

// -- Value readers shared by the sections (load_values.cpp) --

// An enum value spelled as by the parse() functions of fxr/common (names.cpp).
template <class E>
E enumeration(const Ctx& c, const json& j, const std::string& path) {
  const std::string s = string(c, j, path);
  E e{};
  if (!parse(s, e)) c.fail(path, "unknown value '" + s + "'; expected one of: " + names_of<E>());
  return e;
}

// One of a fixed list of names (for choices that have no enum in fxr/common): its index.
int choice(const Ctx& c, const json& j, const std::string& path,
           std::initializer_list<const char*> names);
glm::dvec3 vec3(const Ctx& c, const json& j, const std::string& path);
// [r, g, b] (alpha 1) or [r, g, b, a], each in [0, 1]; `need4` insists on four.
glm::dvec4 color(const Ctx& c, const json& j, const std::string& path, bool need4 = false);
// [r, g, b], each in [0, hi].
glm::dvec3 rgb(const Ctx& c, const json& j, const std::string& path, double hi = 1);

// -- The sections --

// load_precision.cpp: "precision" (the ranges are derive_budgets()'s, checked by the caller).
void parse_precision(const Ctx& c, const json& j, PrecisionConfig& p);

// load_camera.cpp: "camera", "projection", and the "viewport" / "scissor" rectangles.
void parse_camera(const Ctx& c, const json& j, Camera& cam);
void check_camera(const Ctx& c, const Camera& cam);
void parse_projection(const Ctx& c, const json& j, Projection& p);
// A rectangle inside the fb_w x fb_h framebuffer, at least min_size on a side.
Rect parse_rect(const Ctx& c, const json& j, const std::string& path, int fb_w, int fb_h,
                int min_size);

// load_lights.cpp: the legacy single "light" and one entry of "lights".
void parse_light(const Ctx& c, const json& j, Light& l);
SceneLight parse_scene_light(const Ctx& c, const json& j, const std::string& path);

// load_textures.cpp: a texture and a cube map of a material.
TextureDesc parse_texture(const Ctx& c, const json& j, const std::string& path);
CubeDesc parse_cube(const Ctx& c, const json& j, const std::string& path);

// load_materials.cpp: one material, named in "materials" or inline in an object.
Material parse_material(const Ctx& c, const json& j, const std::string& path, std::string name);

// load_objects.cpp: an object's transform and one entry of "objects" (its material by name from
// `materials`, or inline).
glm::dmat4 parse_transform(const Ctx& c, const json& j, const std::string& path);
Object parse_object(const Ctx& c, const json& j, std::size_t index,
                    const std::vector<Material>& materials);

}  // namespace fxr::scene_detail
