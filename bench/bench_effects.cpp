// The cost of each fragment effect alone (docs/effects.md, "Cost"): the same scene (a floor and
// a sphere, 400 x 300) rendered through render_effects() with one effect added at a time, and
// a scene that declares a texture no object uses against the same scene without it.
// Run: build/bench/fxr_bench --benchmark_filter=Effects
// The texture unit alone (docs/texture.md, "Cost"): build/bench/fxr_bench
// --benchmark_filter=Texture
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "fxr/shade/render.hpp"
#include "fxr/texture/texture.hpp"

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
    px = r.main.stats.rop.pixels_written;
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

// The texture unit alone: sample_quad on a 256x256 random RGBA8 texture (mipmapped), 4096 quads
// whose footprints give lambda spread over about 0.2..2.6, per filter: 0 nearest, 1 bilinear,
// 2 bilinear + nearest mip, 3 trilinear. Rate: filtered samples per second.
void BM_TextureFilter(benchmark::State& state) {
  const int k = int(state.range(0));
  std::mt19937 rng(5);
  std::vector<fxr::Texel> texels(256 * 256);
  for (fxr::Texel& t : texels)
    for (auto& c : t)
      c = std::uint8_t(rng() & 0xFF);
  const fxr::Texture tex = fxr::Texture::from_rgba8(256, 256, std::move(texels), true);
  fxr::SamplerConfig cfg;
  cfg.mag = cfg.min = k == 0 ? fxr::Filter::Nearest : fxr::Filter::Linear;
  cfg.mip =
      k < 2 ? fxr::MipFilter::None : (k == 2 ? fxr::MipFilter::Nearest : fxr::MipFilter::Linear);
  const int CF = cfg.precision.coord_frac_bits;
  struct Q {
    std::array<std::int32_t, 4> s, t;
  };
  std::vector<Q> quads(4096);
  std::uniform_real_distribution<double> pos(0.0, 4.0), lam(0.2, 2.6);
  for (Q& q : quads) {
    // One pixel step = 2^lambda texels of level 0: ds = 2^lambda / 256 in normalized units.
    const double step = std::exp2(lam(rng)) / 256.0, s0 = pos(rng), t0 = pos(rng);
    for (int i = 0; i < 4; ++i) {
      q.s[i] = std::int32_t(std::lround((s0 + (i & 1) * step) * double(1 << CF)));
      q.t[i] = std::int32_t(std::lround((t0 + (i >> 1) * step) * double(1 << CF)));
    }
  }
  fxr::TextureStats stats;
  std::array<fxr::Texel, 4> out{};
  for (auto _ : state) {
    for (const Q& q : quads) {
      fxr::sample_quad(tex, cfg, q.s, q.t, 0xF, out, stats);
      benchmark::DoNotOptimize(out.data());
    }
  }
  static const char* names[] = {"nearest", "bilinear", "bilinear + nearest mip", "trilinear"};
  state.SetLabel(names[k]);
  state.counters["samples/s"] = benchmark::Counter(
      double(quads.size()) * 4 * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["fetches/sample"] = double(stats.texel_fetches) / double(stats.samples);
}
BENCHMARK(BM_TextureFilter)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace
