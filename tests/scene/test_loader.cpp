// Tests of the strict scene loader: every error names the file, the key path and the line of
// the key (lines counted by hand in the literals below), --set overrides, defaults, a scene that
// uses every key, and the scenes shipped in scenes/.
#include <gtest/gtest.h>

#include <filesystem>

#include "fxr/scene/scene.hpp"
#include "scene_test_util.hpp"

namespace fxr {
namespace {

using test::load_error;
using test::TempDir;

// The message names the file, the key path and the line.
void expect_error(const std::string& msg, const std::string& path, int line,
                  const std::string& detail) {
  SCOPED_TRACE(msg);
  ASSERT_FALSE(msg.empty()) << "expected a ConfigError";
  EXPECT_NE(msg.find("scene.json"), std::string::npos);
  EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << "path first: " << path;
  EXPECT_NE(msg.find("line " + std::to_string(line) + ")"), std::string::npos) << "line " << line;
  EXPECT_NE(msg.find(detail), std::string::npos) << detail;
}

TEST(SceneErrors, UnknownTopLevelKey) {
  TempDir d;
  expect_error(load_error(d, R"({
  "camera": {"eye": [0, 0, 5]},
  "objets": [],
  "objects": []
})"),
               "objets", 3, "unknown key 'objets'");
}

TEST(SceneErrors, UnknownNestedKeyListsTheKnownOnes) {
  TempDir d;
  const std::string msg = load_error(d, R"({
  "objects": [
    {"type": "cube"},
    {"type": "sphere", "slices": 8},
    {"type": "cube",
     "transform": {"scal": 2}}
  ]
})");
  expect_error(msg, "objects[2].transform.scal", 6, "unknown key 'scal'");
  EXPECT_NE(msg.find("translate, rotate_deg, scale"), std::string::npos) << msg;
}

TEST(SceneErrors, WrongType) {
  TempDir d;
  expect_error(load_error(d, R"({
  "framebuffer": {
    "width": "640", "height": 480
  },
  "objects": []
})"),
               "framebuffer.width", 3, "expected an integer, got \"640\" (string)");
}

TEST(SceneErrors, IntegerGivenAsFloat) {
  TempDir d;
  expect_error(load_error(d, R"({"objects": [],
  "precision": {"subpixel_bits": 8.0}})"),
               "precision.subpixel_bits", 2, "expected an integer");
}

TEST(SceneErrors, ZeroScale) {
  TempDir d;
  expect_error(load_error(d, R"({
  "objects": [
    {"type": "cube", "transform": {
      "translate": [0, 0, 0],
      "scale": [1, 0, 1]}}
  ]
})"),
               "objects[0].transform.scale", 5, "must not be 0");
}

TEST(SceneErrors, ScaleOfTheWrongShape) {
  TempDir d;
  expect_error(load_error(d, R"({"objects": [
  {"type": "cube", "transform": {"scale": [1, 2]}}]})"),
               "objects[0].transform.scale", 2, "expected an array of 3 numbers");
}

TEST(SceneErrors, FieldOfViewOutOfRange) {
  TempDir d;
  expect_error(load_error(d, R"({
  "projection": {"type": "perspective",
                 "fovy_deg": 200},
  "objects": []
})"),
               "projection.fovy_deg", 3, "value 200 is out of range (0, 180)");
}

TEST(SceneErrors, UnknownEnumValueListsTheNames) {
  TempDir d;
  expect_error(load_error(d, R"({
  "objects": [],
  "raster": {
    "cull": "sideways"
  }
})"),
               "raster.cull", 4, "unknown value 'sideways'; expected one of: none, back, front");
  expect_error(load_error(d, R"({
  "objects": [],
  "precision": {"tie_rule": "top-left"}
})"),
               "precision.tie_rule", 3, "top_left, top_left_yup, bottom_right");
  expect_error(load_error(d, R"({"objects": [],
  "precision": {"snap_rounding": "nearest"}
})"),
               "precision.snap_rounding", 2, "trn, trn_zero, rnd, rnd_zero");
}

