// fxr_long_run — the long stability run of the hard-case suite (docs/hard-cases.md): N random
// triangles with vertices anywhere in the guard band, at the default and at the widest accepted
// precision, through setup, the tile walk and the checked depth evaluation. Every edge value the
// walk computes is recomputed in 128 bits and checked against its budget; every covered pixel's
// depth is evaluated by depth_at, whose partial sums are overflow-checked (fxp::OverflowError).
// Not part of the test run: `build/bench/fxr_long_run [N] [SEED]` (default 10^7, seed 1).
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "fxr/depth/depth.hpp"
#include "fxr/raster/raster.hpp"
#include "fxr/setup/setup.hpp"

namespace {

struct Totals {
  std::uint64_t triangles = 0, set_up = 0, fragments = 0, edge_values = 0, traps = 0;
  int widest_edge_bits = 0;
};

int bits_of(fxp::i128 v) {
  return fxp::bit_length(fxp::magnitude(v));
}

void run(const char* label, fxr::PrecisionConfig p, std::uint64_t n, std::uint64_t seed) {
  const fxr::Budgets budgets = fxr::derive_budgets(p);
  const int S = p.subpixel_bits, g = p.guard_band_bits, v = p.max_viewport_bits;
  const fxr::RasterConfig rcfg = fxr::make_raster_config(p, budgets);
  const fxr::DepthConfig dcfg = fxr::make_depth_config(p);
  const fxp::i128 edge_limit = fxp::i128(1) << (budgets.edge_value_bits - 1);

  std::mt19937_64 rng(seed);
  // Vertices anywhere in the guard band, on the subpixel grid (exact in float for S <= 10; for
  // larger S the float's own rounding is part of the input); a 64x64 viewport placed anywhere
  // in [0, 2^v), so that huge triangles are walked at full cost only where they are seen.
  const double lim = std::ldexp(1.0, g);
  std::uniform_real_distribution<double> coord(-lim, lim), depth(0.0, 1.0);
  std::uniform_int_distribution<int> origin(0, (1 << v) - 64);
  Totals t;
  std::vector<fxr::Quad> quads;
  fxr::SetupStats ss;
  fxr::RasterStats rs;
  for (std::uint64_t k = 0; k < n; ++k) {
    const int ox = origin(rng), oy = origin(rng);
    const fxr::SetupConfig cfg = fxr::make_setup_config(p, budgets, {ox, oy, ox + 64, oy + 64});
    fxr::WindowTriangle tri;
    for (auto& vert : tri.v) {
      vert.x = float(coord(rng));
      vert.y = float(coord(rng));
      vert.z = float(depth(rng));
    }
    // One in four triangles is a needle: its third vertex within a few subpixels of the first.
    if (k % 4 == 3) {
      tri.v[2].x = tri.v[0].x + float(std::ldexp(double(rng() % 8), -S));
      tri.v[2].y = tri.v[0].y + float(std::ldexp(double(rng() % 8), -S));
    }
    ++t.triangles;
    const auto st = fxr::setup_triangle(cfg, tri, ss);
    if (!st) continue;
    ++t.set_up;
    quads.clear();
    try {
      fxr::rasterize_probed(rcfg, *st, quads, rs, [&](const fxr::EdgeSample& e) {
        const fxr::EdgeEq& eq = st->edge[e.edge];
        const fxp::i128 exact = fxp::i128(eq.a) * e.x + fxp::i128(eq.b) * e.y + eq.c - eq.bias;
        ++t.edge_values;
        if (exact != e.value || exact >= edge_limit || exact < -edge_limit) ++t.traps;
        t.widest_edge_bits = std::max(t.widest_edge_bits, bits_of(exact));
      });
      for (const fxr::Quad& q : quads) {
        for (int bit = 0; bit < 4; ++bit) {
          if (!(q.mask & (1u << bit))) continue;
          (void)fxr::depth_at(dcfg, st->depth, q.x + (bit & 1), q.y + (bit >> 1), S);
          ++t.fragments;
        }
      }
    } catch (const fxp::OverflowError& e) {
      ++t.traps;
      std::fprintf(stderr, "overflow trap at triangle %" PRIu64 ": %s\n", k, e.what());
    }
  }
  std::printf("%s: %" PRIu64 " triangles, %" PRIu64 " set up (%" PRIu64 " out of range, %" PRIu64
              " zero area, %" PRIu64 " outside), %" PRIu64 " fragments, %" PRIu64
              " edge values checked (widest %d bits of %d), %" PRIu64 " overflow traps\n",
              label, t.triangles, t.set_up, ss.rejected_range, ss.zero_area, ss.outside,
              t.fragments, t.edge_values, t.widest_edge_bits + 1, budgets.edge_value_bits, t.traps);
  if (t.traps) std::exit(1);
}

}  // namespace

int main(int argc, char** argv) {
  const std::uint64_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 10000000ull;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  std::printf("fxr_long_run: %" PRIu64 " triangles per configuration, seed %" PRIu64 "\n", n, seed);
  fxr::PrecisionConfig def;
  run("default (S=8, g=13)", def, n, seed);
  fxr::PrecisionConfig widest;
  widest.subpixel_bits = 16;
  run("widest (S=16, g=13, D24, k=4)", widest, n, seed);
  return 0;
}
