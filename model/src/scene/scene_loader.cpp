// The strict scene loader: JSON text -> Scene (docs/scene-format.md lists every key).
//
// Every key is either required or has a stated default; an unknown key, a value of the wrong
// type or out of its range is a ConfigError whose message names the key path (e.g.
// `objects[2].transform.scale`), the file and the line of the key, or the `--set` override the
// value came from (the strict reader, fxr/json/reader.hpp). Enum values are spelled as by the
// parse() functions of fxr/common (names.cpp). The precision block is checked by derive_budgets()
// here, so a configuration whose datapaths fit no supported width is refused at load time.
//
// This file reads the file, applies the overrides and walks the top level: the small blocks
// (framebuffer, clear, depth, depth_bias, raster, outputs) inline, the checks between sections
// (the framebuffer against precision.max_viewport_bits, `light` or `lights`, `ambient` with
// `lights`), and each larger section through its parser (loader_sections.hpp: load_precision.cpp,
// load_camera.cpp, load_lights.cpp, load_materials.cpp with load_textures.cpp, load_objects.cpp).
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "fxr/common/input_file.hpp"
#include "fxr/common/limits.hpp"
#include "fxr/json/reader.hpp"
#include "fxr/scene/scene.hpp"
#include "loader_sections.hpp"

namespace fxr {
namespace scene_detail {
namespace {

using jsonr::KeyLines;
using jsonr::Override;
using jsonr::parse_json;

// The buffers of buffer_bytes(), refused before anything is allocated when they exceed the
// limit (fxr/common/limits.hpp), with the key to change.
void check_buffers(const Ctx& c, const Scene& sc) {
  const std::string excess = buffer_excess(buffer_bytes(sc));
  if (excess.empty()) return;
  std::size_t n = 0, at = 0;
  for (std::size_t i = 0; i < sc.lights.size(); ++i) {
    if (!sc.lights[i].casts_shadows) continue;
    if (n++ == 0 || sc.lights[i].shadow.size > sc.lights[at].shadow.size) at = i;
  }
  const std::uint64_t fb =
      std::uint64_t(sc.width) * std::uint64_t(sc.height) * kFramebufferBytesPerPixel;
  const std::string what =
      "a " + std::to_string(sc.width) + " x " + std::to_string(sc.height) + " framebuffer (" +
      std::to_string(kFramebufferBytesPerPixel) + " bytes a pixel)" +
      (n ? " with " + std::to_string(n) + " shadow map" + (n > 1 ? "s" : "") : std::string());
  if (buffer_excess(fb).empty()) {
    c.fail(index_path("lights", at) + ".shadow.size",
           what + " " + excess + "; reduce the shadow maps' size or their number");
  }
  c.fail("framebuffer", what + " " + excess + "; reduce framebuffer.width or framebuffer.height");
}

Scene build(const json& root, const Ctx& c) {
  Scene sc;
  sc.source = c.source();
  Obj top(c, root, "");
  if (const json* v = top.opt("description")) sc.description = string(c, *v, "description");

  // The precision block first: the framebuffer's bound depends on it.
  if (const json* v = top.opt("precision")) parse_precision(c, *v, sc.precision);
  try {
    derive_budgets(sc.precision);
  } catch (const ConfigError& e) {
    std::string msg = e.what();
    if (!e.path().empty()) msg = msg.substr(e.path().size() + 2);
    c.fail(e.path(), msg);
  }

  if (const json* v = top.opt("camera")) parse_camera(c, *v, sc.camera);
  check_camera(c, sc.camera);
  if (const json* v = top.opt("projection")) parse_projection(c, *v, sc.projection);

  if (const json* v = top.opt("framebuffer")) {
    Obj o(c, *v, "framebuffer");
    const int vb = sc.precision.max_viewport_bits;
    const std::string why =
        " (at most 2^precision.max_viewport_bits = 2^" + std::to_string(vb) + ")";
    if (const json* w = o.opt("width")) sc.width = integer(c, *w, o.at("width"), 1, 1LL << vb, why);
    if (const json* h = o.opt("height"))
      sc.height = integer(c, *h, o.at("height"), 1, 1LL << vb, why);
    o.finish("the framebuffer");
  }
  const long long fb_max = 1LL << sc.precision.max_viewport_bits;
  if (sc.width > fb_max || sc.height > fb_max) {
    c.fail("framebuffer", "the default " + std::to_string(sc.width) + " x " +
                              std::to_string(sc.height) + " framebuffer exceeds 2^" +
                              "precision.max_viewport_bits = " + std::to_string(fb_max));
  }
  sc.viewport = Rect{0, 0, sc.width, sc.height};
  if (const json* v = top.opt("viewport"))
    sc.viewport = parse_rect(c, *v, "viewport", sc.width, sc.height, 1);
  if (const json* v = top.opt("scissor"))
    sc.scissor = parse_rect(c, *v, "scissor", sc.width, sc.height, 0);

  if (const json* v = top.opt("clear")) {
    Obj o(c, *v, "clear");
    if (const json* col = o.opt("color")) {
      const glm::dvec4 k = color(c, *col, o.at("color"), true);
      sc.clear_color = {k.r, k.g, k.b, k.a};
    }
    if (const json* d = o.opt("depth")) sc.clear_depth = number_in(c, *d, o.at("depth"), 0, 1);
    o.finish("the clear block");
  }
  if (const json* v = top.opt("depth")) {
    Obj o(c, *v, "depth");
    if (const json* f = o.opt("func")) sc.depth_func = enumeration<DepthFunc>(c, *f, o.at("func"));
    if (const json* w = o.opt("write")) sc.depth_write = boolean(c, *w, o.at("write"));
    if (const json* r = o.opt("range")) {
      const std::string rp = o.at("range");
      if (!r->is_array() || r->size() != 2)
        c.fail(rp, "expected [near, far], two numbers in [0, 1], got " + show(*r));
      sc.depth_near = number_in(c, (*r)[0], index_path(rp, 0), 0, 1);
      sc.depth_far = number_in(c, (*r)[1], index_path(rp, 1), 0, 1);
    }
    o.finish("the depth block");
  }
  if (const json* v = top.opt("depth_bias")) {  // polygon offset (fxr/depth/depth_bias.hpp)
    Obj o(c, *v, "depth_bias");
    if (const json* x = o.opt("constant"))
      sc.depth_bias.constant = number_in(c, *x, o.at("constant"), -16777216.0, 16777216.0);
    if (const json* x = o.opt("slope"))
      sc.depth_bias.slope = number_in(c, *x, o.at("slope"), -65536.0, 65536.0);
    if (const json* x = o.opt("clamp"))
      sc.depth_bias.clamp = number_in(c, *x, o.at("clamp"), -1, 1);
    o.finish("the depth_bias block");
  }
  if (const json* v = top.opt("raster")) {
    Obj o(c, *v, "raster");
    if (const json* x = o.opt("cull")) sc.cull = enumeration<CullMode>(c, *x, o.at("cull"));
    if (const json* x = o.opt("front_face"))
      sc.front_ccw = choice(c, *x, o.at("front_face"), {"ccw", "cw"}) == 0;
    if (const json* x = o.opt("viewport_convention"))
      sc.viewport_convention = enumeration<ViewportConvention>(c, *x, o.at("viewport_convention"));
    if (const json* x = o.opt("clip_depth"))
      sc.clip_depth = enumeration<ClipDepth>(c, *x, o.at("clip_depth"));
    o.finish("the raster block");
  }
  if (const json* v = top.opt("light")) {
    Light l;
    parse_light(c, *v, l);
    sc.light = l;
  }
  if (const json* v = top.opt("lights")) {
    if (sc.light)
      c.fail("lights", "a scene has either the single 'light' or a 'lights' array, not both");
    if (!v->is_array()) c.fail("lights", "expected an array of lights, got " + show(*v));
    for (std::size_t i = 0; i < v->size(); ++i)
      sc.lights.push_back(parse_scene_light(c, (*v)[i], index_path("lights", i)));
  }
  if (const json* v = top.opt("ambient")) {
    if (sc.light) c.fail("ambient", "goes with 'lights'; the single 'light' has its own ambient");
    sc.ambient = rgb(c, *v, "ambient");
  }
  check_buffers(c, sc);
  if (const json* v = top.opt("materials")) {
    if (!v->is_object())
      c.fail("materials", "expected an object of named materials, got " + show(*v));
    for (const auto& [name, mj] : v->items())
      sc.materials.push_back(parse_material(c, mj, child_path("materials", name), name));
  }
  if (const json* v = top.opt("outputs")) {
    Obj o(c, *v, "outputs");
    auto flag = [&](const char* key, bool& out) {
      if (const json* x = o.opt(key)) out = boolean(c, *x, o.at(key));
    };
    flag("color_png", sc.outputs.color_png);
    flag("depth_png", sc.outputs.depth_png);
    flag("depth_exr", sc.outputs.depth_exr);
    flag("stats_json", sc.outputs.stats_json);
    flag("raw", sc.outputs.raw);
    o.finish("the outputs block");
  }
  const json& objects = top.req("objects");
  if (!objects.is_array()) c.fail("objects", "expected an array of objects, got " + show(objects));
  std::uint64_t triangles = 0;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    sc.objects.push_back(parse_object(c, objects[i], i, sc.materials));
    // Each mesh is bounded; their sum, with displacement's 4^level, is checked before the next
    // one is built (fxr/common/limits.hpp).
    const Object& ob = sc.objects.back();
    const int level =
        ob.material && ob.material->displacement_map ? ob.material->displacement_level : 0;
    triangles += std::uint64_t(ob.mesh.triangles.size()) << (2 * level);
    if (triangles > kMaxSceneTriangles) {
      c.fail(index_path("objects", i),
             "the scene's meshes reach " + std::to_string(triangles) + " triangles" +
                 (level > 0 ? " (after displacement subdivision)" : "") +
                 ", more than the limit of " + std::to_string(kMaxSceneTriangles));
    }
  }
  top.finish("a scene");
  return sc;
}

Scene load_text(const std::string& text, const std::string& source,
                const std::vector<std::string>& overrides) {
  if (const std::size_t line = nul_line(text))
    throw ConfigError(
        "", source + ", line " + std::to_string(line) + ": a NUL byte; a scene file is JSON text");
  json root = parse_json(text, source);
  KeyLines lines = KeyLines::scan(text, source);
  std::vector<Override> applied;
  if (!overrides.empty() && !root.is_object())
    throw ConfigError("", source + ": the scene must be a JSON object");
  for (const std::string& o : overrides)
    jsonr::apply_override(root, o, "--set", "precision.subpixel_bits=4", applied);
  const Ctx ctx(source, std::move(lines), std::move(applied), "--set",
                std::filesystem::path(source).parent_path());
  return build(root, ctx);
}

}  // namespace
}  // namespace scene_detail

