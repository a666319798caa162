// The composed pipeline (fxr/shade/render.hpp): shading modes, composition ("only what the
// scene calls for"), determinism, texturing, shadows, environment maps, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "fxr/reference/compare.hpp"
#include "fxr/reference/reference.hpp"
#include "fxr/shade/render.hpp"

namespace fxr {
namespace {

const char* kHead = R"("camera": {"eye": [0, 0, 6], "target": [0, 0, 0]},
  "projection": {"type": "perspective", "fovy_deg": 30, "near": 1, "far": 20},
  "framebuffer": {"width": 96, "height": 72}, "clear": {"color": [0, 0, 0, 1]},)";

std::string scene_text(const std::string& body) {
  return std::string("{") + kHead + body + "}";
}

Scene scene_of(const std::string& body) {
  return parse_scene(scene_text(body), "inline.json");
}

const char* kLights = R"("ambient": [0.1, 0.1, 0.1],
  "lights": [{"type": "directional", "direction": [-0.5, -0.4, -1], "color": [1, 1, 1]},
             {"type": "point", "position": [3, 3, 4], "color": [1, 0.9, 0.8], "intensity": 60}],)";

std::string sphere(const std::string& shading, const std::string& extra = "") {
  return std::string(R"({"type": "sphere", "slices": 24, "stacks": 12, "color": [0.8, 0.4, 0.3],
    "shading": ")") +
         shading + "\"" + extra + "}";
}

std::set<std::uint32_t> colours(const Framebuffer& fb) {
  std::set<std::uint32_t> c;
  for (const auto& p : fb.color)
    c.insert(std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16);
  return c;
}

TEST(ShadingModes, FlatGouraudPhongStructure) {
  const std::string mat = R"(, "material": {"ks": [0.6, 0.6, 0.6], "shininess": 40})";
  for (const char* mode : {"flat", "gouraud", "phong"}) {
    SCOPED_TRACE(mode);
    const Scene s = scene_of(std::string(kLights) + "\"objects\": [" + sphere(mode, mat) + "]");
    const EffectsResult r = render_effects(s);
    const PipelineStats& st = r.main.stats;
    ASSERT_GT(st.rop.pixels_written, 500u);
    const std::string m = mode;
    if (m == "flat") {
      // One evaluation per triangle in the vertex stage, no attributes, no fragment program:
      // at most one colour per drawn triangle (+ the clear colour).
      EXPECT_EQ(st.vertex.lighting.evaluations, st.vertex.triangles);
      EXPECT_EQ(st.interp.fragments, 0u);
      EXPECT_EQ(r.effects.programs, 0u);
      EXPECT_LE(colours(r.main.fb).size(), st.setup.triangles_out + 1);
    } else if (m == "gouraud") {
      // Once per vertex, colours interpolated, no fragment program.
      EXPECT_EQ(st.vertex.lighting.evaluations, st.vertex.vertices);
      EXPECT_EQ(st.interp.fragments, st.rop.pixels_written);
      EXPECT_EQ(r.effects.programs, 0u);
      EXPECT_EQ(r.effects.fragment_lighting.evaluations, 0u);
    } else {
      // Per fragment: one evaluation per live pixel, none in the vertex stage.
      EXPECT_EQ(st.vertex.lighting.evaluations, 0u);
      EXPECT_EQ(r.effects.programs, 1u);
      EXPECT_EQ(r.effects.fragment_lighting.evaluations, st.rop.pixels_written);
      EXPECT_GT(colours(r.main.fb).size(), st.setup.triangles_out);
    }
  }
}

