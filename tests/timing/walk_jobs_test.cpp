// The streaming walk (tile_walk.tile_jobs): the walk's jobs cut where the walk found each tile for
// quad coverage (TileGroupWork::first_emit), and the cycles that follow from it, derived by hand
// from the rules of fxr/timing/timing.hpp on hand-built traces.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fxr/timing/timing.hpp"

namespace {

using fxr::timing::Job;
using fxr::timing::PassTrace;
using fxr::timing::StageSpec;
using fxr::timing::TileGroupWork;
using fxr::timing::TimingConfig;

// One accepted triangle with one tile group: `tested` tile tests per level, `partial` partial
// tiles of the last level (no quads covered), found at the given test numbers.
PassTrace one_group(std::vector<int> levels, std::vector<std::uint32_t> tested,
                    std::uint32_t partial, std::vector<std::uint32_t> emits) {
  PassTrace p;
  p.name = "main";
  p.tile_levels = std::move(levels);
  p.setup.push_back({});
  p.walk_groups.push_back(1);
  TileGroupWork g;
  for (std::size_t l = 0; l < tested.size(); ++l)
    g.tested[l] = tested[l];
  g.partial_last = partial;
  g.emit_count = std::uint32_t(emits.size());
  p.groups.push_back(g);
  p.emits.assign(emits.begin(), emits.end());
  return p;
}

TimingConfig streaming(int descend_latency = 0) {
  return fxr::timing::parse_timing_config(
      R"({"setup": {"cycles_per_triangle": 1, "latency": 1},
          "tile_walk": {"tiles_per_cycle": [1], "latency": 1, "tile_jobs": true, "descend_latency": )" +
          std::to_string(descend_latency) + R"(},
          "coverage": {"units": 1, "initiation_interval": 1, "latency": 1, "fifo": 1},
          "memory": {"enabled": false}})",
      "streaming.json");
}

std::vector<Job> walk_of(const TimingConfig& c, const PassTrace& p) {
  for (const StageSpec& s : fxr::timing::build_stages(c, p))
    if (s.name == "tile_walk") return s.jobs;
  ADD_FAILURE() << "no tile_walk stage";
  return {};
}

void expect_jobs(const std::vector<Job>& got, const std::vector<Job>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].work, want[i].work) << "job " << i;
    EXPECT_EQ(got[i].children, want[i].children) << "job " << i;
    EXPECT_EQ(got[i].pops, want[i].pops) << "job " << i;
  }
}

// At one test per cycle a tile's job is the tests since the previous tile's, up to its own; the
// tests after the last tile are a job without a hand-over. The first job takes the triangle.
TEST(StreamingWalk, JobsCutWhereTheTilesWereFound) {
  const TimingConfig c = streaming();
  expect_jobs(walk_of(c, one_group({8}, {20}, 3, {1, 2, 3})),
              {{1, 1, true}, {1, 1, false}, {1, 1, false}, {17, 0, false}});
  expect_jobs(walk_of(c, one_group({8}, {20}, 3, {18, 19, 20})),
              {{18, 1, true}, {1, 1, false}, {1, 1, false}});
  expect_jobs(walk_of(c, one_group({8}, {6}, 1, {2})), {{2, 1, true}, {4, 0, false}});
  // Without the positions (a trace that has none) the group stays one job.
  expect_jobs(walk_of(c, one_group({8}, {20}, 3, {})), {{20, 3, true}});
  // tile_jobs off: one job per group, as before.
  TimingConfig grouped = c;
  grouped.tile_walk.tile_jobs = false;
  expect_jobs(walk_of(grouped, one_group({8}, {20}, 3, {1, 2, 3})), {{20, 1, true}});
}

// The first group's descent (descend_latency 4, one level down: 4 cycles) is a job of its own
// that takes the triangle; the tests of the upper level happen during it, so the group's work,
// max(1, 5 - 4, 4) = 4 cycles, is that of its last 4 tests (numbers 2..5): the tiles found at
// tests 3 and 5 end their jobs after 2 and 4 of those cycles.
TEST(StreamingWalk, AfterADescentTheWorkIsThatOfTheLastTests) {
  expect_jobs(walk_of(streaming(4), one_group({16, 4}, {1, 4}, 2, {3, 5})),
              {{4, 0, true}, {2, 1, false}, {2, 1, false}});
  // Found at tests 2 and 3 (before the work's share starts): still one cycle per hand-over,
  // then the rest.
  expect_jobs(walk_of(streaming(4), one_group({16, 4}, {1, 4}, 2, {2, 3})),
              {{4, 0, true}, {1, 1, false}, {1, 1, false}, {2, 0, false}});
}

// The cycles (coverage: 16 quad slots per 8x8 tile at one per cycle, latency 1, a 1-deep FIFO;
// every other latency 1):
//  tiles found first (tests 1, 2, 3): setup hands the triangle over in cycle 0; the walk hands
//  A over in 1; coverage takes A in 2 (busy 2..17) and the walk B in 2 (into the FIFO); C,
//  found in 3, waits until coverage takes B in 18, and is handed over in 18; the walk's 17
//  remaining tests run 19..35 while coverage does B (18..33) and C (34..49): valid in 50.
//  tiles found last (tests 18, 19, 20): A handed over in 18, taken in 19 (busy 19..34), B in 19,
//  C waits until 35; coverage does B 35..50, C 51..66: valid in 67.
// With the tiles spread over the group's tests (the model before positions were recorded) both
// orders took the same cycles; a walk that finds its tiles late keeps coverage waiting.
TEST(StreamingWalk, WhereTheTilesAreFoundSetsTheCycles) {
  const TimingConfig c = streaming();
  fxr::timing::WorkTrace first, last;
  first.passes.push_back(one_group({8}, {20}, 3, {1, 2, 3}));
  last.passes.push_back(one_group({8}, {20}, 3, {18, 19, 20}));
  EXPECT_EQ(fxr::timing::run_timing(c, first).cycles, 50u);
  EXPECT_EQ(fxr::timing::run_timing(c, last).cycles, 67u);
}

TEST(StreamingWalk, InconsistentPositionsAreRefused) {
  const TimingConfig c = streaming();
  PassTrace p = one_group({8}, {20}, 2, {5, 5});  // not increasing
  EXPECT_THROW(fxr::timing::build_stages(c, p), std::invalid_argument);
  p = one_group({8}, {20}, 2, {5, 21});  // beyond the group's tests
  EXPECT_THROW(fxr::timing::build_stages(c, p), std::invalid_argument);
  p = one_group({8}, {20}, 2, {5, 6});
  p.emits.pop_back();  // the group claims more positions than the trace holds
  EXPECT_THROW(fxr::timing::build_stages(c, p), std::invalid_argument);
}

}  // namespace
