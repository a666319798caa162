// fxraster with effects scenes: bad materials and lights are refused with exit status 2 and the
// key path, writing nothing; a good one reports its units and a section per unit that ran.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "common/run_cli.hpp"

namespace fs = std::filesystem;

namespace {

using fxr::test::RunResult;
RunResult run(const std::string& args) {
  return fxr::test::run_fxraster(args);
}

class CliEffects : public fxr::test::TempDirTest {
 protected:
  CliEffects() : TempDirTest("fxr_clifx_") {}
  bool out_empty() const { return !fs::exists(dir_ / "out") || fs::is_empty(dir_ / "out"); }
};

const char* kGood = R"({"framebuffer": {"width": 64, "height": 48},
  "lights": [{"type": "directional", "direction": [0, -1, -1]}],
  "objects": [{"type": "sphere", "shading": "phong",
               "material": {"ks": [0.5, 0.5, 0.5], "texture": {"pattern": "checker"}}}]})";

TEST_F(CliEffects, BadMaterialExitsTwoAndWritesNothing) {
  struct Case {
    const char* json;
    const char* key;
  };
  const Case cases[] = {
      {R"({"objects": [{"type": "cube", "material": {"shininess": -3}}]})",
       "objects[0].material.shininess"},
      {R"({"objects": [{"type": "cube", "material": {"texture": {"file": "missing.png"}}}]})",
       "objects[0].material.texture.file"},
      {R"({"lights": [{"type": "spot", "spot_cutoff_deg": 120}], "objects": []})",
       "lights[0].spot_cutoff_deg"},
      {R"({"objects": [{"type": "cube", "material": {"glossiness": 1}}]})",
       "objects[0].material.glossiness"},
  };
  for (const Case& c : cases) {
    const std::string scene = write("bad.json", c.json);
    const RunResult r = run("render " + scene + " -o " + (dir_ / "out").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(c.key), std::string::npos) << r.output;
    EXPECT_TRUE(out_empty()) << c.key;
  }
  // A texture file that exists but is not an image: refused when the texture unit is built,
  // before anything is written.
  write("junk.png", "not an image");
  const std::string scene =
      write("junk.json",
            R"({"objects": [{"type": "cube", "material": {"texture": {"file": "junk.png"}}}]})");
  const RunResult r = run("render " + scene + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("objects[0].material.texture"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("junk.png"), std::string::npos) << r.output;
  EXPECT_TRUE(out_empty());
}

TEST_F(CliEffects, InfoAndStatsListOnlyTheUnitsThatRun) {
  const std::string scene = write("good.json", kGood);
  RunResult r = run("info " + scene);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\"fragment_lighting\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"texture\""), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("\"shadow_lookup\""), std::string::npos) << r.output;
  r = run("render " + scene + " -o " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(dir_ / "out" / "good.stats.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["stats"].contains("texture"));
  EXPECT_TRUE(j["stats"].contains("fragment_lighting"));
  EXPECT_FALSE(j["stats"].contains("bump"));
  EXPECT_FALSE(j["stats"].contains("environment"));
  EXPECT_FALSE(j["stats"].contains("shadow_lookup"));
  EXPECT_FALSE(j["stats"].contains("vertex_lighting"));
}

}  // namespace