TEST(SceneErrors, JsonSyntaxErrorGivesTheLine) {
  TempDir d;
  const std::string msg = load_error(d, R"({
  "camera": {"eye": [0, 0, 5]}
  "objects": []
})");
  EXPECT_NE(msg.find("scene.json, line 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("syntax error"), std::string::npos) << msg;
  const std::string big = load_error(d, R"({"objects": [],
  "camera": {"eye": [1e999, 0, 0]}})");
  EXPECT_NE(big.find("scene.json, line 2: JSON number overflow"), std::string::npos) << big;
}

TEST(SceneErrors, ViewportOutsideTheFramebuffer) {
  TempDir d;
  expect_error(load_error(d, R"({
  "framebuffer": {"width": 640, "height": 480},
  "viewport": {"x": 10, "y": 0,
               "width": 640, "height": 480},
  "objects": []
})"),
               "viewport.width", 4, "out of range [1, 630]: it must lie inside the framebuffer");
  expect_error(load_error(d, R"({
  "scissor": {"x": -1, "y": 0, "width": 4, "height": 4},
  "objects": []
})"),
               "scissor.x", 2, "out of range [0, 640]");
}

TEST(SceneErrors, FramebufferBeyondMaxViewportBits) {
  TempDir d;
  expect_error(load_error(d, R"({
  "precision": {"max_viewport_bits": 8},
  "framebuffer": {"width": 256,
                  "height": 257},
  "objects": []
})"),
               "framebuffer.height", 4,
               "out of range [1, 256] (at most 2^precision.max_viewport_bits");
}

TEST(SceneErrors, PerspectiveNearMustBePositive) {
  TempDir d;
  expect_error(load_error(d, R"({
  "projection": {"type": "perspective",
    "near": 0, "far": 10},
  "objects": []
})"),
               "projection.near", 3, "must be positive");
  expect_error(load_error(d, R"({
  "projection": {"type": "frustum", "left": -1, "right": 1, "bottom": -1, "top": 1,
    "near": -1, "far": 10},
  "objects": []
})"),
               "projection.near", 3, "must be positive for a frustum projection");
}

TEST(SceneErrors, FarMustExceedNear) {
  TempDir d;
  expect_error(load_error(d, R"({
  "projection": {"type": "ortho", "left": -1, "right": 1, "bottom": -1, "top": 1,
    "near": 5,
    "far": 5},
  "objects": []
})"),
               "projection.far", 4, "must be greater than projection.near");
}

TEST(SceneErrors, FrustumNeedsAllBounds) {
  TempDir d;
  expect_error(load_error(d, R"({
  "projection": {"type": "frustum", "left": -1, "right": 1, "top": 1, "near": 1, "far": 2},
  "objects": []
})"),
               "projection.bottom", 2, "required key 'bottom' is missing");
  // fovy_deg is a perspective key, not a frustum one.
  expect_error(load_error(d, R"({
  "projection": {"type": "frustum", "left": -1, "right": 1, "bottom": -1, "top": 1, "near": 1,
    "far": 2, "fovy_deg": 40},
  "objects": []
})"),
               "projection.fovy_deg", 3, "the keys of a frustum projection are");
}

TEST(SceneErrors, PrecisionBudgetRefusedAtLoad) {
  TempDir d;
  expect_error(load_error(d, R"({
  "objects": [],
  "precision": {
    "subpixel_bits": 17
  }
})"),
               "precision.subpixel_bits", 4, "value 17 is out of range [0, 16]");
  // No accumulator fits: 16 subpixel bits and a 2^20 guard band need more than 64 bits.
  expect_error(load_error(d, R"({
  "objects": [],
  "precision": {"subpixel_bits": 16,
                "guard_band_bits": 20}
})"),
               "precision.subpixel_bits", 3, "the widest supported accumulator is 64 bits");
  expect_error(load_error(d, R"({
  "objects": [],
  "precision": {"tile_levels": [64,
                                48]}
})"),
               "precision.tile_levels[1]", 4, "must be a power of two");
}

TEST(SceneErrors, MissingRequiredKeys) {
  TempDir d;
  expect_error(load_error(d, R"({
  "objects": [
    {"type": "cube"},
    {"name": "no type"}
  ]
})"),
               "objects[1].type", 4, "required key 'type' is missing");
  const std::string msg = load_error(d, R"({"camera": {}})");
  EXPECT_NE(msg.find("objects: required key 'objects' is missing (" +
                     (d.path() / "scene.json").string() + ", line 1)"),
            std::string::npos)
      << msg;
}

