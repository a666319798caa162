// The timing configuration: defaults tied to the unit timing constants (docs/rtl.md), strict JSON
// whose errors name the key path and the line, overrides.
#include <gtest/gtest.h>

#include <string>

#include "fxr/common/precision.hpp"
#include "fxr/timing/timing.hpp"

namespace {

using fxr::ConfigError;
using fxr::timing::parse_timing_config;
using fxr::timing::TimingConfig;

// The message of the ConfigError that parsing `text` throws ("" when none).
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_timing_config(text, "t.json", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TimingConfig, DefaultsComeFromTheUnitTimingOfTheRtlUnits) {
  const TimingConfig c;
  // docs/rtl.md: coverage latency 3, depth 6, reciprocal 2k + 2, each one per cycle.
  EXPECT_EQ(c.coverage.latency, 3);
  EXPECT_EQ(c.coverage.initiation_interval, 1);
  EXPECT_EQ(c.coverage.units, 1);
  EXPECT_EQ(c.depth.latency, 6);
  EXPECT_EQ(c.depth.initiation_interval, 1);
  for (int k = 0; k <= 3; ++k) {
    EXPECT_EQ(c.reciprocal(k).latency, 2 * k + 2) << k;
    EXPECT_EQ(c.reciprocal(k).initiation_interval, 1) << k;
  }
  const TimingConfig parsed = parse_timing_config("{}", "t.json");
  EXPECT_EQ(fxr::timing::timing_config_to_json(parsed), fxr::timing::timing_config_to_json(c));
}

TEST(TimingConfig, ANonPipelinedReciprocalIssuesOncePerLatency) {
  TimingConfig c = parse_timing_config(R"({"interp": {"reciprocal_pipelined": false}})", "t");
  EXPECT_EQ(c.reciprocal(3).latency, 8);
  EXPECT_EQ(c.reciprocal(3).initiation_interval, 8);
  c = parse_timing_config(R"({"interp": {"reciprocal_ii": 2, "reciprocal_latency": 5}})", "t");
  EXPECT_EQ(c.reciprocal(1).latency, 5);
  EXPECT_EQ(c.reciprocal(1).initiation_interval, 2);
}

TEST(TimingConfig, ValuesAreRead) {
  const TimingConfig c = parse_timing_config(R"({
    "clock_mhz": 650,
    "tile_walk": {"tiles_per_cycle": [1, 2, 8], "fifo": 2},
    "texture": {"taps_per_cycle": 8},
    "rop": {"pixels_per_cycle": 2, "latency": 3}
  })",
                                             "t.json");
  EXPECT_EQ(c.clock_mhz, 650);
  EXPECT_EQ(c.tile_walk.tiles_per_cycle, (std::vector<int>{1, 2, 8}));
  EXPECT_EQ(c.tile_walk.fifo, 2);
  EXPECT_EQ(c.texture.taps_per_cycle, 8);
  EXPECT_EQ(c.rop.pixels_per_cycle, 2);
  EXPECT_EQ(c.rop.latency, 3);
  EXPECT_EQ(c.depth.units, TimingConfig{}.depth.units);
}

TEST(TimingConfig, UnknownKeysAreRefusedWithTheirPathAndLine) {
  std::string e = error_of("{\n  \"interp\": {\n    \"reciprocal_unitz\": 4\n  }\n}\n");
  EXPECT_NE(e.find("interp.reciprocal_unitz"), std::string::npos) << e;
  EXPECT_NE(e.find("t.json, line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("reciprocal_units"), std::string::npos) << e;  // lists the known keys
  e = error_of("{\"colck_mhz\": 3}");
  EXPECT_NE(e.find("colck_mhz"), std::string::npos) << e;
  e = error_of("{\"fragment\": {}}");
  EXPECT_NE(e.find("unknown key 'fragment'"), std::string::npos) << e;
  e = error_of("{\"vertex\": {\"fifo\": 4}}");  // the first stage reads the command stream
  EXPECT_NE(e.find("vertex.fifo"), std::string::npos) << e;
}

TEST(TimingConfig, BadValuesNameTheKey) {
  std::string e = error_of("{\"depth\": {\"units\": 0}}");
  EXPECT_NE(e.find("depth.units"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  e = error_of("{\"depth\": {\"latency\": 2.5}}");
  EXPECT_NE(e.find("depth.latency: expected an integer"), std::string::npos) << e;
  e = error_of("{\"rop\": {\"fifo\": \"8\"}}");
  EXPECT_NE(e.find("rop.fifo"), std::string::npos) << e;
  e = error_of("{\"tile_walk\": {\"tiles_per_cycle\": [1, 0]}}");
  EXPECT_NE(e.find("tile_walk.tiles_per_cycle[1]"), std::string::npos) << e;
  e = error_of("{\"clock_mhz\": -5}");
  EXPECT_NE(e.find("clock_mhz"), std::string::npos) << e;
  e = error_of("{\"interp\": {\"reciprocal_ii\": 2, \"reciprocal_pipelined\": false}}");
  EXPECT_NE(e.find("interp.reciprocal_pipelined"), std::string::npos) << e;
  e = error_of("{\"interp\": 3}");
  EXPECT_NE(e.find("interp: expected an object"), std::string::npos) << e;
  e = error_of("{\"interp\": {,}}");
  EXPECT_NE(e.find("t.json, line 1, column"), std::string::npos) << e;
}

TEST(TimingConfig, OverridesApplyAndAreNamedInErrors) {
  const TimingConfig c = parse_timing_config(
      "{\"interp\": {\"reciprocal_units\": 2}}", "t.json",
      {"interp.reciprocal_units=4", "tile_walk.tiles_per_cycle=[2,4]", "shade.lanes=8"});
  EXPECT_EQ(c.interp.reciprocal_units, 4);
  EXPECT_EQ(c.tile_walk.tiles_per_cycle, (std::vector<int>{2, 4}));
  EXPECT_EQ(c.shade.lanes, 8);
  std::string e = error_of("{}", {"interp.reciprocal_unitz=4"});
  EXPECT_NE(e.find("interp.reciprocal_unitz"), std::string::npos) << e;
  EXPECT_NE(e.find("--timing-set interp.reciprocal_unitz=4"), std::string::npos) << e;
  e = error_of("{}", {"depth.units=many"});
  EXPECT_NE(e.find("depth.units: expected an integer"), std::string::npos) << e;
  e = error_of("{}", {"noequals"});
  EXPECT_NE(e.find("KEY=VALUE"), std::string::npos) << e;
  e = error_of("{}", {"rop..fifo=3"});
  EXPECT_NE(e.find("malformed key"), std::string::npos) << e;
}

TEST(TimingConfig, AMissingFileIsNamed) {
  try {
    fxr::timing::load_timing_config("/nonexistent/timing.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/timing.json"), std::string::npos);
  }
}

}  // namespace
