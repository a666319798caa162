// The logic-depth model (fxr/timing/logic_depth.hpp, docs/timing.md "Logic depth"): the level
// formulas and the default units' paths by hand, the calibration (the default precision gives
// every stage today's latency, each structural choice included), wider subpixels deepening the
// tile, coverage and depth units by the hand-computed amount on the tiny scene and the cycles by
// the derivable amount, a given latency overriding the derived one, and monotonicity: more bits
// never fewer levels, a shorter latency or fewer cycles.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "common/seed.hpp"
#include "common/tiny_scene.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/shade/render.hpp"
#include "fxr/timing/logic_depth.hpp"
#include "fxr/timing/timing.hpp"

namespace fxr {
namespace {

using timing::add_levels;
using timing::mul_levels;
using timing::rom_levels;
using timing::stage_latencies;
using timing::TimingConfig;
using timing::unit_levels;
using timing::wallace_stages;

TEST(LogicDepth, LevelFormulasByHand) {
  EXPECT_EQ(add_levels(1), 1);
  EXPECT_EQ(add_levels(2), 1);
  EXPECT_EQ(add_levels(3), 2);
  EXPECT_EQ(add_levels(48), 6);  // 32 < 48 <= 64
  EXPECT_EQ(add_levels(64), 6);
  EXPECT_EQ(add_levels(65), 7);
  EXPECT_EQ(add_levels(101), 7);
  EXPECT_EQ(wallace_stages(1), 0);
  EXPECT_EQ(wallace_stages(2), 0);
  EXPECT_EQ(wallace_stages(3), 1);
  EXPECT_EQ(wallace_stages(4), 2);  // 4 -> 3 -> 2
  EXPECT_EQ(wallace_stages(8), 4);  // 8 -> 6 -> 4 -> 3 -> 2
  // 25 -> 17 (8 triples + 1) -> 12 (5 + 2) -> 8 (4) -> 6 (2 + 2) -> 4 -> 3 -> 2
  EXPECT_EQ(wallace_stages(25), 7);
  // 43 -> 29 -> 20 -> 14 -> 10 -> 7 -> 5 -> 4 -> 3 -> 2 (Dadda's 43..63 rows: 9 stages)
  EXPECT_EQ(wallace_stages(43), 9);
  EXPECT_EQ(mul_levels(25, 24), 7 + 6);  // 24 rows: 7 stages; a 49-bit adder: 6
  EXPECT_EQ(mul_levels(8, 17), 4 + 5);
  EXPECT_EQ(rom_levels(8), 3 + 2);  // decode 3, word line 1, read 1
  EXPECT_EQ(rom_levels(1), 1 + 2);
}

// The default precision's budgets: coord_bits 24, edge_coef_bits 25, edge_value_bits 48,
// depth_coef_bits 76, depth_eval_bits 101, depth_out_bits 24, persp_sum_bits 79.
//   tile / coverage: AB x CB 13, the 3:2 1, E (48 bits) 6, the step 6 = 26;
//   depth: dx (25 bits) 5, DC x (CB+1) (25 rows: 7, 102 bits: 7) 14, 3:2 + 101 bits 8, the step
//     7, the clamp 7, rnd_conv 7, the D24 test 5 = 53;
//   reciprocal (M 24, T 8, R 24, W 26, k 1): table 5; m r 25 x 27 (7 + 6) 13, rounding (52) 6,
//     2 - p (28) 5, r (2 - p) 27 x 28 (7 + 6) 13, rounding (55) 6 = 43; output (27) 5: 53;
//   interp (QF 30, BF 16, AF 16): E q 48 x 30 (8 + 7) 15, 3:2 + 79 bits 8, n r 78 x 25 (7 + 7)
//     14, rounding (103) 7, fix-up (18) 5, blend 17 x 33 (6 + 6) 12, 3:2 + 48 bits 7,
//     rounding 6 = 74;
//   texture (SB 8, LF 8, CF 16): rounding (16) 4, 2^SB - alpha (9) 4, weights 9 x 9 (4 + 5) 9,
//     texel 17 x 8 (4 + 5) 9, two 3:2 + 24 bits 7, blend 9 x 24 (4 + 6) 10, sum and rounding
//     (32) 5 + 5 = 53.
// The default levels_per_cycle is what the RTL coverage and depth units fit per cycle.
TEST(LogicDepth, DefaultUnitsByHand) {
  const timing::UnitLevels u = unit_levels(PrecisionConfig{});
  EXPECT_EQ(u.tile_walk, 26);
  EXPECT_EQ(u.coverage, 26);
  EXPECT_EQ(u.depth, 53);
  EXPECT_EQ(u.reciprocal, 53);
  EXPECT_EQ(u.interp, 74);
  EXPECT_EQ(u.texture, 53);
  const int lpc = TimingConfig{}.logic.levels_per_cycle;
  EXPECT_EQ(lpc, (u.coverage + timing::coverage_quad_timing().latency - 1) /
                     timing::coverage_quad_timing().latency);
  EXPECT_EQ(lpc, (u.depth + timing::depth_unit_timing().latency - 1) /
                     timing::depth_unit_timing().latency);
}

// At the RTL's widths every stage has today's latency, for each structural choice (calibrated
// on its own) and each iteration count.
TEST(LogicDepth, TheDefaultPrecisionGivesTodaysLatencies) {
  const TimingConfig c;
  std::vector<PrecisionConfig> ps(1);
  for (DepthFormat f : {DepthFormat::D16, DepthFormat::D32F})
    ps.emplace_back().depth_format = f;
  ps.emplace_back().depth_rounding = fxp::Quant::Trn;
  ps.emplace_back().interpolation = InterpMode::Affine;
  ps.emplace_back().vertex_arithmetic = VertexArithmetic::FP64;
  for (int k = 0; k <= 4; ++k)
    ps.emplace_back().recip_iterations = k;
  for (const PrecisionConfig& p : ps) {
    const timing::StageLatencies s = stage_latencies(c, p);
    EXPECT_EQ(s.levels, s.calibration);
    EXPECT_EQ(s.tile_walk, 2);
    EXPECT_EQ(s.coverage, timing::coverage_quad_timing().latency);
    EXPECT_EQ(s.depth, timing::depth_unit_timing().latency);
    EXPECT_EQ(s.interp, 4);
    EXPECT_EQ(s.texture, 16);
    EXPECT_EQ(s.reciprocal.latency, timing::reciprocal_timing(p.recip_iterations).latency);
    EXPECT_EQ(s.reciprocal.initiation_interval, 1);
    EXPECT_EQ(s.reciprocal.latency, c.reciprocal(p.recip_iterations).latency);
  }
}

// Wider reciprocal outputs: R = 40 (W = 42): m r 25 x 43 (7 + 7) 14, rounding (68) 7, 2 - p (44)
// 6, r (2 - p) 43 x 44 (9 + 7) 16, rounding (87) 7: a step of 50 (+7); output (43) 6 (+1): 61,
// 8 levels more, one cycle: 5 (and II 5 when iterative). R = 16 (W = 18): step 12 + 6 + 5 + 12 + 6
// = 41, output 5: 51, 2 levels fewer, not a whole cycle: 4.
TEST(LogicDepth, ReciprocalWidthsMoveItsLatency) {
  PrecisionConfig p;
  p.recip_output_bits = 40;
  EXPECT_EQ(unit_levels(p).reciprocal, 61);
  EXPECT_EQ(stage_latencies(TimingConfig{}, p).reciprocal.latency, 5);
  TimingConfig iterative;
  iterative.interp.reciprocal_pipelined = false;
  EXPECT_EQ(stage_latencies(iterative, p).reciprocal.initiation_interval, 5);
  p.recip_iterations = 3;  // three steps of 7 more levels each, and the output's 1: 22, 3 cycles
  EXPECT_EQ(stage_latencies(TimingConfig{}, p).reciprocal.latency, 8 + 3);
  p = PrecisionConfig{};
  p.recip_output_bits = 16;
  EXPECT_EQ(unit_levels(p).reciprocal, 51);
  EXPECT_EQ(stage_latencies(TimingConfig{}, p).reciprocal.latency, 4);
  TimingConfig given;
  given.interp.reciprocal_latency = 4;
  p.recip_output_bits = 40;
  EXPECT_EQ(stage_latencies(given, p).reciprocal.latency, 4);
}

// S = 16: coord_bits 32, edge_coef_bits 33, edge_value_bits 64, depth_coef_bits 92,
// depth_eval_bits 125. Tile / coverage: 33 x 32 (32 rows: 8 stages, 65 bits: 7) 15, 3:2 1,
// 64 bits 6 + 6 = 28 (+2); depth: dx (33) 6, 92 x 33 (8 + 7) 15, 3:2 + 125 bits 8, 7 + 7 + 7, the
// D24 test 5 = 55 (+2). Two levels more each: one register more in the walk (2 -> 3), coverage
// (3 -> 4) and depth (6 -> 7); interpolator, reciprocal and filter unchanged. S = 4 (coord 20,
// coef 21, value 40, depth 68 / 89): 26 and 53, the default's latencies.
TEST(LogicDepth, WiderSubpixelsDeepenTheEdgeAndDepthUnits) {
  PrecisionConfig p;
  p.subpixel_bits = 16;
  const timing::UnitLevels u = unit_levels(p);
  EXPECT_EQ(u.coverage, 28);
  EXPECT_EQ(u.tile_walk, 28);
  EXPECT_EQ(u.depth, 55);
  const timing::StageLatencies s = stage_latencies(TimingConfig{}, p);
  EXPECT_EQ(s.tile_walk, 3);
  EXPECT_EQ(s.coverage, 4);
  EXPECT_EQ(s.depth, 7);
  EXPECT_EQ(s.interp, 4);
  EXPECT_EQ(s.texture, 16);
  EXPECT_EQ(s.reciprocal.latency, 4);
  p.subpixel_bits = 4;
  EXPECT_EQ(unit_levels(p).coverage, 26);
  EXPECT_EQ(unit_levels(p).depth, 53);
  EXPECT_EQ(stage_latencies(TimingConfig{}, p).depth, 6);
}

timing::WorkTrace tiny_trace(const std::vector<std::string>& sets) {
  const std::string path = fxr::test::test_temp_path("fxr_logic_tiny", ".json");
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(fxr::test::tiny_scene("flat").c_str(), f);
  std::fclose(f);
  const Scene s = load_scene(path, sets);
  std::remove(path.c_str());
  timing::WorkRecorder rec;
  render_effects(s, &rec);
  return rec.take();
}

const timing::StageResult& stage(const timing::TimingReport& r, const std::string& name) {
  for (const auto& s : r.stages)
    if (s.name == name) return s;
  ADD_FAILURE() << "no stage " << name;
  return r.stages.front();
}

// The hand-derived configuration of WorkTrace.TinySceneCyclesByHand (the depth unit the only slow
// stage: 256 busy cycles from cycle 7, frame 264), with the walk's, coverage's and depth's
// latencies of 1 made calibration points. At S = 16 the tiny scene's vertices still lie on whole
// pixels (the same 20 quads) and each of the three takes one register more (2 levels more, see
// above): the first quad reaches the depth unit 2 cycles later (walk + coverage), which is then
// busy in cycles 9 .. 264 and hands its last quad over one cycle later than before (its own
// register): ROP in 266, valid in 267 = 264 + 3.
TEST(LogicDepth, WiderSubpixelsCostTheTinySceneItsRegisters) {
  const std::string cfg_text = R"({
    "vertex": {"cycles_per_vertex": 0, "cycles_per_lighting": 0, "latency": 1},
    "clip": {"latency": 1}, "setup": {"cycles_per_triangle": 1, "latency": 1},
    "tile_walk": {"tiles_per_cycle": 1, "latency": 1, "latency_from_widths": true},
    "coverage": {"latency": 1, "latency_from_widths": true},
    "depth": {"units": 1, "initiation_interval": 4, "latency": 1, "latency_from_widths": true},
    "rop": {"latency": 1},
    "memory": {"enabled": false}})";
  const TimingConfig cfg = timing::parse_timing_config(cfg_text, "tiny-timing.json");
  const timing::WorkTrace t8 = tiny_trace({});
  const timing::WorkTrace t16 = tiny_trace({"precision.subpixel_bits=16"});
  ASSERT_EQ(t16.passes.back().quads.size(), 20u);
  EXPECT_EQ(t16.passes.back().precision.subpixel_bits, 16);
  const timing::TimingReport r8 = timing::run_timing(cfg, t8);
  const timing::TimingReport r16 = timing::run_timing(cfg, t16);
  EXPECT_EQ(r8.cycles, 264u);
  EXPECT_EQ(r16.cycles, 267u);
  EXPECT_EQ(stage(r16, "tile_walk").latency, 2);
  EXPECT_EQ(stage(r16, "coverage").latency, 2);
  EXPECT_EQ(stage(r16, "depth").latency, 2);
  EXPECT_EQ(stage(r16, "depth").busy, 256u);
  EXPECT_EQ(stage(r16, "depth").starved, 9u);
  // Given latencies (the TinySceneCyclesByHand file) do not move: 264 at S = 16 too.
  const TimingConfig fixed = timing::parse_timing_config(
      R"({
    "vertex": {"cycles_per_vertex": 0, "cycles_per_lighting": 0, "latency": 1},
    "clip": {"latency": 1}, "setup": {"cycles_per_triangle": 1, "latency": 1},
    "tile_walk": {"tiles_per_cycle": 1, "latency": 1}, "coverage": {"latency": 1},
    "depth": {"units": 1, "initiation_interval": 4, "latency": 1}, "rop": {"latency": 1},
    "memory": {"enabled": false}})",
      "tiny-timing.json");
  EXPECT_EQ(timing::run_timing(fixed, t16).cycles, 264u);
  // The default configuration: the latencies of the wider units, and a slower frame.
  const timing::TimingReport d8 = timing::run_timing(TimingConfig{}, t8);
  const timing::TimingReport d16 = timing::run_timing(TimingConfig{}, t16);
  EXPECT_EQ(stage(d16, "coverage").latency, 4);
  EXPECT_EQ(stage(d16, "depth").latency, 7);
  EXPECT_EQ(stage(d16, "tile_walk").latency, 3);
  EXPECT_GT(d16.cycles, d8.cycles);
}