TEST(SceneErrors, DuplicateKey) {
  TempDir d;
  expect_error(load_error(d, R"({
  "objects": [],
  "camera": {"eye": [0, 0, 5],
             "eye": [0, 0, 6]}
})"),
               "camera.eye", 4, "duplicate key 'eye'");
}

TEST(SceneErrors, VertexColourCountMustMatchTheMesh) {
  TempDir d;
  expect_error(load_error(d, R"({
  "objects": [
    {"type": "quad",
     "vertex_colors": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}
  ]
})"),
               "objects[0].vertex_colors", 4, "expected an array of 4 colours");
  expect_error(load_error(d, R"({
  "objects": [
    {"type": "quad",
     "vertex_colors": [[1, 0, 0], [0, 1, 0], [0, 0, 1],
                       [0, 0, 2]]}
  ]
})"),
               "objects[0].vertex_colors[3][2]", 5, "value 2 is out of range [0, 1]");
}

TEST(SceneErrors, ObjFileMissingNamesTheFile) {
  TempDir d;
  const std::string msg = load_error(d, R"({
  "objects": [
    {"type": "obj",
     "file": "meshes/missing.obj"}
  ]
})");
  expect_error(msg, "objects[0].file", 4, "meshes/missing.obj' does not exist");
  // Relative to the scene file's directory.
  EXPECT_NE(msg.find((d.path() / "meshes/missing.obj").string()), std::string::npos) << msg;
}

TEST(SceneErrors, KeysOfAnotherMeshType) {
  TempDir d;
  expect_error(load_error(d, R"({
  "objects": [
    {"type": "cube", "slices": 8}
  ]
})"),
               "objects[0].slices", 3, "the keys of a cube object are");
  expect_error(load_error(d, R"({
  "objects": [
    {"type": "sphere",
     "slices": 2}
  ]
})"),
               "objects[0].slices", 4, "out of range [3, 1024]");
  expect_error(load_error(d, R"({
  "objects": [
    {"type": "teapot"}
  ]
})"),
               "objects[0].type", 3, "expected one of: plane, quad, cube, sphere, grid, obj");
}

TEST(SceneErrors, CameraUpParallelToTheViewDirection) {
  TempDir d;
  expect_error(load_error(d, R"({
  "camera": {"eye": [0, 5, 0], "target": [0, 0, 0],
             "up": [0, 2, 0]},
  "objects": []
})"),
               "camera.up", 3, "parallel to the view direction");
}

TEST(SceneErrors, ColourOutOfRangeAndNonObjectRoot) {
  TempDir d;
  expect_error(load_error(d, R"({
  "objects": [{"type": "cube", "color": [1, 1.5, 0]}]
})"),
               "objects[0].color[1]", 2, "value 1.5 is out of range [0, 1]");
  const std::string msg = load_error(d, "[1, 2]");
  EXPECT_NE(msg.find("expected an object, got [1,2] (array)"), std::string::npos) << msg;
}

TEST(SceneErrors, DepthRangeAndClear) {
  TempDir d;
  expect_error(load_error(d, R"({
  "objects": [],
  "depth": {"range": [0, 1, 2]}
})"),
               "depth.range", 3, "expected [near, far]");
  expect_error(load_error(d, R"({
  "objects": [],
  "clear": {"color": [0, 0, 0]}
})"),
               "clear.color", 3, "expected an array of 4 numbers");
}

TEST(SceneErrors, UnreadableFile) {
  try {
    load_scene("/nonexistent/dir/scene.json");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scene.json"), std::string::npos);
  }
}

constexpr const char* kSmall = R"({
  "objects": [
    {"type": "cube", "color": [0.5, 0.5, 0.5]},
    {"type": "quad"}
  ]
})";

