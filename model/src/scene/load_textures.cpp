// The scene loader's textures and cube maps (docs/scene-format.md "materials.NAME", the texture
// and cube map forms): an image file (relative to the scene file; it must exist) or a procedural
// pattern, with the sampler's wrap, filter and mip modes; a cube map from six faces, a cross or
// the procedural sky, with its filter and seamless switch. The images themselves are read when the
// texture unit is built, not here.
#include <filesystem>
#include <string>

#include "loader_sections.hpp"

namespace fxr::scene_detail {

namespace {

std::filesystem::path resolve(const Ctx& c, const std::string& f) {
  const std::filesystem::path p(f);
  return p.is_absolute() ? p : c.base_dir() / p;
}

std::string existing_file(const Ctx& c, const json& j, const std::string& path) {
  const std::string f = string(c, j, path);
  const std::filesystem::path full = resolve(c, f);
  if (!std::filesystem::is_regular_file(full))
    c.fail(path, "file '" + full.string() + "' does not exist or is not a regular file");
  return full.string();
}

TexFilter tex_filter(const Ctx& c, const json& j, const std::string& path) {
  return choice(c, j, path, {"nearest", "linear"}) == 0 ? TexFilter::Nearest : TexFilter::Linear;
}

TexWrap tex_wrap(const Ctx& c, const json& j, const std::string& path) {
  switch (choice(c, j, path, {"repeat", "clamp_to_edge", "mirrored_repeat"})) {
    case 0:
      return TexWrap::Repeat;
    case 1:
      return TexWrap::ClampToEdge;
    default:
      return TexWrap::MirroredRepeat;
  }
}

}  // namespace

TextureDesc parse_texture(const Ctx& c, const json& j, const std::string& path) {
  Obj o(c, j, path);
  TextureDesc t;
  t.key_path = path;
  const json* file = o.opt("file");
  const json* pattern = o.opt("pattern");
  if (file && pattern) c.fail(o.at("pattern"), "give either 'file' or 'pattern', not both");
  if (file) {
    t.source = TextureDesc::Source::File;
    t.file = existing_file(c, *file, o.at("file"));
  } else {
    t.source =
        choice(c, pattern ? *pattern : json("checker"), o.at("pattern"), {"checker", "grid"}) == 0
            ? TextureDesc::Source::Checker
            : TextureDesc::Source::Grid;
  }
  auto procedural_only = [&](const char* key) {
    if (file) c.fail(o.at(key), std::string("'") + key + "' applies to a procedural pattern only");
  };
  if (const json* v = o.opt("size")) {
    procedural_only("size");
    t.size = integer(c, *v, o.at("size"), 1, 4096);
    if ((t.size & (t.size - 1)) != 0)
      c.fail(o.at("size"), "must be a power of two, got " + std::to_string(t.size));
  }
  if (const json* v = o.opt("cells")) {
    procedural_only("cells");
    t.cells = integer(c, *v, o.at("cells"), 1, 4096);
  }
  if (const json* v = o.opt("color0")) {
    procedural_only("color0");
    t.color0 = color(c, *v, o.at("color0"));
  }
  if (const json* v = o.opt("color1")) {
    procedural_only("color1");
    t.color1 = color(c, *v, o.at("color1"));
  }
  if (const json* v = o.opt("wrap")) t.wrap_s = t.wrap_t = tex_wrap(c, *v, o.at("wrap"));
  if (const json* v = o.opt("wrap_s")) t.wrap_s = tex_wrap(c, *v, o.at("wrap_s"));
  if (const json* v = o.opt("wrap_t")) t.wrap_t = tex_wrap(c, *v, o.at("wrap_t"));
  if (const json* v = o.opt("mag_filter")) t.mag = tex_filter(c, *v, o.at("mag_filter"));
  if (const json* v = o.opt("min_filter")) t.min = tex_filter(c, *v, o.at("min_filter"));
  if (const json* v = o.opt("mip")) {
    const int m = choice(c, *v, o.at("mip"), {"none", "nearest", "linear"});
    t.mip = m == 0 ? MipMode::None : (m == 1 ? MipMode::Nearest : MipMode::Linear);
  }
  o.finish("a texture");
  return t;
}

CubeDesc parse_cube(const Ctx& c, const json& j, const std::string& path) {
  Obj o(c, j, path);
  CubeDesc d;
  d.key_path = path;
  const json* faces = o.opt("faces");
  const json* cross = o.opt("cross");
  const json* pattern = o.opt("pattern");
  const json* dynamic = o.opt("dynamic");
  if (int(faces != nullptr) + int(cross != nullptr) + int(pattern != nullptr) +
          int(dynamic != nullptr) >
      1)
    c.fail(path, "give one of 'faces', 'cross', 'pattern' or 'dynamic'");
  if (faces) {
    const std::string fp = o.at("faces");
    if (!faces->is_array() || faces->size() != 6)
      c.fail(fp,
             "expected an array of 6 image files (+x, -x, +y, -y, +z, -z), got " + show(*faces));
    d.source = CubeDesc::Source::Faces;
    for (std::size_t i = 0; i < 6; ++i)
      d.faces[i] = existing_file(c, (*faces)[i], index_path(fp, i));
  } else if (cross) {
    d.source = CubeDesc::Source::Cross;
    d.cross = existing_file(c, *cross, o.at("cross"));
  } else if (dynamic) {
    // Rendered from the scene (six passes): {"center": [x, y, z], "near": N, "far": F,
    // "depth_format": "d24"}, every key optional; the face size is the cube's "size".
    d.source = CubeDesc::Source::Dynamic;
    Obj dy(c, *dynamic, o.at("dynamic"));
    if (const json* v = dy.opt("center")) d.dynamic.center = vec3(c, *v, dy.at("center"));
    const json* n = dy.opt("near");
    const json* f = dy.opt("far");
    if ((n == nullptr) != (f == nullptr))
      c.fail(n ? dy.at("near") : dy.at("far"), "give both 'near' and 'far', or neither (fitted)");
    if (n) {
      d.dynamic.near = number_in(c, *n, dy.at("near"), 0, 1e6, true, false);
      d.dynamic.far = number_in(c, *f, dy.at("far"), 0, 1e6, true, false);
      if (!(d.dynamic.far > d.dynamic.near)) c.fail(dy.at("far"), "must be greater than near");
    }
    if (const json* v = dy.opt("depth_format"))
      d.dynamic.format = enumeration<DepthFormat>(c, *v, dy.at("depth_format"));
    dy.finish("a dynamic cube map");
  } else {
    if (pattern) choice(c, *pattern, o.at("pattern"), {"sky"});
    d.source = CubeDesc::Source::Sky;
  }
  if (const json* v = o.opt("size")) {
    if (d.source != CubeDesc::Source::Sky && d.source != CubeDesc::Source::Dynamic)
      c.fail(o.at("size"), "'size' applies to the procedural sky and a dynamic cube only");
    d.size = integer(c, *v, o.at("size"), 1, 2048);
    if ((d.size & (d.size - 1)) != 0)
      c.fail(o.at("size"), "must be a power of two, got " + std::to_string(d.size));
  }
  if (const json* v = o.opt("filter")) d.filter = tex_filter(c, *v, o.at("filter"));
  if (const json* v = o.opt("seamless")) d.seamless = boolean(c, *v, o.at("seamless"));
  o.finish("a cube map");
  return d;
}

}  // namespace fxr::scene_detail
