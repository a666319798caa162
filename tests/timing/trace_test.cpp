// The work trace and the whole-unit timing model on real renders: the recorder changes nothing,
// the trace agrees with every block's own counters, a tiny scene's counts and cycles derived by
// hand, the precision choices that must change cycles do, and monotonicity / determinism at the
// configuration level.
#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "common/tiny_scene.hpp"
#include "fxr/pipeline/stats_json.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/shade/render.hpp"
#include "fxr/timing/timing.hpp"

namespace fxr {
namespace {

using fxr::test::tiny_scene;

using timing::PassTrace;
using timing::TimingConfig;
using timing::WorkRecorder;

int bits(std::uint8_t m) {
  return __builtin_popcount(unsigned(m) & 0xFu);
}

Scene scene_file(const std::string& name, const std::vector<std::string>& sets = {}) {
  return load_scene(std::string(FXR_SOURCE_DIR) + "/scenes/" + name, sets);
}

nlohmann::ordered_json without_host(nlohmann::ordered_json j) {
  j.erase("host");
  return j;
}

// A recorded render draws triangle by triangle; an unrecorded one clips a batch of triangles, sets
// up a batch, walks each and defers its programs' quads to the end of the batch
// (RasterCore::draw(span)). The two must give the same bytes and every count the same: this
// compares them on scenes of several objects with programs, shadow and cube passes.
TEST(WorkTrace, RecorderLeavesEveryOutputUntouched) {
  const std::vector<Scene> scenes = {
      scene_file("default.json"),
      scene_file("fx-shadow.json", {"lights[0].shadow.size=256", "lights[0].shadow.pcf=true"}),
      scene_file("fx-mipmap.json"),
      scene_file("fx-cubemap.json"),
      scene_file("fx-sphere-shading.json", {"objects[0].shading=phong"}),
      // Shadows, a cube map, a normal map and a texture in one frame (the program's texel taps
      // recorded from every unit at once).
      scene_file("fx-shadow.json",
                 {"lights[0].shadow.size=256", "lights[0].shadow.pcf=true",
                  R"(objects[0].material={"texture": {"pattern": "checker", "size": 64}})",
                  R"(objects[1].material.normal_map={"pattern": "grid", "size": 32, "cells": 4})",
                  R"(objects[2].material.environment_map={"pattern": "sky", "size": 32})"}),
      scene_file("fx-bump-displace.json"),
  };
  for (const Scene& s : scenes) {
    SCOPED_TRACE(s.source);
    const EffectsResult a = render_effects(s);
    WorkRecorder rec;
    const EffectsResult b = render_effects(s, &rec);
    EXPECT_EQ(a.main.fb.color, b.main.fb.color);
    EXPECT_EQ(a.main.fb.depth.data(), b.main.fb.depth.data());
    EXPECT_EQ(a.main.fb.coverage, b.main.fb.coverage);
    EXPECT_EQ(without_host(stats_to_json(a.main.stats)), without_host(stats_to_json(b.main.stats)));
    EXPECT_EQ(effects_stats_to_json(a.composition, a.effects),
              effects_stats_to_json(b.composition, b.effects));
    EXPECT_FALSE(rec.trace().passes.empty());
  }
}

// Everything the trace holds is also counted by the blocks themselves (Stats): the two must agree.
void expect_trace_matches(const PassTrace& p, const PipelineStats& s) {
  EXPECT_EQ(p.clip.size(), s.clip.triangles_in);
  std::uint64_t outputs = 0;
  for (const auto& c : p.clip)
    outputs += c.outputs;
  EXPECT_EQ(outputs, s.clip.triangles_out);
  EXPECT_EQ(p.setup.size(), s.setup.triangles_in);
  std::uint64_t accepted = 0;
  for (const auto& w : p.setup)
    accepted += w.outcome == timing::SetupOutcome::Accepted;
  EXPECT_EQ(accepted, s.setup.triangles_out);
  EXPECT_EQ(p.walk_groups.size(), s.setup.triangles_out);
  EXPECT_EQ(p.quads.size(), s.raster.quads);
  std::uint64_t group_quads = 0, covered = 0, live = 0, interpolated = 0, partial = 0;
  std::vector<std::uint64_t> tested(p.tile_levels.size()), acc(p.tile_levels.size());
  for (const auto& g : p.groups) {
    group_quads += g.quads;
    partial += g.partial_last;
    for (std::size_t l = 0; l < p.tile_levels.size(); ++l) {
      tested[l] += g.tested[l];
      acc[l] += g.accepted[l];
    }
  }
  for (const auto& q : p.quads) {
    covered += std::uint64_t(bits(q.covered));
    live += std::uint64_t(bits(q.live));
    interpolated += q.interpolated;
  }
  EXPECT_EQ(group_quads, s.raster.quads);
  EXPECT_EQ(covered, s.raster.fragments);
  EXPECT_EQ(live, s.depth.passed);
  EXPECT_EQ(interpolated, s.interp.fragments);
  ASSERT_EQ(s.raster.levels.size(), p.tile_levels.size());
  for (std::size_t l = 0; l < p.tile_levels.size(); ++l) {
    EXPECT_EQ(tested[l], s.raster.levels[l].tested) << l;
    EXPECT_EQ(acc[l], s.raster.levels[l].accepted) << l;
  }
  EXPECT_EQ(partial, s.raster.levels.back().partial);
}

TEST(WorkTrace, AgreesWithEveryBlocksCounters) {
  for (const Scene& s :
       {scene_file("default.json"), scene_file("fx-shadow.json", {"lights[0].shadow.size=256"}),
        scene_file("fx-bump-displace.json")}) {
    SCOPED_TRACE(s.source);
    WorkRecorder rec;
    const EffectsResult r = render_effects(s, &rec);
    const auto& passes = rec.trace().passes;
    ASSERT_EQ(passes.size(), r.effects.shadow_pass_pipeline.size() + 1);
    for (std::size_t i = 0; i + 1 < passes.size(); ++i) {
      EXPECT_EQ(passes[i].name, "shadow_depth[" + std::to_string(i) + "]");
      EXPECT_TRUE(passes[i].depth_only);
      EXPECT_TRUE(passes[i].fragments.empty());
      expect_trace_matches(passes[i], r.effects.shadow_pass_pipeline[i]);
    }
    const PassTrace& main = passes.back();
    EXPECT_EQ(main.name, "main");
    EXPECT_FALSE(main.depth_only);
    expect_trace_matches(main, r.main.stats);
    std::uint64_t vertices = 0, tex = 0, shadow = 0, lights = 0;
    for (const auto& o : main.objects)
      vertices += o.vertices;
    EXPECT_EQ(vertices, r.main.stats.vertex.vertices);
    EXPECT_EQ(main.lit_evaluations, r.main.stats.vertex.lighting.evaluations);
    for (const auto& f : main.fragments) {
      tex += f.texture_taps;
      shadow += f.shadow_taps;
      lights += f.light_terms;
    }
    const EffectStats& e = r.effects;
    EXPECT_EQ(tex, e.texture.texel_fetches + e.bump.texel_fetches + e.normal_map.texel_fetches);
    EXPECT_EQ(shadow, e.shadow.texel_compares);
    EXPECT_EQ(lights, e.fragment_lighting.light_terms);
  }
}

// The tiny scene by hand (tile levels 8 and 4). Lower triangle (inside: y <= x, y >= 4, x <= 12),
// bounding box [4, 12)^2. Level 8: tiles (0,0), (8,0), (0,8), (8,8) tested; (0,8) is rejected by
// the diagonal (y >= 8.5 > x <= 7.5 at every corner), the others are partial (none lies inside
// the bounding box). Level 4, one child each inside the box: (4,4) partial (the diagonal),
// (8,4) accepted (all corners below the diagonal, inside the box: 4 full quads), (8,8) partial.
// Partial (4,4) holds quads (4,4) diagonal, (6,4) full, (4,6) empty, (6,6) diagonal: 3 emitted,
// likewise (8,8): 10 quads. The upper triangle is the mirror image: 10 quads, the 4 diagonal
// quads shared. 20 quads, 64 fragments (the tie rule gives each diagonal pixel to one triangle).
// Tile groups in walk order (row-major from the bottom left), tests since the previous group:
//   lower: (0,0) l8 1, l4 1 partial 1, 3 quads; (8,0) l8 1, l4 1 accepted, 4 quads;
//          (8,8) l8 2 (with the rejected (0,8)), l4 1 partial 1, 3 quads
//   upper: (0,0) 1, 1 partial, 3 quads; (0,8) l8 2 (with the rejected (8,0)), l4 1 accepted,
//          4 quads; (8,8) 1, 1 partial, 3 quads.
TEST(WorkTrace, TinySceneCountsByHand) {
  WorkRecorder rec;
  const EffectsResult r = render_effects(parse_scene(tiny_scene("flat"), "tiny.json"), &rec);
  EXPECT_EQ(r.main.stats.raster.quads, 20u);
  EXPECT_EQ(r.main.stats.raster.fragments, 64u);
  ASSERT_EQ(rec.trace().passes.size(), 1u);
  const PassTrace& p = rec.trace().passes[0];
  ASSERT_EQ(p.objects.size(), 1u);
  EXPECT_EQ(p.objects[0].vertices, 4u);
  EXPECT_EQ(p.objects[0].triangles, 2u);
  ASSERT_EQ(p.clip.size(), 2u);
  EXPECT_EQ(p.clip[0].outcome, timing::ClipOutcome::Accepted);
  EXPECT_EQ(p.clip[0].outputs, 1u);
  ASSERT_EQ(p.setup.size(), 2u);
  EXPECT_EQ(p.setup[0].attributes, 0u);  // flat, unlit: no attribute channels
  EXPECT_EQ(p.walk_groups, (std::vector<std::uint32_t>{3, 3}));
  struct G {
    std::uint32_t t8, t4, a4, partial, quads;
  };
  const G expect[] = {{1, 1, 0, 1, 3}, {1, 1, 1, 0, 4}, {2, 1, 0, 1, 3},
                      {1, 1, 0, 1, 3}, {2, 1, 1, 0, 4}, {1, 1, 0, 1, 3}};
  ASSERT_EQ(p.groups.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const auto& g = p.groups[i];
    EXPECT_EQ(g.tested[0], expect[i].t8) << i;
    EXPECT_EQ(g.tested[1], expect[i].t4) << i;
    EXPECT_EQ(g.accepted[0], 0u) << i;
    EXPECT_EQ(g.accepted[1], expect[i].a4) << i;
    EXPECT_EQ(g.partial_last, expect[i].partial) << i;
    EXPECT_EQ(g.quads, expect[i].quads) << i;
  }
  int live = 0;
  for (const auto& q : p.quads) {
    EXPECT_EQ(q.live, q.covered);  // one layer: every covered pixel passes `less` against 1.0
    EXPECT_EQ(q.interpolated, 0u);
    live += bits(q.live);
  }
  EXPECT_EQ(live, 64);
}

// Cycles of the tiny scene by hand, with a configuration chosen so that the depth unit is the
// only slow stage: 1 unit at 4 cycles per pixel (64 pixels: 256 cycles), every latency 1, no
// vertex cost, 1 tile test per cycle.
//   vertex: triangle 0 in cycle 0 (no work), usable by clip in 1; clip (1 cycle) -> setup in 2
//   (1 cycle) -> walk in 3: group 1 tests 1 + 1 tiles in cycles 3-4, hands its tile job over in 4
//   -> coverage in 5: 4 quad slots (partial tile of 4), 3 quads, quad 0 handed over once
//   2 of 4 slots are done (2 * 3 >= 4), in cycle 6 -> depth takes it in cycle 7.
// From then on depth never waits (the 20 quads are all in its FIFO or ahead of it long before it
// has used 4 cycles per pixel), so it is busy in cycles 7 .. 7 + 256 - 1 = 262; the last quad
// reaches the ROP in 263 (1 cycle), valid in 264.
TEST(WorkTrace, TinySceneCyclesByHand) {
  WorkRecorder rec;
  render_effects(parse_scene(tiny_scene("flat"), "tiny.json"), &rec);
  const TimingConfig cfg = timing::parse_timing_config(R"({
    "vertex": {"cycles_per_vertex": 0, "cycles_per_lighting": 0, "latency": 1},
    "clip": {"latency": 1}, "setup": {"cycles_per_triangle": 1, "latency": 1},
    "tile_walk": {"tiles_per_cycle": 1, "latency": 1}, "coverage": {"latency": 1},
    "depth": {"units": 1, "initiation_interval": 4, "latency": 1}, "rop": {"latency": 1},
    "memory": {"enabled": false}})",
                                                       "tiny-timing.json");
  const timing::TimingReport t = timing::run_timing(cfg, rec.trace());
  EXPECT_EQ(t.cycles, 264u);
  std::vector<std::string> names;
  for (const auto& s : t.stages)
    names.push_back(s.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"vertex", "clip", "setup", "tile_walk", "coverage", "depth",
                                      "rop"}));  // no interp: nothing to interpolate
  const auto& depth = t.stages[5];
  EXPECT_EQ(depth.jobs, 20u);
  EXPECT_EQ(depth.busy, 256u);
  EXPECT_EQ(depth.starved, 7u);
  EXPECT_EQ(depth.stalled, 0u);
  EXPECT_EQ(t.stages[6].jobs, 20u);
  EXPECT_EQ(t.stages[6].busy, 20u);
  EXPECT_EQ(t.stages[3].busy, 14u);  // walk: 2 + 2 + 3 and 2 + 3 + 2 tile tests
  EXPECT_EQ(t.stages[4].busy, 24u);  // coverage: 6 tile jobs of 4 quad slots
  EXPECT_EQ(t.stages[std::size_t(t.bottleneck)].name, "depth");
  EXPECT_DOUBLE_EQ(t.frame_time_us(), 0.264);  // 1000 MHz
}

