// The outputs of a run are one transaction (docs/cli.md, "Outputs of a run: one transaction"):
// when the LAST output of a subcommand cannot be written (a directory stands at its path), the
// run exits 1 with one line naming that path and leaves no file of the run — no earlier output,
// no temporary, no directory it created — while a complete file of an earlier run at the same
// path stays untouched. An output that is one of the run's inputs is refused with exit 2 naming
// both, and the input is left as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "common/run_cli.hpp"

namespace fs = std::filesystem;

namespace {

using fxr::test::RunResult;

class OutputTransaction : public fxr::test::TempDirTest {
 public:
  using TempDirTest::path;
  using TempDirTest::write;  // for the cases' set-up functions

 protected:
  OutputTransaction() : TempDirTest("fxr_outtx_") {}
  std::vector<std::string> entries() const { return fxr::test::dir_entries(dir_); }
  std::string slurp(const std::string& name) const { return fxr::test::file_bytes(dir_ / name); }
};

constexpr const char* kScene = R"({"framebuffer": {"width": 32, "height": 24},
 "objects": [{"type": "cube"}]})";
constexpr const char* kTriangles = "0 0 0.5  8 0 0.5  8 8 0.5  1 0 0\n";

struct LastOutputCase {
  const char* name;
  std::function<void(OutputTransaction&)> inputs;  // files the command reads
  std::string args;                                // relative paths: run in the test directory (%D)
  std::string blocked;                             // the last output: a directory is made there
  std::string previous;  // an earlier output of the run: a complete file from an earlier run
};

// %D in args stands for the test directory.
std::string expand(std::string s, const std::string& dir) {
  for (std::size_t at; (at = s.find("%D")) != std::string::npos;)
    s.replace(at, 2, dir);
  return s;
}

TEST_F(OutputTransaction, LastOutputImpossibleLeavesNoFileOfTheRun) {
  const std::vector<LastOutputCase> cases = {
      {"render", [](auto& t) { t.write("s.json", kScene); }, "render %D/s.json -o %D/out",
       "out/s.stats.json", "out/s.png"},
      {"render --compare-reference, raw dumps", [](auto& t) { t.write("s.json", kScene); },
       "render %D/s.json -o %D/out --compare-reference --set outputs.raw=true", "out/s.stats.json",
       "out/s.depth.raw"},
      {"raster", [](auto& t) { t.write("tris.txt", kTriangles); },
       "raster %D/tris.txt --window --size 8x8 -o %D/out/t", "out/t.stats.json", "out/t.png"},
      {"vectors (hex + sidecar)", [](auto&) {},
       "vectors --unit depth --count 20 --seed 3 -o %D/out/v.hex", "out/v.hex.json", "out/v.hex"},
      // -o names a new directory: the run creates it and removes it again.
      {"zfight", [](auto&) {}, "zfight --quick -o %D/out/new --vectors %D/out",
       "out/zfight_d32f_rev_zf48.hex.json", "out/zfight_d16.hex"},
  };
  for (const LastOutputCase& c : cases) {
    SCOPED_TRACE(c.name);
    TearDown();
    SetUp();
    c.inputs(*this);
    fs::create_directories(dir_ / c.blocked);
    write(c.previous, "complete file of an earlier run\n");
    const std::vector<std::string> before = entries();
    const RunResult r = fxr::test::run_fxraster(expand(c.args, dir_.string()));
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_EQ(fxr::test::lines_naming(r.output, path(c.blocked)), 1) << r.output;
    EXPECT_NE(r.output.find("cannot write '" + path(c.blocked) + "'"), std::string::npos)
        << r.output;
    EXPECT_EQ(entries(), before) << r.output;  // nothing added: no output, no temporary
    EXPECT_EQ(slurp(c.previous), "complete file of an earlier run\n");
  }
}

// The same commands with nothing in the way write every file (and nothing else).
TEST_F(OutputTransaction, WithoutTheObstacleEveryOutputIsWritten) {
  write("s.json", kScene);
  write("tris.txt", kTriangles);
  fs::create_directories(dir_ / "v");  // vectors -o does not create a directory
  ASSERT_EQ(fxr::test::run_fxraster("render " + path("s.json") + " -o " + path("r")).status, 0);
  ASSERT_EQ(fxr::test::run_fxraster("raster " + path("tris.txt") + " --window --size 8x8 -o " +
                                    path("t/t"))
                .status,
            0);
  ASSERT_EQ(fxr::test::run_fxraster("vectors --unit depth --count 20 -o " + path("v/v.hex")).status,
            0);
  EXPECT_EQ(entries(), (std::vector<std::string>{"r/", "r/s.depth.exr", "r/s.depth.png", "r/s.png",
                                                 "r/s.stats.json", "s.json", "t/", "t/t.cov.raw",
                                                 "t/t.depth.raw", "t/t.png", "t/t.stats.json",
                                                 "tris.txt", "v/", "v/v.hex", "v/v.hex.json"}));
}

struct InputCase {
  const char* name;
  std::function<void(OutputTransaction&)> inputs;
  std::string args;
  std::string input;  // the input an output would overwrite
};

TEST_F(OutputTransaction, OutputThatIsAnInputIsRefused) {
  const std::string scene_with_texture =
      R"({"framebuffer": {"width": 32, "height": 24}, "objects": [{"type": "quad",
          "material": {"texture": {"file": "s.png"}}}]})";
  const std::string scene_with_obj =
      R"({"framebuffer": {"width": 32, "height": 24}, "objects": [{"type": "obj",
          "file": "s.depth.png"}]})";
  const std::vector<InputCase> cases = {
      {"render: NAME.png is the scene's texture",
       [&](auto& t) {
         t.write("s.json", scene_with_texture);
         t.write("s.png", "texture bytes\n");
       },
       "render %D/s.json -o %D", "s.png"},
      {"render: NAME.depth.png is the scene's OBJ mesh",
       [&](auto& t) {
         t.write("s.json", scene_with_obj);
         t.write("s.depth.png", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
       },
       "render %D/s.json -o %D", "s.depth.png"},
      {"render: NAME.stats.json is the timing configuration",
       [](auto& t) {
         t.write("s.json", kScene);
         t.write("out/s.stats.json", "{}\n");
       },
       "render %D/s.json -o %D/out --timing-config %D/out/s.stats.json", "out/s.stats.json"},
      {"raster: PREFIX.png is the triangle list", [](auto& t) { t.write("t.png", kTriangles); },
       "raster %D/t.png --window --size 8x8 -o %D/t", "t.png"},
      {"raster: PREFIX.stats.json is the triangle list, spelled differently",
       [](auto& t) { t.write("t.stats.json", kTriangles); },
       "raster %D/t.stats.json --window --size 8x8 -o %D/./t", "t.stats.json"},
  };
  for (const InputCase& c : cases) {
    SCOPED_TRACE(c.name);
    TearDown();
    SetUp();
    fs::create_directories(dir_ / "out");
    c.inputs(*this);
    const std::string content = slurp(c.input);
    const std::vector<std::string> before = entries();
    const RunResult r = fxr::test::run_fxraster(expand(c.args, dir_.string()));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("the input '" + path(c.input) + "'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("refusing to overwrite an input"), std::string::npos) << r.output;
    EXPECT_EQ(entries(), before) << r.output;
    EXPECT_EQ(slurp(c.input), content);
  }
}

}  // namespace
