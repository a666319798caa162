// fxraster — the command-line front end of the model.
//
//   fxraster render SCENE.json [-o DIR] [--set KEY=VALUE ...] [--compare-reference]
//   fxraster raster TRIS.txt --size WxH [--window] [--subpixel-bits S] [--depth F]
//                   [--tie-rule NAME] [--depth-func F] -o PREFIX
//   fxraster info [SCENE.json] [--set KEY=VALUE ...]
//
// Exit status: 0 success, 2 bad input (one line naming the file / key / line), 1 other failure
// (an output could not be written). Outputs are written atomically (fxr/io/atomic_file.hpp).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "fxr/common/version.hpp"
#include "fxr/io/image_io.hpp"
#include "fxr/io/json_io.hpp"
#include "fxr/io/outputs.hpp"
#include "fxr/io/raw_io.hpp"
#include "fxr/io/triangles.hpp"
#include "fxr/pipeline/pipeline.hpp"
#include "fxr/pipeline/stats_json.hpp"
#include "fxr/reference/compare.hpp"
#include "fxr/reference/reference.hpp"
#include "fxr/scene/scene.hpp"

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

// Bad input: reported as one line, exit status 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <class E>
E parse_enum(const std::string& flag, const std::string& value) {
  E e{};
  if (!fxr::parse(value, e)) {
    throw InputError(flag + ": unknown value '" + value + "' (expected one of " +
                     fxr::names_of<E>() + ")");
  }
  return e;
}

ordered_json run_header(const std::string& command, const std::string& input) {
  return {{"fxraster", fxr::version()}, {"command", command}, {"input", input}};
}

void print_summary(const fxr::PipelineStats& s) {
  std::printf(
      "  triangles: %llu submitted, %llu set up (%llu zero-area, %llu culled, %llu outside)\n",
      (unsigned long long)s.setup.triangles_in, (unsigned long long)s.setup.triangles_out,
      (unsigned long long)s.setup.zero_area, (unsigned long long)s.setup.culled,
      (unsigned long long)s.setup.outside);
  std::printf("  fragments: %llu in %llu quads, %llu passed depth, %llu pixels written\n",
              (unsigned long long)s.raster.fragments, (unsigned long long)s.raster.quads,
              (unsigned long long)s.depth.passed, (unsigned long long)s.pixels_written);
  const double back = s.host.setup + s.host.raster;
  std::printf("  host time: %.3f s total, back end %.3f s (%.3g covered px/s)\n", s.host.total,
              back, back > 0 ? double(s.raster.fragments) / back : 0.0);
}

void write_images(const std::string& prefix, const fxr::Framebuffer& fb, const fxr::Outputs& o,
                  std::vector<std::string>& written) {
  const fxr::OutputPaths p = fxr::output_paths(prefix);
  if (o.color_png) {
    fxr::write_color_png(p.color_png, fb);
    written.push_back(p.color_png);
  }
  if (o.depth_png) {
    fxr::write_depth_png(p.depth_png, fb);
    written.push_back(p.depth_png);
  }
  if (o.depth_exr) {
    fxr::write_depth_exr(p.depth_exr, fb);
    written.push_back(p.depth_exr);
  }
  if (o.raw) {
    fxr::write_raw_dumps(prefix, fb);
    written.push_back(p.coverage_raw);
    written.push_back(p.depth_raw);
  }
}