TEST(ShadingModes, PhongHighlightBrighterThanGouraudOnCoarseMesh) {
  // A coarse sphere with a sharp highlight: Gouraud misses most of it between vertices, Phong
  // finds it per fragment (the seed's reason for Phong shading).
  const std::string mat =
      R"(, "slices": 8, "stacks": 4, "material": {"ks": [1, 1, 1], "shininess": 200})";
  auto peak = [&](const char* mode) {
    const Scene s = scene_of(
        R"("ambient": [0, 0, 0], "lights": [{"type": "directional", "direction": [0.25, -0.3, -1]}],)"
        R"("objects": [{"type": "sphere", "color": [0.3, 0.3, 0.3], "shading": ")" +
        std::string(mode) + "\"" + mat + "}]");
    int best = 0;
    for (const auto& p : render_effects(s).main.fb.color)
      best = std::max(best, int(p[0]));
    return best;
  };
  EXPECT_GE(peak("phong"), 250);
  EXPECT_LT(peak("gouraud"), peak("phong"));
}

TEST(ShadingModes, PhongAgainstFloat64Reference) {
  const std::string mat = R"(, "material": {"ks": [0.5, 0.5, 0.5], "shininess": 30})";
  for (const char* mode : {"flat", "gouraud", "phong"}) {
    SCOPED_TRACE(mode);
    const Scene s = scene_of(std::string(kLights) + "\"objects\": [" + sphere(mode, mat) + "]");
    const EffectsResult r = render_effects(s);
    const ReferenceImage ref = render_reference(r.prepared);
    const CompareReport rep = compare(r.main.fb, ref, r.prepared);
    EXPECT_EQ(rep.coverage_mismatch, 0u);
    EXPECT_LE(rep.color_max, 4.0);  // FP32 lighting and the u1.16 barycentrics against float64
    ASSERT_TRUE(rep.psnr_db.has_value());
    EXPECT_GT(*rep.psnr_db, 45.0);
  }
}

TEST(Composition, UnusedTextureIsNotConstructed) {
  const std::string decl =
      R"("materials": {"checker": {"texture": {"pattern": "checker", "size": 64}}},)";
  const Scene unused =
      scene_of(std::string(kLights) + decl + "\"objects\": [" + sphere("phong") + "]");
  const Scene none = scene_of(std::string(kLights) + "\"objects\": [" + sphere("phong") + "]");
  const Scene used = scene_of(std::string(kLights) + decl + "\"objects\": [" +
                              sphere("phong", R"(, "material": "checker")") + "]");
  const Composition cu = compose(unused), cn = compose(none), cd = compose(used);
  EXPECT_FALSE(cu.texture);
  EXPECT_EQ(cu.units(), cn.units());
  EXPECT_TRUE(cd.texture);
  const EffectsResult ru = render_effects(unused), rn = render_effects(none),
                      rd = render_effects(used);
  EXPECT_EQ(ru.effects.textures_loaded, 0u);
  EXPECT_EQ(rd.effects.textures_loaded, 1u);
  EXPECT_EQ(ru.effects.texture.samples, 0u);
  EXPECT_GT(rd.effects.texture.samples, 0u);
  EXPECT_EQ(ru.main.fb.color, rn.main.fb.color);  // declaring it changes nothing
  const auto ju = effects_stats_to_json(cu, ru.effects), jd = effects_stats_to_json(cd, rd.effects);
  EXPECT_FALSE(ju.contains("texture"));
  EXPECT_TRUE(jd.contains("texture"));
  EXPECT_FALSE(ju.contains("shadow_lookup"));
}

