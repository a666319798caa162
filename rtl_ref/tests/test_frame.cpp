// The frame cosimulation as a user runs it (docs/rtl.md, "Frame cosimulation"): a frame that
// matches exits 0 with PASS; a model wrong at one pixel on purpose (--corrupt-expected) is
// exit 1 with the first mismatch naming the pixel, the triangle that reached it and the cycle,
// and --fst writes the waveform around it (atomically: nothing else left); bad input is exit 2
// naming the option or the configuration; --max-cycle-error fails a bound the timing model
// misses.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using fxr::test::run_command;
using Proc = fxr::test::RunResult;

const std::string kCosim = std::string(FXR_BINARY_DIR) + "/model/fxraster-cosim";
const std::string kFrames = std::string(FXR_SOURCE_DIR) + "/rtl_ref/tests/frames/";

class FrameCosim : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fxr_frame_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }
  static Proc frame(const std::string& args) { return run_command(kCosim + " --frame " + args); }
  fs::path dir_;
};

TEST_F(FrameCosim, AMatchingFramePasses) {
  const Proc r = frame(kFrames + "fullscreen.txt --size 256x256 --window --json " + path("f.json"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("pixels: 0 of 65536 mismatch"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("PASS"), std::string::npos) << r.output;
  std::ifstream j(path("f.json"));
  const std::string text((std::istreambuf_iterator<char>(j)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"mismatched_pixels\": 0"), std::string::npos) << text;
  EXPECT_NE(text.find("\"rtl_cycles\": "), std::string::npos) << text;
}

TEST_F(FrameCosim, TheFirstMismatchIsReportedWithPixelTriangleCycleAndWaveform) {
  // big.txt's one triangle covers pixel (100, 120).
  const Proc r =
      frame(kFrames + "big.txt --size 256x256 --window --corrupt-expected 100,120 --fst " +
            path("m.fst") + " --fst-window 8");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("pixels: 1 of 65536 mismatch"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("first mismatch: pixel (100, 120): depth: model "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("triangle 0 at cycle "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("FAIL"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(path("m.fst"))) << r.output;
  EXPECT_GT(fs::file_size(path("m.fst")), 0u);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_))
    files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1) << "a temporary was left beside the waveform";
}

TEST_F(FrameCosim, BadInputIsExit2NamingIt) {
  struct Case {
    std::string args, names;
  };
  const Case cases[] = {
      {kFrames + "big.txt --size 256x256 --window --depth d32f", "no verilated raster pipeline"},
      {kFrames + "big.txt --size 512x512 --window", "larger than the RTL's 256x256"},
      {kFrames + "big.txt --size 256 --window", "--size"},
      {kFrames + "big.txt --size 256x256 --window --tile-levels 32,8", "tile_levels [32,8]"},
      {kFrames + "big.txt --size 256x256 --window --corrupt-expected 300,1", "--corrupt-expected"},
      {path("missing.txt") + " --size 256x256 --window", "missing.txt"},
      {std::string(FXR_SOURCE_DIR) + "/scenes/default.json", "larger than the RTL's"},
      {kFrames + "big.txt --size 256x256 --window --fifo1 --timing-config " +
           std::string(FXR_SOURCE_DIR) + "/rtl_ref/timing/frame.json",
       "the FIFO depths differ"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const Proc r = frame(c.args);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(c.names), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("PASS"), std::string::npos) << r.output;
  }
}

TEST_F(FrameCosim, ACycleErrorOverTheBoundFails) {
  // The default configuration of the timing model (not the RTL's) is far off this RTL.
  std::ofstream(path("t.json")) << "{\"tile_walk\": {\"fifo\": 4}, \"coverage\": {\"fifo\": 4}, "
                                   "\"depth\": {\"fifo\": 11}, \"rop\": {\"fifo\": 14}, "
                                   "\"memory\": {\"enabled\": false}}\n";
  const Proc r = frame(kFrames + "tiny.txt --size 256x256 --window --timing-config " +
                       path("t.json") + " --max-cycle-error 2");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("exceeds the bound 2.00 %"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pixels: 0 of 65536 mismatch"), std::string::npos) << r.output;
}

TEST_F(FrameCosim, ACounterErrorOverTheBoundFails) {
  // Without the tile sequencer the model's total is 7.6 % off on the depth-1 pipeline, and the
  // set-up's stalled cycles by about as much of the frame; with it, both are within 0.5 %.
  const std::string list = kFrames + "slivers.txt --size 256x256 --window --fifo1";
  const Proc bad = frame(list + " --timing-set tile_walk.tile_jobs=false --max-counter-error 0.5");
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find("setup stalled cycles differ by"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("pixels: 0 of 65536 mismatch"), std::string::npos) << bad.output;
  const Proc good = frame(list + " --max-counter-error 0.5");
  EXPECT_EQ(good.status, 0) << good.output;
}

TEST_F(FrameCosim, TheMemorySystemIsRefused) {  // the RTL's memories are ideal
  std::ofstream(path("m.json")) << "{\"tile_walk\": {\"tiles_per_cycle\": [1], \"fifo\": 4}, "
                                   "\"coverage\": {\"fifo\": 4}, \"depth\": {\"fifo\": 11}, "
                                   "\"rop\": {\"fifo\": 14}}\n";
  const Proc r =
      frame(kFrames + "big.txt --size 256x256 --window --timing-config " + path("m.json"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("memory.enabled must be false"), std::string::npos) << r.output;
}

}  // namespace
