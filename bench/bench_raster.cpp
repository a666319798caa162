// Throughput of the raster core (setup -> tile walk -> depth/ROP), single-threaded, and the first
// table of what accuracy costs in time. Run: build/bench/fxr_bench (see docs/performance.md).
#include <benchmark/benchmark.h>

#include <random>
#include <span>

#include "fxr/pipeline/pipeline.hpp"

namespace {

using fxr::WindowTriangle;

WindowTriangle tri(float x0, float y0, float x1, float y1, float x2, float y2, float z,
                   std::uint32_t id) {
  WindowTriangle t;
  t.v[0].x = x0, t.v[0].y = y0, t.v[1].x = x1, t.v[1].y = y1, t.v[2].x = x2, t.v[2].y = y2;
  for (auto& v : t.v)
    v.z = z;
  t.v[1].z = z * 0.5f;
  t.id = id;
  t.flat_rgba = {std::uint8_t(id * 37), std::uint8_t(id * 91), std::uint8_t(id * 13), 255};
  return t;
}

// A 1024x1024 grid mesh of 64x64 cells, two triangles each: 8192 triangles.
std::vector<WindowTriangle> grid_mesh(int size, int cells) {
  std::vector<WindowTriangle> out;
  const float step = float(size) / float(cells);
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const float x0 = i * step, y0 = j * step, x1 = x0 + step, y1 = y0 + step;
      const float z = 0.25f + 0.5f * float(i + j) / float(2 * cells);
      out.push_back(tri(x0, y0, x1, y0, x1, y1, z, std::uint32_t(out.size())));
      out.push_back(tri(x0, y0, x1, y1, x0, y1, z, std::uint32_t(out.size())));
    }
  }
  return out;
}

std::vector<WindowTriangle> tiny_triangles(int size, int count) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> pos(2.0f, float(size) - 4.0f), off(-1.5f, 1.5f);
  std::vector<WindowTriangle> out;
  for (int k = 0; k < count; ++k) {
    const float x = pos(rng), y = pos(rng);
    out.push_back(tri(x, y, x + 1.5f + off(rng) * 0.3f, y + off(rng) * 0.3f, x + off(rng) * 0.3f,
                      y + 1.5f, 0.5f, std::uint32_t(k)));
  }
  return out;
}

void add_gouraud(std::vector<WindowTriangle>& tris) {
  for (auto& t : tris) {
    t.num_attributes = 4;
    for (int i = 0; i < 3; ++i) {
      t.v[i].inv_w = 1.0f / (1.0f + float(i));
      for (int c = 0; c < 4; ++c)
        t.v[i].attr[c] = 0.25f * float((i + c) % 4);
    }
  }
}

fxr::RasterCoreConfig config(int size) {
  fxr::RasterCoreConfig c;
  c.width = c.height = size;
  c.viewport = {0, 0, size, size};
  return c;
}

// Times the draw calls only: one core, its framebuffer cleared (RasterCore::clear()) outside the
// timed region before each iteration, as `fxraster raster --repeat` does.
void run(benchmark::State& state, const std::vector<WindowTriangle>& tris,
         const fxr::RasterCoreConfig& cfg) {
  std::uint64_t frags = 0, triangles = 0;
  fxr::RasterCore core(cfg);
  for (auto _ : state) {
    state.PauseTiming();
    core.clear();
    state.ResumeTiming();
    // The whole list in one call (set up a batch at a time), as `fxraster raster` draws it.
    core.draw(std::span<const WindowTriangle>(tris), fxr::RasterCore::ticks());
    benchmark::DoNotOptimize(core.framebuffer().color.data());
    frags += core.stats().raster.fragments;
    triangles += tris.size();
  }
  state.counters["covered_px/s"] = benchmark::Counter(double(frags), benchmark::Counter::kIsRate);
  state.counters["tris/s"] = benchmark::Counter(double(triangles), benchmark::Counter::kIsRate);
}

// The perspective-correct Gouraud mesh: a 64x64-cell grid over the whole viewport in clip space,
// its inner vertices jittered by up to a quarter cell (an integer hash, so that
// scripts/grid-mesh.py writes the very same FP32 triangle list for `fxraster raster`), w rising
// from 1 at the left edge to 4 at the right, RGBA colour attributes varying smoothly across the
// screen; clipped and mapped to window space once, outside the timed region (8192 triangles, none
// clipped).
double jitter(int i, int j, int k) {  // in [-0.25, 0.25)
  std::uint32_t h =
      std::uint32_t(i) * 73856093u ^ std::uint32_t(j) * 19349663u ^ std::uint32_t(k) * 83492791u;
  h ^= h >> 16;
  h *= 0x45d9f3bu;
  h ^= h >> 16;
  return (double(h & 0xFFFF) / 65536.0 - 0.5) * 0.5;
}

