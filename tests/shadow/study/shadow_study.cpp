// shadow_study — the figures of docs/shadows.md: shadow acne and peter-panning against the
// depth bias, shadow-map resolution and depth format. Renders a floor with a box standing on it
// and a floating sphere, lit by a directional or a spot light, and writes a top-down image of
// the floor's visibility per configuration, coloured against the exact geometric shadow
// (float64 ray casting against the scene's triangles):
//   light grey: lit, correct      dark grey: shadowed, correct
//   red: acne (shadowed, should be lit)      cyan: light leak (lit, should be shadowed)
// PCF visibilities in between are drawn as grey levels and counted as shadowed below 1/2.
//
// Usage: shadow_study [OUT_DIR]   (default docs/images/shadows; prints the tables as Markdown)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "fxr/io/image_io.hpp"
#include "fxr/shadow/cube_pass.hpp"
#include "fxr/shadow/shadow.hpp"

using namespace fxr;

namespace {

constexpr int kImg = 256;  // floor image size (pixels)

Object object(Mesh mesh, const glm::dvec3& t, const glm::dvec3& s) {
  Object o;
  o.mesh = std::move(mesh);
  o.model = model_matrix(t, {0, 0, 0}, s);
  return o;
}

Scene study_scene() {
  Scene s;
  s.objects.push_back(object(make_grid(8, 8), {0, 0, 0}, {2, 1, 2}));            // floor
  s.objects.push_back(object(make_cube(), {-0.8, 0.4, -0.5}, {0.4, 0.4, 0.4}));  // box on it
  s.objects.push_back(object(make_uv_sphere(24, 12), {0.7, 0.9, 0.6}, {0.4, 0.4, 0.4}));
  // A thin wall (one quad) in the plane x = 0.2, y in [0, 0.5], z in [-1.6, -0.6], facing +x.
  Object wall = object(make_plane(1), {0.2, 0.25, -1.1}, {0.5, 0.25, 1});
  wall.model = model_matrix({0.2, 0.25, -1.1}, {0, 90, 0}, {0.5, 0.25, 1});
  s.objects.push_back(wall);
  return s;
}

struct Tri {
  glm::dvec3 a, b, c;
};

std::vector<Tri> casters(const Scene& s) {  // every object but the floor (index 0)
  std::vector<Tri> out;
  for (std::size_t oi = 1; oi < s.objects.size(); ++oi) {
    const Object& o = s.objects[oi];
    auto w = [&](std::uint32_t i) {
      return glm::dvec3(o.model * glm::dvec4(o.mesh.positions[i], 1));
    };
    for (const auto& t : o.mesh.triangles)
      out.push_back({w(t[0]), w(t[1]), w(t[2])});
  }
  return out;
}

// Möller–Trumbore in double: does the ray p + t dir, t in (eps, tmax), hit the triangle?
bool hits(const Tri& tr, const glm::dvec3& p, const glm::dvec3& dir, double tmax) {
  const glm::dvec3 e1 = tr.b - tr.a, e2 = tr.c - tr.a, h = glm::cross(dir, e2);
  const double det = glm::dot(e1, h);
  if (std::abs(det) < 1e-14) return false;
  const double f = 1 / det;
  const glm::dvec3 s = p - tr.a;
  const double u = f * glm::dot(s, h);
  if (u < 0 || u > 1) return false;
  const glm::dvec3 q = glm::cross(s, e1);
  const double v = f * glm::dot(dir, q);
  if (v < 0 || u + v > 1) return false;
  const double t = f * glm::dot(e2, q);
  return t > 1e-9 && t < tmax;
}

glm::dvec3 floor_point(int px, int py) {  // image row 0 = bottom = z = +2
  return {-2 + 4 * (px + 0.5) / kImg, 0, 2 - 4 * (py + 0.5) / kImg};
}

// Exact shadow of the floor image.
std::vector<char> oracle(const Scene& s, const ShadowLight& l) {
  const std::vector<Tri> tris = casters(s);
  std::vector<char> shadow(std::size_t(kImg) * kImg, 0);
  for (int y = 0; y < kImg; ++y)
    for (int x = 0; x < kImg; ++x) {
      const glm::dvec3 p = floor_point(x, y);
      glm::dvec3 dir;
      double tmax = 1e30;
      if (l.kind == ShadowLight::Kind::Directional) {
        dir = -glm::normalize(l.direction);
      } else {
        dir = l.position - p;
        tmax = 1;
      }
      for (const Tri& t : tris)
        if (hits(t, p, dir, tmax)) {
          shadow[std::size_t(y) * kImg + x] = 1;
          break;
        }
    }
  return shadow;
}

struct Result {
  double acne = 0, leak = 0;  // fractions of the geometrically lit / shadowed floor
  double edge = 0;            // disagreement inside the border along shadow edges
  double contact_leak = 0;    // mean light-leak width at the box's contact edge (world units)
  double ms = 0;
};

// Pixels within `radius` image pixels of a pixel of the other oracle class: the stated border
// along shadow edges where the map's sampling (nearest texel, or PCF) may legitimately differ
// from the exact shadow; errors there count as edge aliasing, not as acne or leak.
std::vector<char> edge_band(const std::vector<char>& shadow, int radius) {
  std::vector<char> band(shadow.size(), 0);
  for (int y = 0; y < kImg; ++y)
    for (int x = 0; x < kImg; ++x) {
      const char c = shadow[std::size_t(y) * kImg + x];
      for (int dy = -radius; dy <= radius && !band[std::size_t(y) * kImg + x]; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= kImg || yy >= kImg) continue;
          if (shadow[std::size_t(yy) * kImg + xx] != c) {
            band[std::size_t(y) * kImg + x] = 1;
            break;
          }
        }
    }
  return band;
}