const timing::StageResult& stage(const timing::TimingReport& r, const std::string& name) {
  for (const auto& s : r.stages)
    if (s.name == name) return s;
  ADD_FAILURE() << "no stage " << name;
  return r.stages.front();
}

timing::TimingReport time_scene(const std::string& json, const TimingConfig& cfg = {},
                                const std::vector<std::string>& sets = {}) {
  Scene s = parse_scene(json, "tiny.json");
  if (!sets.empty()) {  // the same scene with overrides, through the loader
    const std::string path = fxr::test::test_temp_path("fxr_timing_tiny", ".json");
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(json.c_str(), f);
    std::fclose(f);
    s = load_scene(path, sets);
    std::remove(path.c_str());
  }
  WorkRecorder rec;
  render_effects(s, &rec);
  return timing::run_timing(cfg, rec.trace());
}

// Gouraud: 4 colour channels. Perspective with one shared reciprocal unit: one reciprocal per
// interpolated pixel, so a quad costs as many cycles as it has live pixels: 64 over the 20 quads;
// affine: the channels (16 <= 32 per cycle) and lanes (4) fit one cycle per quad: 20, as do four
// reciprocal units (the default). The interpolator's latency is 4 + the reciprocal's 2k + 2 in
// perspective mode, 4 in affine.
TEST(TimingModel, PerspectiveAndReciprocalIterationsFeedTheInterpolator) {
  const std::string g = tiny_scene("gouraud");
  TimingConfig one;
  one.interp.reciprocal_units = 1;
  const auto persp = time_scene(g, one);
  EXPECT_EQ(stage(persp, "interp").busy, 64u);
  const auto affine = time_scene(g, one, {"precision.interpolation=affine"});
  EXPECT_EQ(stage(affine, "interp").busy, 20u);
  EXPECT_EQ(stage(affine, "interp").latency, 4);
  EXPECT_LT(affine.cycles, persp.cycles);
  EXPECT_EQ(stage(time_scene(g), "interp").busy, 20u);
  TimingConfig narrow;  // 4 pixels x 4 channels at 8 channels per cycle: 2 cycles per full quad
  narrow.interp.channels_per_cycle = 8;
  EXPECT_GT(stage(time_scene(g, narrow), "interp").busy, 20u);
  for (int k = 0; k <= 3; ++k) {
    const auto r = time_scene(g, {}, {"precision.recip_iterations=" + std::to_string(k)});
    EXPECT_EQ(stage(r, "interp").latency, 4 + 2 * k + 2) << k;
  }
}

