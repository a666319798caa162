// The memory side of the work trace (docs/timing.md, "The work trace"): every texel tap of every
// fragment program recorded, each inside its surface and of the kind its counter says; the
// shadow lookups' taps on the very surface the shadow depth pass wrote; a nearest, 1:1 texture
// whose taps are derived from the geometry; and each quad's position against the framebuffer's
// coverage buffer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "fxr/scene/scene.hpp"
#include "fxr/shade/render.hpp"
#include "fxr/timing/trace.hpp"

namespace fxr {
namespace {

using timing::FragmentWork;
using timing::PassTrace;
using timing::Surface;
using timing::SurfaceKind;
using timing::WorkRecorder;
using timing::WorkTrace;

Scene scene_file(const std::string& name, const std::vector<std::string>& sets = {}) {
  return load_scene(std::string(FXR_SOURCE_DIR) + "/scenes/" + name, sets);
}

// Everything in one frame: a textured floor, a normal-mapped box, a reflective ball, all
// receiving the shadow of one light (small map and textures, to keep the test quick).
std::vector<std::string> kitchen_sink(bool pcf) {
  return {"lights[0].shadow.size=256",
          std::string("lights[0].shadow.pcf=") + (pcf ? "true" : "false"),
          R"(objects[0].material={"texture": {"pattern": "checker", "size": 64, "cells": 8}})",
          R"(objects[1].material.normal_map={"pattern": "grid", "size": 32, "cells": 4})",
          R"(objects[2].material.environment_map={"pattern": "sky", "size": 32})",
          "objects[2].material.reflectivity=0.5"};
}

struct Case {
  std::string name;
  Scene scene;
};

// Every scene of scenes/ with a fragment program, in the variants the gallery shows, and the
// kitchen sink: nearest and trilinear 2D textures, bump (3 samples per pixel), normal map, cube
// environment and skybox (per-face and seamless), shadows with and without PCF.
std::vector<Case> effect_scenes() {
  std::vector<Case> c;
  c.push_back({"checker-floor", scene_file("fx-checker-floor.json")});
  c.push_back({"mip-trilinear", scene_file("fx-mipmap.json")});
  c.push_back({"mip-none-nearest",
               scene_file("fx-mipmap.json", {"objects[0].material.texture.mip=none",
                                             "objects[0].material.texture.mag_filter=nearest",
                                             "objects[0].material.texture.min_filter=nearest"})});
  c.push_back({"bump", scene_file("fx-bump-displace.json")});
  c.push_back({"cubemap", scene_file("fx-cubemap.json")});
  c.push_back({"cubemap-seamless",  // taps on the neighbouring faces, 3 at a cube corner
               scene_file("fx-cubemap.json", {"materials.sky.environment_map.seamless=true",
                                              "materials.chrome.environment_map.seamless=true"})});
  c.push_back({"shadow", scene_file("fx-shadow.json", {"lights[0].shadow.size=256"})});
  c.push_back({"shadow-pcf", scene_file("fx-shadow.json", {"lights[0].shadow.size=256",
                                                           "lights[0].shadow.pcf=true"})});
  c.push_back({"kitchen-sink", scene_file("fx-shadow.json", kitchen_sink(false))});
  c.push_back({"kitchen-sink-pcf", scene_file("fx-shadow.json", kitchen_sink(true))});
  return c;
}

bool is_cube(const Surface& s) {
  return s.name.rfind("cube '", 0) == 0;
}

// The checks of one pass: the taps of each FragmentWork are its own (consecutive records whose
// texels sum to taps()), each a texel or a bilinear footprint whose texels lie inside its
// surface's level, and per kind they are as many texels as the counters say (2D textures, cube
// faces, shadow-map depth).
void expect_taps_complete(const WorkTrace& tr, const PassTrace& p) {
  std::size_t next = 0;
  for (const FragmentWork& f : p.fragments) {
    ASSERT_EQ(f.first_tap, next);
    ASSERT_LE(std::size_t(f.first_tap) + f.tap_count, p.taps.size());
    std::uint32_t tex = 0, cube = 0, shadow = 0;
    for (std::uint32_t i = f.first_tap; i < f.first_tap + f.tap_count; ++i) {
      const timing::TexelTap& t = p.taps[i];
      ASSERT_LT(t.surface, tr.surfaces.size());
      const Surface& s = tr.surfaces[t.surface];
      ASSERT_LT(t.level, s.levels.size()) << s.name;
      ASSERT_TRUE(t.texels == 1 || t.texels == 4) << s.name;
      for (int k = 0; k < t.texels; ++k) {
        EXPECT_LT(t.tx(k), s.levels[t.level].width) << s.name;
        EXPECT_LT(t.ty(k), s.levels[t.level].height) << s.name;
      }
      if (s.kind == SurfaceKind::Depth)
        shadow += t.texels;
      else if (is_cube(s))
        cube += t.texels;
      else
        tex += t.texels;
      EXPECT_NE(s.kind, SurfaceKind::Color) << s.name;  // a program reads no colour buffer
    }
    EXPECT_EQ(tex, f.texture_taps);
    EXPECT_EQ(cube, f.cube_taps);
    EXPECT_EQ(shadow, f.shadow_taps);
    next += f.tap_count;
  }
  EXPECT_EQ(next, p.taps.size());  // no tap outside a FragmentWork
}

TEST(TexelTaps, EveryTapIsRecordedInsideItsSurface) {
  for (const Case& c : effect_scenes()) {
    SCOPED_TRACE(c.name);
    WorkRecorder rec;
    const EffectsResult r = render_effects(c.scene, &rec);
    const WorkTrace& tr = rec.trace();
    ASSERT_FALSE(tr.passes.empty());
    const PassTrace& main = tr.passes.back();
    ASSERT_FALSE(main.fragments.empty());
    EXPECT_FALSE(main.taps.empty());
    for (const PassTrace& p : tr.passes)
      expect_taps_complete(tr, p);
    std::uint64_t tex = 0, cube = 0, shadow = 0;
    for (const FragmentWork& f : main.fragments) {
      tex += f.texture_taps;
      cube += f.cube_taps;
      shadow += f.shadow_taps;
    }
    std::printf("%-17s %zu surfaces, taps: %llu 2D, %llu cube, %llu shadow\n", c.name.c_str(),
                tr.surfaces.size(), (unsigned long long)tex, (unsigned long long)cube,
                (unsigned long long)shadow);
    // Every texture surface in RGBA8, each level half the one before (at least 1).
    for (const Surface& s : tr.surfaces) {
      ASSERT_FALSE(s.levels.empty()) << s.name;
      if (s.kind == SurfaceKind::Texture) {
        EXPECT_EQ(s.bytes_per_element, 4) << s.name;
      }
      for (std::size_t l = 1; l < s.levels.size(); ++l) {
        EXPECT_EQ(s.levels[l].width, std::max(s.levels[l - 1].width / 2, 1)) << s.name;
        EXPECT_EQ(s.levels[l].height, std::max(s.levels[l - 1].height / 2, 1)) << s.name;
      }
    }
    // The trace's taps total the units' own counters.
    const EffectStats& e = r.effects;
    EXPECT_EQ(tex, e.texture.texel_fetches + e.bump.texel_fetches + e.normal_map.texel_fetches);
    EXPECT_EQ(cube, e.environment.texel_fetches + e.skybox.texel_fetches);
    EXPECT_EQ(shadow, e.shadow.texel_compares);
  }
}

// The surfaces by name and kind: one per texture, six per cube map, the shadow map once (the
// depth pass's, keyed by the same storage).
TEST(TexelTaps, SurfacesAreNamedAfterTheirResources) {
  WorkRecorder rec;
  render_effects(scene_file("fx-shadow.json", kitchen_sink(true)), &rec);
  const WorkTrace& tr = rec.trace();
  std::vector<std::string> names;
  for (const Surface& s : tr.surfaces)
    names.push_back(s.name);
  auto has = [&](const std::string& n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  EXPECT_TRUE(has("shadow_depth[0] depth"));
  EXPECT_TRUE(has("main depth"));
  EXPECT_TRUE(has("main color"));
  EXPECT_TRUE(has("texture 'checkerboard 64/8'"));
  EXPECT_TRUE(has("texture 'grid 32/4'"));
  int faces = 0;
  for (const Surface& s : tr.surfaces)
    if (is_cube(s)) {
      ++faces;
      EXPECT_EQ(s.kind, SurfaceKind::Texture);
      EXPECT_EQ(s.levels.size(), 6u);  // 32, 16, 8, 4, 2, 1
      EXPECT_EQ(s.levels[0].width, 32);
    }
  EXPECT_GE(faces, 1);
  EXPECT_LE(faces, 6);
  EXPECT_EQ(std::count(names.begin(), names.end(), "shadow_depth[0] depth"), 1);
}

// The shadow lookups read the map the shadow pass wrote: its depth surface, of kind Depth, in
// the map's stored width (D24: 4 bytes, D16: 2).
TEST(TexelTaps, ShadowTapsReadTheShadowPassSurface) {
  for (const auto& [format, bytes] : {std::pair{"d24", 4}, std::pair{"d16", 2}}) {
    for (const bool pcf : {false, true}) {
      SCOPED_TRACE(std::string(format) + (pcf ? " pcf" : ""));
      WorkRecorder rec;
      const EffectsResult r = render_effects(
          scene_file("fx-shadow.json",
                     {"lights[0].shadow.size=256",
                      std::string("lights[0].shadow.pcf=") + (pcf ? "true" : "false"),
                      std::string("lights[0].shadow.depth_format=") + format}),
          &rec);
      const WorkTrace& tr = rec.trace();
      ASSERT_EQ(tr.passes.size(), 2u);
      const PassTrace& shadow = tr.passes[0];
      const PassTrace& main = tr.passes[1];
      ASSERT_GE(shadow.depth_surface, 0);
      const Surface& s = tr.surfaces[std::size_t(shadow.depth_surface)];
      EXPECT_EQ(s.kind, SurfaceKind::Depth);
      EXPECT_EQ(s.bytes_per_element, bytes);
      ASSERT_EQ(s.levels.size(), 1u);
      EXPECT_EQ(s.levels[0].width, 256);
      EXPECT_EQ(s.levels[0].height, 256);
      std::uint64_t taps = 0;
      for (const timing::TexelTap& t : main.taps) {
        EXPECT_EQ(t.surface, std::uint32_t(shadow.depth_surface));
        EXPECT_EQ(t.level, 0u);
        taps += t.texels;
      }
      EXPECT_EQ(taps, r.effects.shadow.texel_compares);
      EXPECT_GT(taps, 0u);
      EXPECT_NE(main.depth_surface, shadow.depth_surface);
    }
  }
}

// A 24 x 12 framebuffer at one world unit per pixel (ortho -12..12 x -6..6, window x = world x +
// 12, y = world y + 6) and a quad scaled by (8, 4): window [4, 20) x [2, 10), 16 x 8 pixels, its
// texture coordinates (u, v) = ((x - 4) / 16, (y - 2) / 8) at window (x, y), times uv_scale.
std::string aligned_quad(const std::string& texture, const std::string& uv_scale) {
  return R"({
  "camera": {"eye": [0, 0, 1], "target": [0, 0, 0], "up": [0, 1, 0]},
  "projection": {"type": "ortho", "left": -12, "right": 12, "bottom": -6, "top": 6,
                 "near": 0.5, "far": 2},
  "framebuffer": {"width": 24, "height": 12},
  "objects": [{"type": "quad", "transform": {"scale": [8, 4, 1]}, "shading": "gouraud",
               "material": {"texture": )" +
         texture + R"(, "uv_scale": )" + uv_scale + "}}]\n}\n";
}

// Nearest filtering, no mipmaps, texel centres on pixel centres. Pixel (x, y) has its centre at
// u = (x - 4 + 1/2) / 16 * su of the texture's width W: u W = (x - 4 + 1/2) su W / 16. With a
// 16 x 16 texture and uv_scale (1, 1/2) that is texel (x - 4, y - 2), the texture's lower half at
// 1:1; with an 8 x 8 texture and uv_scale (2, 1) it is (x - 4 mod 8, y - 2): the texture twice
// side by side (repeat). Magnification (λ = 0), one tap per live pixel, in pixel order.
TEST(TexelTaps, NearestOneToOneReadsTheTexelUnderEachPixel) {
  struct C {
    int size;
    const char* uv_scale;
    int wrap_x;  // the texel column repeats every wrap_x pixels
  };
  for (const C& c : {C{16, "[1, 0.5]", 16}, C{8, "[2, 1]", 8}}) {
    SCOPED_TRACE(c.uv_scale);
    const std::string tex = R"({"pattern": "checker", "size": )" + std::to_string(c.size) +
                            R"(, "cells": 2, "mip": "none", "mag_filter": "nearest",
                               "min_filter": "nearest"})";
    WorkRecorder rec;
    const EffectsResult r =
        render_effects(parse_scene(aligned_quad(tex, c.uv_scale), "aligned.json"), &rec);
    const WorkTrace& tr = rec.trace();
    ASSERT_EQ(tr.passes.size(), 1u);
    const PassTrace& p = tr.passes[0];
    const std::string name =
        "texture 'checkerboard " + std::to_string(c.size) + "/2'";  // Texture::checkerboard
    int pixels = 0;
    for (const timing::QuadWork& q : p.quads) {
      ASSERT_NE(q.fragment, timing::kNoFragment);
      const FragmentWork& f = p.fragments[q.fragment];
      ASSERT_EQ(f.tap_count, std::uint32_t(__builtin_popcount(q.live)));
      std::uint32_t k = f.first_tap;
      for (int i = 0; i < 4; ++i) {
        if (!(q.live & (1u << i))) continue;
        const int x = q.x + (i & 1), y = q.y + (i >> 1);
        const timing::TexelTap& t = p.taps[k++];
        ASSERT_LT(t.surface, tr.surfaces.size());
        EXPECT_EQ(tr.surfaces[t.surface].name, name);
        EXPECT_EQ(t.level, 0u);
        EXPECT_EQ(t.texels, 1u);
        EXPECT_EQ(int(t.x), (x - 4) % c.wrap_x) << x << "," << y;
        EXPECT_EQ(int(t.y), y - 2) << x << "," << y;
        ++pixels;
      }
    }
    EXPECT_EQ(pixels, 16 * 8);
    EXPECT_EQ(r.effects.texture.texel_fetches, 16u * 8u);
    const Surface& s = tr.surfaces[p.taps.at(0).surface];
    EXPECT_EQ(s.kind, SurfaceKind::Texture);
    EXPECT_EQ(s.bytes_per_element, 4);
    ASSERT_EQ(s.levels.size(), 1u);
    EXPECT_EQ(s.levels[0].width, c.size);
    EXPECT_EQ(s.levels[0].height, c.size);
  }
}

// Bilinear magnification of the same quad (16 x 16 texture, uv_scale (1, 1/2), repeat): each
// live pixel's read is one footprint record whose texels, in the filter's order, are (x0, y0),
// (x1, y0), (x0, y1), (x1, y1), with x1 = x0 + 1 mod 16, y1 = y0 + 1, and x0 the texel under the
// pixel or the one to its left (the sample sits on the texel's centre, u W - 1/2 = x - 4, up to
// the interpolators' rounding), y0 likewise (TexelSink::footprint, WorkRecorder::footprint).
TEST(TexelTaps, BilinearFootprintsInTheFiltersOrder) {
  const std::string tex = R"({"pattern": "checker", "size": 16, "cells": 2, "mip": "none",
                              "mag_filter": "linear", "min_filter": "linear"})";
  WorkRecorder rec;
  const EffectsResult r =
      render_effects(parse_scene(aligned_quad(tex, "[1, 0.5]"), "aligned.json"), &rec);
  const PassTrace& p = rec.trace().passes.at(0);
  int pixels = 0;
  for (const timing::QuadWork& q : p.quads) {
    ASSERT_NE(q.fragment, timing::kNoFragment);
    const FragmentWork& f = p.fragments[q.fragment];
    ASSERT_EQ(f.tap_count, std::uint32_t(__builtin_popcount(q.live)));
    ASSERT_EQ(f.taps(), 4u * std::uint32_t(__builtin_popcount(q.live)));
    std::uint32_t k = f.first_tap;
    for (int i = 0; i < 4; ++i) {
      if (!(q.live & (1u << i))) continue;
      const int x = q.x + (i & 1), y = q.y + (i >> 1);
      const timing::TexelTap& t = p.taps[k++];
      ASSERT_EQ(t.texels, 4u);
      EXPECT_EQ(t.level, 0u);
      const int x0 = t.tx(0), y0 = t.ty(0);
      EXPECT_TRUE(x0 == x - 4 || x0 == (x - 5 + 16) % 16) << x << "," << y;
      EXPECT_TRUE(y0 == y - 2 || y0 == (y - 3 + 16) % 16) << x << "," << y;
      const int x1 = (x0 + 1) % 16, y1 = (y0 + 1) % 16;
      const int want[4][2] = {{x0, y0}, {x1, y0}, {x0, y1}, {x1, y1}};
      for (int j = 0; j < 4; ++j) {
        EXPECT_EQ(t.tx(j), want[j][0]) << j;
        EXPECT_EQ(t.ty(j), want[j][1]) << j;
      }
      ++pixels;
    }
  }
  EXPECT_EQ(pixels, 16 * 8);
  EXPECT_EQ(r.effects.texture.texel_fetches, 4u * 16u * 8u);
}

// Each quad's position: even, inside the framebuffer, and its covered pixels summed per pixel
// are the framebuffer's coverage buffer (the raster core's own count of fragments per pixel).
TEST(QuadPositions, CoveredPixelsSumToTheCoverageBuffer) {
  for (const Case& c : {Case{"default", scene_file("default.json")},
                        Case{"intersecting", scene_file("intersecting.json")},
                        Case{"cubemap", scene_file("fx-cubemap.json")},
                        Case{"kitchen-sink", scene_file("fx-shadow.json", kitchen_sink(true))}}) {
    SCOPED_TRACE(c.name);
    WorkRecorder rec;
    const EffectsResult r = render_effects(c.scene, &rec);
    const Framebuffer& fb = r.main.fb;
    for (const PassTrace& p : rec.trace().passes) {
      std::vector<std::uint32_t> count(std::size_t(p.width) * std::size_t(p.height), 0);
      for (const timing::QuadWork& q : p.quads) {
        ASSERT_EQ(q.x % 2, 0);
        ASSERT_EQ(q.y % 2, 0);
        ASSERT_LT(q.x, p.width);
        ASSERT_LT(q.y, p.height);
        EXPECT_EQ(q.live & ~q.covered, 0);
        for (int i = 0; i < 4; ++i) {
          if (!(q.covered & (1u << i))) continue;
          const int x = q.x + (i & 1), y = q.y + (i >> 1);
          ASSERT_LT(x, p.width);
          ASSERT_LT(y, p.height);
          ++count[std::size_t(y) * std::size_t(p.width) + std::size_t(x)];
        }
      }
      if (p.depth_only) continue;  // the shadow pass's coverage is not kept
      ASSERT_EQ(p.width, fb.width);
      ASSERT_EQ(p.height, fb.height);
      EXPECT_EQ(count, fb.coverage);
    }
  }
}

}  // namespace
}  // namespace fxr
