// fxr/timing/trace.hpp — the work trace: what each block of the functional pipeline did, in
// order, recorded only when asked (docs/timing.md, "The work trace").
//
// The pipeline (RasterCore, render_scene, render_effects, the shadow passes) takes an optional
// WorkRecorder pointer; null (the default) records nothing and changes nothing. When set, the
// blocks' own counters and masks are copied out at the points where they are final — the
// recorder never takes part in the arithmetic, so the image is bit-identical with and without it
// (tests/timing checks that). The timing model (fxr/timing/timing.hpp) replays the trace
// through a chain of stages.
//
// Granularity, per pass (one per shadow map, then the main pass):
//   front end  per object: vertices transformed, triangles; per pass: lighting evaluations
//   clip       per clip-space triangle: outcome and window triangles produced
//   setup      per window triangle: outcome (accepted or why dropped) and attribute channels
//   tile walk  per set-up triangle, per top-level tile that produced quads (a "tile group"),
//              plus a tail for the tests after the last such tile: tiles tested and accepted
//              per level, partial tiles of the last level, quads emitted
//   quads      per quad in walk order: its position, covered mask, depth-passing ("live")
//              mask, pixels interpolated and channels, and for a fragment program the
//              FragmentWork with the texels its taps read
//   memory     per frame the surfaces (framebuffers, textures by level, shadow maps) with their
//              sizes and bytes per element; per pass the framebuffer's surfaces; per texel read
//              (one texel or a bilinear footprint) its surface, level and texel coordinates. The
//              timing model's memory system (docs/timing.md, "Memory") turns these into addresses
//              under its layouts.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "fxr/clip/clip.hpp"  // ClipOutcome
#include "fxr/common/big_buffer.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/common/records.hpp"  // WalkTest
#include "fxr/setup/setup.hpp"     // SetupOutcome

