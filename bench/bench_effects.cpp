// The cost of each fragment effect alone (docs/effects.md, "Cost"): the same scene (a floor and
// a sphere, 400 x 300) rendered through render_effects() with one effect added at a time, and
// a scene that declares a texture no object uses against the same scene without it.
// Run: build/bench/fxr_bench --benchmark_filter=Effects
#include <benchmark/benchmark.h>

#include <string>

#include "fxr/shade/render.hpp"

namespace {

// Configuration k: the objects' shading and material.
std::string scene_json(int k, bool declare_unused_texture = false) {
  const char* lights =
      k == 0 ? ""
             : (k == 7 ? R"("lights": [{"type": "directional", "direction": [-0.5, -1, -0.4],
                             "casts_shadows": true, "shadow": {"size": 512}}],)"
                       : R"("lights": [{"type": "directional", "direction": [-0.5, -1, -0.4]},
                             {"type": "point", "position": [2, 3, 3], "intensity": 40}],)");
  std::string shading = k == 0 ? "flat" : (k == 1 || k == 3 || k == 4 ? "gouraud" : "phong");
  std::string mat;
  switch (k) {
    case 3:
      mat =
          R"(, "material": {"texture": {"pattern": "checker", "size": 256, "mip": "none"}, "uv_scale": [4, 4]})";
      break;
    case 4:
      mat =
          R"(, "material": {"texture": {"pattern": "checker", "size": 256, "mip": "linear"}, "uv_scale": [4, 4]})";
      break;
    case 5:
      mat = R"(, "material": {"bump_map": {"pattern": "grid", "size": 256}, "uv_scale": [4, 4]})";
      break;
    case 6:
      mat =
          R"(, "material": {"environment_map": {"pattern": "sky", "size": 128}, "reflectivity": 0.7})";
      break;
    default:
      mat = k >= 2 ? R"(, "material": {"ks": [0.5, 0.5, 0.5], "shininess": 40})" : "";
  }
  const std::string decl =
      declare_unused_texture
          ? R"("materials": {"unused": {"texture": {"pattern": "checker", "size": 1024}}},)"
          : "";
  return std::string(R"({"camera": {"eye": [0, 2.5, 5], "target": [0, 0.3, 0]},
    "projection": {"type": "perspective", "fovy_deg": 45, "near": 0.5, "far": 40},
    "framebuffer": {"width": 400, "height": 300}, "outputs": {"stats_json": false},)") +
         lights + decl + R"("objects": [
      {"type": "grid", "nx": 8, "ny": 8, "transform": {"scale": 3}, "shading": ")" +
         shading + "\"" + mat + R"(},
      {"type": "sphere", "slices": 32, "stacks": 16, "transform": {"translate": [0, 1, 0]},
       "color": [0.8, 0.4, 0.3], "shading": ")" +
         shading + "\"" + mat + "}]}";
}

const char* kNames[] = {"core (flat, unlit)", "+ Gouraud",           "+ Phong",
                        "+ bilinear texture", "+ trilinear texture", "+ bump (Phong)",
                        "+ cube (Phong)",     "+ shadows (Phong)"};

void BM_Effects(benchmark::State& state) {
  const int k = int(state.range(0));
  const fxr::Scene s = fxr::parse_scene(scene_json(k), "bench_effects.json");
  std::uint64_t px = 0;
  for (auto _ : state) {
    const fxr::EffectsResult r = fxr::render_effects(s);
    px = r.main.stats.pixels_written;
    benchmark::DoNotOptimize(r.main.fb.color.data());
  }
  state.SetLabel(kNames[k]);
  state.counters["px"] = double(px);
  state.counters["px/s"] =
      benchmark::Counter(double(px) * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Effects)->DenseRange(0, 7)->Unit(benchmark::kMillisecond);

// Gouraud scene with and without a declared (unused) 1024^2 texture: the texture unit is not
// constructed, so the two must cost the same (docs/effects.md: within 5%).
void BM_EffectsUnusedTexture(benchmark::State& state) {
  const bool declare = state.range(0) != 0;
  const fxr::Scene s = fxr::parse_scene(scene_json(1, declare), "bench_effects.json");
  for (auto _ : state) {
    const fxr::EffectsResult r = fxr::render_effects(s);
    benchmark::DoNotOptimize(r.main.fb.color.data());
  }
  state.SetLabel(declare ? "declares an unused texture" : "no texture declared");
}
BENCHMARK(BM_EffectsUnusedTexture)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