std::uint64_t buffer_bytes(const Scene& sc) {
  std::uint64_t bytes =
      std::uint64_t(sc.width) * std::uint64_t(sc.height) * kFramebufferBytesPerPixel;
  for (const SceneLight& l : sc.lights) {
    const auto size = std::uint64_t(l.shadow.size);
    const std::uint64_t maps = l.type == LightType::Point ? 6 : 1;  // a cube: six faces
    if (l.casts_shadows) bytes += maps * size * size * kFramebufferBytesPerPixel;
  }
  for (const Object& o : sc.objects)  // a dynamic environment map: six face framebuffers
    if (o.material && o.material->environment_map &&
        o.material->environment_map->source == CubeDesc::Source::Dynamic) {
      const auto size = std::uint64_t(o.material->environment_map->size);
      bytes += 6 * size * size * kFramebufferBytesPerPixel;
    }
  return bytes;
}

Scene parse_scene(const std::string& json_text, const std::string& source_name) {
  return jsonr::guard_json_input(
      source_name, [&] { return scene_detail::load_text(json_text, source_name, {}); });
}

Scene parse_scene(const std::string& json_text, const std::string& source_name,
                  const std::vector<std::string>& overrides) {
  return jsonr::guard_json_input(
      source_name, [&] { return scene_detail::load_text(json_text, source_name, overrides); });
}

Scene load_scene(const std::string& path) {
  return load_scene(path, {});
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  return jsonr::guard_json_input(path, [&] {
    return scene_detail::load_text(read_input_file(path, kSceneFile), path, overrides);
  });
}

}  // namespace fxr
