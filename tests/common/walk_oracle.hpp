// An independent hierarchical tile walk for the walk's tests (tests/raster/emits_test.cpp,
// tests/timing/sequencer_test.cpp), written from the walk's documented order (raster.hpp:
// top-level tiles in row-major order from the bounding box's aligned corner, a partial tile's
// children recursively in the same order, clipped to the box) and the tile test's definition (a
// tile is rejected when some edge is outside at all four corner samples, accepted when every edge
// is inside at all four and the tile lies inside the box; a last-level tile that is neither is
// partial), evaluated in 128 bits; and the random triangles those tests walk.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <iterator>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "fixedpoint/core.hpp"
#include "fxr/common/records.hpp"
#include "fxr/setup/setup.hpp"
#include "setup/setup_test_util.hpp"

namespace fxr::test {

struct WalkOracle {
  using Key = std::tuple<int, int, int>;  // level, tx, ty
  const SetupTriangle& tri;
  const std::vector<int>& levels;
  int S;
  std::vector<Key> where;             // per test in depth-first order
  std::vector<WalkTest> tests;        // the same: level, outcome, quads
  std::map<Key, WalkOutcome> class_;  // the outcome of each tile

  fxp::i128 edge(int i, int px, int py) const {
    using fxp::i128;
    const i128 unit = i128(1) << (S + 1), half = i128(1) << S;
    const EdgeEq& e = tri.edge[i];
    return i128(e.a) * (i128(px) * unit + half) + i128(e.b) * (i128(py) * unit + half) + e.c -
           e.bias;
  }
  bool covered(int px, int py) const {
    const Rect& bb = tri.bbox;
    if (px < bb.x0 || py < bb.y0 || px >= bb.x1 || py >= bb.y1) return false;
    for (int i = 0; i < 3; ++i)
      if (edge(i, px, py) < 0) return false;
    return true;
  }
  void tile(std::size_t l, int tx, int ty) {
    const int T = levels[l];
    const Rect& bb = tri.bbox;
    where.emplace_back(int(l), tx, ty);
    tests.push_back(WalkTest{0, std::uint8_t(l), WalkOutcome::Reject});
    WalkTest& t = tests.back();
    bool all_in = true;
    for (int i = 0; i < 3; ++i) {
      int out = 0;
      for (int c = 0; c < 4; ++c)
        out += edge(i, tx + (c & 1) * (T - 1), ty + (c >> 1) * (T - 1)) < 0;
      if (out == 4) {
        class_[where.back()] = WalkOutcome::Reject;
        return;
      }
      all_in = all_in && out == 0;
    }
    const bool inside = tx >= bb.x0 && ty >= bb.y0 && tx + T <= bb.x1 && ty + T <= bb.y1;
    if (all_in && inside) {
      t.outcome = WalkOutcome::Accept;
      t.quads = std::uint32_t(T / 2) * std::uint32_t(T / 2);
    } else if (l + 1 == levels.size()) {
      t.outcome = WalkOutcome::Partial;
      for (int qy = std::max(ty, bb.y0 & ~1); qy < std::min(ty + T, bb.y1); qy += 2)
        for (int qx = std::max(tx, bb.x0 & ~1); qx < std::min(tx + T, bb.x1); qx += 2)
          t.quads += covered(qx, qy) || covered(qx + 1, qy) || covered(qx, qy + 1) ||
                     covered(qx + 1, qy + 1);
    } else {
      t.outcome = WalkOutcome::Descend;
    }
    class_[where.back()] = t.outcome;
    if (t.outcome != WalkOutcome::Descend) return;
    const int C = levels[l + 1];
    for (int cy = std::max(ty, bb.y0 & ~(C - 1)); cy < std::min(ty + T, bb.y1); cy += C)
      for (int cx = std::max(tx, bb.x0 & ~(C - 1)); cx < std::min(tx + T, bb.x1); cx += C)
        tile(l + 1, cx, cy);
  }
  void run() {
    const int T = levels[0];
    const Rect& bb = tri.bbox;
    if (bb.empty()) return;
    for (int ty = bb.y0 & ~(T - 1); ty < bb.y1; ty += T)
      for (int tx = bb.x0 & ~(T - 1); tx < bb.x1; tx += T)
        tile(0, tx, ty);
  }
  // The tiles handed to quad coverage (accepted, or partial at the last level): each one's
  // position in the walk's tests, counting from 1.
  std::vector<std::uint32_t> emits() const {
    std::vector<std::uint32_t> e;
    for (std::size_t i = 0; i < tests.size(); ++i)
      if (tests[i].outcome == WalkOutcome::Accept || tests[i].outcome == WalkOutcome::Partial)
        e.push_back(std::uint32_t(i + 1));
    return e;
  }
};

// A walk's recorded tile tests (rasterize_streamed's `tests`) equal the oracle's: level, outcome
// and quads of each, in order. n names the triangle in a failure.
inline void expect_same_tests(const std::vector<WalkTest>& got, const std::vector<WalkTest>& want,
                              int n) {
  ASSERT_EQ(got.size(), want.size()) << "triangle " << n;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].level, want[i].level) << "triangle " << n << " test " << i;
    ASSERT_EQ(int(got[i].outcome), int(want[i].outcome)) << "triangle " << n << " test " << i;
    ASSERT_EQ(got[i].quads, want[i].quads) << "triangle " << n << " test " << i;
  }
}

