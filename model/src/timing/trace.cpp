// The work recorder (fxr/timing/trace.hpp): appends what the blocks report to the current pass.
#include "fxr/timing/trace.hpp"

#include <algorithm>

namespace fxr::timing {

const char* name(SurfaceKind k) {
  switch (k) {
    case SurfaceKind::Depth:
      return "depth";
    case SurfaceKind::Color:
      return "color";
    case SurfaceKind::Texture:
      return "texture";
  }
  return "?";
}

void WorkRecorder::begin_pass(const std::string& name, bool depth_only) {
  PassTrace p;
  p.name = name;
  p.depth_only = depth_only;
  trace_.passes.push_back(std::move(p));
  has_pending_ = false;
  tap_mark_ = 0;
}

namespace {

bool same_shape(const Surface& a, const Surface& b) {
  if (a.kind != b.kind || a.bytes_per_element != b.bytes_per_element ||
      a.levels.size() != b.levels.size())
    return false;
  for (std::size_t i = 0; i < a.levels.size(); ++i)
    if (a.levels[i].width != b.levels[i].width || a.levels[i].height != b.levels[i].height)
      return false;
  return true;
}

}  // namespace

std::uint32_t WorkRecorder::surface(const void* key, Surface s) {
  for (const auto& [k, id] : surface_keys_)
    if (k == key && same_shape(trace_.surfaces[id], s)) return id;
  return new_surface(key, std::move(s));
}

std::uint32_t WorkRecorder::new_surface(const void* key, Surface s) {
  const auto id = std::uint32_t(trace_.surfaces.size());
  trace_.surfaces.push_back(std::move(s));
  for (auto& [k, old] : surface_keys_)
    if (k == key) {
      old = id;  // the earlier buffer at this address is gone
      return id;
    }
  surface_keys_.emplace_back(key, id);
  return id;
}

void WorkRecorder::framebuffer(int width, int height, std::uint32_t depth_surface, bool depth_write,
                               std::int32_t color_surface) {
  PassTrace& p = pass();
  p.width = width;
  p.height = height;
  // A quad record per 2 x 2 pixels once over (grown geometrically beyond).
  p.quads.reserve(std::size_t(width / 2 + 1) * std::size_t(height / 2 + 1));
  p.depth_surface = std::int32_t(depth_surface);
  p.depth_write = depth_write;
  p.color_surface = color_surface;
}

void WorkRecorder::fragment(const FragmentWork& w) {
  PassTrace& p = pass();
  pending_ = w;
  pending_.first_tap = std::uint32_t(tap_mark_);
  pending_.tap_count = std::uint32_t(p.taps.size() - tap_mark_);
  tap_mark_ = p.taps.size();
  has_pending_ = true;
}

void WorkRecorder::raster_config(const std::vector<int>& tile_levels, bool perspective,
                                 int recip_iterations) {
  // A second raster core without begin_pass() in between: its work is a pass of its own.
  if (!trace_.passes.empty() && (!pass().clip.empty() || !pass().setup.empty()))
    begin_pass("pass[" + std::to_string(trace_.passes.size()) + "]", false);
  PassTrace& p = pass();
  p.tile_levels = tile_levels;
  p.perspective = perspective;
  p.recip_iterations = recip_iterations;
}

void WorkRecorder::raster_config(const PrecisionConfig& precision) {
  raster_config(precision.tile_levels, precision.interpolation == InterpMode::Perspective,
                precision.recip_iterations);
  pass().precision = precision;
}

void WorkRecorder::front_end(std::vector<ObjectWork> objects, std::uint64_t lit_evaluations) {
  PassTrace& p = pass();
  p.objects = std::move(objects);
  p.lit_evaluations = lit_evaluations;
  p.has_front_end = true;
}

void WorkRecorder::clip(ClipOutcome outcome, int outputs) {
  PassTrace& p = pass();
  p.has_front_end = true;
  p.clip.push_back(ClipWork{outcome, std::uint16_t(std::clamp(outputs, 0, 0xFFFF))});
}

void WorkRecorder::setup(SetupOutcome outcome, int attributes) {
  pass().setup.push_back(SetupWork{outcome, std::uint8_t(std::clamp(attributes, 0, 255))});
}

void WorkRecorder::walk_begin() {
  pass().walk_groups.push_back(0);
}

void WorkRecorder::tile_group(const TileGroupWork& g, std::span<const std::uint32_t> emits) {
  PassTrace& p = pass();
  if (p.walk_groups.empty()) p.walk_groups.push_back(0);
  ++p.walk_groups.back();
  p.groups.push_back(g);
  p.groups.back().first_emit = std::uint32_t(p.emits.size());
  p.groups.back().emit_count = std::uint32_t(emits.size());
  p.emits.insert(p.emits.end(), emits.begin(), emits.end());
}

void WorkRecorder::tile_tests(std::span<const WalkTest> tests) {
  PassTrace& p = pass();
  p.walk_tests.push_back(std::uint32_t(tests.size()));
  p.tests.insert(p.tests.end(), tests.begin(), tests.end());
}

void WorkRecorder::quad(int x, int y, std::uint8_t covered, std::uint8_t live, int interpolated,
                        int channels) {
  PassTrace& p = pass();
  QuadWork q;
  q.x = std::uint16_t(x);
  q.y = std::uint16_t(y);
  q.covered = covered;
  q.live = live;
  q.interpolated = std::uint8_t(std::clamp(interpolated, 0, 4));
  q.channels = std::uint8_t(std::clamp(channels, 0, 255));
  if (has_pending_) {
    q.fragment = std::uint32_t(p.fragments.size());
    p.fragments.push_back(pending_);
    has_pending_ = false;
  }
  p.quads.push_back(q);
}

}  // namespace fxr::timing