// Classify every floor sample of `vis` against the exact shadow (acne, leak, edge band of 2
// map texels = texel_floor world units) and write the image.
Result classify(const std::function<unsigned(const glm::vec3&)>& vis, double texel_floor,
                const std::vector<char>& shadow, const std::string& png) {
  const int radius = int(std::ceil(2 * texel_floor / (4.0 / kImg)));
  const std::vector<char> band = edge_band(shadow, radius);
  Image8 img;
  img.width = img.height = kImg;
  img.rgba.resize(std::size_t(kImg) * kImg);
  long lit_n = 0, sh_n = 0, acne = 0, leak = 0, edge_n = 0, edge_err = 0;
  for (int y = 0; y < kImg; ++y)
    for (int x = 0; x < kImg; ++x) {
      const std::size_t i = std::size_t(y) * kImg + x;
      const unsigned v = vis(glm::vec3(floor_point(x, y)));
      const bool model_shadow = v < kShadowVisibilityOne / 2;
      const bool want = shadow[i];
      std::array<std::uint8_t, 4> c;
      const std::uint8_t g = std::uint8_t(60 + (170 * v) / kShadowVisibilityOne);
      c = {g, g, g, 255};
      if (band[i]) {
        ++edge_n;
        if (model_shadow != bool(want)) ++edge_err;
      } else if (want) {
        ++sh_n;
        if (!model_shadow) {
          ++leak;
          c = {0, 220, 230, 255};
        }
      } else {
        ++lit_n;
        if (model_shadow) {
          ++acne;
          c = {230, 30, 30, 255};
        }
      }
      img.rgba[i] = c;
    }
  if (!png.empty()) write_png(png, img);
  Result r;
  r.acne = double(acne) / std::max(1L, lit_n);
  r.leak = double(leak) / std::max(1L, sh_n);
  r.edge = double(edge_err) / std::max(1L, edge_n);
  return r;
}

// The light-leak (peter-panning) width at the thin wall's base: the wall's side x = 0.2 faces
// away from a light on its −x side; scan the floor outward from its base along 16 lines (z in
// [-1.3, -0.9], inside the wall's z extent) and average the distance to the first shadowed point
// (0.5 when none is found within 0.5 of the wall).
template <class Map>
double wall_leak_width(const Map& map) {
  ShadowStats st;
  double total = 0;
  const int lines = 16;
  for (int k = 0; k < lines; ++k) {
    const double z = -1.3 + 0.4 * k / (lines - 1);
    double w = 0.5;
    for (int i = 0; i <= 2000; ++i) {
      const double x = 0.2 + 1e-4 + 0.5 * i / 2000;
      if (map.visibility(glm::vec3(float(x), 0, float(z)), glm::vec3(0, 1, 0), st) <
          kShadowVisibilityOne / 2) {
        w = x - 0.2;
        break;
      }
    }
    total += w;
  }
  return total / lines;
}

