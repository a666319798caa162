// The file names of one output prefix (fxr/io/outputs.hpp; docs/outputs.md).
#include "fxr/io/outputs.hpp"

namespace fxr {

OutputPaths output_paths(const std::string& prefix) {
  OutputPaths p;
  p.color_png = prefix + ".png";
  p.depth_png = prefix + ".depth.png";
  p.depth_exr = prefix + ".depth.exr";
  p.stats_json = prefix + ".stats.json";
  p.coverage_raw = prefix + ".cov.raw";
  p.depth_raw = prefix + ".depth.raw";
  p.color_diff_png = prefix + ".diff.png";
  p.depth_error_png = prefix + ".depth_err.png";
  return p;
}

}  // namespace fxr
