// fuzz_triangles — libFuzzer target for the raw triangle list parser (fxr/io/triangles.hpp,
// docs/fuzzing.md). Byte 0 selects the format: bit 0x10 set (e.g. 'W') window space, clear
// (e.g. 'C') clip space; the rest is the text. ConfigError is the expected refusal; anything
// else is a crash. Accepted lists are checked against the format's promises: ids 0, 1, 2, ...,
// alpha 255 and, for window space, finite x, y, z.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "fxr/io/triangles.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool clip = !(data[0] & 0x10);
  std::istringstream in(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  try {
    if (clip) {
      const auto tris = fxr::parse_clip_triangles(in, "fuzz.txt");
      for (std::size_t i = 0; i < tris.size(); ++i) {
        if (tris[i].id != i) std::abort();
        if (tris[i].flat_rgba[3] != 255) std::abort();
      }
    } else {
      const auto tris = fxr::parse_window_triangles(in, "fuzz.txt");
      for (std::size_t i = 0; i < tris.size(); ++i) {
        if (tris[i].id != i) std::abort();
        if (tris[i].flat_rgba[3] != 255) std::abort();
        for (const auto& v : tris[i].v)
          if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) std::abort();
      }
    }
  } catch (const fxr::ConfigError&) {
    // Expected: the input is not a valid triangle list.
  }
  return 0;
}
