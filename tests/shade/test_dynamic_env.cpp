// Dynamic environment maps (docs/effects.md "Dynamic environment maps"): the six colour passes
// from the reflecting object's centre. Oracle: the scene's geometry itself — unlit coloured
// quads placed on the six axes around the point, each filling the middle of one face, so the
// texel the texture unit's own face table (cube_face_coords) reads for a direction towards a
// quad must hold that quad's colour, and the reflecting object (which would cover every face
// from inside) must not appear in its own cube.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "fxr/reference/compare.hpp"
#include "fxr/reference/reference.hpp"
#include "fxr/shade/render.hpp"
#include "fxr/timing/trace.hpp"

namespace fxr {
namespace {

// Six unlit quads at distance 3 from `c` on the six axes (+x red, -x green, +y blue, -y yellow,
// +z magenta, -z cyan), 2 x 2 each, and a sphere of radius 1 around c that reflects them.
std::string six_quads(const std::string& center, const std::string& dyn_extra = "") {
  const char* quads[6] = {
      R"({"type": "plane", "transform": {"translate": [3, 0, 0], "rotate_deg": [0, -90, 0]}, "color": [1, 0, 0]})",
      R"({"type": "plane", "transform": {"translate": [-3, 0, 0], "rotate_deg": [0, 90, 0]}, "color": [0, 1, 0]})",
      R"({"type": "plane", "transform": {"translate": [0, 3, 0], "rotate_deg": [90, 0, 0]}, "color": [0, 0, 1]})",
      R"({"type": "plane", "transform": {"translate": [0, -3, 0], "rotate_deg": [-90, 0, 0]}, "color": [1, 1, 0]})",
      R"({"type": "plane", "transform": {"translate": [0, 0, 3], "rotate_deg": [0, 180, 0]}, "color": [1, 0, 1]})",
      R"({"type": "plane", "transform": {"translate": [0, 0, -3]}, "color": [0, 1, 1]})"};
  std::string objs;
  for (const char* q : quads)
    objs += std::string(q) + ",\n";
  return R"({"camera": {"eye": [0, 0, 8], "target": [0, 0, 0]},
    "framebuffer": {"width": 64, "height": 64},
    "clear": {"color": [0, 0, 0, 1]},
    "objects": [)" +
         objs +
         R"({"name": "ball", "type": "sphere", "shading": "phong", "transform": {"translate": )" +
         center + R"(},
       "material": {"reflectivity": 1, "environment_map": {"dynamic": {)" +
         dyn_extra + R"(}, "size": 32, "filter": "nearest"}}}]})";
}

Texel at(const CubeMap& c, const glm::dvec3& d) {
  const TexturePrecision tp;
  const CubeCoord cc = cube_face_coords(float(d.x), float(d.y), float(d.z), tp);
  const Texture& t = c.faces[std::size_t(cc.face)];
  const int x = int(std::ldexp(double(cc.s), -tp.coord_frac_bits) * t.width());
  const int y = int(std::ldexp(double(cc.t), -tp.coord_frac_bits) * t.height());
  return t.texel(0, std::min(x, t.width() - 1), std::min(y, t.height() - 1));
}

TEST(DynamicEnvironment, FacesHoldWhatLiesInTheirDirection) {
  const Scene s = parse_scene(six_quads("[0, 0, 0]"), "dyn.json");
  const EffectsResult r = render_effects(s);
  EXPECT_EQ(r.composition.environment_cubes, 1);
  ASSERT_EQ(r.environment_cubes.size(), 1u);
  ASSERT_EQ(r.effects.environment_pass_pipeline.size(), 6u);
  const CubeMap& c = *r.environment_cubes[0];
  EXPECT_EQ(c.faces[0].width(), 32);
  const std::array<std::array<int, 3>, 6> want = {
      {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 0}, {255, 0, 255}, {0, 255, 255}}};
  const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    // The face centre and two off-centre directions, all inside the quad (offsets <= 0.2 of the
    // axis, the quad spans tan 1/3): a face in the wrong slot reads another quad's colour (the
    // orientation within a face is the next test's).
    for (const glm::dvec3& off :
         {glm::dvec3(0), glm::dvec3(0.2, 0.1, 0.15), glm::dvec3(-0.2, 0.1, -0.1)}) {
      glm::dvec3 d = axes[f] + off - axes[f] * glm::dot(off, axes[f]);
      const Texel t = at(c, d);
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(int(t[std::size_t(k)]), want[std::size_t(f)][std::size_t(k)]) << "face " << f;
    }
  }
  // Towards a face's corner (tan 45°, beyond the 2 x 2 quads at distance 3): the clear colour,
  // not the ball (excluded from its own cube) and not a quad.
  const Texel corner = at(c, {0.9, 0.95, 1.0});
  EXPECT_EQ(int(corner[0]) + int(corner[1]) + int(corner[2]), 0);
}

// The orientation within a face: a small white marker beside the +z quad's centre, towards +x
// and +y, must be read back by the texture unit in that direction (a mirrored or flipped face
// reads it at the opposite one).
TEST(DynamicEnvironment, FaceOrientationMatchesTheTextureUnit) {
  std::string text = six_quads("[0, 0, 0]");
  const std::string marker =
      R"({"type": "plane", "transform": {"translate": [0.5, 0.4, 2.9], "rotate_deg": [0, 180, 0], "scale": 0.15}, "color": [1, 1, 1]},
)";
  text.insert(text.find(R"({"name": "ball")"), marker);
  const EffectsResult r = render_effects(parse_scene(text, "dyn.json"));
  const CubeMap& c = *r.environment_cubes[0];
  const Texel on = at(c, {0.5, 0.4, 2.9}), mirrored_x = at(c, {-0.5, 0.4, 2.9}),
              mirrored_y = at(c, {0.5, -0.4, 2.9});
  EXPECT_EQ(int(on[0]) + int(on[1]) + int(on[2]), 3 * 255);
  EXPECT_EQ(int(mirrored_x[1]), 0);  // magenta: the +z quad
  EXPECT_EQ(int(mirrored_y[1]), 0);
}

TEST(DynamicEnvironment, CentreIsTheObjectsOrTheGivenPoint) {
  // Moved to (0, 0, 1) with its default centre, the cube is rendered from there: the +z quad at
  // distance 2 subtends more of the face (tan = 1/2), so a direction at tan 0.45 still sees it.
  const EffectsResult a = render_effects(parse_scene(six_quads("[0, 0, 1]"), "dyn.json"));
  const Texel ta = at(*a.environment_cubes[0], {0.45, 0, 1});
  EXPECT_EQ(int(ta[0]), 255);
  EXPECT_EQ(int(ta[1]), 0);
  // The same ball with "center": [0, 0, 0]: tan 0.45 is beyond the quad (tan 1/3): clear.
  const EffectsResult b =
      render_effects(parse_scene(six_quads("[0, 0, 1]", R"("center": [0, 0, 0])"), "dyn.json"));
  const Texel tb = at(*b.environment_cubes[0], {0.45, 0, 1});
  EXPECT_EQ(int(tb[0]) + int(tb[1]) + int(tb[2]), 0);
}

TEST(DynamicEnvironment, UnusedDynamicCubeCostsNothing) {
  // Declared in a material nobody uses: no passes, no cube.
  const Scene s = parse_scene(
      R"({"materials": {"mirror": {"environment_map": {"dynamic": {}}}},
          "objects": [{"type": "cube", "shading": "phong"}]})",
      "dyn.json");
  const EffectsResult r = render_effects(s);
  EXPECT_EQ(r.composition.environment_cubes, 0);
  EXPECT_EQ(r.composition.passes(), std::vector<std::string>{"main"});
  EXPECT_TRUE(r.environment_cubes.empty());
}