TEST(Composition, UnitsAndPassesFollowTheObjects) {
  Composition c = compose(scene_of(R"("objects": [{"type": "cube", "shading": "flat"}])"));
  EXPECT_EQ(c.units(),
            (std::vector<std::string>{"vertex", "clip", "setup", "raster", "depth", "rop"}));
  EXPECT_EQ(c.passes(), std::vector<std::string>{"main"});
  // A shadow caster with no receiver (only Gouraud objects) runs no shadow pass.
  const char* caster =
      R"("lights": [{"type": "directional", "direction": [0, -1, -0.2], "casts_shadows": true}],)";
  c = compose(scene_of(std::string(caster) + R"("objects": [{"type": "cube"}])"));
  EXPECT_EQ(c.shadow_passes, 0);
  c = compose(
      scene_of(std::string(caster) + R"("objects": [{"type": "cube", "shading": "phong"}])"));
  EXPECT_EQ(c.shadow_passes, 1);
  EXPECT_EQ(c.passes(), (std::vector<std::string>{"shadow_depth[0]", "main"}));
  // A point light's cube: six passes, after the 2D maps, in the texture unit's face order.
  c = compose(scene_of(
      R"("lights": [{"type": "point", "casts_shadows": true},
                    {"type": "spot", "direction": [0, -1, 0], "casts_shadows": true}],
         "objects": [{"type": "cube", "shading": "phong"}])"));
  EXPECT_EQ(c.shadow_passes, 1);
  EXPECT_EQ(c.shadow_cubes, 1);
  EXPECT_EQ(c.passes(),
            (std::vector<std::string>{"shadow_depth[0]", "shadow_cube[0]+x", "shadow_cube[0]-x",
                                      "shadow_cube[0]+y", "shadow_cube[0]-y", "shadow_cube[0]+z",
                                      "shadow_cube[0]-z", "main"}));
}

// Only what is used: a point light that casts shadows on no receiver (Gouraud objects only)
// builds no cube, and the frame is the frame without the shadow flag, counter for counter.
TEST(Composition, UnusedCubeShadowCostsNothing) {
  auto scene = [](bool casts) {
    return scene_of(std::string(R"("lights": [{"type": "point", "position": [0, 3, 0],
       "casts_shadows": )") +
                    (casts ? "true" : "false") + R"(}],
       "objects": [{"type": "cube"}, {"type": "grid", "transform": {"scale": 3}}])");
  };
  const EffectsResult a = render_effects(scene(true)), b = render_effects(scene(false));
  EXPECT_EQ(a.composition.shadow_cubes, 0);
  EXPECT_EQ(a.composition.passes(), std::vector<std::string>{"main"});
  EXPECT_TRUE(a.effects.shadow_pass_stats.empty());
  EXPECT_EQ(a.main.fb.color, b.main.fb.color);
  EXPECT_EQ(a.main.stats.setup.triangles_in, b.main.stats.setup.triangles_in);
  EXPECT_EQ(a.main.stats.raster.fragments, b.main.stats.raster.fragments);
  EXPECT_EQ(a.main.stats.depth.passed, b.main.stats.depth.passed);
  EXPECT_EQ(a.effects.programs, b.effects.programs);
}

// A fragment program's pixels do not depend on what the raster core drew before them: the
// attributes and colours of a quad pass through one scratch pair the core keeps for all its
// triangles (fragment_back_end.hpp, ProgramColourStage), whose slots a program is not handed
// hold earlier quads' values. Eight small textured, bump-mapped squares (every pixel of a quad
// interpolated, for the derivatives), each of two triangles drawn right after another object,
// and a lit sphere without a texture (the live pixels only): each object's pixels are the same
// bytes drawn alone (after nothing: zeros) as drawn after the others, in two orders. (Fails
// where the stage leaves a quad's helper pixels out, or the program does not ask for them.)
TEST(Composition, AProgramsPixelsDoNotDependOnTheObjectsDrawnBefore) {
  std::vector<std::string> objects{
      R"({"type": "sphere", "slices": 24, "stacks": 12, "shading": "phong",
    "transform": {"translate": [1.1, 0, 0], "scale": 0.9}, "color": [0.8, 0.4, 0.3]})"};
  for (int k = 0; k < 8; ++k) {
    objects.push_back(R"({"type": "plane", "shading": "phong", "transform": {"translate": [)" +
                      std::to_string(-1.9 + 0.45 * (k % 4)) + ", " +
                      std::to_string(k < 4 ? 0.5 : -0.5) +
                      R"(, 0], "scale": 0.15, "rotate_deg": [0, 0, )" + std::to_string(10 * k) +
                      R"(]}, "material": {"texture": {"pattern": "checker", "size": 64,
      "cells": 8}, "uv_scale": [3, 3], "bump_map": {"pattern": "grid", "size": 64, "cells": 4},
      "bump_scale": 4}})");
  }
  auto image = [&](const std::vector<std::string>& list) {
    std::string text;
    for (const std::string& o : list)
      text += (text.empty() ? "" : ", ") + o;
    return render_effects(scene_of(std::string(kLights) + "\"objects\": [" + text + "]")).main.fb;
  };
  std::vector<std::string> after = objects;  // the sphere last
  std::rotate(after.begin(), after.begin() + 1, after.end());
  const Framebuffer all = image(objects), all_after = image(after);
  for (const std::string& o : objects) {
    const Framebuffer alone = image({o});
    std::size_t pixels = 0;
    for (std::size_t i = 0; i < alone.color.size(); ++i) {
      if (alone.coverage[i] == 0) continue;
      ++pixels;
      ASSERT_EQ(all.coverage[i], alone.coverage[i]) << "objects overlap at pixel " << i;
      ASSERT_EQ(all.color[i], alone.color[i]) << o << "\npixel " << i;
      ASSERT_EQ(all_after.color[i], alone.color[i]) << o << "\npixel " << i;
    }
    EXPECT_GT(pixels, 20u) << o;
  }
}