namespace fxr::timing {

using fxr::kMaxTileLevels;  // fxr/common/precision.hpp
inline constexpr std::uint32_t kNoFragment = 0xFFFFFFFFu;

using fxr::ClipOutcome;   // the clip block's returned outcome
using fxr::SetupOutcome;  // the setup block's returned outcome
using fxr::WalkOutcome;   // a tile test's outcome (fxr/common/records.hpp)
using fxr::WalkTest;      // a tile test: level, outcome, quads

struct ObjectWork {
  std::uint64_t vertices = 0;   // vertices transformed (each mesh vertex once)
  std::uint64_t triangles = 0;  // clip-space triangles assembled, in submission order
};

struct ClipWork {
  ClipOutcome outcome = ClipOutcome::Accepted;
  std::uint16_t outputs = 0;  // window triangles produced (a clipped polygon's fan)
};

struct SetupWork {
  SetupOutcome outcome = SetupOutcome::Accepted;
  std::uint8_t attributes = 0;  // attribute channels (plane setup per channel)
};

// The walk of one top-level tile that handed quads to the back end, or the tail of a triangle's
// walk (quads == 0): the tests since the previous group.
struct TileGroupWork {
  std::array<std::uint32_t, kMaxTileLevels> tested{};    // per level: tiles tested
  std::array<std::uint32_t, kMaxTileLevels> accepted{};  // per level: trivially accepted
  std::uint32_t partial_last = 0;  // partial tiles of the last level (quads tested per pixel)
  std::uint32_t quads = 0;         // quads emitted: the QuadWork records that follow
  // The tiles handed to quad coverage (accepted[] + partial_last of them), where the walk found
  // each: PassTrace::emits[first_emit, first_emit + emit_count), the group's tile tests up to and
  // including the tile's (emit_count 0 with tiles: not recorded; the model spreads them evenly).
  std::uint32_t first_emit = 0, emit_count = 0;
};

// What one quad's fragment program did (counters of the fragment units, summed over the quad's
// pixels). Taps are texel reads: nearest 1, bilinear 4, trilinear 8 per sample; shadow taps are
// map texels compared (1, or 4 with 2x2 PCF).
struct FragmentWork {
  std::uint32_t texture_samples = 0, texture_taps = 0;  // 2D: material, normal and bump maps
  std::uint32_t cube_samples = 0, cube_taps = 0;        // environment and skybox cube maps
  std::uint32_t shadow_lookups = 0, shadow_taps = 0;    // shadow-map compares
  std::uint32_t light_terms = 0;                        // per-light terms of the lighting
  std::uint32_t perturbations = 0;  // bump / normal-map normal perturbations (pixels)
  std::uint32_t reflections = 0;    // environment reflections and skybox directions (pixels)
  std::uint32_t taps() const { return texture_taps + cube_taps + shadow_taps; }
  // The texels read, in the order the units read them: the records PassTrace::taps[first_tap,
  // first_tap + tap_count), whose texels sum to taps() when the texel recording is complete.
  std::uint32_t first_tap = 0, tap_count = 0;
};

// A buffer in memory that a cache reads or writes (WorkTrace::surfaces). Each level is a
// row-major image (row 0 = the bottom row, as the framebuffer and textures); the memory system
// places the surfaces and lays each level out linearly or in blocks (docs/timing.md, "Memory").
enum class SurfaceKind : std::uint8_t { Depth, Color, Texture };
const char* name(SurfaceKind k);  // "depth", "color", "texture"
struct Surface {
  std::string name;  // e.g. "main depth", "texture 'brick.png'", "cube 'sky' +x"
  SurfaceKind kind = SurfaceKind::Texture;
  int bytes_per_element = 4;  // D16 2; D24 (in a 32-bit word) and D32F 4; RGBA8 4
  struct Level {
    int width = 0, height = 0;
  };
  std::vector<Level> levels;  // one for a framebuffer; a texture's mip pyramid, level 0 first
};

// A read of the texture unit (or a shadow-map compare): one texel, or a bilinear footprint of
// four read together, in the filter's order (x, y), (x1, y), (x, y1), (x1, y1); its surface
// (index into WorkTrace::surfaces), mip level and texel coordinates after wrapping. A footprint
// is one record instead of four: the recording and the texture port's pass over it a quarter of
// the records (docs/timing.md, "The cost of timing mode").
struct TexelTap {
  std::uint16_t surface = 0;
  std::uint8_t level = 0;
  std::uint8_t texels = 1;       // 1: the texel (x, y); 4: the footprint
  std::uint16_t x = 0, y = 0;    // the texel, or the footprint's first
  std::uint16_t x1 = 0, y1 = 0;  // the footprint's second column and row (texels == 4)
  // Texel i (< texels) in the filter's order.
  int tx(int i) const { return i & 1 ? x1 : x; }
  int ty(int i) const { return i & 2 ? y1 : y; }
};

struct QuadWork {
  std::uint16_t x = 0, y = 0;            // the quad's lower-left pixel (even coordinates)
  std::uint8_t covered = 0;              // coverage mask (bit i: pixel i of the quad)
  std::uint8_t live = 0;                 // covered and passing the depth test
  std::uint8_t interpolated = 0;         // pixels whose attributes were interpolated (0..4)
  std::uint8_t channels = 0;             // attribute channels per interpolated pixel
  std::uint32_t fragment = kNoFragment;  // index into Pass::fragments, or none (fixed path)
};

struct PassTrace {
  std::string name = "main";
  bool depth_only = false;  // a shadow depth pass: no colour writes
  // Facts of the pass's precision block that change cycles.
  std::vector<int> tile_levels{64, 16, 4};
  bool perspective = true;
  int recip_iterations = 1;
  // The whole precision block, for the widths of the logic-depth model (fxr/timing/
  // logic_depth.hpp); tile_levels, perspective and recip_iterations above take precedence.
  PrecisionConfig precision;

  // The framebuffer the pass draws into: its size and surfaces (indices into WorkTrace::surfaces;
  // -1: none, e.g. no colour in a shadow depth pass, or nothing recorded).
  int width = 0, height = 0;
  std::int32_t depth_surface = -1, color_surface = -1;
  bool depth_write = true;  // passing samples store their depth