// Only what is sampled gets passes: an object that samples no environment map adds no
// environment cube pass, whether the scene declares a dynamic material nobody uses or another
// object reflects one. The frame with the unused declaration is the frame without it, counter
// for counter, and what `fxraster info` lists (compose(...).passes()) agrees.
TEST(DynamicEnvironment, ObjectsThatSampleNoEnvironmentMapAddNoCubePasses) {
  const std::string objects =
      R"("objects": [{"type": "grid", "transform": {"translate": [0, -1, 0], "scale": 3}},
                     {"type": "cube", "shading": "phong", "material": {"ks": [0.5, 0.5, 0.5]}})";
  const std::string camera =
      R"("camera": {"eye": [0, 2, 5], "target": [0, 0, 0]}, "framebuffer": {"width": 64, "height": 48},
         "lights": [{"type": "directional", "direction": [-0.3, -1, -0.5]}],)";
  const Scene declared = parse_scene(
      "{" + camera +
          R"("materials": {"mirror": {"environment_map": {"dynamic": {}, "size": 16}}},)" +
          objects + "]}",
      "declared.json");
  const Scene absent = parse_scene("{" + camera + objects + "]}", "absent.json");
  for (const Scene* sc : {&declared, &absent})
    EXPECT_EQ(compose(*sc).passes(), std::vector<std::string>{"main"});
  const EffectsResult a = render_effects(declared), b = render_effects(absent);
  EXPECT_EQ(a.composition.environment_cubes, 0);
  EXPECT_TRUE(a.environment_cubes.empty());
  EXPECT_TRUE(a.effects.environment_pass_pipeline.empty());
  EXPECT_EQ(a.effects.environment_fragments, 0u);
  EXPECT_EQ(a.effects.environment.samples, 0u);
  EXPECT_EQ(a.effects.cube_maps_loaded, 0u);
  EXPECT_EQ(a.main.fb.color, b.main.fb.color);
  EXPECT_EQ(a.main.fb.depth.data(), b.main.fb.depth.data());
  EXPECT_EQ(a.main.stats.setup.triangles_in, b.main.stats.setup.triangles_in);
  EXPECT_EQ(a.main.stats.raster.fragments, b.main.stats.raster.fragments);
  EXPECT_EQ(a.main.stats.depth.passed, b.main.stats.depth.passed);
  EXPECT_EQ(a.effects.programs, b.effects.programs);
  // A third object that does reflect a dynamic map: one cube, six passes, not one per object.
  const Scene one =
      parse_scene("{" + camera + objects +
                      R"(, {"type": "sphere", "transform": {"translate": [1.5, 0, 0], "scale": 0.5},
                "shading": "phong", "material": {"environment_map": {"dynamic": {}, "size": 16}}}]})",
                  "one.json");
  const EffectsResult c = render_effects(one);
  EXPECT_EQ(c.composition.environment_cubes, 1);
  EXPECT_EQ(c.environment_cubes.size(), 1u);
  EXPECT_EQ(c.effects.environment_pass_pipeline.size(), 6u);
  EXPECT_EQ(compose(one).passes().size(), 7u);
  EXPECT_GT(c.effects.environment_fragments, 0u);
}