Result run(const Scene& s, const ShadowLight& l, const ShadowConfig& cfg,
           const std::vector<char>& shadow, const std::string& png) {
  const ShadowMap map = ShadowMap::render(s, l, cfg);
  // Border: 2 map texels, at most, on the floor (directional: texel / cos of the light's angle
  // to the floor normal; spot: the texel footprint at the farthest floor corner, bounded alike).
  double texel_floor;
  if (l.kind == ShadowLight::Kind::Directional) {
    const Projection& p = map.light_projection();
    texel_floor = (p.right - p.left) / cfg.size / std::abs(glm::normalize(l.direction).y);
  } else {
    const double far = glm::length(l.position - glm::dvec3(2, 0, -2));
    const double cosang = l.position.y / far;
    texel_floor = 2 * far * std::tan(l.cone_deg * M_PI / 360) / cfg.size / cosang;
  }
  ShadowStats st;
  Result r = classify(
      [&](const glm::vec3& p) { return unsigned(map.visibility(p, glm::vec3(0, 1, 0), st)); },
      texel_floor, shadow, png);
  // The wall's side x = 0.2 faces away from a light travelling +x (wall_leak_width).
  if (l.kind == ShadowLight::Kind::Directional && l.direction.x > 0)
    r.contact_leak = wall_leak_width(map);
  return r;
}

// Floor width of one texel of a point light's cube face, bounded over the floor: at the farthest
// floor corner (distance d, the face's texel 2/(size − 2) of tan at its edge, times d) divided by
// the incidence there (light height / d).
double point_texel_floor(const glm::dvec3& light, int size) {
  double t = 0;
  for (const glm::dvec3 c :
       {glm::dvec3(2, 0, 2), glm::dvec3(2, 0, -2), glm::dvec3(-2, 0, 2), glm::dvec3(-2, 0, -2)}) {
    const double far = glm::length(light - c);
    t = std::max(t, 2 * far / (size - 2) / (light.y / far));
  }
  return t;
}

// A point light's cube shadow map (fxr/shadow/cube_pass.hpp) on the same floor. Border: 2
// texels of the face that holds the farthest floor corner, at its incidence (as the spot).
Result run_point(const Scene& s, const glm::dvec3& light, const ShadowConfig& cfg,
                 const std::vector<char>& shadow, const std::string& png) {
  CubeShadowLight cl;
  cl.position = light;
  const CubeShadowMap map = CubeShadowMap::render(s, cl, cfg);
  ShadowStats st;
  Result r = classify(
      [&](const glm::vec3& p) { return unsigned(map.visibility(p, glm::vec3(0, 1, 0), st)); },
      point_texel_floor(light, cfg.size), shadow, png);
  if (light.x < 0.2) r.contact_leak = wall_leak_width(map);
  return r;
}

const char* bias_name(ShadowConfig::Bias b) {
  return b == ShadowConfig::Bias::PolygonOffset ? "polygon offset" : "receiver";
}

}  // namespace

int study(const std::string& dir);

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "docs/images/shadows";
  try {
    std::filesystem::create_directories(dir);
    return study(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shadow_study: %s\n", e.what());
    return 2;
  }
}