// Tile sizes change the tests the walk makes (the trace counts them): with the single level 4,
// each triangle tests the 4 tiles of its box; grouped by the tiles with quads: 1, 1, 2 per
// triangle, 8 in all at one test per cycle, against 14 with levels 8 and 4.
TEST(TimingModel, TileSizesFeedTheWalk) {
  TimingConfig one;
  one.tile_walk.tiles_per_cycle = {1};
  EXPECT_EQ(stage(time_scene(tiny_scene("flat"), one), "tile_walk").busy, 14u);
  EXPECT_EQ(
      stage(time_scene(tiny_scene("flat"), one, {"precision.tile_levels=[4]"}), "tile_walk").busy,
      8u);
}

// Texture filters change the taps: nearest 1 per sample, bilinear 4 (mip none: level 0 only), one
// sample per live pixel, 64 in all. At 4 taps per cycle: nearest 1 cycle per quad (20), bilinear
// one per live pixel (64).
TEST(TimingModel, TextureFilterFeedsTheTaps) {
  const auto material = [](const std::string& f) {
    return R"({"texture": {"pattern": "checker", "size": 16, "cells": 4, "mip": "none", "mag_filter": ")" +
           f + R"(", "min_filter": ")" + f + R"("}})";
  };
  TimingConfig cfg;
  cfg.texture.taps_per_cycle = 4;
  for (const auto& [filter, taps, cycles] :
       {std::tuple{"nearest", 64u, 20u}, std::tuple{"linear", 256u, 64u}}) {
    WorkRecorder rec;
    render_effects(parse_scene(tiny_scene("gouraud", material(filter)), "tiny.json"), &rec);
    std::uint64_t t = 0, samples = 0;
    for (const auto& f : rec.trace().passes.back().fragments) {
      t += f.texture_taps;
      samples += f.texture_samples;
    }
    EXPECT_EQ(samples, 64u) << filter;
    EXPECT_EQ(t, taps) << filter;
    EXPECT_EQ(stage(timing::run_timing(cfg, rec.trace()), "texture").busy, cycles) << filter;
  }
}

