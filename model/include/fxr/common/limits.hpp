// fxr/common/limits.hpp — the bounds on what one run may allocate, checked from the configuration
// before anything is allocated, so that a configuration too large to hold is refused with the
// bytes it needs and the key to change instead of ending in std::bad_alloc (docs/cli.md, "Input
// limits and option ranges"). The byte counts per pixel are the model's buffers; the blocks that
// own them check the figures here against their element types (static_assert).
#pragma once

#include <cstdint>
#include <string>

namespace fxr {

inline constexpr std::uint64_t kGiB = std::uint64_t(1) << 30;

// The buffers of one render: the framebuffer, every shadow map, and the float64 reference image
// with --compare-reference, together.
inline constexpr std::uint64_t kMaxBufferBytes = 8 * kGiB;
// A framebuffer pixel (fxr/pipeline/framebuffer.hpp): colour RGBA8, depth (32 bits), coverage
// count (32 bits). A shadow map texel is rendered through a framebuffer of its own.
inline constexpr std::uint64_t kFramebufferBytesPerPixel = 12;
// A pixel of the float64 reference image (fxr/reference/reference.hpp): RGBA and two depths as
// doubles, a fragment count, a written flag.
inline constexpr std::uint64_t kReferenceBytesPerPixel = 53;

// The triangles of a scene's meshes together, counted after displacement subdivision (4^level
// per triangle).
inline constexpr std::uint64_t kMaxSceneTriangles = std::uint64_t(1) << 25;

// "a 65536 x 65536 framebuffer needs N bytes (48 GiB)": the message part for `bytes` against
// kMaxBufferBytes; empty when it fits.
std::string buffer_excess(std::uint64_t bytes);

}  // namespace fxr