TEST(Determinism, SameSceneSameImage) {
  const Scene s = scene_of(
      std::string(kLights) +
      R"("objects": [{"type": "plane", "transform": {"rotate_deg": [-60, 0, 0], "scale": 2},
     "shading": "phong", "material": {"ks": [0.4, 0.4, 0.4],
     "texture": {"pattern": "checker", "size": 128, "cells": 8}, "uv_scale": [4, 4],
     "bump_map": {"pattern": "grid", "size": 64, "cells": 4}}},)" +
      sphere(
          "phong",
          R"(, "material": {"environment_map": {"pattern": "sky", "size": 32}, "reflectivity": 0.6})") +
      "]");
  const EffectsResult a = render_effects(s), b = render_effects(s);
  EXPECT_EQ(a.main.fb.color, b.main.fb.color);
  EXPECT_EQ(a.main.fb.depth.data(), b.main.fb.depth.data());
  EXPECT_GT(a.effects.texture.samples, 0u);
  EXPECT_GT(a.effects.bump_fragments, 0u);
  EXPECT_GT(a.effects.environment_fragments, 0u);
}

TEST(Texture, CheckerFloorUsesMipLevelsAndRepeats) {
  // A receding floor with uv_scale 4: the far part minifies (levels above 0 are read).
  const Scene s = parse_scene(R"({"camera": {"eye": [0, 1, 4], "target": [0, 0, -4]},
    "projection": {"type": "perspective", "fovy_deg": 50, "near": 0.5, "far": 50},
    "framebuffer": {"width": 128, "height": 96},
    "objects": [{"type": "grid", "nx": 4, "ny": 4, "transform": {"scale": 20}, "shading": "gouraud",
      "material": {"texture": {"pattern": "checker", "size": 256, "cells": 16, "mip": "linear"},
                   "uv_scale": [8, 8]}}]})",
                              "floor.json");
  const EffectsResult r = render_effects(s);
  const TextureStats& t = r.effects.texture;
  EXPECT_EQ(t.samples, r.main.stats.rop.pixels_written);
  EXPECT_GT(t.minified, 0u);
  EXPECT_GT(t.trilinear, 0u);
  EXPECT_GT(t.level_samples[3], 0u);
}

