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

namespace {

namespace fs = std::filesystem;

struct Proc {
  int status = -1;
  std::string out;
};

Proc run(const std::string& cmd) {
  Proc r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p))
    r.out += buf;
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

int lines_naming(const std::string& out, const std::string& what) {
  int n = 0;
  std::size_t at = 0;
  while (at < out.size()) {
    const std::size_t end = std::min(out.find('\n', at), out.size());
    if (out.substr(at, end - at).find(what) != std::string::npos) ++n;
    at = end + 1;
  }
  return n;
}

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
  std::string slurp(const std::string& name) const {
    std::ifstream in(dir_ / name, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  std::vector<std::string> entries() const {
    std::vector<std::string> v;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      std::string n = fs::relative(e.path(), dir_).string();
      if (e.is_directory()) n += "/";
      v.push_back(n);
    }
    std::sort(v.begin(), v.end());
    return v;
  }
  Proc cosim(const std::string& args) const {
    return run(kCosim + " --unit reciprocal " + path("v.hex") + " " + args);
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
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_EQ(lines_naming(r.out, "--trace " + c.trace), 1) << r.out;
    EXPECT_NE(r.out.find("the input '" + c.input + "'"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("PASS"), std::string::npos) << r.out;  // refused before running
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
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_EQ(lines_naming(r.out, "cannot write '" + c.trace + "'"), 1) << r.out;
    EXPECT_NE(r.out.find(c.reason), std::string::npos) << r.out;
    EXPECT_EQ(entries(), before) << r.out;  // no waveform, no temporary, no .hier file
    expect_inputs_untouched();
  }
}

TEST_F(CosimCli, TraceReplacesAnEarlierWaveformAndLeavesNoTemporary) {
  std::ofstream(path("w.fst")) << "an earlier waveform\n";
  const Proc r = cosim("--trace " + path("w.fst"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("waveform: " + path("w.fst")), std::string::npos) << r.out;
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
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_EQ(lines_naming(r.out, c.option), 1) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;  // one line only
  }
  // The ends of the ranges are accepted.
  for (const char* ok :
       {"--seed 0 --gap 0 --stall 0", "--seed 18446744073709551615 --gap 99", "--bench 0.03"}) {
    SCOPED_TRACE(ok);
    const Proc r = cosim(ok);
    EXPECT_EQ(r.status, 0) << r.out;
  }
}

}  // namespace
