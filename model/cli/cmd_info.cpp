// fxraster info [SCENE.json] [--set KEY=VALUE ...] [--timing] [--timing-config FILE.json]
//              [--timing-set K=V ...]
// fxraster info --fields
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "fxr/io/json_io.hpp"
#include "fxr/pipeline/stats_json.hpp"
#include "fxr/reference/reference.hpp"
#include "fxr/scene/effects.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/shade/render.hpp"
#include "fxr/timing/timing.hpp"

namespace fxr::cli {
namespace {

using nlohmann::ordered_json;

struct InfoOptions {
  std::string scene;
  std::vector<std::string> sets;
  std::string timing_file;
  std::vector<std::string> timing_sets;
  bool timing = false;
  bool fields = false;
};

int cmd_info(const InfoOptions& o) {
  if (o.fields) {  // the tables of fxr/common/precision.hpp and of each statistics struct
    std::cout << "precision keys (precision.KEY; docs/scene-format.md):\n"
              << fxr::precision_keys_reference()
              << "\nstatistics (stats.json \"stats\"; a section per unit that ran):\n"
              << fxr::pipeline_counters_reference();
    for (const char* t : {"texture", "bump", "normal_map", "environment", "skybox"})
      std::cout << fxr::counters_reference<fxr::TextureStats>(t);
    std::cout << fxr::counters_reference<fxr::LightingStats>("fragment_lighting")
              << fxr::counters_reference<fxr::ShadowStats>("shadow_lookup")
              << fxr::counters_reference<fxr::DisplaceStats>("displacement")
              << "\nthe float64 reference (stats.json \"reference.counts\", --compare-reference):\n"
              << fxr::counters_reference<fxr::ReferenceStats>("reference.counts");
    return 0;
  }
  const std::string& scene_path = o.scene;
  const std::vector<std::string>& sets = o.sets;
  // The timing configuration is read first, so that a bad one is refused whatever else is given.
  std::optional<fxr::timing::TimingConfig> timing;
  if (o.timing || !o.timing_file.empty() || !o.timing_sets.empty()) {
    timing = o.timing_file.empty() ? fxr::timing::timing_config_from_overrides(o.timing_sets)
                                   : fxr::timing::load_timing_config(o.timing_file, o.timing_sets);
  }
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
    // The units and passes the scene instantiates: only what some object uses.
    const fxr::Composition comp = fxr::compose(scene);
    j["units"] = comp.units();
    j["passes"] = comp.passes();
    ordered_json objs = ordered_json::array();
    for (const auto& o : scene.objects) {
      const fxr::ObjectEffects e = fxr::object_effects(scene, o);
      const fxr::AttributeLayout l = fxr::attribute_layout(e);
      static const char* kShading[] = {"flat", "gouraud", "phong"};
      objs.push_back({{"name", o.name},
                      {"shading", kShading[int(o.shading)]},
                      {"material", o.material ? o.material->name : ""},
                      {"attributes", l.count},
                      {"fragment_program", e.fragment_program()}});
    }
    j["object_units"] = objs;
    j["lights"] = scene.light ? 1 : scene.lights.size();
  } else if (!sets.empty()) {
    throw InputError("--set needs a SCENE.json");
  }
  const fxr::Budgets b = fxr::derive_budgets(precision);
  j["precision"] = fxr::precision_to_json(precision);
  j["budgets"] = fxr::budgets_to_json(b);
  if (timing) j["timing"] = fxr::timing::timing_config_to_json(*timing);
  std::cout << j.dump(2) << "\n\nbit budgets:\n" << b.str();
  if (timing) {
    std::cout << "\ntiming stages (docs/timing.md; latencies for this precision, "
                 "precision.recip_iterations = "
              << precision.recip_iterations << "):\n"
              << fxr::timing::timing_stage_table(*timing, precision);
  }
  return 0;
}

}  // namespace

Command add_info(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* info =
      app.add_subcommand("info", "print the resolved configuration and every bit budget");
  info->add_option("scene", o->scene, "scene JSON file (default: the built-in defaults)");
  info->add_option("--set", o->sets, "override a scene key");
  info->add_flag("--timing", o->timing, "also list the timing model's stages (docs/timing.md)");
  info->add_option("--timing-config", o->timing_file,
                   "timing configuration FILE.json (implies --timing)");
  info->add_option("--timing-set", o->timing_sets, "override a timing key (implies --timing)");
  info->add_flag("--fields", o->fields,
                 "list every precision key (range, unit, meaning) and every statistic");
  return {info, [o] { return cmd_info(*o); }, o};
}

}  // namespace fxr::cli
