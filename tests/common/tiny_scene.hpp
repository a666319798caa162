// The tiny scene of the timing and sweep tests (tests/timing/trace_test.cpp derives its 20 quads
// and 64 fragments by hand). A 16 x 16 framebuffer, one world unit per pixel (ortho -8..8), a
// quad scaled by 4: window [4, 12)^2, 8 x 8 = 64 pixels, pixel edges on the quad's edges, at depth
// 1/3 (z = 0 between near 0.5 and far 2). Two triangles split along y = x (mesh order: (v00, v10,
// v11) below the diagonal, then (v00, v11, v01)). `shading` and an optional `material` object.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

namespace fxr::test {

// A temporary file name of the running test's own, `stem` and the test's name and process id in
// it: ctest runs each test in a process of its own, several at once, so a name shared by two
// tests is a race (two tests wrote and removed one such file while the other read it).
inline std::string test_temp_path(const std::string& stem, const std::string& ext) {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  return testing::TempDir() + stem + "_" + (info ? info->name() : "none") + "_" +
         std::to_string(getpid()) + ext;
}

inline std::string tiny_scene(const std::string& shading, const std::string& material = "") {
  return R"({
  "camera": {"eye": [0, 0, 1], "target": [0, 0, 0], "up": [0, 1, 0]},
  "projection": {"type": "ortho", "left": -8, "right": 8, "bottom": -8, "top": 8,
                 "near": 0.5, "far": 2},
  "framebuffer": {"width": 16, "height": 16},
  "precision": {"tile_levels": [8, 4]},
  "objects": [{"type": "quad", "transform": {"scale": 4}, "color": [1, 0.5, 0.25],
               "shading": ")" +
         shading + "\"" + (material.empty() ? "" : ", \"material\": " + material) + "}]\n}\n";
}

}  // namespace fxr::test
