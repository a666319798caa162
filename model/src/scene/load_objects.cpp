// The scene loader's objects (docs/scene-format.md "objects[i]" and "Meshes"): the mesh (a built-in
// plane, quad, cube, UV sphere or grid, or an OBJ file relative to the scene file), the material
// (a name from `materials` or one inline, checked against the mesh's texture coordinates), the
// transform (translate, rotate_deg, scale), the colour, per-vertex colours and shading.
#include <algorithm>
#include <filesystem>
#include <string>

#include "loader_sections.hpp"

namespace fxr::scene_detail {

glm::dmat4 parse_transform(const Ctx& c, const json& j, const std::string& path) {
  Obj o(c, j, path);
  glm::dvec3 t(0.0), r(0.0), s(1.0);
  if (const json* v = o.opt("translate")) t = vec3(c, *v, o.at("translate"));
  if (const json* v = o.opt("rotate_deg")) r = vec3(c, *v, o.at("rotate_deg"));
  if (const json* v = o.opt("scale")) {
    const std::string sp = o.at("scale");
    if (v->is_number()) {
      s = glm::dvec3(number(c, *v, sp));
    } else if (v->is_array()) {
      s = vec3(c, *v, sp);
    } else {
      c.fail(sp, "expected a number or an array of 3 numbers, got " + show(*v));
    }
    if (s.x == 0 || s.y == 0 || s.z == 0) c.fail(sp, "a scale factor must not be 0");
  }
  o.finish("a transform (translate, rotate_deg, scale)");
  return model_matrix(t, r, s);
}

Object parse_object(const Ctx& c, const json& j, std::size_t index,
                    const std::vector<Material>& materials) {
  const std::string path = index_path("objects", index);
  Obj o(c, j, path);
  Object ob;
  ob.name = "object" + std::to_string(index);
  if (const json* v = o.opt("name")) ob.name = string(c, *v, o.at("name"));
  static constexpr std::initializer_list<const char*> kTypes = {"plane",  "quad", "cube",
                                                                "sphere", "grid", "obj"};
  const int type = choice(c, o.req("type"), o.at("type"), kTypes);
  ob.type = kTypes.begin()[type];
  auto count = [&](const char* key, int def, int lo, int hi) {
    const json* v = o.opt(key);
    return v ? integer(c, *v, o.at(key), lo, hi) : def;
  };
  switch (type) {
    case 0:
      ob.mesh = make_plane(count("subdivisions", 1, 1, 1024));
      break;
    case 1:
      ob.mesh = make_plane(1);
      break;
    case 2:
      ob.mesh = make_cube();
      break;
    case 3: {
      const int slices = count("slices", 32, 3, 1024);
      ob.mesh = make_uv_sphere(slices, count("stacks", 16, 2, 1024));
      break;
    }
    case 4: {
      const int nx = count("nx", 8, 1, 1024);
      ob.mesh = make_grid(nx, count("ny", 8, 1, 1024));
      break;
    }
    default: {
      const std::string fp = o.at("file");
      const std::filesystem::path f(string(c, o.req("file"), fp));
      const std::filesystem::path full = f.is_absolute() ? f : c.base_dir() / f;
      try {
        ob.mesh = load_obj(full.string());
        ob.file = full.string();
      } catch (const ConfigError& e) {
        c.fail(fp, e.what());
      }
    }
  }
  if (const json* v = o.opt("material")) {
    const std::string mp = o.at("material");
    if (v->is_string()) {
      const std::string n = v->get<std::string>();
      const auto it = std::find_if(materials.begin(), materials.end(),
                                   [&](const Material& m) { return m.name == n; });
      if (it == materials.end()) {
        std::string names;
        for (const Material& m : materials)
          names += (names.empty() ? "" : ", ") + m.name;
        c.fail(mp, "no material named '" + n + "' in 'materials' (declared: " +
                       (names.empty() ? std::string("none") : names) + ")");
      }
      ob.material = *it;
    } else {
      ob.material = parse_material(c, *v, mp, ob.name);
    }
    if (ob.material->uses_uv() && ob.mesh.uvs.empty())
      c.fail(mp, "the material uses texture coordinates and this " + ob.type +
                     " mesh has none (an OBJ file needs vt on every face corner)");
    if (type == 3 && ob.material->uses_uv()) {  // a seam column so that u does not wrap
      ob.mesh = make_uv_sphere_seamed(count("slices", 32, 3, 1024), count("stacks", 16, 2, 1024));
    }
  }
  if (const json* v = o.opt("transform")) ob.model = parse_transform(c, *v, o.at("transform"));
  if (const json* v = o.opt("color")) ob.color = color(c, *v, o.at("color"));
  if (const json* v = o.opt("vertex_colors")) {
    const std::string vp = o.at("vertex_colors");
    const std::size_t n = ob.mesh.positions.size();
    if (!v->is_array() || v->size() != n) {
      c.fail(vp, "expected an array of " + std::to_string(n) + " colours (one per vertex of this " +
                     ob.type + " mesh), got " +
                     (v->is_array() ? std::to_string(v->size()) + " colours" : show(*v)));
    }
    for (std::size_t i = 0; i < n; ++i)
      ob.mesh.colors.push_back(color(c, (*v)[i], index_path(vp, i)));
  }
  if (const json* v = o.opt("shading")) {
    const int sh = choice(c, *v, o.at("shading"), {"flat", "gouraud", "phong"});
    ob.shading = sh == 0 ? Shading::Flat : (sh == 1 ? Shading::Gouraud : Shading::Phong);
  }
  o.finish(std::string("a ") + ob.type + " object");
  return ob;
}

}  // namespace fxr::scene_detail
