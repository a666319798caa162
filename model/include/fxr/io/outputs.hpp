// fxr/io/outputs.hpp — the names of every file a run writes for one output PREFIX (a path
// without extension, e.g. out/default), so that the CLI, the scripts and docs/outputs.md agree.
#pragma once

#include <string>

namespace fxr {

struct OutputPaths {
  std::string color_png;        // PREFIX.png             colour, RGBA8, row 0 = top
  std::string depth_png;        // PREFIX.depth.png       16-bit gray depth visualisation
  std::string depth_exr;        // PREFIX.depth.exr       float32 window depth, channel Z
  std::string stats_json;       // PREFIX.stats.json      statistics (and comparison report)
  std::string coverage_raw;     // PREFIX.cov.raw         uint32 LE fragments per pixel
  std::string depth_raw;        // PREFIX.depth.raw       uint32 LE stored depth
  std::string color_diff_png;   // PREFIX.diff.png        |model - reference| colour, scaled
  std::string depth_error_png;  // PREFIX.depth_err.png   depth error heat map
};

OutputPaths output_paths(const std::string& prefix);

}  // namespace fxr
