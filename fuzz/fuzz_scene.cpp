// fuzz_scene — libFuzzer target for the scene JSON loader (fxr/scene/scene.hpp, docs/fuzzing.md).
// The input bytes are the JSON text. fxr::ConfigError is the loader's one expected way to refuse
// an input; any other exception escapes and libFuzzer reports it as a crash, as it does for
// ASan/UBSan findings inside the loader. An accepted scene is checked against the loader's
// promises (below); a broken promise aborts.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fxr/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const fxr::Scene s = fxr::parse_scene(text, "fuzz.json");
    // A scene the loader accepted must keep the promises of docs/scene-format.md: a framebuffer
    // of 1..2^v pixels a side, a non-empty viewport inside it, and a precision block whose
    // budgets derive (the loader refuses the others at load time).
    const int fb_max = 1 << s.precision.max_viewport_bits;
    if (s.width < 1 || s.height < 1 || s.width > fb_max || s.height > fb_max) std::abort();
    const fxr::Rect& v = s.viewport;
    if (v.empty() || v.x0 < 0 || v.y0 < 0 || v.x1 > s.width || v.y1 > s.height) std::abort();
    try {
      (void)fxr::derive_budgets(s.precision);
    } catch (const fxr::ConfigError&) {
      std::abort();  // accepted, yet the raster core would refuse it
    }
    for (const fxr::Object& o : s.objects) {
      const std::size_t n = o.mesh.positions.size();  // normals, colours: per vertex or none
      if (!o.mesh.normals.empty() && o.mesh.normals.size() != n) std::abort();
      if (!o.mesh.colors.empty() && o.mesh.colors.size() != n) std::abort();
      for (const auto& t : o.mesh.triangles)
        for (std::uint32_t i : t)
          if (i >= n) std::abort();  // index out of the mesh
    }
  } catch (const fxr::ConfigError&) {
    // Expected: the input is not a valid scene.
  }
  return 0;
}
