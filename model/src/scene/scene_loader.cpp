// The strict scene loader: JSON text -> Scene (docs/scene-format.md lists every key).
//
// Every key is either required or has a stated default; an unknown key, a value of the wrong
// type or out of its range is a ConfigError whose message names the key path (e.g.
// `objects[2].transform.scale`), the file and the line of the key, or the `--set` override the
// value came from. Enum values are spelled as by the parse() functions of fxr/common
// (names.cpp). The precision block is checked by derive_budgets() here, so a configuration whose
// datapaths fit no supported width is refused at load time.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fxr/json/reader.hpp"
#include "fxr/scene/scene.hpp"

namespace fxr {
namespace {

using jsonr::boolean;
using jsonr::child_path;
using jsonr::Ctx;
using jsonr::fmt_num;
using jsonr::index_path;
using jsonr::integer;
using jsonr::KeyLines;
using jsonr::number;
using jsonr::number_in;
using jsonr::Obj;
using jsonr::Override;
using jsonr::parse_json;
using jsonr::show;
using jsonr::string;
using nlohmann::json;

template <class E>
E enumeration(const Ctx& c, const json& j, const std::string& path) {
  const std::string s = string(c, j, path);
  E e{};
  if (!parse(s, e)) c.fail(path, "unknown value '" + s + "'; expected one of: " + names_of<E>());
  return e;
}

fxp::Quant quant(const Ctx& c, const json& j, const std::string& path) {
  const std::string s = string(c, j, path);
  fxp::Quant q{};
  if (!fxp::parse(s, q)) {
    std::string names;
    for (fxp::Quant m : {fxp::Quant::Trn, fxp::Quant::TrnZero, fxp::Quant::Rnd, fxp::Quant::RndZero,
                         fxp::Quant::RndMinInf, fxp::Quant::RndInf, fxp::Quant::RndConv})
      names += (names.empty() ? "" : ", ") + std::string(fxp::name(m));
    c.fail(path, "unknown rounding mode '" + s + "'; expected one of: " + names);
  }
  return q;
}

// One of a fixed list of names (for choices that have no enum in fxr/common).
int choice(const Ctx& c, const json& j, const std::string& path,
           std::initializer_list<const char*> names) {
  const std::string s = string(c, j, path);
  int k = 0;
  std::string all;
  for (const char* n : names) {
    if (s == n) return k;
    all += (all.empty() ? "" : ", ") + std::string(n);
    ++k;
  }
  c.fail(path, "unknown value '" + s + "'; expected one of: " + all);
}

glm::dvec3 vec3(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3)
    c.fail(path, "expected an array of 3 numbers, got " + show(j));
  return {number(c, j[0], index_path(path, 0)), number(c, j[1], index_path(path, 1)),
          number(c, j[2], index_path(path, 2))};
}

// [r, g, b] (alpha 1) or [r, g, b, a], each in [0, 1]; `need4` insists on four.
glm::dvec4 color(const Ctx& c, const json& j, const std::string& path, bool need4 = false) {
  if (!j.is_array() || j.size() < (need4 ? 4u : 3u) || j.size() > 4) {
    c.fail(path, std::string("expected an array of ") + (need4 ? "4" : "3 or 4") +
                     " numbers in [0, 1], got " + show(j));
  }
  glm::dvec4 v(1.0);
  for (std::size_t i = 0; i < j.size(); ++i)
    v[int(i)] = number_in(c, j[i], index_path(path, i), 0, 1);
  return v;
}

void parse_precision(const Ctx& c, const json& j, PrecisionConfig& p) {
  Obj o(c, j, "precision");
  struct IntKey {
    const char* key;
    int PrecisionConfig::*field;
  };
  static constexpr IntKey kInts[] = {
      {"subpixel_bits", &PrecisionConfig::subpixel_bits},
      {"guard_band_bits", &PrecisionConfig::guard_band_bits},
      {"max_viewport_bits", &PrecisionConfig::max_viewport_bits},
      {"depth_vertex_frac_bits", &PrecisionConfig::depth_vertex_frac_bits},
      {"depth_plane_guard_bits", &PrecisionConfig::depth_plane_guard_bits},
      {"inv_w_bits", &PrecisionConfig::inv_w_bits},
      {"bary_frac_bits", &PrecisionConfig::bary_frac_bits},
      {"attr_frac_bits", &PrecisionConfig::attr_frac_bits},
      {"recip_input_bits", &PrecisionConfig::recip_input_bits},
      {"recip_table_bits", &PrecisionConfig::recip_table_bits},
      {"recip_iterations", &PrecisionConfig::recip_iterations},
      {"recip_output_bits", &PrecisionConfig::recip_output_bits},
  };
  // Ranges are derive_budgets()'s; here only "an integer".
  const long long lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
  for (const IntKey& k : kInts)
    if (const json* v = o.opt(k.key)) p.*(k.field) = integer(c, *v, o.at(k.key), lo, hi);
  if (const json* v = o.opt("snap_rounding")) p.snap_rounding = quant(c, *v, o.at("snap_rounding"));
  if (const json* v = o.opt("depth_rounding"))
    p.depth_rounding = quant(c, *v, o.at("depth_rounding"));
  if (const json* v = o.opt("tie_rule")) p.tie_rule = enumeration<TieRule>(c, *v, o.at("tie_rule"));
  if (const json* v = o.opt("depth_format"))
    p.depth_format = enumeration<DepthFormat>(c, *v, o.at("depth_format"));
  if (const json* v = o.opt("interpolation"))
    p.interpolation = enumeration<InterpMode>(c, *v, o.at("interpolation"));
  if (const json* v = o.opt("depth_bias_r"))
    p.depth_bias_r = enumeration<DepthBiasR>(c, *v, o.at("depth_bias_r"));
  if (const json* v = o.opt("depth_bias_slope"))
    p.depth_bias_slope = enumeration<DepthBiasSlope>(c, *v, o.at("depth_bias_slope"));
  if (const json* v = o.opt("texture")) {
    Obj t(c, *v, o.at("texture"));
    for (auto [key, field] : {std::pair{"subtexel_bits", &TexturePrecision::subtexel_bits},
                              std::pair{"lod_frac_bits", &TexturePrecision::lod_frac_bits},
                              std::pair{"coord_frac_bits", &TexturePrecision::coord_frac_bits}})
      if (const json* x = t.opt(key)) p.texture.*field = integer(c, *x, t.at(key), lo, hi);
    t.finish("precision.texture");
    try {
      validate(p.texture, "precision.texture");
    } catch (const ConfigError& e) {
      std::string msg = e.what();
      if (!e.path().empty() && msg.size() > e.path().size() + 2)
        msg = msg.substr(e.path().size() + 2);
      c.fail(e.path(), msg);
    }
  }
  if (const json* v = o.opt("tile_levels")) {
    const std::string path = o.at("tile_levels");
    if (!v->is_array()) c.fail(path, "expected an array of integers, got " + show(*v));
    p.tile_levels.clear();
    for (std::size_t i = 0; i < v->size(); ++i)
      p.tile_levels.push_back(integer(c, (*v)[i], index_path(path, i), lo, hi));
  }
  o.finish("precision");
}

void parse_camera(const Ctx& c, const json& j, Camera& cam) {
  Obj o(c, j, "camera");
  if (const json* v = o.opt("eye")) cam.eye = vec3(c, *v, o.at("eye"));
  if (const json* v = o.opt("target")) cam.target = vec3(c, *v, o.at("target"));
  if (const json* v = o.opt("up")) cam.up = vec3(c, *v, o.at("up"));
  o.finish("the camera");
}

void check_camera(const Ctx& c, const Camera& cam) {
  const glm::dvec3 d = cam.eye - cam.target;
  const double len = glm::length(d);
  if (!(len > 0) || !std::isfinite(len)) c.fail("camera.target", "must differ from camera.eye");
  const double up = glm::length(cam.up);
  if (!(up > 0) || !std::isfinite(up)) c.fail("camera.up", "must not be the zero vector");
  if (!(glm::length(glm::cross(cam.up / up, d / len)) > 1e-9))
    c.fail("camera.up", "is parallel to the view direction (eye - target)");
}

void parse_projection(const Ctx& c, const json& j, Projection& p) {
  Obj o(c, j, "projection");
  const int type = choice(c, o.req("type"), o.at("type"), {"perspective", "frustum", "ortho"});
  auto num = [&](const char* key, bool required, double& out) {
    if (const json* v = required ? &o.req(key) : o.opt(key)) out = number(c, *v, o.at(key));
  };
  if (type == 0) {
    p.kind = Projection::Kind::Perspective;
    if (const json* v = o.opt("fovy_deg"))
      p.fovy_deg = number_in(c, *v, o.at("fovy_deg"), 0, 180, true, true);
    if (const json* v = o.opt("aspect"))
      p.aspect = number_in(c, *v, o.at("aspect"), 0, 1e6, true, false);
    num("near", false, p.near);
    num("far", false, p.far);
  } else {
    p.kind = type == 1 ? Projection::Kind::Frustum : Projection::Kind::Ortho;
    num("left", true, p.left);
    num("right", true, p.right);
    num("bottom", true, p.bottom);
    num("top", true, p.top);
    num("near", true, p.near);
    num("far", true, p.far);
    if (!(p.right > p.left)) c.fail(o.at("right"), "must be greater than projection.left");
    if (!(p.top > p.bottom)) c.fail(o.at("top"), "must be greater than projection.bottom");
  }
  if (p.kind != Projection::Kind::Ortho && !(p.near > 0))
    c.fail(o.at("near"), "must be positive for a " +
                             std::string(type == 0 ? "perspective" : "frustum") +
                             " projection, got " + fmt_num(p.near));
  if (!(p.far > p.near))
    c.fail(o.at("far"),
           "must be greater than projection.near (" + fmt_num(p.near) + "), got " + fmt_num(p.far));
  o.finish(std::string("a ") +
           (type == 0   ? "perspective"
            : type == 1 ? "frustum"
                        : "ortho") +
           " projection");
}

Rect parse_rect(const Ctx& c, const json& j, const std::string& path, int fb_w, int fb_h,
                int min_size) {
  Obj o(c, j, path);
  const std::string inside = ": it must lie inside the framebuffer (" + std::to_string(fb_w) +
                             " x " + std::to_string(fb_h) + ")";
  const int x = integer(c, o.req("x"), o.at("x"), 0, fb_w - min_size, inside);
  const int y = integer(c, o.req("y"), o.at("y"), 0, fb_h - min_size, inside);
  const int w = integer(c, o.req("width"), o.at("width"), min_size, fb_w - x, inside);
  const int h = integer(c, o.req("height"), o.at("height"), min_size, fb_h - y, inside);
  o.finish("the " + path);
  return Rect{x, y, x + w, y + h};
}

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

// -- Effects: lights and materials (docs/scene-format.md "lights", "materials") --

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
  if (int(faces != nullptr) + int(cross != nullptr) + int(pattern != nullptr) > 1)
    c.fail(path, "give one of 'faces', 'cross' or 'pattern'");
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
  } else {
    if (pattern) choice(c, *pattern, o.at("pattern"), {"sky"});
    d.source = CubeDesc::Source::Sky;
  }
  if (const json* v = o.opt("size")) {
    if (d.source != CubeDesc::Source::Sky)
      c.fail(o.at("size"), "'size' applies to the procedural sky only");
    d.size = integer(c, *v, o.at("size"), 1, 2048);
    if ((d.size & (d.size - 1)) != 0)
      c.fail(o.at("size"), "must be a power of two, got " + std::to_string(d.size));
  }
  if (const json* v = o.opt("filter")) d.filter = tex_filter(c, *v, o.at("filter"));
  o.finish("a cube map");
  return d;
}