  std::vector<ObjectWork> objects;         // empty: a raw triangle list (3 vertices per triangle)
  std::uint64_t lit_evaluations = 0;       // vertex-stage lighting evaluations of the pass
  bool has_front_end = false;              // the pass started from clip space (vertex and clip ran)
  std::vector<ClipWork> clip;              // per clip-space triangle
  std::vector<SetupWork> setup;            // per window triangle
  std::vector<std::uint32_t> walk_groups;  // per accepted triangle: its TileGroupWork records
  // The long records in buffers that ask for huge pages (fxr/common/big_buffer.hpp).
  template <class T>
  using Buffer = std::vector<T, BigBufferAllocator<T>>;
  Buffer<TileGroupWork> groups;
  Buffer<std::uint32_t> emits;  // TileGroupWork::first_emit
  // Per accepted triangle (walk_groups' order) the number of its tile tests, which follow one
  // another in `tests` in walk order; empty when the walk's tests were not recorded (a trace
  // built by hand), then the model's streaming walk falls back to the groups' emits.
  std::vector<std::uint32_t> walk_tests;
  Buffer<WalkTest> tests;
  Buffer<QuadWork> quads;
  Buffer<FragmentWork> fragments;
  Buffer<TexelTap> taps;  // every fragment's texel taps, in quad order
};

struct WorkTrace {
  std::vector<PassTrace> passes;
  std::vector<Surface> surfaces;  // every pass's, in the order they were first used
};

// The recording side. Blocks call it in pipeline order; it appends to the current pass (a pass
// named "main" is begun by the first record when none was; a raster core attached to a pass
// that already holds another core's work begins "pass[i]").
class WorkRecorder {
 public:
  void begin_pass(const std::string& name, bool depth_only);
  // The precision facts of the raster core that draws the current pass.
  void raster_config(const std::vector<int>& tile_levels, bool perspective, int recip_iterations);
  // The same from the core's precision block, which the pass keeps for its widths.
  void raster_config(const PrecisionConfig& precision);
  void front_end(std::vector<ObjectWork> objects, std::uint64_t lit_evaluations);
  void clip(ClipOutcome outcome, int outputs);
  void setup(SetupOutcome outcome, int attributes);
  void walk_begin();  // an accepted triangle's walk starts
  // A tile group; `emits`: where its tiles for quad coverage were found (TileGroupWork).
  void tile_group(const TileGroupWork& g, std::span<const std::uint32_t> emits = {});
  // The accepted triangle's tile tests in walk order, once after its walk (none: an empty box).
  void tile_tests(std::span<const WalkTest> tests);
  // A surface of the frame, registered once per key (the address of the buffer's storage): the
  // same key gives the same index, so a shadow map written by its depth pass and read by the
  // main pass is one surface. An address names a buffer only while it lives: a pass's
  // framebuffer is freed when the pass ends and the allocator may hand its storage to the next
  // pass's framebuffer or to a texture, so a key already taken by a surface of another kind or
  // another size gets a new surface (and names that one from then on).
  std::uint32_t surface(const void* key, Surface s);
  // A surface for a buffer allocated for the current pass (its framebuffer): always a new one,
  // never a surface of an earlier pass at the same address; the key names it from then on.
  std::uint32_t new_surface(const void* key, Surface s);
  // The framebuffer of the current pass (color_surface -1: no colour writes).
  void framebuffer(int width, int height, std::uint32_t depth_surface, bool depth_write,
                   std::int32_t color_surface);
  // One texel read by the quad being shaded (belongs to the FragmentWork recorded next).
  void tap(std::uint32_t surface, int level, int x, int y) {
    pass().taps.push_back(TexelTap{std::uint16_t(surface), std::uint8_t(level), 1, std::uint16_t(x),
                                   std::uint16_t(y), 0, 0});
  }
  // A bilinear footprint, one record: (x0, y0), (x1, y0), (x0, y1), (x1, y1).
  void footprint(std::uint32_t surface, int level, int x0, int x1, int y0, int y1) {
    pass().taps.push_back(TexelTap{std::uint16_t(surface), std::uint8_t(level), 4,
                                   std::uint16_t(x0), std::uint16_t(y0), std::uint16_t(x1),
                                   std::uint16_t(y1)});
  }
  // The fragment program's work for the quad recorded next; its taps are those recorded since
  // the previous fragment().
  void fragment(const FragmentWork& w);
  void quad(int x, int y, std::uint8_t covered, std::uint8_t live, int interpolated, int channels);

  // The current pass (begun by the first record when none was).
  const PassTrace& current_pass() { return pass(); }
  const WorkTrace& trace() const { return trace_; }
  WorkTrace take() { return std::move(trace_); }

 private:
  PassTrace& pass() {
    if (trace_.passes.empty()) trace_.passes.emplace_back();
    return trace_.passes.back();
  }
  WorkTrace trace_;
  FragmentWork pending_;
  bool has_pending_ = false;
  std::size_t tap_mark_ = 0;  // taps of the current pass claimed by a FragmentWork
  std::vector<std::pair<const void*, std::uint32_t>> surface_keys_;
};

}  // namespace fxr::timing