// PCF compares the 2 x 2 texels around the sample: 4 taps per lookup inside the map, 1 without.
TEST(TimingModel, PcfFeedsTheShadowTaps) {
  for (const bool pcf : {false, true}) {
    WorkRecorder rec;
    const EffectsResult r = render_effects(
        scene_file("fx-shadow.json",
                   {"lights[0].shadow.size=256",
                    std::string("lights[0].shadow.pcf=") + (pcf ? "true" : "false")}),
        &rec);
    std::uint64_t taps = 0, lookups = 0;
    for (const auto& f : rec.trace().passes.back().fragments) {
      taps += f.shadow_taps;
      lookups += f.shadow_lookups;
    }
    const ShadowStats& s = r.effects.shadow;
    EXPECT_EQ(lookups, s.lookups);
    EXPECT_GT(lookups, s.outside);
    EXPECT_EQ(taps, (pcf ? 4u : 1u) * (s.lookups - s.outside)) << pcf;
  }
}

TEST(TimingModel, SameTraceSameNumbers) {
  WorkRecorder a, b;
  const Scene s = scene_file("fx-shadow.json", {"lights[0].shadow.size=256"});
  render_effects(s, &a);
  render_effects(s, &b);
  const TimingConfig cfg;
  const auto ja = timing::timing_to_json(timing::run_timing(cfg, a.trace()), cfg);
  EXPECT_EQ(ja, timing::timing_to_json(timing::run_timing(cfg, a.trace()), cfg));
  EXPECT_EQ(ja, timing::timing_to_json(timing::run_timing(cfg, b.trace()), cfg));
  EXPECT_EQ(ja["passes"].size(), 2u);
}