TEST(LogicDepth, AGivenLatencyOverridesTheDerivedOne) {
  PrecisionConfig p;
  p.subpixel_bits = 16;
  TimingConfig c = timing::parse_timing_config(R"({"coverage": {"latency": 3}})", "t.json");
  EXPECT_FALSE(c.coverage.latency_from_widths);
  EXPECT_TRUE(c.depth.latency_from_widths);
  EXPECT_EQ(stage_latencies(c, p).coverage, 3);
  EXPECT_EQ(stage_latencies(c, p).depth, 7);
  c = timing::timing_config_from_overrides({"depth.latency=9"});
  EXPECT_EQ(stage_latencies(c, p).depth, 9);
  c = timing::timing_config_from_overrides({"depth.latency=9", "depth.latency_from_widths=true"});
  EXPECT_EQ(stage_latencies(c, p).depth, 10);  // 9 at the default widths, + 1
  c = timing::timing_config_from_overrides({"logic.levels_per_cycle=1"});
  EXPECT_EQ(stage_latencies(c, p).depth, 6 + 2);  // one register per level
  // The JSON form round-trips (latency_from_widths: true keeps the latency a calibration point).
  const TimingConfig d;
  const TimingConfig back =
      timing::parse_timing_config(timing::timing_config_to_json(d).dump(), "stats.json");
  EXPECT_EQ(timing::timing_config_to_json(back), timing::timing_config_to_json(d));
  EXPECT_EQ(stage_latencies(back, p).coverage, 4);
}