// `"seamless": true` reaches a dynamic map's sampler (render.cpp copies it for every cube
// source). A mirror ball inside a closed room of six differently coloured unlit walls, each
// wall exactly one face of the cube: bilinear footprints at a face edge read the neighbouring
// wall's colour only when seamless, so the frame changes, and only at the pixels that reflect
// directions near a face edge (a minority of the ball); "seamless": false is the default.
TEST(DynamicEnvironment, SeamlessReachesDynamicMaps) {
  auto scene = [](const std::string& seamless) {
    const char* walls[6] = {
        R"({"type": "plane", "transform": {"translate": [3, 0, 0], "rotate_deg": [0, -90, 0], "scale": 3}, "color": [1, 0, 0]})",
        R"({"type": "plane", "transform": {"translate": [-3, 0, 0], "rotate_deg": [0, 90, 0], "scale": 3}, "color": [0, 1, 0]})",
        R"({"type": "plane", "transform": {"translate": [0, 3, 0], "rotate_deg": [90, 0, 0], "scale": 3}, "color": [0, 0, 1]})",
        R"({"type": "plane", "transform": {"translate": [0, -3, 0], "rotate_deg": [-90, 0, 0], "scale": 3}, "color": [1, 1, 0]})",
        R"({"type": "plane", "transform": {"translate": [0, 0, 3], "rotate_deg": [0, 180, 0], "scale": 3}, "color": [1, 0, 1]})",
        R"({"type": "plane", "transform": {"translate": [0, 0, -3], "scale": 3}, "color": [0, 1, 1]})"};
    std::string objs;
    for (const char* w : walls)
      objs += std::string(w) + ",\n";
    return parse_scene(
        R"({"camera": {"eye": [0.3, 0.5, 2.5], "target": [0, 0, 0]},
            "projection": {"type": "perspective", "fovy_deg": 60, "near": 0.5, "far": 20},
            "framebuffer": {"width": 96, "height": 96}, "clear": {"color": [0, 0, 0, 1]},
            "raster": {"cull": "none"}, "objects": [)" +
            objs +
            R"({"name": "ball", "type": "sphere", "slices": 48, "stacks": 24, "shading": "phong",
                "material": {"reflectivity": 1, "environment_map": {"dynamic": {}, "size": 8)" +
            seamless + "}}}]}",
        "seamless.json");
  };
  const EffectsResult def = render_effects(scene("")),
                      off = render_effects(scene(R"(, "seamless": false)")),
                      on = render_effects(scene(R"(, "seamless": true)"));
  EXPECT_EQ(def.main.fb.color, off.main.fb.color);
  ASSERT_EQ(on.main.fb.color.size(), off.main.fb.color.size());
  // The cubes themselves are the same (seamless is a sampling mode, not a rendering one).
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x)
        ASSERT_EQ(on.environment_cubes[0]->faces[std::size_t(f)].texel(0, x, y),
                  off.environment_cubes[0]->faces[std::size_t(f)].texel(0, x, y));
  std::size_t differ = 0;
  for (std::size_t i = 0; i < on.main.fb.color.size(); ++i)
    if (on.main.fb.color[i] != off.main.fb.color[i]) ++differ;
  const std::uint64_t ball = on.effects.environment_fragments;
  EXPECT_GT(differ, 0u);
  EXPECT_LT(double(differ), 0.5 * double(ball)) << differ << " of " << ball;
  std::printf("seamless on vs off: %zu of %llu reflecting pixels differ\n", differ,
              (unsigned long long)ball);
}

