// fxraster render --timing / info --timing as a user runs them: without --timing nothing changes
// (no timing section in stats.json), with it a summary and a timing section; a bad timing
// configuration exits 2 naming the key path and line and writes nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "common/run_cli.hpp"
#include "common/tiny_scene.hpp"

namespace fs = std::filesystem;

namespace {

using fxr::test::RunResult;

class CliTiming : public fxr::test::TempDirTest {
 protected:
  CliTiming() : TempDirTest("fxr_cli_timing_") {}
  void SetUp() override {
    TempDirTest::SetUp();
    write("tiny.json", fxr::test::tiny_scene("flat"));  // 20 quads, 64 fragments
  }
  nlohmann::json stats() const {
    std::ifstream in(path("out/tiny.stats.json"));
    return nlohmann::json::parse(in);
  }
  RunResult render(const std::string& extra) const {
    return fxr::test::run_fxraster("render " + path("tiny.json") + " -o " + path("out") + " " +
                                   extra);
  }
};

TEST_F(CliTiming, WithoutTimingNothingChanges) {
  const RunResult r = render("");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("  timing"), std::string::npos) << r.output;
  EXPECT_FALSE(stats().contains("timing"));
}

TEST_F(CliTiming, TimingPrintsASummaryAndWritesASection) {
  const RunResult r = render("--timing");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("timing: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("host time"), std::string::npos) << r.output;
  const nlohmann::json j = stats();
  ASSERT_TRUE(j.contains("timing"));
  EXPECT_GT(j["timing"]["cycles"].get<long long>(), 0);
  EXPECT_EQ(j["timing"]["passes"].size(), 1u);
  EXPECT_EQ(j["timing"]["stages"][0]["name"], "vertex");
  EXPECT_EQ(j["timing"]["config"]["depth"]["latency"], 6);
  EXPECT_TRUE(j["timing"].contains("bottleneck"));
  EXPECT_EQ(j["stats"]["raster"]["quads"], 20);
}

// The configuration of trace_test.cpp's TinySceneCyclesByHand: 264 cycles, derived there.
TEST_F(CliTiming, TimingFileAndOverridesAreUsed) {
  write("t.json", R"({"vertex": {"cycles_per_vertex": 0, "cycles_per_lighting": 0, "latency": 1},
    "clip": {"latency": 1}, "setup": {"cycles_per_triangle": 1, "latency": 1},
    "tile_walk": {"tiles_per_cycle": 1, "latency": 1}, "coverage": {"latency": 1},
    "depth": {"units": 1, "initiation_interval": 4, "latency": 1}, "rop": {"latency": 1},
    "memory": {"enabled": false}, "clock_mhz": 500})");
  RunResult r = render("--timing-config " + path("t.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(stats()["timing"]["cycles"], 264);
  EXPECT_EQ(stats()["timing"]["frame_time_us"], 0.528);
  EXPECT_EQ(stats()["timing"]["bottleneck"], "depth");
  r = render("--timing-config " + path("t.json") + " --timing-set depth.initiation_interval=1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_LT(stats()["timing"]["cycles"].get<int>(), 264);
  r = render("--timing-set depth.units=1");  // implies --timing, defaults otherwise
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(stats()["timing"]["config"]["depth"]["units"], 1);
}

TEST_F(CliTiming, BadTimingConfigurationExitsTwoAndWritesNothing) {
  write("bad.json", "{\n  \"depth\": {\n    \"unitz\": 2\n  }\n}\n");
  RunResult r = render("--timing-config " + path("bad.json"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("depth.unitz"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bad.json, line 3"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  r = render("--timing-set rop.pixels_per_cycle=0");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("rop.pixels_per_cycle"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CliTiming, InfoListsTheStagesWhenAsked) {
  RunResult r = fxr::test::run_fxraster("info");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("timing stages"), std::string::npos);
  r = fxr::test::run_fxraster("info --timing --timing-set interp.reciprocal_units=4");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("timing stages"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("4 reciprocal(s)"), std::string::npos) << r.output;
  for (const char* s : {"vertex", "tile_walk", "coverage", "depth", "interp", "texture", "rop"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
}

}  // namespace