// A random window triangle in a 512 x 512 viewport for the walk tests: a tile-level set from
// `level_sets`, S in {2, 4, 8}, a size from half a pixel to 300 pixels, a third of them slivers
// along their first edge.
struct RandomWalkTriangle {
  std::vector<int> levels;
  int S = 0;
  WindowTriangle w;
};

inline RandomWalkTriangle random_walk_triangle(std::mt19937_64& rng,
                                               const std::vector<std::vector<int>>& level_sets) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double scales[] = {0.5, 4.0, 20.0, 90.0, 300.0};
  RandomWalkTriangle r;
  r.levels = level_sets[rng() % level_sets.size()];
  r.S = std::array<int, 3>{2, 4, 8}[rng() % 3];
  const double scale = scales[rng() % std::size(scales)];
  const double cx = u(rng) * 512, cy = u(rng) * 512;
  for (int i = 0; i < 3; ++i) {
    r.w.v[i].x = float(cx + scale * (u(rng) - 0.5));
    r.w.v[i].y = float(cy + scale * (u(rng) - 0.5));
  }
  if (rng() % 3 == 0) {  // a sliver along the first edge
    r.w.v[2].x = float(0.5 * (r.w.v[0].x + r.w.v[1].x) + (u(rng) - 0.5));
    r.w.v[2].y = float(0.5 * (r.w.v[0].y + r.w.v[1].y) + (u(rng) - 0.5));
  }
  return r;
}

// `draws` random walk triangles (random_walk_triangle) set up in a 512 x 512 viewport (top-left
// rule, the triangle's S and tile levels); for each that sets up, the oracle's walk is run and
// f(n, ctx, st, oracle) called, n the draw. Stops at a fatal failure; returns how many set up.
template <class F>
long for_each_walked_triangle(std::mt19937_64& rng, const std::vector<std::vector<int>>& level_sets,
                              int draws, F&& f) {
  long triangles = 0;
  for (int n = 0; n < draws; ++n) {
    const RandomWalkTriangle rt = random_walk_triangle(rng, level_sets);
    const Ctx ctx =
        make_ctx(ctx_precision(rt.S, TieRule::TopLeft, rt.levels), Rect{0, 0, 512, 512});
    SetupStats ss;
    const auto st = setup_triangle(ctx.setup, rt.w, ss);
    if (!st) continue;
    ++triangles;
    WalkOracle o{*st, rt.levels, rt.S, {}, {}, {}};
    o.run();
    f(n, ctx, *st, o);
    if (::testing::Test::HasFatalFailure()) break;
  }
  return triangles;
}

}  // namespace fxr::test