// A program that only textures takes its own path (base * texel in four lanes, program.cpp
// shade_plain_texture); the same object with an environment map of reflectivity 0 takes the
// general one, whose mix (1 - 0) c + 0 e is c exactly: the two images are the same bytes, with
// vertex colours (a lit Gouraud floor) and with the object's colour (an unlit Phong one).
TEST(Texture, PlainTextureProgramIsTheGeneralOne) {
  for (const std::string shading : {"gouraud", "phong"}) {
    auto scene = [&](const std::string& extra) {
      return parse_scene(R"({"camera": {"eye": [0, 1, 4], "target": [0, 0, -4]},
        "projection": {"type": "perspective", "fovy_deg": 50, "near": 0.5, "far": 50},
        "framebuffer": {"width": 128, "height": 96}, )" +
                             std::string(shading == "gouraud" ? kLights : "") +
                             R"("objects": [{"type": "grid", "nx": 4, "ny": 4,
          "transform": {"scale": 20}, "shading": ")" +
                             shading + R"(", "color": [0.9, 0.7, 0.4],
          "material": {"texture": {"pattern": "checker", "size": 256, "cells": 16,
                                   "mip": "linear", "color0": [1, 0.5, 0.25]},
                       "uv_scale": [8, 8])" +
                             extra + "}}]}",
                         "floor.json");
    };
    const EffectsResult plain = render_effects(scene(""));
    const EffectsResult general = render_effects(
        scene(R"(, "environment_map": {"pattern": "sky", "size": 16}, "reflectivity": 0)"));
    EXPECT_EQ(general.effects.environment.samples, plain.effects.texture.samples);
    EXPECT_EQ(plain.effects.environment.samples, 0u);
    EXPECT_EQ(plain.main.fb.color, general.main.fb.color) << shading;
    EXPECT_GT(colours(plain.main.fb).size(), 50u) << shading;
  }
}

TEST(Shadows, OccluderDarkensTheFloorBelowIt) {
  const Scene s = parse_scene(R"({"camera": {"eye": [0, 4, 6], "target": [0, 0, 0]},
    "projection": {"type": "perspective", "fovy_deg": 45, "near": 1, "far": 30},
    "framebuffer": {"width": 96, "height": 72},
    "ambient": [0.1, 0.1, 0.1],
    "lights": [{"type": "directional", "direction": [0, -1, 0], "casts_shadows": true,
                "shadow": {"size": 256}}],
    "objects": [
      {"name": "floor", "type": "grid", "transform": {"scale": 3}, "shading": "phong"},
      {"name": "box", "type": "cube", "transform": {"translate": [0, 1.5, 0], "scale": 0.5}, "shading": "phong"}]})",
                              "shadow.json");
  const EffectsResult r = render_effects(s);
  EXPECT_EQ(r.composition.shadow_passes, 1);
  EXPECT_GT(r.effects.shadow.lookups, 0u);
  EXPECT_GT(r.effects.shadow.shadowed, 0u);
  EXPECT_GT(r.effects.shadow.lit, r.effects.shadow.shadowed);
  // The floor's shadowed pixels show the ambient term only: 0.1 * 255 = 25.5.
  int dark = 0;
  for (const auto& p : r.main.fb.color)
    dark += (p[0] >= 25 && p[0] <= 26) ? 1 : 0;
  EXPECT_GT(dark, 20);
}