int cmd_render(const std::string& scene_path, const std::string& out_dir,
               const std::vector<std::string>& sets, bool compare_reference) {
  const fxr::Scene scene = fxr::load_scene(scene_path, sets);
  const fxr::RenderResult r = fxr::render_scene(scene);
  // Everything is computed before the first file is written: a failure leaves no outputs.
  std::optional<fxr::ReferenceImage> ref;
  std::optional<fxr::CompareReport> rep;
  if (compare_reference) {
    ref = fxr::render_reference(scene);
    rep = fxr::compare(r.fb, *ref, scene);
  }

  ordered_json stats = run_header("render", scene_path);
  stats["framebuffer"] = {{"width", r.fb.width}, {"height", r.fb.height}};
  stats["precision"] = fxr::precision_to_json(scene.precision);
  stats["budgets"] = fxr::budgets_to_json(r.budgets);
  stats["stats"] = fxr::stats_to_json(r.stats);
  if (rep) stats["reference"] = rep->to_json();

  fs::create_directories(out_dir);
  const std::string prefix = (fs::path(out_dir) / fs::path(scene_path).stem()).string();
  const fxr::OutputPaths paths = fxr::output_paths(prefix);
  std::vector<std::string> written;
  write_images(prefix, r.fb, scene.outputs, written);
  if (ref) {
    fxr::write_png(paths.color_diff_png, fxr::color_diff_image(r.fb, *ref));
    fxr::write_png(paths.depth_error_png, fxr::depth_error_image(r.fb, *ref, scene));
    written.push_back(paths.color_diff_png);
    written.push_back(paths.depth_error_png);
  }

  std::printf("fxraster render %s: %dx%d, %s, %d subpixel bits\n", scene_path.c_str(), r.fb.width,
              r.fb.height, fxr::name(scene.precision.depth_format), scene.precision.subpixel_bits);
  print_summary(r.stats);
  if (rep) {
    std::printf(
        "  vs float64 reference: coverage mismatches %llu px, fragment-count mismatches "
        "%llu px\n",
        (unsigned long long)rep->coverage_mismatch,
        (unsigned long long)rep->fragment_count_mismatch);
    std::printf("  depth error (%s): median %.3g, p99 %.3g, mean %.3g, max %.3g",
                rep->depth_unit.c_str(), rep->depth_p50, rep->depth_p99, rep->depth_mean,
                rep->depth_max);
    if (rep->eye_available)
      std::printf("; eye space max %.3g (relative %.3g)", rep->eye_max, rep->eye_rel_max);
    const std::string psnr =
        rep->psnr_db ? std::to_string(*rep->psnr_db) + " dB" : std::string("inf (identical)");
    std::printf("\n  colour error: max %.3g, mean %.3g (8-bit units), PSNR %s\n", rep->color_max,
                rep->color_mean, psnr.c_str());
  }
  if (scene.outputs.stats_json) {
    fxr::write_json(paths.stats_json, stats);
    written.push_back(paths.stats_json);
  }
  std::printf("  wrote:");
  for (const std::string& w : written)
    std::printf(" %s", w.c_str());
  std::printf("\n");
  return 0;
}

struct RasterOptions {
  std::string input, size = "", prefix, depth = "d24", tie_rule = "top_left", depth_func = "less";
  std::string cull = "none";
  int subpixel_bits = 8;
  bool window = false;
};

int cmd_raster(const RasterOptions& o) {
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(o.size.c_str(), "%d%c%d", &w, &x, &h) != 3 || x != 'x' || w < 1 || h < 1)
    throw InputError("--size: expected WxH with positive integers, got '" + o.size + "'");
  fxr::RasterCoreConfig cfg;
  cfg.width = w;
  cfg.height = h;
  cfg.viewport = {0, 0, w, h};
  cfg.precision.subpixel_bits = o.subpixel_bits;
  cfg.precision.depth_format = parse_enum<fxr::DepthFormat>("--depth", o.depth);
  cfg.precision.tie_rule = parse_enum<fxr::TieRule>("--tie-rule", o.tie_rule);
  cfg.depth_func = parse_enum<fxr::DepthFunc>("--depth-func", o.depth_func);
  cfg.cull = parse_enum<fxr::CullMode>("--cull", o.cull);
  while ((1 << cfg.precision.max_viewport_bits) < std::max(w, h)) {
    if (++cfg.precision.max_viewport_bits > cfg.precision.guard_band_bits)
      throw InputError("--size: " + o.size + " exceeds the guard band (2^" +
                       std::to_string(cfg.precision.guard_band_bits) + " pixels)");
  }
  fxr::derive_budgets(cfg.precision);  // refuse a configuration with no fitting width

  fxr::RenderResult r;
  if (o.window) {
    r = fxr::render_window_triangles(fxr::load_window_triangles(o.input), cfg);
  } else {
    fxr::ClipConfig clip;
    clip.viewport = cfg.viewport;
    clip.guard_band_bits = cfg.precision.guard_band_bits;
    r = fxr::render_clip_triangles(fxr::load_clip_triangles(o.input), cfg, clip);
  }
  if (fs::path(o.prefix).has_parent_path())
    fs::create_directories(fs::path(o.prefix).parent_path());
  const fxr::OutputPaths paths = fxr::output_paths(o.prefix);
  fxr::write_color_png(paths.color_png, r.fb);
  fxr::write_raw_dumps(o.prefix, r.fb);
  ordered_json stats = run_header("raster", o.input);
  stats["framebuffer"] = {{"width", w}, {"height", h}};
  stats["precision"] = fxr::precision_to_json(cfg.precision);
  stats["budgets"] = fxr::budgets_to_json(r.budgets);
  stats["stats"] = fxr::stats_to_json(r.stats);
  fxr::write_json(paths.stats_json, stats);
  std::printf("fxraster raster %s: %dx%d, %s\n", o.input.c_str(), w, h, o.depth.c_str());
  print_summary(r.stats);
  std::printf("  wrote: %s %s %s %s\n", paths.color_png.c_str(), paths.coverage_raw.c_str(),
              paths.depth_raw.c_str(), paths.stats_json.c_str());
  return 0;
}

