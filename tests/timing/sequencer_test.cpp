// The tile sequencer's order (fxr::timing::sequencer_order) and the walk's test recording it is
// built from (rasterize_streamed's `tests`, the trace's PassTrace::tests), against independent
// implementations written here: a depth-first walk from the walk's documented order and the tile
// test's definition (tests/common/walk_oracle.hpp, evaluated in 128 bits), and a sequencer
// written as the RTL's (rtl_ref/rtl/fxr_raster_top.sv: a stack of generators, each stepping over
// a tile range in row-major order; a descending tile's result pushes its children's generator on
// top `delay` cycles after its issue; the generators carry tile coordinates, not test indices).
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <map>
#include <random>
#include <tuple>

#include "common/walk_oracle.hpp"
#include "fxr/timing/timing.hpp"
#include "setup/setup_test_util.hpp"

namespace fxr::test {
namespace {

using timing::SequencedTest;
using Key = WalkOracle::Key;

// The RTL's sequencer, stall-free: per cycle one test from the generator on top of the stack;
// a tile above the last level is classified `delay` - 1 cycles later, at the end of that cycle
// a descending one pushes its children's generator. Returns (tile, the parent's position + 1).
std::vector<std::pair<Key, std::uint32_t>> rtl_order(const WalkOracle& o, int delay) {
  struct Gen {
    int level, x0, x1, y0, y1, cx, cy;
    std::uint32_t parent;
  };
  const Rect& bb = o.tri.bbox;
  const int L = int(o.levels.size());
  std::vector<std::pair<Key, std::uint32_t>> out;
  if (bb.empty()) return out;
  const int m0 = ~(o.levels[0] - 1);
  std::vector<Gen> stack{{0, bb.x0 & m0, bb.x1, bb.y0 & m0, bb.y1, bb.x0 & m0, bb.y0 & m0, 0}};
  std::deque<std::pair<int, std::size_t>> results;  // (cycles left, position)
  while (!stack.empty() || !results.empty()) {
    if (!stack.empty()) {
      Gen& g = stack.back();
      const Key k{g.level, g.cx, g.cy};
      out.emplace_back(k, g.parent);
      if (g.level + 1 < L) results.emplace_back(delay, out.size() - 1);
      const int step = o.levels[std::size_t(g.level)];
      if (g.cx + step < g.x1) {
        g.cx += step;
      } else {
        g.cx = g.x0;
        g.cy += step;
        if (g.cy >= g.y1) stack.pop_back();
      }
    }
    for (auto& r : results)
      --r.first;
    if (!results.empty() && results.front().first == 0) {
      const std::size_t p = results.front().second;
      results.pop_front();
      const auto [l, tx, ty] = out[p].first;
      if (o.class_.at(out[p].first) == WalkOutcome::Descend) {
        const int T = o.levels[std::size_t(l)], C = o.levels[std::size_t(l) + 1];
        const int x0 = std::max(tx, bb.x0 & ~(C - 1)), y0 = std::max(ty, bb.y0 & ~(C - 1));
        stack.push_back(Gen{l + 1, x0, std::min(tx + T, bb.x1), y0, std::min(ty + T, bb.y1), x0, y0,
                            std::uint32_t(p + 1)});
      }
    }
  }
  return out;
}

TEST(Sequencer, RecordedTestsAndOrderEqualIndependentOnes) {
  std::mt19937_64 rng(test_seed(20261224));
  const std::vector<std::vector<int>> level_sets = {{8}, {16, 4}, {64, 16, 4}, {32, 8, 2}};
  long tests = 0, reordered = 0;
  std::vector<SequencedTest> seq;
  const auto walk = [&](int n, const Ctx& ctx, const SetupTriangle& st, const WalkOracle& o) {
    // The recording: the walk's tests, levels, outcomes and quads.
    std::vector<WalkTest> got;
    std::vector<Quad> scratch;
    RasterStats rs;
    rasterize_streamed(
        ctx.raster, st, scratch, rs, [](const std::vector<Quad>&, const TileCounts&) {}, nullptr,
        &got);
    expect_same_tests(got, o.tests, n);
    tests += long(got.size());

    // delay 1: the walk's own depth-first order.
    timing::sequencer_order(got, 1, seq);
    ASSERT_EQ(seq.size(), got.size());
    for (std::size_t i = 0; i < seq.size(); ++i)
      ASSERT_EQ(seq[i].test, i) << "triangle " << n;
    // The RTL's delay (a 3-stage classifier: children tested 4 cycles after their parent) and
    // others: the same tiles in the order of the independent sequencer, with its parents.
    for (const int delay : {2, 4, 7}) {
      timing::sequencer_order(got, delay, seq);
      const auto want = rtl_order(o, delay);
      ASSERT_EQ(seq.size(), want.size()) << "triangle " << n << " delay " << delay;
      for (std::size_t i = 0; i < seq.size(); ++i) {
        ASSERT_EQ(o.where[seq[i].test], want[i].first)
            << "triangle " << n << " delay " << delay << " position " << i;
        ASSERT_EQ(seq[i].parent, want[i].second)
            << "triangle " << n << " delay " << delay << " position " << i;
        if (delay == 4 && seq[i].test != i) ++reordered;
      }
    }
  };
  const long triangles = for_each_walked_triangle(rng, level_sets, 1200, walk);
  std::printf("%ld triangles, %ld tile tests, %ld out of depth-first order at delay 4\n", triangles,
              tests, reordered);
  EXPECT_GT(triangles, 800);
  EXPECT_GT(reordered, 1000);  // the orders differ: the comparison has something to compare
}

// By hand: a 32x32 box at 16, 4 (4 top tiles, the first partial with 2 children tested).
TEST(Sequencer, ChildrenInterruptTheSiblings) {
  using O = WalkOutcome;
  // Depth-first: A (descends: children a1, a2), B, C (descends: c1), D.
  const std::vector<WalkTest> t = {{0, 0, O::Descend}, {0, 1, O::Reject},  {4, 1, O::Partial},
                                   {0, 0, O::Reject},  {0, 0, O::Descend}, {0, 1, O::Partial},
                                   {0, 0, O::Accept}};
  std::vector<SequencedTest> seq;
  // The order at `delay`: (test, parent) per issue slot.
  const auto expect_order = [&](int delay,
                                const std::vector<std::pair<std::uint32_t, std::uint32_t>>& want) {
    timing::sequencer_order(t, delay, seq);
    ASSERT_EQ(seq.size(), want.size()) << delay;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      EXPECT_EQ(seq[i].test, want[i].first) << delay << " " << i;
      EXPECT_EQ(seq[i].parent, want[i].second) << delay << " " << i;
    }
  };
  // delay 2: A in slot 0, its children from slot 2 (after B): A B a1 a2; C in slot 4, D in 5,
  // C's child in 6.
  expect_order(2, {{0, 0}, {3, 0}, {1, 1}, {2, 1}, {4, 0}, {6, 0}, {5, 5}});
  // delay 4: A B C D in slots 0-3; A's children are pushed at the end of slot 3 (a1, a2 in 4,
  // 5); C's (tested in 2) at the end of slot 5: c1 in 6.
  expect_order(4, {{0, 0}, {3, 0}, {4, 0}, {6, 0}, {1, 1}, {2, 1}, {5, 3}});
  // Not a depth-first walk: a child after a rejected tile.
  const std::vector<WalkTest> bad = {{0, 0, O::Reject}, {0, 1, O::Reject}};
  EXPECT_THROW(timing::sequencer_order(bad, 4, seq), std::invalid_argument);
  const std::vector<WalkTest> childless = {{0, 0, O::Descend}, {0, 0, O::Reject}};
  EXPECT_THROW(timing::sequencer_order(childless, 4, seq), std::invalid_argument);
}

}  // namespace
}  // namespace fxr::test