std::vector<WindowTriangle> gouraud_clip_mesh(int size, int cells) {
  const int n = cells + 1;
  std::vector<fxr::ClipVertex> grid(std::size_t(n * n));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const bool inner = i > 0 && j > 0 && i < cells && j < cells;
      const double u = (i + (inner ? jitter(i, j, 0) : 0.0)) / cells;
      const double v = (j + (inner ? jitter(i, j, 1) : 0.0)) / cells;
      const double w = 1.0 + 3.0 * u, x = 2.0 * u - 1.0, y = 2.0 * v - 1.0;
      fxr::ClipVertex& cv = grid[std::size_t(j * n + i)];
      cv.pos = {float(x * w), float(y * w), float((0.25 + 0.5 * v) * w), float(w)};
      cv.attr = {float(u), float(v), float(1.0 - u * v), 1.0f};
    }
  }
  auto at = [&](int i, int j) { return grid[std::size_t(j * n + i)]; };
  std::vector<fxr::ClipTriangle> clip;
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      fxr::ClipTriangle a, b;
      a.v = {at(i, j), at(i + 1, j), at(i + 1, j + 1)};
      b.v = {at(i, j), at(i + 1, j + 1), at(i, j + 1)};
      for (fxr::ClipTriangle* t : {&a, &b}) {
        t->num_attributes = 4;
        t->id = std::uint32_t(clip.size());
        clip.push_back(*t);
      }
    }
  }
  fxr::ClipConfig cc;
  cc.viewport = {0, 0, size, size};
  fxr::ClipStats cs;
  std::vector<WindowTriangle> out;
  for (const fxr::ClipTriangle& t : clip)
    fxr::clip_triangle(cc, t, out, cs);
  return out;
}

void BM_GridMesh8192(benchmark::State& state) {
  static const auto tris = grid_mesh(1024, 64);
  run(state, tris, config(1024));
}
BENCHMARK(BM_GridMesh8192)->Unit(benchmark::kMillisecond);

void BM_TwoFullScreen(benchmark::State& state) {
  static const std::vector<WindowTriangle> tris{tri(0, 0, 1024, 0, 1024, 1024, 0.5f, 0),
                                                tri(0, 0, 1024, 1024, 0, 1024, 0.5f, 1)};
  run(state, tris, config(1024));
}
BENCHMARK(BM_TwoFullScreen)->Unit(benchmark::kMillisecond);

void BM_Tiny100k(benchmark::State& state) {
  static const auto tris = tiny_triangles(1024, 100000);
  run(state, tris, config(1024));
}
BENCHMARK(BM_Tiny100k)->Unit(benchmark::kMillisecond);

// The blocks alone on the grid mesh: setup (snapping, edges, bbox, depth plane, 1/w), and the
// tile walk over triangles set up beforehand (quads into a vector, no fragment work).
fxr::SetupConfig setup_config(int size) {
  const fxr::PrecisionConfig p;
  return fxr::make_setup_config(p, fxr::derive_budgets(p), {0, 0, size, size});
}

void BM_SetupOnlyGridMesh(benchmark::State& state) {
  static const auto tris = grid_mesh(1024, 64);
  const fxr::SetupConfig cfg = setup_config(1024);
  std::uint64_t n = 0;
  for (auto _ : state) {
    fxr::SetupStats st;
    for (const WindowTriangle& t : tris)
      benchmark::DoNotOptimize(fxr::setup_triangle(cfg, t, st));
    n += tris.size();
  }
  state.counters["tris/s"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SetupOnlyGridMesh)->Unit(benchmark::kMillisecond);

void BM_RasterOnlyGridMesh(benchmark::State& state) {
  static const auto tris = grid_mesh(1024, 64);
  const fxr::SetupConfig scfg = setup_config(1024);
  std::vector<fxr::SetupTriangle> set_up;
  fxr::SetupStats st;
  for (const WindowTriangle& t : tris)
    set_up.push_back(*fxr::setup_triangle(scfg, t, st));
  const fxr::RasterConfig rcfg = fxr::make_raster_config(scfg.precision, scfg.budgets);
  std::vector<fxr::Quad> quads;
  std::uint64_t frags = 0;
  for (auto _ : state) {
    fxr::RasterStats rs;
    for (const fxr::SetupTriangle& t : set_up) {
      quads.clear();
      fxr::rasterize(rcfg, t, quads, rs);
      benchmark::DoNotOptimize(quads.data());
    }
    frags += rs.fragments;
  }
  state.counters["covered_px/s"] = benchmark::Counter(double(frags), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RasterOnlyGridMesh)->Unit(benchmark::kMillisecond);

// What accuracy costs: the grid mesh against subpixel bits.
void BM_GridSubpixelBits(benchmark::State& state) {
  static const auto tris = grid_mesh(1024, 64);
  auto cfg = config(1024);
  cfg.precision.subpixel_bits = int(state.range(0));
  run(state, tris, cfg);
}
BENCHMARK(BM_GridSubpixelBits)
    ->Arg(0)
    ->Arg(4)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond);

// ... against the depth format.
void BM_GridDepthFormat(benchmark::State& state) {
  static const auto tris = grid_mesh(1024, 64);
  auto cfg = config(1024);
  cfg.precision.depth_format = fxr::DepthFormat(state.range(0));  // 0 d16, 1 d24, 2 d32f
  run(state, tris, cfg);
}
BENCHMARK(BM_GridDepthFormat)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// ... and, with Gouraud colour interpolated perspective-correctly, against reciprocal steps.
void BM_GridGouraudRecipIterations(benchmark::State& state) {
  static const auto tris = [] {
    auto t = grid_mesh(1024, 64);
    add_gouraud(t);
    return t;
  }();
  auto cfg = config(1024);
  cfg.precision.recip_iterations = int(state.range(0));
  run(state, tris, cfg);
}
BENCHMARK(BM_GridGouraudRecipIterations)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The perspective-correct Gouraud mesh (RGBA, 1 Newton-Raphson step: the default precision).
void BM_GouraudClipMesh8192(benchmark::State& state) {
  static const auto tris = gouraud_clip_mesh(1024, 64);
  run(state, tris, config(1024));
}
BENCHMARK(BM_GouraudClipMesh8192)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