int cmd_info(const std::string& scene_path, const std::vector<std::string>& sets) {
  fxr::PrecisionConfig precision;
  ordered_json j = run_header("info", scene_path);
  if (!scene_path.empty()) {
    const fxr::Scene scene = fxr::load_scene(scene_path, sets);
    precision = scene.precision;
    j["framebuffer"] = {{"width", scene.width}, {"height", scene.height}};
    j["objects"] = scene.objects.size();
    std::size_t tris = 0;
    for (const auto& o : scene.objects)
      tris += o.mesh.triangles.size();
    j["triangles"] = tris;
    j["depth"] = {{"func", fxr::name(scene.depth_func)},
                  {"write", scene.depth_write},
                  {"clear", scene.clear_depth},
                  {"range", {scene.depth_near, scene.depth_far}}};
    j["raster"] = {{"cull", fxr::name(scene.cull)},
                   {"front_face", scene.front_ccw ? "ccw" : "cw"},
                   {"viewport_convention", fxr::name(scene.viewport_convention)},
                   {"clip_depth", fxr::name(scene.clip_depth)}};
    bool any_gouraud = false;
    for (const auto& o : scene.objects)
      any_gouraud |= o.shading == fxr::Shading::Gouraud;
    ordered_json units = ordered_json::array({"vertex", "clip", "setup", "raster", "depth", "rop"});
    if (any_gouraud) units.push_back("interp");
    j["units"] = units;
  } else if (!sets.empty()) {
    throw InputError("--set needs a SCENE.json");
  }
  const fxr::Budgets b = fxr::derive_budgets(precision);
  j["precision"] = fxr::precision_to_json(precision);
  j["budgets"] = fxr::budgets_to_json(b);
  std::cout << j.dump(2) << "\n\nbit budgets:\n" << b.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fxraster — a bit-accurate, cycle-approximate model of a GPU raster unit"};
  app.set_version_flag("--version", std::string(fxr::version()));
  app.require_subcommand(1);

  std::string scene_path, out_dir = "out";
  std::vector<std::string> sets;
  bool compare = false;
  CLI::App* render = app.add_subcommand("render", "render a scene JSON file into DIR");
  render->add_option("scene", scene_path, "scene JSON file")->required();
  render->add_option("-o,--out", out_dir, "output directory (default out)");
  render->add_option("--set", sets, "override a scene key, e.g. precision.subpixel_bits=4");
  render->add_flag("--compare-reference", compare,
                   "also render the float64 reference and report the error");

  RasterOptions ro;
  CLI::App* raster =
      app.add_subcommand("raster", "rasterize a raw triangle list (bit-exact coverage and depth)");
  raster->add_option("triangles", ro.input, "triangle list (docs/outputs.md)")->required();
  raster->add_option("--size", ro.size, "framebuffer WxH")->required();
  raster->add_flag("--window", ro.window, "vertices in window coordinates: x y z (no w)");
  raster->add_option("--subpixel-bits", ro.subpixel_bits, "subpixel bits S (0..16, default 8)");
  raster->add_option("--depth", ro.depth, "depth format d16|d24|d32f (default d24)");
  raster->add_option("--tie-rule", ro.tie_rule, "tie rule (default top_left)");
  raster->add_option("--depth-func", ro.depth_func, "depth function (default less)");
  raster->add_option("--cull", ro.cull, "cull none|back|front (default none)");
  raster->add_option("-o,--out", ro.prefix, "output prefix: PREFIX.png, .cov.raw, .depth.raw")
      ->required();

  std::string info_scene;
  std::vector<std::string> info_sets;
  CLI::App* info =
      app.add_subcommand("info", "print the resolved configuration and every bit budget");
  info->add_option("scene", info_scene, "scene JSON file (default: the built-in defaults)");
  info->add_option("--set", info_sets, "override a scene key");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    if (*render) return cmd_render(scene_path, out_dir, sets, compare);
    if (*raster) return cmd_raster(ro);
    if (*info) return cmd_info(info_scene, info_sets);
  } catch (const fxr::ConfigError& e) {
    std::fprintf(stderr, "fxraster: error: %s\n", e.what());
    return 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "fxraster: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fxraster: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