glm::dvec3 rgb(const Ctx& c, const json& j, const std::string& path, double hi = 1) {
  if (!j.is_array() || j.size() != 3)
    c.fail(path, "expected an array of 3 numbers in [0, " + fmt_num(hi) + "], got " + show(j));
  glm::dvec3 v;
  for (int i = 0; i < 3; ++i)
    v[i] = number_in(c, j[std::size_t(i)], index_path(path, std::size_t(i)), 0, hi);
  return v;
}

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
  if (const json* v = o.opt("displacement_map"))
    m.displacement_map = parse_texture(c, *v, o.at("displacement_map"));
  if (const json* v = o.opt("displacement_level"))
    m.displacement_level = integer(c, *v, o.at("displacement_level"), 0, 8);
  if (const json* v = o.opt("displacement_scale"))
    m.displacement_scale = number_in(c, *v, o.at("displacement_scale"), -100, 100);
  o.finish("a material");
  return m;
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
  if (l.casts_shadows && l.type == LightType::Point)
    c.fail(o.at("casts_shadows"),
           "a point light cannot cast shadows (no cube shadow maps); use a spot light");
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
    so.finish("a shadow map");
  }
  o.finish(what);
  return l;
}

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
  for (std::size_t i = 0; i < objects.size(); ++i)
    sc.objects.push_back(parse_object(c, objects[i], i, sc.materials));
  top.finish("a scene");
  return sc;
}

Scene load_text(const std::string& text, const std::string& source,
                const std::vector<std::string>& overrides) {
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

Scene parse_scene(const std::string& json_text, const std::string& source_name) {
  return load_text(json_text, source_name, {});
}

Scene load_scene(const std::string& path) {
  return load_scene(path, {});
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("", "cannot read scene file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return load_text(ss.str(), path, overrides);
}

}  // namespace fxr
