// The fxraster command as a user runs it: exit status, the one-line error naming the problem, and
// that a failed run writes nothing (outputs go to a temporary name and are renamed at the end).
#include <gtest/gtest.h>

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

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("fxr_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
  }
  std::size_t files_in(const std::string& sub) const {
    if (!fs::exists(dir_ / sub)) return 0;
    return std::size_t(std::distance(fs::directory_iterator(dir_ / sub), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(Cli, RenderDefaultSceneWritesEveryOutput) {
  const RunResult r = run("render " FXR_SOURCE_DIR "/scenes/default.json -o " + path("out") +
                          " --compare-reference");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"default.png", "default.depth.png", "default.depth.exr",
                        "default.stats.json", "default.diff.png", "default.depth_err.png"}) {
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  }
  std::ifstream in(path("out/default.stats.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* k : {"precision", "budgets", "stats", "reference"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["stats"].contains("interp"));  // the default scene is Gouraud-shaded
  EXPECT_GT(j["stats"]["raster"]["fragments"].get<long long>(), 0);
  EXPECT_NE(r.output.find("vs float64 reference"), std::string::npos) << r.output;
}

TEST_F(Cli, UnknownSceneKeyIsRefusedWithPathAndLineAndNothingWritten) {
  write("bad.json",
        "{\n  \"framebuffer\": {\"width\": 64, \"height\": 64},\n  \"objects\": [],\n"
        "  \"precision\": {\n    \"subpixel_bitz\": 4\n  }\n}\n");
  const RunResult r = run("render " + path("bad.json") + " -o " + path("out"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("precision.subpixel_bitz"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bad.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("5"), std::string::npos) << r.output;  // the key is on line 5
  EXPECT_EQ(files_in("out"), 0u);
}

TEST_F(Cli, BudgetThatFitsNoWidthIsRefusedNamingTheKey) {
  const RunResult r = run("render " FXR_SOURCE_DIR "/scenes/default.json -o " + path("out") +
                          " --set precision.subpixel_bits=16 --set precision.guard_band_bits=14");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("precision.subpixel_bits"), std::string::npos) << r.output;
  EXPECT_EQ(files_in("out"), 0u);
}

TEST_F(Cli, BadTriangleLineIsRefusedWithFileAndLine) {
  write("tris.txt",
        "# two triangles\n0 0 0.5  8 0 0.5  8 8 0.5  1 0 0\n0 0 0.5  8 8 x  0 8 0.5  0 1 0\n");
  const RunResult r =
      run("raster " + path("tris.txt") + " --window --size 8x8 -o " + path("out/t"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("tris.txt:3"), std::string::npos) << r.output;
  EXPECT_EQ(files_in("out"), 0u);
}

TEST_F(Cli, BadOptionValueExitsTwo) {
  write("tris.txt", "0 0 0.5  8 0 0.5  8 8 0.5  1 0 0\n");
  const RunResult r =
      run("raster " + path("tris.txt") + " --window --size 8x8 --depth d20 -o " + path("t"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("d16, d24, d32f"), std::string::npos) << r.output;
}

// Two window-space triangles tiling an 8x8 square exactly: by hand, every pixel centre is
// covered exactly once (the diagonal passes through centres (i+.5, i+.5), owned by one side by
// the tie rule), and the stored D24 depth of z = 0.5 is round(0.5 * (2^24 - 1)) = 8388608
// (8388607.5 rounds half to even).
TEST_F(Cli, RasterWritesBitExactCoverageAndDepth) {
  write("tris.txt", "0 0 0.5  8 0 0.5  8 8 0.5  1 0 0\n0 0 0.5  8 8 0.5  0 8 0.5  0 1 0\n");
  const RunResult r = run("raster " + path("tris.txt") + " --window --size 8x8 -o " + path("t"));
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream cov(path("t.cov.raw"), std::ios::binary),
      dep(path("t.depth.raw"), std::ios::binary);
  for (int i = 0; i < 64; ++i) {
    unsigned char c[4], d[4];
    ASSERT_TRUE(cov.read(reinterpret_cast<char*>(c), 4));
    ASSERT_TRUE(dep.read(reinterpret_cast<char*>(d), 4));
    EXPECT_EQ(c[0] | c[1] << 8 | c[2] << 16 | c[3] << 24, 1) << "pixel " << i;
    EXPECT_EQ(d[0] | d[1] << 8 | d[2] << 16 | unsigned(d[3]) << 24, 8388608u) << "pixel " << i;
  }
  EXPECT_TRUE(fs::exists(path("t.png")));
}

// --vertex-arithmetic picks the front end (FrontEnd64.* test its arithmetic): stats.json records
// it, a clip-space list whose numbers are exact in FP32 and whose divide is exact (w = 1) gives
// the same files either way, and an unknown name is refused naming the option.
TEST_F(Cli, RasterVertexArithmeticOption) {
  write("tris.txt", "-1 -1 0 1  1 -1 0 1  1 1 0 1  1 0 0\n");
  ASSERT_EQ(run("raster " + path("tris.txt") + " --size 8x8 -o " + path("a")).status, 0);
  const RunResult r =
      run("raster " + path("tris.txt") + " --size 8x8 --vertex-arithmetic fp64 -o " + path("b"));
  ASSERT_EQ(r.status, 0) << r.output;
  auto bytes = [&](const std::string& name) {
    std::ifstream f(path(name), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  for (const char* ext : {".png", ".cov.raw", ".depth.raw"})
    EXPECT_EQ(bytes(std::string("a") + ext), bytes(std::string("b") + ext)) << ext;
  EXPECT_EQ(nlohmann::json::parse(bytes("a.stats.json"))["precision"]["vertex_arithmetic"], "fp32");
  EXPECT_EQ(nlohmann::json::parse(bytes("b.stats.json"))["precision"]["vertex_arithmetic"], "fp64");
  const RunResult bad =
      run("raster " + path("tris.txt") + " --size 8x8 --vertex-arithmetic fp16 -o " + path("c"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--vertex-arithmetic"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(path("c.png")));
}

// --repeat N draws the list N times into a cleared framebuffer: the outputs are those of one pass
// (byte for byte), the counts those of one pass, and host.repeat reports the N passes.
TEST_F(Cli, RasterRepeatWritesTheOutputsOfOnePass) {
  write("tris.txt",
        "0 0 0.5 1 0 0  8 0 0.5 0 1 0  8 8 0.5 0 0 1\n0 0 0.25  8 8 0.75  0 8 0.5  0 1 0\n");
  ASSERT_EQ(run("raster " + path("tris.txt") + " --window --size 8x8 -o " + path("one")).status, 0);
  const RunResult r =
      run("raster " + path("tris.txt") + " --window --size 8x8 --repeat 3 -o " + path("three"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("3 passes: back end min"), std::string::npos) << r.output;
  auto bytes = [&](const std::string& name) {
    std::ifstream f(path(name), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  for (const char* ext : {".png", ".cov.raw", ".depth.raw"})
    EXPECT_EQ(bytes(std::string("one") + ext), bytes(std::string("three") + ext)) << ext;
  const auto one = nlohmann::json::parse(bytes("one.stats.json"));
  const auto three = nlohmann::json::parse(bytes("three.stats.json"));
  EXPECT_EQ(one["stats"]["raster"], three["stats"]["raster"]);
  EXPECT_EQ(one["stats"]["depth"], three["stats"]["depth"]);
  EXPECT_EQ(one["stats"]["interp"], three["stats"]["interp"]);
  EXPECT_EQ(one["stats"]["host"]["repeat"]["passes"], 1);
  const auto& rep = three["stats"]["host"]["repeat"];
  EXPECT_EQ(rep["passes"], 3);
  EXPECT_LE(rep["back_end_s"]["min"].get<double>(), rep["back_end_s"]["median"].get<double>());
  EXPECT_GT(three["stats"]["host"]["peak_rss_bytes"].get<double>(), 0);
  EXPECT_EQ(
      run("raster " + path("tris.txt") + " --window --size 8x8 --repeat 0 -o " + path("z")).status,
      2);
}

// render --repeat N: N whole renders of a textured scene with its timing trace; the files are
// the same bytes as one render's, the counters and the timing report the same, host.repeat added.
TEST_F(Cli, RenderRepeatWritesTheOutputsOfOneRender) {
  const std::string scene = std::string(FXR_SOURCE_DIR) + "/scenes/fx-mipmap.json";
  ASSERT_EQ(run("render " + scene + " --timing -o " + path("one")).status, 0);
  const RunResult r = run("render " + scene + " --timing --repeat 3 -o " + path("three"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("3 passes: back end min"), std::string::npos) << r.output;
  // The cost of timing mode: 3 renders of each kind and 3 model runs, the fastest of each, and
  // the ratio printed is (R + M) / F of the printed figures (to their rounding).
  double rs = 0, ms = 0, fs = 0, x = 0;
  const auto at = r.output.find("timing mode: recorded render");
  ASSERT_NE(at, std::string::npos) << r.output;
  ASSERT_EQ(std::sscanf(r.output.c_str() + at,
                        "timing mode: recorded render %lf s + model %lf s against %lf s without "
                        "the recorder (fastest of 3 each): %lfx",
                        &rs, &ms, &fs, &x),
            4)
      << r.output.substr(at);
  EXPECT_GT(rs, 0);
  EXPECT_GT(ms, 0);
  EXPECT_GT(fs, 0);
  EXPECT_NEAR(x, (rs + ms) / fs, 0.01 + 0.0002 * (1 + x) / fs);
  auto bytes = [&](const std::string& name) {
    std::ifstream f(path(name), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  for (const char* f : {"fx-mipmap.png", "fx-mipmap.depth.png"})
    EXPECT_EQ(bytes(std::string("one/") + f), bytes(std::string("three/") + f)) << f;
  const auto one = nlohmann::json::parse(bytes("one/fx-mipmap.stats.json"));
  const auto three = nlohmann::json::parse(bytes("three/fx-mipmap.stats.json"));
  for (const char* k : {"raster", "depth", "interp", "rop"})
    EXPECT_EQ(one["stats"][k], three["stats"][k]) << k;
  EXPECT_EQ(one["timing"], three["timing"]);
  EXPECT_FALSE(one["stats"]["host"].contains("repeat"));  // one render: as before
  EXPECT_EQ(three["stats"]["host"]["repeat"]["passes"], 3);
  EXPECT_EQ(run("render " + scene + " --repeat 0 -o " + path("z")).status, 2);
}

// The interpolators' vector lanes (docs/interp.md, "Barycentrics in vector lanes") change no
// output: a scene through the fixed colour path and one through fragment programs, with the
// timing model, give the same image, depth and counters with FXR_SCALAR=1 (the scalar datapath
// alone) as without (the vector lanes where the CPU has them).
TEST_F(Cli, ScalarAndVectorDatapathsWriteTheSameOutputs) {
  auto bytes = [&](const std::string& name) {
    std::ifstream f(path(name), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  for (const std::string name : {"default", "fx-mipmap"}) {
    const std::string scene = std::string(FXR_SOURCE_DIR) + "/scenes/" + name + ".json";
    ASSERT_EQ(run("render " + scene + " --timing -o " + path("vector")).status, 0);
    const RunResult r = fxr::test::run_command("FXR_SCALAR=1 " + std::string(FXR_BINARY_DIR) +
                                               "/model/fxraster render " + scene + " --timing -o " +
                                               path("scalar"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir_ / "vector" / (name + ".png"))) << name;
    for (const std::string f : {".png", ".depth.png", ".depth.exr"}) {  // those the scene writes
      EXPECT_EQ(fs::exists(dir_ / "vector" / (name + f)), fs::exists(dir_ / "scalar" / (name + f)));
      EXPECT_EQ(bytes("vector/" + name + f), bytes("scalar/" + name + f)) << name + f;
    }
    const auto v = nlohmann::json::parse(bytes("vector/" + name + ".stats.json"));
    const auto s = nlohmann::json::parse(bytes("scalar/" + name + ".stats.json"));
    EXPECT_TRUE(v["stats"].contains("interp")) << name;
    for (const auto& [k, value] : v["stats"].items()) {
      if (k == "host") continue;  // times
      EXPECT_EQ(value, s["stats"][k]) << name << " " << k;
    }
    EXPECT_EQ(v["timing"], s["timing"]) << name;
  }
}

// An 18-field line (per-vertex colours in window space) is read and its colours interpolated
// (the values are checked in tests/pipeline, PerVertexColourListIsInterpolated).
TEST_F(Cli, RasterPerVertexColours) {
  write("tris.txt", "0 0 0.5 1 0 0  8 0 0.5 0 1 0  8 8 0.5 0 0 1\n");
  const RunResult r = run("raster " + path("tris.txt") + " --window --size 8x8 -o " + path("t"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto st = nlohmann::json::parse(std::ifstream(path("t.stats.json")));
  EXPECT_GT(st["stats"]["interp"]["fragments"].get<long long>(), 0);
}

TEST_F(Cli, InfoPrintsBudgets) {
  const RunResult r = run("info");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("edge value E, C        48 bits"), std::string::npos) << r.output;
}

}  // namespace