// The float64 reference's shadows are the exact geometric ones (a ray towards the light against
// every triangle). Hand derivation for this scene: the light travels straight down, so the floor
// under the box's footprint [-0.5, 0.5]^2 is in shadow; the camera at (0, 4, 6) looks at the
// origin, which lands on the centre of the image, and sees it past the box (the eye ray to the
// origin crosses the box's height y in [1, 2] at z >= 1.5, outside the box's z <= 0.5). So the
// reference's centre pixel is ambient only (0.1) with shadows and fully lit (0.1 + N.L = 1.1,
// clamped to 1) without; and the model's shadow map agrees with the reference to within its
// edge pixels (PSNR well above what a reference without shadows scores).
TEST(Shadows, ReferenceCastsTheExactShadow) {
  auto scene = [](bool shadows) {
    return parse_scene(std::string(R"({"camera": {"eye": [0, 4, 6], "target": [0, 0, 0]},
    "projection": {"type": "perspective", "fovy_deg": 45, "near": 1, "far": 30},
    "framebuffer": {"width": 96, "height": 72},
    "ambient": [0.1, 0.1, 0.1],
    "lights": [{"type": "directional", "direction": [0, -1, 0], "casts_shadows": )") +
                           (shadows ? R"(true, "shadow": {"size": 256})" : "false") + R"(}],
    "objects": [
      {"name": "floor", "type": "grid", "transform": {"scale": 3}, "shading": "phong"},
      {"name": "box", "type": "cube", "transform": {"translate": [0, 1.5, 0], "scale": 0.5}, "shading": "phong"}]})",
                       "shadow.json");
  };
  const Scene lit = scene(false), shadowed = scene(true);
  const ReferenceImage ref_lit = render_reference(lit), ref_sh = render_reference(shadowed);
  const std::size_t c = ref_sh.index(48, 36);
  EXPECT_NEAR(ref_sh.rgba[c][0], 0.1, 1e-6);
  EXPECT_NEAR(ref_lit.rgba[c][0], 1.0, 1e-6);
  const EffectsResult r = render_effects(shadowed);
  const CompareReport with = compare(r.main.fb, ref_sh, shadowed);
  const CompareReport without = compare(r.main.fb, ref_lit, shadowed);
  ASSERT_TRUE(with.psnr_db.has_value());
  ASSERT_TRUE(without.psnr_db.has_value());
  EXPECT_GT(*with.psnr_db, 30.0);
  EXPECT_GT(*with.psnr_db, *without.psnr_db + 10.0);
}

// The point light's cube shadow map against the reference's exact visibility. Hand derivation as
// above with the light at (0, 4, 0), no attenuation: the segment from the floor's origin to the
// light crosses the box [-0.5, 0.5] x [1, 2] x [-0.5, 0.5], so the centre pixel is ambient only
// (0.1) with shadows and 0.1 + N.L = 1.1 -> 1 without. The shadow lies under the -y face of the
// cube, the floor's far parts on the four side faces (every face is looked up).
TEST(Shadows, PointLightCubeMatchesTheExactShadow) {
  auto scene = [](bool shadows, bool pcf) {
    return parse_scene(std::string(R"({"camera": {"eye": [0, 4, 6], "target": [0, 0, 0]},
    "projection": {"type": "perspective", "fovy_deg": 45, "near": 1, "far": 30},
    "framebuffer": {"width": 96, "height": 72},
    "ambient": [0.1, 0.1, 0.1],
    "lights": [{"type": "point", "position": [0, 4, 0], "attenuation": "none", "casts_shadows": )") +
                           (shadows ? std::string(R"(true, "shadow": {"size": 256, "pcf": )") +
                                          (pcf ? "true" : "false") + "}"
                                    : std::string("false")) +
                           R"(}],
    "objects": [
      {"name": "floor", "type": "grid", "transform": {"scale": 6}, "shading": "phong"},
      {"name": "box", "type": "cube", "transform": {"translate": [0, 1.5, 0], "scale": 0.5}, "shading": "phong"}]})",
                       "point-shadow.json");
  };
  const Scene lit = scene(false, false);
  const ReferenceImage ref_lit = render_reference(lit);
  for (bool pcf : {false, true}) {
    const Scene shadowed = scene(true, pcf);
    const ReferenceImage ref_sh = render_reference(shadowed);
    const std::size_t c = ref_sh.index(48, 36);
    EXPECT_NEAR(ref_sh.rgba[c][0], 0.1, 1e-6);
    EXPECT_NEAR(ref_lit.rgba[c][0], 1.0, 1e-6);
    const EffectsResult r = render_effects(shadowed);
    EXPECT_EQ(r.composition.shadow_cubes, 1);
    EXPECT_EQ(r.effects.shadow_pass_stats.size(), 6u);
    EXPECT_EQ(r.effects.shadow.outside, 0u);
    EXPECT_GT(r.effects.shadow.shadowed, 0u);
    const CompareReport with = compare(r.main.fb, ref_sh, shadowed);
    const CompareReport without = compare(r.main.fb, ref_lit, shadowed);
    ASSERT_TRUE(with.psnr_db.has_value());
    ASSERT_TRUE(without.psnr_db.has_value());
    EXPECT_GT(*with.psnr_db, 30.0) << "pcf " << pcf;
    EXPECT_GT(*with.psnr_db, *without.psnr_db + 10.0) << "pcf " << pcf;
  }
}