// More bits never fewer levels, a shorter latency or fewer cycles: from random valid precisions,
// one more bit of each width knob. Exception, by construction: subtexel_bits reaching
// coord_frac_bits turns the weights' rounding into a shift (one adder fewer).
TEST(LogicDepth, MoreBitsNeverFewerCycles) {
  std::mt19937_64 rng(fxr::test::test_seed(15));
  const auto pick = [&](int lo, int hi) { return lo + int(rng() % std::uint64_t(hi - lo + 1)); };
  const timing::WorkTrace trace = tiny_trace({});
  TimingConfig iterative;
  iterative.interp.reciprocal_pipelined = false;
  iterative.logic.levels_per_cycle = 4;
  int checked = 0;
  for (int round = 0; round < 40; ++round) {
    PrecisionConfig p;
    p.subpixel_bits = pick(0, 16);
    p.guard_band_bits = pick(10, 16);
    p.max_viewport_bits = pick(8, p.guard_band_bits);
    p.depth_format = round % 3 == 0 ? DepthFormat::D16 : DepthFormat::D24;
    p.depth_plane_guard_bits = pick(1, 8);
    p.inv_w_bits = pick(8, 40);
    p.bary_frac_bits = pick(4, 30);
    p.attr_frac_bits = pick(4, 16);
    p.recip_input_bits = pick(8, 40);
    p.recip_table_bits = pick(1, 8);
    p.recip_iterations = pick(0, 3);
    p.recip_output_bits = pick(4, 40);
    p.texture.subtexel_bits = pick(0, 16);
    p.texture.lod_frac_bits = pick(0, 16);
    p.texture.coord_frac_bits = pick(4, 24);
    try {
      derive_budgets(p);
    } catch (const ConfigError&) {
      continue;
    }
    std::vector<PrecisionConfig> wider;
    const auto more = [&](auto member) {
      PrecisionConfig q = p;
      ++(q.*member);
      wider.push_back(q);
    };
    for (auto m : {&PrecisionConfig::subpixel_bits, &PrecisionConfig::guard_band_bits,
                   &PrecisionConfig::max_viewport_bits, &PrecisionConfig::depth_plane_guard_bits,
                   &PrecisionConfig::depth_vertex_frac_bits, &PrecisionConfig::inv_w_bits,
                   &PrecisionConfig::bary_frac_bits, &PrecisionConfig::attr_frac_bits,
                   &PrecisionConfig::recip_input_bits, &PrecisionConfig::recip_table_bits,
                   &PrecisionConfig::recip_output_bits})
      more(m);
    for (auto m : {&TexturePrecision::subtexel_bits, &TexturePrecision::lod_frac_bits,
                   &TexturePrecision::coord_frac_bits}) {
      PrecisionConfig q = p;
      ++(q.texture.*m);
      if (m == &TexturePrecision::subtexel_bits &&
          q.texture.subtexel_bits >= q.texture.coord_frac_bits)
        continue;
      wider.push_back(q);
    }
    const timing::UnitLevels u0 = unit_levels(p);
    for (const PrecisionConfig& q : wider) {
      try {
        derive_budgets(q);
      } catch (const ConfigError&) {
        continue;
      }
      const timing::UnitLevels u = unit_levels(q);
      EXPECT_GE(u.tile_walk, u0.tile_walk);
      EXPECT_GE(u.coverage, u0.coverage);
      EXPECT_GE(u.depth, u0.depth);
      EXPECT_GE(u.reciprocal, u0.reciprocal);
      EXPECT_GE(u.interp, u0.interp);
      EXPECT_GE(u.texture, u0.texture);
      for (const TimingConfig& c : {TimingConfig{}, iterative}) {
        timing::WorkTrace a = trace, b = trace;
        // The pass's own facts (tile levels, mode, iterations) stay the trace's; its widths vary.
        PrecisionConfig pa = p, pb = q;
        pa.recip_iterations = pb.recip_iterations = a.passes.back().recip_iterations;
        a.passes.back().precision = pa;
        b.passes.back().precision = pb;
        EXPECT_LE(timing::run_timing(c, a).cycles, timing::run_timing(c, b).cycles);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace fxr
