// fuzz_obj — libFuzzer target for the OBJ mesh loader (fxr::parse_obj, fxr/scene/scene.hpp;
// docs/fuzzing.md): the line check the model makes before tinyobjloader reads a file, then
// tinyobjloader itself (its triangulation included) and the mesh built from what it returns. The
// input bytes are the OBJ text. fxr::ConfigError is the loader's one expected way to refuse an
// input; any other exception escapes and libFuzzer reports it as a crash, as it does for
// ASan/UBSan findings. An accepted mesh is checked against the loader's promises (below); a
// broken promise aborts.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fxr/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const fxr::Mesh m = fxr::parse_obj(text, "fuzz.obj");
    // docs/scene-format.md, "Meshes": at least one triangle, every index naming a vertex, normals
    // and texture coordinates one per vertex or none, every value finite.
    const std::size_t n = m.positions.size();
    if (m.triangles.empty() || n == 0) std::abort();
    if (!m.normals.empty() && m.normals.size() != n) std::abort();
    if (!m.uvs.empty() && m.uvs.size() != n) std::abort();
    if (!m.colors.empty()) std::abort();  // an OBJ's vertex colours are ignored
    for (const auto& t : m.triangles)
      for (std::uint32_t i : t)
        if (i >= n) std::abort();
    for (const auto& p : m.positions)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
    for (const auto& v : m.normals)
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) std::abort();
    for (const auto& t : m.uvs)
      if (!std::isfinite(t.x) || !std::isfinite(t.y)) std::abort();
  } catch (const fxr::ConfigError&) {
    // Expected: the input is not a valid OBJ mesh.
  }
  return 0;
}
