// fxraster-cosim as a user runs it, on the hostile side (docs/rtl.md, "fxraster-cosim"): --trace
// never overwrites the vector file or its sidecar (exit 2, naming both, the input untouched); a
// waveform that cannot be written (a directory, a missing directory) is exit 1 naming the path
// with nothing left behind; every numeric option is parsed strictly within its documented range
// (exit 2, one line naming the option).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "common/run_cli.hpp"

namespace {

namespace fs = std::filesystem;

using fxr::test::lines_naming;
using Proc = fxr::test::RunResult;
using fxr::test::run_command;

const std::string kCosim = std::string(FXR_BINARY_DIR) + "/model/fxraster-cosim";

// A copy of a small golden file (1000 reciprocal vectors, a verilated configuration) in a
// directory of the test's own.
class CosimCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fxr_cosim_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path src = fs::path(FXR_SOURCE_DIR) / "vectors/reciprocal/reciprocal_small.hex";
    fs::copy_file(src, dir_ / "v.hex");
    fs::copy_file(src.string() + ".json", dir_ / "v.hex.json");
    hex_ = slurp("v.hex");
    sidecar_ = slurp("v.hex.json");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string slurp(const std::string& name) const { return fxr::test::file_bytes(dir_ / name); }
  std::vector<std::string> entries() const { return fxr::test::dir_entries(dir_); }
  Proc cosim(const std::string& args) const {
    return run_command(kCosim + " --unit reciprocal " + path("v.hex") + " " + args);
  }
  void expect_inputs_untouched() const {
    EXPECT_EQ(slurp("v.hex"), hex_);
    EXPECT_EQ(slurp("v.hex.json"), sidecar_);
  }
  fs::path dir_;
  std::string hex_, sidecar_;
};

TEST_F(CosimCli, TraceOverAnInputIsRefused) {
  fs::create_symlink(path("v.hex"), path("link.fst"));
  struct Case {
    std::string trace, input;
  };
  const std::vector<Case> cases = {
      {path("v.hex"), path("v.hex")},
      {path("v.hex.json"), path("v.hex.json")},
      {(dir_ / "." / "v.hex").string(), path("v.hex")},
      {path("link.fst"), path("v.hex")},
  };
  const std::vector<std::string> before = entries();
  for (const Case& c : cases) {
    SCOPED_TRACE(c.trace);
    const Proc r = cosim("--trace " + c.trace);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_EQ(lines_naming(r.output, "--trace " + c.trace), 1) << r.output;
    EXPECT_NE(r.output.find("the input '" + c.input + "'"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("PASS"), std::string::npos) << r.output;  // refused before running
    EXPECT_EQ(entries(), before);
    expect_inputs_untouched();
  }
}

TEST_F(CosimCli, TraceThatCannotBeWrittenIsAnErrorLeavingNothing) {
  fs::create_directories(path("dir"));
  std::ofstream(path("file")) << "a file\n";
  struct Case {
    std::string trace, reason;
  };
  const std::vector<Case> cases = {
      {path("dir"), "is a directory"},
      {path("missing/w.fst"), "does not exist"},
      {path("file/w.fst"), "is not a directory"},
  };
  const std::vector<std::string> before = entries();
  for (const Case& c : cases) {
    SCOPED_TRACE(c.trace);
    const Proc r = cosim("--trace " + c.trace);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_EQ(lines_naming(r.output, "cannot write '" + c.trace + "'"), 1) << r.output;
    EXPECT_NE(r.output.find(c.reason), std::string::npos) << r.output;
    EXPECT_EQ(entries(), before) << r.output;  // no waveform, no temporary, no .hier file
    expect_inputs_untouched();
  }
}

TEST_F(CosimCli, TraceReplacesAnEarlierWaveformAndLeavesNoTemporary) {
  std::ofstream(path("w.fst")) << "an earlier waveform\n";
  const Proc r = cosim("--trace " + path("w.fst"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("waveform: " + path("w.fst")), std::string::npos) << r.output;
  EXPECT_EQ(entries(), (std::vector<std::string>{"v.hex", "v.hex.json", "w.fst"}));
  EXPECT_GT(fs::file_size(path("w.fst")), 100u);
  EXPECT_NE(slurp("w.fst"), "an earlier waveform\n");
  expect_inputs_untouched();
}

TEST_F(CosimCli, NumericOptionsOutsideTheirRangeAreRefusedNamingTheOption) {
  struct Case {
    const char* option;
    const char* value;
  };
  const std::vector<Case> cases = {
      {"--bench", "inf"}, {"--bench", "-1"},  {"--bench", "nan"},
      {"--bench", "0"},   {"--bench", "601"}, {"--bench", "1e999"},
      {"--bench", "abc"}, {"--bench", "''"},  {"--bench", "' 1'"},
      {"--bench", "1s"},  {"--seed", "-1"},   {"--seed", "1.5"},
      {"--seed", "0x10"}, {"--seed", "nan"},  {"--seed", "18446744073709551616"},
      {"--gap", "100"},   {"--gap", "-1"},    {"--gap", "5.0"},
      {"--gap", "nan"},   {"--stall", "100"}, {"--stall", "inf"},
      {"--stall", "+5"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.option) + " " + c.value);
    const Proc r = cosim(std::string(c.option) + " " + c.value);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_EQ(lines_naming(r.output, c.option), 1) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;  // one line only
  }
  // The ends of the ranges are accepted.
  for (const char* ok :
       {"--seed 0 --gap 0 --stall 0", "--seed 18446744073709551615 --gap 99", "--bench 0.03"}) {
    SCOPED_TRACE(ok);
    const Proc r = cosim(ok);
    EXPECT_EQ(r.status, 0) << r.output;
  }
}

}  // namespace