// Every pass of a recorded frame has its own framebuffer surfaces, and a texture tap never lands
// on another pass's framebuffer. The recorder keys surfaces by their storage's address, and the
// six faces render into framebuffers that are freed between faces, so the allocator may hand
// the next face the same address: before the fix, the second face's depth and colour were
// recorded as the first face's surfaces, and a frame's cycles depended on what the process had
// allocated before (fx-dynamic-env at D16: 168 730 cycles alone, 168 709 as the third of three
// renders). Oracle: the names the passes give their surfaces.
TEST(DynamicEnvironment, EveryPassRecordsItsOwnFramebufferSurfaces) {
  for (const char* format : {"d16", "d24"}) {
    std::string text = six_quads("[0, 0, 0]");
    text.insert(1, std::string(R"("precision": {"depth_format": ")") + format + R"("}, )");
    const Scene s = parse_scene(text, "dyn.json");
    for (int run = 0; run < 3; ++run) {
      timing::WorkRecorder rec;
      render_effects(s, &rec);
      const timing::WorkTrace& t = rec.trace();
      ASSERT_EQ(t.passes.size(), 7u);
      for (const timing::PassTrace& p : t.passes) {
        ASSERT_GE(p.depth_surface, 0) << p.name;
        EXPECT_EQ(t.surfaces[std::size_t(p.depth_surface)].name, p.name + " depth")
            << format << " run " << run;
        ASSERT_GE(p.color_surface, 0) << p.name;
        EXPECT_EQ(t.surfaces[std::size_t(p.color_surface)].name, p.name + " color")
            << format << " run " << run;
        for (const timing::TexelTap& tap : p.taps)
          ASSERT_EQ(t.surfaces[tap.surface].kind, timing::SurfaceKind::Texture)
              << p.name << ": a tap on '" << t.surfaces[tap.surface].name << "'";
      }
    }
  }
}

TEST(DynamicEnvironment, PassesAreNamedAndBadKeysRefused) {
  const Composition c = compose(parse_scene(six_quads("[0, 0, 0]"), "dyn.json"));
  EXPECT_EQ(c.passes(),
            (std::vector<std::string>{"environment_cube[0]+x", "environment_cube[0]-x",
                                      "environment_cube[0]+y", "environment_cube[0]-y",
                                      "environment_cube[0]+z", "environment_cube[0]-z", "main"}));
  auto path = [](const std::string& text) {
    try {
      parse_scene(text, "bad.json");
    } catch (const ConfigError& e) {
      return e.path();
    }
    return std::string("<none>");
  };
  EXPECT_EQ(path(six_quads("[0, 0, 0]", R"("centre": [0, 0, 0])")),
            "objects[6].material.environment_map.dynamic.centre");
  EXPECT_EQ(path(six_quads("[0, 0, 0]", R"("near": 1)")),
            "objects[6].material.environment_map.dynamic.near");
  EXPECT_EQ(path(six_quads("[0, 0, 0]", R"("near": 2, "far": 1)")),
            "objects[6].material.environment_map.dynamic.far");
  EXPECT_EQ(path(R"({"objects": [{"type": "cube", "material": {"skybox": true,
                "environment_map": {"dynamic": {}}}}]})"),
            "objects[0].material.skybox");
  EXPECT_EQ(path(R"({"objects": [{"type": "cube", "material":
                {"environment_map": {"dynamic": {}, "size": 24}}}]})"),
            "objects[0].material.environment_map.size");
}

}  // namespace
}  // namespace fxr