// A cube map's `seamless` is a boolean (default false); anything else is refused at its path.
TEST(SceneErrors, CubeMapSeamlessIsABoolean) {
  TempDir d;
  expect_error(load_error(d, R"({
  "materials": {"sky": {"skybox": true,
    "environment_map": {"pattern": "sky", "size": 16,
                        "seamless": "yes"}}},
  "objects": [{"type": "cube", "material": "sky"}]
})"),
               "materials.sky.environment_map.seamless", 4, "expected true or false, got \"yes\"");
  expect_error(load_error(d, R"({
  "materials": {"sky": {"skybox": true,
    "environment_map": {"pattern": "sky",
      "seamles": true}}},
  "objects": [{"type": "cube", "material": "sky"}]
})"),
               "materials.sky.environment_map.seamles", 4, "unknown key 'seamles'");
  const std::string path = d.write("scene.json", R"({
  "materials": {"sky": {"skybox": true, "environment_map": {"pattern": "sky", "size": 16}}},
  "objects": [{"type": "cube", "material": "sky"}]})");
  EXPECT_FALSE(load_scene(path).objects[0].material->environment_map->seamless);
  EXPECT_TRUE(load_scene(path, {"materials.sky.environment_map.seamless=true"})
                  .objects[0]
                  .material->environment_map->seamless);
}

TEST(SceneOverrides, SetValuesOfEveryKind) {
  TempDir d;
  const std::string path = d.write("scene.json", kSmall);
  const Scene s = load_scene(
      path, {"precision.subpixel_bits=4", "objects[1].color=[1,0,0]", "raster.cull=back",
             "light.ambient=0.5", "description=two words", "precision.tile_levels=[32,8]"});
  EXPECT_EQ(s.precision.subpixel_bits, 4);
  EXPECT_EQ(s.objects[1].color, glm::dvec4(1, 0, 0, 1));
  EXPECT_EQ(s.cull, CullMode::Back);  // not JSON: taken as the string "back"
  ASSERT_TRUE(s.light.has_value());   // a block the file leaves out is created
  EXPECT_EQ(s.light->ambient, 0.5);
  EXPECT_EQ(s.light->direction, Light{}.direction);
  EXPECT_EQ(s.description, "two words");
  EXPECT_EQ(s.precision.tile_levels, (std::vector<int>{32, 8}));
  // Later overrides win.
  EXPECT_EQ(load_scene(path, {"precision.subpixel_bits=4", "precision.subpixel_bits=6"})
                .precision.subpixel_bits,
            6);
}

TEST(SceneOverrides, ErrorsNameTheOverride) {
  TempDir d;
  auto expect_set_error = [&](const std::string& set, const std::string& path,
                              const std::string& detail) {
    const std::string msg = load_error(d, kSmall, {set});
    SCOPED_TRACE(msg);
    if (!path.empty()) {
      EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << path;
    }
    EXPECT_NE(msg.find(detail), std::string::npos) << detail;
    EXPECT_NE(msg.find("--set " + set), std::string::npos);
  };
  expect_set_error("camera.fov=3", "camera.fov", "unknown key 'fov'");
  expect_set_error("framebuffer.width=10000", "framebuffer.width", "out of range [1, 4096]");
  expect_set_error("precision.tile_levels[1]=5", "precision.tile_levels",
                   "is not in the file; set it whole");
  const std::string msg = load_error(d, R"({"objects": [],
  "precision": {"tile_levels": [64, 16]}})",
                                     {"precision.tile_levels[1]=5"});
  EXPECT_EQ(msg.rfind("precision.tile_levels[1]: tile size 5 must be a power of two", 0), 0u)
      << msg;
  EXPECT_NE(msg.find("--set precision.tile_levels[1]=5)"), std::string::npos) << msg;
  expect_set_error("objects[2].color=[1,1,1]", "objects", "index 2 is out of range");
  expect_set_error("objects[0].color.r=1", "objects[0].color", "is array, not an object");
  expect_set_error("objects[0].shading=toon", "objects[0].shading",
                   "expected one of: flat, gouraud, phong");
  expect_set_error("nonsense", "", "expected KEY=VALUE");
  expect_set_error("a..b=1", "", "malformed key");
}