// On a real trace: every faster rate or deeper FIFO, one at a time, never makes the frame slower
// with the ideal memory. (With a memory system it may, by a few cycles: a faster stage reorders
// the requests in the one memory; on this scene one variant cost 16 cycles of 229 278.)
TEST(TimingModel, FasterUnitsAndDeeperFifosNeverSlowTheFrame) {
  WorkRecorder rec;
  render_effects(scene_file("fx-cubemap.json"), &rec);
  TimingConfig base;
  base.memory.enabled = false;
  const std::uint64_t c0 = timing::run_timing(base, rec.trace()).cycles;
  std::vector<TimingConfig> variants(15, base);
  variants[0].interp.reciprocal_units = 8;
  variants[1].texture.taps_per_cycle = 32;
  variants[2].depth.units = 8;
  variants[3].interp.channels_per_cycle = 64;
  variants[4].tile_walk.tiles_per_cycle = {4, 16};
  variants[5].shade.lanes = 16;
  variants[6].setup.cycles_per_triangle = 1;
  variants[7].vertex.cycles_per_vertex = 1;
  variants[8].rop.pixels_per_cycle = 8;
  variants[9].depth.fifo = 64;
  variants[10].interp.fifo = 64;
  variants[11].coverage.fifo = 16;
  variants[12].texture.latency = 4;
  variants[13].coverage.units = 4;
  variants[14].shade.fifo = 4;  // shallower: may only be slower
  for (std::size_t i = 0; i + 1 < variants.size(); ++i)
    EXPECT_LE(timing::run_timing(variants[i], rec.trace()).cycles, c0) << "variant " << i;
  EXPECT_GE(timing::run_timing(variants.back(), rec.trace()).cycles, c0);
  EXPECT_LT(timing::run_timing(variants[5], rec.trace()).cycles, c0);  // shade: the bottleneck
}