namespace fxr {
namespace {

// The float64 reference casts the reflection ray into the scene. Hand derivation: a unit mirror
// ball at the origin seen from (0, 0, 3); the centre pixel sees its point (0, 0, 1) with N = V =
// +z, so R = +z, which hits the red unlit quad at z = 5 (half side 3, behind the camera, facing
// the ball): exactly red in the reference, and red in the model (the cube's +z face).
TEST(DynamicEnvironment, ReferenceRayCastsTheReflection) {
  const Scene s = parse_scene(R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0]},
    "projection": {"type": "perspective", "fovy_deg": 60, "near": 0.5, "far": 20},
    "framebuffer": {"width": 64, "height": 64}, "clear": {"color": [0, 0, 0, 1]},
    "objects": [
      {"type": "plane", "transform": {"translate": [0, 0, 5], "rotate_deg": [0, 180, 0], "scale": 3}, "color": [1, 0, 0]},
      {"type": "plane", "transform": {"translate": [0, -2, 0], "rotate_deg": [-90, 0, 0], "scale": 6}, "color": [0, 0.5, 1]},
      {"name": "ball", "type": "sphere", "slices": 48, "stacks": 24, "shading": "phong",
       "material": {"reflectivity": 1, "environment_map": {"dynamic": {}, "size": 64}}}]})",
                              "dyn-ref.json");
  const ReferenceImage ref = render_reference(s);
  const std::size_t c = ref.index(32, 32);
  EXPECT_NEAR(ref.rgba[c][0], 1.0, 1e-9);
  EXPECT_NEAR(ref.rgba[c][1], 0.0, 1e-9);
  EXPECT_NEAR(ref.rgba[c][2], 0.0, 1e-9);
  const EffectsResult r = render_effects(s);
  const auto& px = r.main.fb.color[std::size_t(32) * 64 + 32];
  EXPECT_EQ(int(px[0]), 255);
  EXPECT_EQ(int(px[1]), 0);
  const CompareReport rep = compare(r.main.fb, ref, s);
  ASSERT_TRUE(rep.psnr_db.has_value());
  EXPECT_GT(*rep.psnr_db, 20.0);
  std::printf("dynamic environment vs ray-cast reference: PSNR %.2f dB\n", *rep.psnr_db);
}

}  // namespace
}  // namespace fxr
