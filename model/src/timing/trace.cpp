// The work recorder (fxr/timing/trace.hpp): appends what the blocks report to the current pass.
#include "fxr/timing/trace.hpp"

#include <algorithm>

namespace fxr::timing {

PassTrace& WorkRecorder::pass() {
  if (trace_.passes.empty()) trace_.passes.emplace_back();
  return trace_.passes.back();
}

void WorkRecorder::begin_pass(const std::string& name, bool depth_only) {
  PassTrace p;
  p.name = name;
  p.depth_only = depth_only;
  trace_.passes.push_back(std::move(p));
  has_pending_ = false;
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

void WorkRecorder::tile_group(const TileGroupWork& g) {
  PassTrace& p = pass();
  if (p.walk_groups.empty()) p.walk_groups.push_back(0);
  ++p.walk_groups.back();
  p.groups.push_back(g);
}

void WorkRecorder::quad(std::uint8_t covered, std::uint8_t live, int interpolated, int channels) {
  PassTrace& p = pass();
  QuadWork q;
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