TEST(BadInput, MaterialsAndLightsNameTheKey) {
  auto err = [](const std::string& body) {
    try {
      parse_scene(scene_text(body), "bad.json");
    } catch (const ConfigError& e) {
      return std::make_pair(e.path(), std::string(e.what()));
    }
    return std::make_pair(std::string("<none>"), std::string());
  };
  auto [p1, m1] = err(R"("objects": [{"type": "cube", "material": {"shininess": -1}}])");
  EXPECT_EQ(p1, "objects[0].material.shininess");
  EXPECT_NE(m1.find("must not be negative"), std::string::npos) << m1;
  auto [p2, m2] =
      err(R"("objects": [{"type": "cube", "material": {"texture": {"file": "nope.png"}}}])");
  EXPECT_EQ(p2, "objects[0].material.texture.file");
  EXPECT_NE(m2.find("nope.png"), std::string::npos) << m2;
  auto [p3, m3] = err(R"("lights": [{"type": "point", "colour": [1, 1, 1]}], "objects": [])");
  EXPECT_EQ(p3, "lights[0].colour");
  auto [p4, m4] = err(
      R"("lights": [{"type": "point", "casts_shadows": true, "shadow": {"near": 0.1}}], "objects": [])");
  EXPECT_EQ(p4, "lights[0].shadow.near");
  EXPECT_NE(m4.find("both 'near' and 'far'"), std::string::npos) << m4;
  auto [p4b, m4b] = err(
      R"("lights": [{"type": "spot", "casts_shadows": true, "shadow": {"near": 0.1}}], "objects": [])");
  EXPECT_EQ(p4b, "lights[0].shadow.near");  // a spot light's map has no near/far key
  auto [p4c, m4c] = err(
      R"("lights": [{"type": "point", "casts_shadows": true, "shadow": {"size": 3}}], "objects": [])");
  EXPECT_EQ(p4c, "lights[0].shadow.size");
  auto [p4d, m4d] = err(
      R"("lights": [{"type": "point", "casts_shadows": true, "shadow": {"near": 2, "far": 1}}], "objects": [])");
  EXPECT_EQ(p4d, "lights[0].shadow.far");
  auto [p5, m5] = err(R"("objects": [{"type": "cube", "material": "missing"}])");
  EXPECT_EQ(p5, "objects[0].material");
  EXPECT_NE(m5.find("no material named 'missing'"), std::string::npos) << m5;
  auto [p6, m6] = err(R"("light": {}, "lights": [], "objects": [])");
  EXPECT_EQ(p6, "lights");
  auto [p7, m7] = err(R"("materials": {"m": {"kd": [1, 2, 0]}}, "objects": [])");
  EXPECT_EQ(p7, "materials.m.kd[1]");
  auto [p8, m8] = err(R"("precision": {"texture": {"subtexel_bits": 40}}, "objects": [])");
  EXPECT_EQ(p8, "precision.texture.subtexel_bits");
  auto [p9, m9] = err(
      R"("objects": [{"type": "cube", "material": {"texture": {"pattern": "checker", "size": 100}}}])");
  EXPECT_EQ(p9, "objects[0].material.texture.size");
}

TEST(BadInput, TextureFileWithWrongContentNamesKeyAndFile) {
  const std::string dir = ::testing::TempDir();
  const std::string f = dir + "/not_an_image.png";
  {
    std::FILE* fp = std::fopen(f.c_str(), "wb");
    std::fputs("not a png", fp);
    std::fclose(fp);
  }
  const Scene s =
      parse_scene(scene_text(R"("objects": [{"type": "cube", "material": {"texture": {"file": ")" +
                             f + "\"}}}]"),
                  "bad.json");
  try {
    render_effects(s);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "objects[0].material.texture");
    EXPECT_NE(std::string(e.what()).find("not_an_image.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fxr
