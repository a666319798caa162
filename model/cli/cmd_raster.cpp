// fxraster raster TRIS.txt --size WxH [--window] [--subpixel-bits S] [--depth F]
//                 [--tie-rule NAME] [--depth-func F] [--cull C] [--repeat N]
//                 [--vertex-arithmetic fp32|fp64] -o PREFIX
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.hpp"
#include "fxr/common/input_file.hpp"
#include "fxr/common/limits.hpp"
#include "fxr/io/image_io.hpp"
#include "fxr/io/json_io.hpp"
#include "fxr/io/output_set.hpp"
#include "fxr/io/outputs.hpp"
#include "fxr/io/raw_io.hpp"
#include "fxr/io/triangles.hpp"
#include "fxr/pipeline/pipeline.hpp"
#include "fxr/pipeline/stats_json.hpp"

namespace fxr::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

struct RasterOptions {
  std::string input, size = "", prefix, depth = "d24", tie_rule = "top_left", depth_func = "less";
  std::string cull = "none", vertex_arithmetic = "fp32";
  std::string subpixel_bits = "8", repeat = "1";
  bool window = false;
};

int cmd_raster(const RasterOptions& o) {
  fxr::RasterCoreConfig cfg;
  // WxH: two decimal integers, each 1 .. 2^guard_band_bits (the largest viewport the guard band
  // holds), and nothing else.
  const int gb = cfg.precision.guard_band_bits;
  const auto x = o.size.find('x');
  if (x == std::string::npos || o.size.find('x', x + 1) != std::string::npos)
    throw InputError("--size: expected WxH, e.g. 640x480, got '" + fxr::printable(o.size) + "'");
  const std::uint64_t side_max = std::uint64_t(1) << gb;
  const int w = int(parse_uint("--size (width)", o.size.substr(0, x), 1, side_max));
  const int h = int(parse_uint("--size (height)", o.size.substr(x + 1), 1, side_max));
  if (const std::string ex =
          fxr::buffer_excess(std::uint64_t(w) * std::uint64_t(h) * fxr::kFramebufferBytesPerPixel);
      !ex.empty())
    throw InputError("--size: a " + o.size + " framebuffer " + ex);
  cfg.width = w;
  cfg.height = h;
  cfg.viewport = {0, 0, w, h};
  cfg.precision.subpixel_bits = int(parse_uint("--subpixel-bits", o.subpixel_bits, 0, 16));
  cfg.precision.depth_format = parse_enum<fxr::DepthFormat>("--depth", o.depth);
  cfg.precision.tie_rule = parse_enum<fxr::TieRule>("--tie-rule", o.tie_rule);
  cfg.depth_func = parse_enum<fxr::DepthFunc>("--depth-func", o.depth_func);
  cfg.cull = parse_enum<fxr::CullMode>("--cull", o.cull);
  cfg.precision.vertex_arithmetic =
      parse_enum<fxr::VertexArithmetic>("--vertex-arithmetic", o.vertex_arithmetic);
  while ((1 << cfg.precision.max_viewport_bits) < std::max(w, h)) {
    if (++cfg.precision.max_viewport_bits > cfg.precision.guard_band_bits)
      throw InputError("--size: " + o.size + " exceeds the guard band (2^" +
                       std::to_string(cfg.precision.guard_band_bits) + " pixels)");
  }
  const int passes = int(parse_uint("--repeat", o.repeat, 1, 10000));
  if (passes > 1) steady_allocator();
  fxr::derive_budgets(cfg.precision);  // refuse a configuration with no fitting width
  const fxr::OutputPaths paths = fxr::output_paths(o.prefix);
  // The triangle list is never overwritten by an output (exit status 2, before anything runs).
  fxr::refuse_overwriting_inputs(
      {o.input}, {paths.color_png, paths.coverage_raw, paths.depth_raw, paths.stats_json});

  const fxr::RenderResult r = fxr::render_triangle_file(o.input, o.window, cfg, nullptr, passes);
  ordered_json stats = run_header("raster", o.input);
  stats["framebuffer"] = {{"width", w}, {"height", h}};
  stats["precision"] = fxr::precision_to_json(cfg.precision);
  stats["budgets"] = fxr::budgets_to_json(r.budgets);
  stats["stats"] = fxr::stats_to_json(r.stats);
  const ordered_json rep = repeat_json(r.passes, r.stats.raster.fragments);
  stats["stats"]["host"]["repeat"] = rep;
  stats["stats"]["host"]["peak_rss_bytes"] = peak_rss_bytes();
  // The four files are one transaction (fxr/io/output_set.hpp): all of them or none.
  fxr::OutputSet out({o.input});
  if (fs::path(o.prefix).has_parent_path()) out.make_directories(fs::path(o.prefix).parent_path());
  fxr::write_color_png(out, paths.color_png, r.fb);
  fxr::write_raw_dumps(out, o.prefix, r.fb);
  fxr::write_json(out, paths.stats_json, stats);
  out.commit();
  std::printf("fxraster raster %s: %dx%d, %s\n", o.input.c_str(), w, h, o.depth.c_str());
  print_summary(r.stats);
  if (passes > 1) print_repeat(rep);
  std::printf("  wrote: %s %s %s %s\n", paths.color_png.c_str(), paths.coverage_raw.c_str(),
              paths.depth_raw.c_str(), paths.stats_json.c_str());
  return 0;
}

}  // namespace

Command add_raster(CLI::App& app) {
  auto ro = std::make_shared<RasterOptions>();
  CLI::App* raster =
      app.add_subcommand("raster", "rasterize a raw triangle list (bit-exact coverage and depth)");
  raster->add_option("triangles", ro->input, "triangle list (docs/outputs.md)")->required();
  raster->add_option("--size", ro->size, "framebuffer WxH, each 1..8192")
      ->type_name("WxH")
      ->required();
  raster->add_flag("--window", ro->window, "vertices in window coordinates: x y z (no w)");
  raster->add_option("--subpixel-bits", ro->subpixel_bits, "subpixel bits S (0..16, default 8)")
      ->type_name("INT");
  raster->add_option("--depth", ro->depth, "depth format d16|d24|d32f (default d24)");
  raster->add_option("--tie-rule", ro->tie_rule, "tie rule (default top_left)");
  raster->add_option("--depth-func", ro->depth_func, "depth function (default less)");
  raster->add_option("--cull", ro->cull, "cull none|back|front (default none)");
  raster->add_option("--vertex-arithmetic", ro->vertex_arithmetic,
                     "front end positions fp32|fp64 (default fp32; docs/vertex-clip.md)");
  raster
      ->add_option("--repeat", ro->repeat,
                   "draw the list N times into a cleared framebuffer (1..10000, default 1); "
                   "outputs of the last, min/median host times in stats.json host.repeat")
      ->type_name("N");
  raster->add_option("-o,--out", ro->prefix, "output prefix: PREFIX.png, .cov.raw, .depth.raw")
      ->required();
  return {raster, [ro] { return cmd_raster(*ro); }, ro};
}

}  // namespace fxr::cli