int study(const std::string& dir) {
  const Scene scene = study_scene();
  ShadowLight sun;
  sun.direction = {1, -1, 0.5};
  ShadowLight spot;
  spot.kind = ShadowLight::Kind::Spot;
  spot.position = {-1.5, 3.0, 1.2};
  spot.direction = glm::dvec3(0, 0, 0) - spot.position;
  spot.cone_deg = 80;
  const std::vector<char> sun_shadow = oracle(scene, sun), spot_shadow = oracle(scene, spot);
  auto texel = [&](int size) {
    Camera c;
    Projection p;
    shadow_light_frustum(scene, sun, c, p);
    return (p.right - p.left) / size;
  };
  auto row = [](const char* a, const std::string& b, const Result& r, const std::string& img) {
    std::printf("| %s | %s | %.2f%% | %.2f%% | %.2f%% | %.4f | %s |\n", a, b.c_str(), 100 * r.acne,
                100 * r.leak, 100 * r.edge, r.contact_leak, img.c_str());
  };
  const char* head =
      "| bias | %s | acne | leak | edge disagreement | wall leak width (world) | image |\n"
      "|---|---|---|---|---|---|---|\n";

  // The slope-scaled bias sweep and the resolution sweep, for the directional and the point
  // light: `render(cfg, image path or "")` runs one configuration, `prefix` names its images,
  // `cell(name)` is the table's image cell, `texel_of(size)` the texel size the row names.
  using Render = std::function<Result(const ShadowConfig&, const std::string&)>;
  using Cell = std::function<std::string(const std::string&)>;
  auto slope_sweep = [&](DepthFormat format, double constant, const std::string& prefix,
                         const Render& render, const Cell& cell) {
    std::printf(head, "slope factor");
    for (ShadowConfig::Bias mode :
         {ShadowConfig::Bias::PolygonOffset, ShadowConfig::Bias::Receiver})
      for (double sl : {0.0, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0}) {
        ShadowConfig cfg;
        cfg.size = 512;
        cfg.format = format;
        cfg.bias_mode = mode;
        cfg.bias_constant = constant;
        cfg.bias_slope = sl;
        char nb[64], vb[32];
        std::snprintf(nb, sizeof nb, "%sslope_%g.png", prefix.c_str(), sl);
        std::snprintf(vb, sizeof vb, "%g", sl);
        const bool img = mode == ShadowConfig::Bias::PolygonOffset;
        row(bias_name(mode), vb, render(cfg, img ? dir + "/" + nb : ""), img ? cell(nb) : "-");
      }
  };
  auto resolution_sweep = [&](const char* column, const std::string& prefix,
                              const std::function<double(int)>& texel_of, const Render& render,
                              const Cell& cell) {
    std::printf(head, column);
    for (int size : {64, 128, 256, 512, 1024, 2048})
      for (bool pcf : {false, true}) {
        ShadowConfig cfg;
        cfg.size = size;
        cfg.format = DepthFormat::D24;
        cfg.pcf = pcf;
        const std::string n =
            prefix + "size_" + std::to_string(size) + (pcf ? "_pcf" : "") + ".png";
        char vb[64];
        std::snprintf(vb, sizeof vb, "%d (%.4f)", size, texel_of(size));
        row(pcf ? "PCF 2x2" : "nearest", vb, render(cfg, dir + "/" + n), cell(n));
      }
  };
  const Render sun_run = [&](const ShadowConfig& cfg, const std::string& img) {
    return run(scene, sun, cfg, sun_shadow, img);
  };
  const Cell plain = [](const std::string& n) { return n; };

  std::printf("## Constant bias sweep (directional, 512^2, D16, slope factor 0)\n\n");
  std::printf(head, "constant (r units)");
  for (ShadowConfig::Bias mode : {ShadowConfig::Bias::PolygonOffset, ShadowConfig::Bias::Receiver})
    for (double b : {0.0, 16.0, 64.0, 256.0, 1024.0, 4096.0}) {
      ShadowConfig cfg;
      cfg.size = 512;
      cfg.format = DepthFormat::D16;
      cfg.bias_mode = mode;
      cfg.bias_constant = b;
      cfg.bias_slope = 0;
      const bool img = mode == ShadowConfig::Bias::PolygonOffset;
      const std::string name = img ? "const_" + std::to_string(int(b)) + ".png" : "-";
      row(bias_name(mode), std::to_string(int(b)),
          run(scene, sun, cfg, sun_shadow, img ? dir + "/" + name : ""), name);
    }
  std::printf("\nmap texel: %.5f world units (512^2)\n", texel(512));

  std::printf("\n## Slope-scaled bias sweep (directional, 512^2, D16, constant 2)\n\n");
  slope_sweep(DepthFormat::D16, 2, "", sun_run, plain);

  std::printf("\n## Resolution (directional, D24, polygon offset, constant 2, slope 1.5)\n\n");
  resolution_sweep("size (texel, world)", "", texel, sun_run, plain);

  std::printf(
      "\n## Depth format (512^2, polygon offset): acne/leak at constant 2, slope 1.5; "
      "smallest constant (power of two, slope 0) without acne\n\n");
  std::printf(
      "| light | format | acne | leak | edge | min constant (r units) | = window depth "
      "| leak there | image |\n|---|---|---|---|---|---|---|---|---|\n");
  for (int li = 0; li < 2; ++li) {
    const ShadowLight& l = li == 0 ? sun : spot;
    const std::vector<char>& sh = li == 0 ? sun_shadow : spot_shadow;
    for (DepthFormat f : {DepthFormat::D16, DepthFormat::D24, DepthFormat::D32F}) {
      ShadowConfig cfg;
      cfg.size = 512;
      cfg.format = f;
      const std::string n = std::string(li == 0 ? "sun_" : "spot_") + name(f) + ".png";
      const Result r2 = run(scene, l, cfg, sh, dir + "/" + n);
      double minb = -1;
      Result at;
      cfg.bias_slope = 0;
      for (double b = 1; b <= double(1 << 24); b *= 2) {
        cfg.bias_constant = b;
        const Result r = run(scene, l, cfg, sh, "");
        if (r.acne == 0) {
          minb = b;
          at = r;
          break;
        }
      }
      // r (precision.depth_bias_r = exact): 2^-n for UNORM; for D32F 2^(e-23) with e the
      // exponent of the primitive's largest depth, here about 2^-24 for depths in [1/2, 1).
      const double r = f == DepthFormat::D16   ? std::ldexp(1.0, -16)
                       : f == DepthFormat::D24 ? std::ldexp(1.0, -24)
                                               : std::ldexp(1.0, -24);
      std::printf("| %s | %s | %.2f%% | %.2f%% | %.2f%% | %.0f | %.2e | %.2f%% | %s |\n",
                  li == 0 ? "directional" : "spot", name(f), 100 * r2.acne, 100 * r2.leak,
                  100 * r2.edge, minb, minb * r, 100 * at.leak, n.c_str());
    }
  }

  // The point light (a cube shadow map) among the same casters. Placed 1.8 above the floor on
  // the −x side of the wall, beside the box (not over any caster), so that most of the floor is
  // lit, each caster throws a shadow (the box and the wall towards +x / +z, the sphere far to
  // +x +z) and the floor is seen through five faces (−y under the light, the four sides farther
  // out); the wall's shadow along the leak-width lines is 0.5·D/(h − 0.5) long (D = 0.2 − x_L).
  const glm::dvec3 point_pos{-0.84, 1.8, -1.1};
  ShadowLight point_as_spot;  // the oracle needs only the position
  point_as_spot.kind = ShadowLight::Kind::Spot;
  point_as_spot.position = point_pos;
  const std::vector<char> point_shadow = oracle(scene, point_as_spot);
  long shadowed = 0;
  for (char c : point_shadow)
    shadowed += c;
  std::printf(
      "\n## Point light (cube shadow map) at (%g, %g, %g): %.1f%% of the floor in the exact "
      "shadow; wall shadow %.4f long on the leak-width lines\n",
      point_pos.x, point_pos.y, point_pos.z, 100.0 * shadowed / double(point_shadow.size()),
      0.5 * (0.2 - point_pos.x) / (point_pos.y - 0.5));
  auto link = [](const std::string& n) { return "[" + n + "](images/shadows/" + n + ")"; };
  const double r16 = std::ldexp(1.0, -16), r24 = std::ldexp(1.0, -24);

  std::printf(
      "\n### Point light: constant bias sweep (6 x 512^2 faces, polygon offset, slope factor 0)"
      "\n\n| format | constant (r units) | = window depth | nearest: acne | leak | edge | wall "
      "leak width | PCF 2x2: acne | leak | edge | wall leak width | image (nearest) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  // The same window depths for the three formats where they overlap (D16's c = D24's 256 c).
  const std::vector<double> c16{0, 1, 2, 4, 8, 16, 64},
      c24{0, 1, 4, 16, 32, 64, 256, 1024, 4096, 16384};
  for (DepthFormat f : {DepthFormat::D16, DepthFormat::D24, DepthFormat::D32F})
    for (double b : f == DepthFormat::D16 ? c16 : c24) {
      ShadowConfig cfg;
      cfg.size = 512;
      cfg.format = f;
      cfg.bias_constant = b;
      cfg.bias_slope = 0;
      const std::string n =
          std::string("point_") + name(f) + "_c" + std::to_string(int(b)) + ".png";
      const Result rn = run_point(scene, point_pos, cfg, point_shadow, dir + "/" + n);
      cfg.pcf = true;
      const Result rp = run_point(scene, point_pos, cfg, point_shadow, "");
      std::printf(
          "| %s | %.0f | %.2e | %.2f%% | %.2f%% | %.2f%% | %.4f | %.2f%% | %.2f%% | %.2f%% | "
          "%.4f | %s |\n",
          name(f), b, b * (f == DepthFormat::D16 ? r16 : r24), 100 * rn.acne, 100 * rn.leak,
          100 * rn.edge, rn.contact_leak, 100 * rp.acne, 100 * rp.leak, 100 * rp.edge,
          rp.contact_leak, link(n).c_str());
    }

  // D24 and constant 0 (not the 2D sweep's D16 and constant 2): 1 r of D16 already covers the
  // faces' half-texel slope term (the constant sweep), so D16 would show no acne to remove.
  const Render point_run = [&](const ShadowConfig& cfg, const std::string& img) {
    return run_point(scene, point_pos, cfg, point_shadow, img);
  };
  std::printf("\n### Point light: slope-scaled bias sweep (6 x 512^2 faces, D24, constant 0)\n\n");
  slope_sweep(DepthFormat::D24, 0, "point_", point_run, link);

  std::printf("\n### Point light: resolution (D24, polygon offset, constant 2, slope 1.5)\n\n");
  resolution_sweep(
      "face size (floor texel bound, world)", "point_",
      [&](int size) { return point_texel_floor(point_pos, size); }, point_run, link);

  std::printf(
      "\n### Point light: depth format (6 x 512^2 faces, polygon offset): acne/leak at the "
      "default bias (constant 2, slope 1.5); smallest constant (0 or a power of two, slope 0) "
      "without acne\n\n");
  std::printf(
      "| format | filter | acne | leak | edge | wall leak width | min constant (r units) | "
      "= window depth | leak there | wall leak width there | image |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (DepthFormat f : {DepthFormat::D16, DepthFormat::D24, DepthFormat::D32F})
    for (bool pcf : {false, true}) {
      ShadowConfig cfg;
      cfg.size = 512;
      cfg.format = f;
      cfg.pcf = pcf;
      const std::string n = std::string("point_") + name(f) + (pcf ? "_pcf" : "") + ".png";
      const Result r2 = run_point(scene, point_pos, cfg, point_shadow, dir + "/" + n);
      double minb = -1;
      Result at;
      cfg.bias_slope = 0;
      for (double b = 0; b <= double(1 << 24); b = b == 0 ? 1 : 2 * b) {
        cfg.bias_constant = b;
        const Result r = run_point(scene, point_pos, cfg, point_shadow, "");
        if (r.acne == 0) {
          minb = b;
          at = r;
          break;
        }
      }
      std::printf(
          "| %s | %s | %.2f%% | %.2f%% | %.2f%% | %.4f | %.0f | %.2e | %.2f%% | %.4f | %s |\n",
          name(f), pcf ? "PCF 2x2" : "nearest", 100 * r2.acne, 100 * r2.leak, 100 * r2.edge,
          r2.contact_leak, minb, minb * (f == DepthFormat::D16 ? r16 : r24), 100 * at.leak,
          at.contact_leak, link(n).c_str());
    }
  return 0;
}