TEST(SceneDefaults, MinimalScene) {
  const Scene s = parse_scene(R"({"objects": [{"type": "cube"}]})", "inline.json");
  EXPECT_EQ(s.source, "inline.json");
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 480);
  EXPECT_EQ(s.viewport.x0, 0);
  EXPECT_EQ(s.viewport.y0, 0);
  EXPECT_EQ(s.viewport.x1, 640);
  EXPECT_EQ(s.viewport.y1, 480);
  EXPECT_FALSE(s.scissor.has_value());
  EXPECT_FALSE(s.light.has_value());
  EXPECT_EQ(s.projection.kind, Projection::Kind::Perspective);
  EXPECT_EQ(s.projection.fovy_deg, 45);
  EXPECT_EQ(s.projection.aspect, 0);
  EXPECT_EQ(s.projection.near, 0.1);
  EXPECT_EQ(s.projection.far, 100);
  EXPECT_EQ(s.camera.eye, glm::dvec3(0, 0, 5));
  EXPECT_EQ(s.depth_func, DepthFunc::Less);
  EXPECT_TRUE(s.depth_write);
  EXPECT_EQ(s.depth_near, 0.0);
  EXPECT_EQ(s.depth_far, 1.0);
  EXPECT_EQ(s.clear_depth, 1.0);
  EXPECT_EQ(s.cull, CullMode::None);
  EXPECT_TRUE(s.front_ccw);
  EXPECT_EQ(s.viewport_convention, ViewportConvention::GL);
  EXPECT_EQ(s.clip_depth, ClipDepth::NegOneToOne);
  const PrecisionConfig def;
  EXPECT_EQ(s.precision.subpixel_bits, def.subpixel_bits);
  EXPECT_EQ(s.precision.tile_levels, def.tile_levels);
  EXPECT_EQ(s.precision.depth_format, def.depth_format);
  EXPECT_TRUE(s.outputs.color_png);
  EXPECT_FALSE(s.outputs.raw);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].name, "object0");
  EXPECT_EQ(s.objects[0].type, "cube");
  EXPECT_EQ(s.objects[0].shading, Shading::Gouraud);
  EXPECT_EQ(s.objects[0].color, glm::dvec4(1, 1, 1, 1));
  EXPECT_EQ(s.objects[0].model, glm::dmat4(1.0));
  EXPECT_TRUE(s.objects[0].mesh.colors.empty());
}

TEST(SceneDefaults, ViewportFollowsTheFramebuffer) {
  const Scene s = parse_scene(R"({"framebuffer": {"width": 320, "height": 200}, "objects": []})",
                              "inline.json");
  EXPECT_EQ(s.viewport.x1, 320);
  EXPECT_EQ(s.viewport.y1, 200);
}