TEST(TimingModel, ConfigurationsBuiltInCodeAreChecked) {
  WorkRecorder rec;
  render_effects(parse_scene(tiny_scene("flat"), "tiny.json"), &rec);
  TimingConfig c;
  c.depth.units = 0;
  EXPECT_THROW(timing::run_timing(c, rec.trace()), std::invalid_argument);
  c = TimingConfig{};
  c.rop.fifo = 0;
  EXPECT_THROW(timing::run_timing(c, rec.trace()), std::invalid_argument);
}

}  // namespace
}  // namespace fxr

namespace fxr::timing {
namespace {

// The timing report prices every recorded pass as a pass of the frame: one per name, in order,
// each with cycles, adding up to the frame's, each named in the summary.
void expect_priced_as_passes(const WorkTrace& trace, const std::vector<std::string>& names) {
  const TimingReport t = run_timing(TimingConfig{}, trace);
  ASSERT_EQ(t.passes.size(), names.size());
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < t.passes.size(); ++i) {
    EXPECT_EQ(t.passes[i].name, names[i]);
    EXPECT_GT(t.passes[i].chain.cycles, 0u) << names[i];
    sum += t.passes[i].chain.cycles;
  }
  EXPECT_EQ(sum, t.cycles);
  const std::string text = timing_summary(t);
  for (const std::string& n : names)
    EXPECT_NE(text.find(" " + n + " "), std::string::npos) << n;
}

// The point light's cube shadow map: six depth passes ("shadow_cube[0]+x" ... "-z", in the
// texture unit's face order), each recorded apart and agreeing with its own pass-1 counters; the
// timing report prices each as a pass of the frame (its cycles add up to the frame's) and names
// it in the summary.
TEST(WorkTrace, CubeShadowPassesAreRecordedAndTimedAsPasses) {
  const Scene s = scene_file("fx-point-shadow.json", {"lights[0].shadow.size=64"});
  WorkRecorder rec;
  const EffectsResult r = render_effects(s, &rec);
  const std::vector<std::string> names = r.composition.passes();
  ASSERT_EQ(names.size(), 7u);
  const auto& passes = rec.trace().passes;
  ASSERT_EQ(passes.size(), names.size());
  ASSERT_EQ(r.effects.shadow_pass_pipeline.size(), 6u);
  const char* faces[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(passes[i].name, std::string("shadow_cube[0]") + faces[i]);
    EXPECT_EQ(passes[i].name, names[i]);
    EXPECT_TRUE(passes[i].depth_only);
    expect_trace_matches(passes[i], r.effects.shadow_pass_pipeline[i]);
  }
  EXPECT_EQ(passes.back().name, "main");
  expect_priced_as_passes(rec.trace(), names);
}

// A dynamic environment map's six colour passes ("environment_cube[0]+x" ... "-z"): recorded as
// passes with fragments (not depth only), each agreeing with its own pipeline counters, and
// priced as passes of the frame.
TEST(WorkTrace, EnvironmentCubePassesAreRecordedAndTimedAsPasses) {
  const Scene s =
      scene_file("fx-dynamic-env.json", {"objects[3].material.environment_map.size=16",
                                         "framebuffer.width=64", "framebuffer.height=48"});
  WorkRecorder rec;
  const EffectsResult r = render_effects(s, &rec);
  const std::vector<std::string> names = r.composition.passes();
  ASSERT_EQ(names.size(), 7u);
  const auto& passes = rec.trace().passes;
  ASSERT_EQ(passes.size(), names.size());
  ASSERT_EQ(r.effects.environment_pass_pipeline.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(passes[i].name, names[i]);
    EXPECT_EQ(passes[i].name.rfind("environment_cube[0]", 0), 0u) << passes[i].name;
    EXPECT_FALSE(passes[i].depth_only);
    expect_trace_matches(passes[i], r.effects.environment_pass_pipeline[i]);
  }
  expect_priced_as_passes(rec.trace(), names);
}

}  // namespace
}  // namespace fxr::timing
