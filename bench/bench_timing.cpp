// The cost of timing mode (docs/timing.md, "Cost of timing mode"): a scene rendered without and
// with the work recorder, and the timing model over the recorded trace with the memory system
// on and off. Run from the checkout: build/bench/fxr_bench --benchmark_filter=Timing
// (FXR_BENCH_SCENE=path picks another scene than scenes/default.json).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "fxr/shade/render.hpp"
#include "fxr/timing/timing.hpp"

namespace {

const fxr::Scene& bench_scene() {
  static const fxr::Scene s = [] {
    const char* p = std::getenv("FXR_BENCH_SCENE");
    return fxr::load_scene(p ? p : "scenes/default.json");
  }();
  return s;
}

void BM_TimingRenderFunctional(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(fxr::render_effects(bench_scene(), nullptr));
}
BENCHMARK(BM_TimingRenderFunctional)->Unit(benchmark::kMillisecond);

void BM_TimingRenderRecorded(benchmark::State& state) {
  for (auto _ : state) {
    fxr::timing::WorkRecorder rec;
    benchmark::DoNotOptimize(fxr::render_effects(bench_scene(), &rec));
  }
}
BENCHMARK(BM_TimingRenderRecorded)->Unit(benchmark::kMillisecond);

// range(0): 1 the memory system on, 0 the ideal memory.
void BM_TimingModel(benchmark::State& state) {
  fxr::timing::WorkRecorder rec;
  fxr::render_effects(bench_scene(), &rec);
  fxr::timing::TimingConfig cfg;
  cfg.memory.enabled = state.range(0) != 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(fxr::timing::run_timing(cfg, rec.trace()).cycles);
}
BENCHMARK(BM_TimingModel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