TEST(SceneParse, EveryKey) {
  const Scene s = parse_scene(R"({
  "description": "all keys",
  "camera": {"eye": [1, 2, 3], "target": [0, 1, 0], "up": [0, 0, 1]},
  "projection": {"type": "perspective", "fovy_deg": 60, "aspect": 1.5, "near": 0.5, "far": 20},
  "framebuffer": {"width": 200, "height": 100},
  "viewport": {"x": 10, "y": 20, "width": 150, "height": 60},
  "scissor": {"x": 0, "y": 0, "width": 0, "height": 100},
  "clear": {"color": [0.1, 0.2, 0.3, 0.4], "depth": 0.5},
  "depth": {"func": "gequal", "write": false, "range": [1, 0]},
  "raster": {"cull": "front", "front_face": "cw", "viewport_convention": "seed_w_minus_1",
             "clip_depth": "zero_to_one"},
  "light": {"direction": [0, -1, 0], "color": [1, 0.5, 0.25], "ambient": 0.1},
  "precision": {"subpixel_bits": 4, "snap_rounding": "trn", "tie_rule": "all_inclusive",
                "guard_band_bits": 14, "max_viewport_bits": 10, "tile_levels": [32, 4],
                "depth_format": "d16", "depth_rounding": "trn", "depth_vertex_frac_bits": 24,
                "depth_plane_guard_bits": 3, "interpolation": "affine", "inv_w_bits": 20,
                "bary_frac_bits": 12, "attr_frac_bits": 10, "recip_input_bits": 16,
                "recip_table_bits": 6, "recip_iterations": 2, "recip_output_bits": 20},
  "outputs": {"color_png": false, "depth_png": false, "depth_exr": false, "stats_json": false,
              "raw": true},
  "objects": [
    {"name": "floor", "type": "grid", "nx": 2, "ny": 3, "shading": "flat",
     "transform": {"translate": [0, -1, 0], "rotate_deg": [0, 0, 0], "scale": 4},
     "color": [0.2, 0.4, 0.6]},
    {"type": "sphere", "slices": 5, "stacks": 4, "color": [1, 1, 1, 0.5]},
    {"type": "plane", "subdivisions": 3}
  ]
})",
                              "every.json");
  EXPECT_EQ(s.description, "all keys");
  EXPECT_EQ(s.camera.up, glm::dvec3(0, 0, 1));
  EXPECT_EQ(s.projection.fovy_deg, 60);
  EXPECT_EQ(s.projection.aspect, 1.5);
  EXPECT_EQ(s.width, 200);
  EXPECT_EQ(s.viewport.x0, 10);
  EXPECT_EQ(s.viewport.x1, 160);
  EXPECT_EQ(s.viewport.y1, 80);
  ASSERT_TRUE(s.scissor.has_value());
  EXPECT_TRUE(s.scissor->empty());
  EXPECT_EQ(s.clear_color[3], 0.4);
  EXPECT_EQ(s.clear_depth, 0.5);
  EXPECT_EQ(s.depth_func, DepthFunc::GEqual);
  EXPECT_FALSE(s.depth_write);
  EXPECT_EQ(s.depth_near, 1.0);  // reversed depth range is allowed, as in GL
  EXPECT_EQ(s.depth_far, 0.0);
  EXPECT_EQ(s.cull, CullMode::Front);
  EXPECT_FALSE(s.front_ccw);
  EXPECT_EQ(s.viewport_convention, ViewportConvention::SeedMinus1);
  EXPECT_EQ(s.clip_depth, ClipDepth::ZeroToOne);
  ASSERT_TRUE(s.light.has_value());
  EXPECT_EQ(s.light->color, glm::dvec3(1, 0.5, 0.25));
  EXPECT_EQ(s.precision.snap_rounding, fxp::Quant::Trn);
  EXPECT_EQ(s.precision.tie_rule, TieRule::AllInclusive);
  EXPECT_EQ(s.precision.guard_band_bits, 14);
  EXPECT_EQ(s.precision.tile_levels, (std::vector<int>{32, 4}));
  EXPECT_EQ(s.precision.depth_format, DepthFormat::D16);
  EXPECT_EQ(s.precision.interpolation, InterpMode::Affine);
  EXPECT_EQ(s.precision.recip_iterations, 2);
  EXPECT_EQ(s.precision.recip_output_bits, 20);
  EXPECT_TRUE(s.outputs.raw);
  EXPECT_FALSE(s.outputs.stats_json);
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].name, "floor");
  EXPECT_EQ(s.objects[0].shading, Shading::Flat);
  EXPECT_EQ(s.objects[0].mesh.triangles.size(), 12u);
  EXPECT_EQ(s.objects[0].model[0][0], 4.0);
  EXPECT_EQ(s.objects[0].model[3][1], -1.0);
  EXPECT_EQ(s.objects[0].color, glm::dvec4(0.2, 0.4, 0.6, 1.0));
  EXPECT_EQ(s.objects[1].mesh.triangles.size(), 2u * 5 * 3);
  EXPECT_EQ(s.objects[1].color.a, 0.5);
  EXPECT_EQ(s.objects[2].mesh.triangles.size(), 18u);
}

TEST(SceneFiles, ShippedScenesLoad) {
  const std::filesystem::path dir = std::filesystem::path(FXR_SOURCE_DIR) / "scenes";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    SCOPED_TRACE(e.path().string());
    const Scene s = load_scene(e.path().string());
    EXPECT_FALSE(s.objects.empty());
    ++n;
  }
  EXPECT_GE(n, 3);
  const Scene def = load_scene((dir / "default.json").string());
  EXPECT_EQ(def.width, 640);
  EXPECT_EQ(def.height, 480);
  ASSERT_TRUE(def.light.has_value());
}

}  // namespace
}  // namespace fxr
