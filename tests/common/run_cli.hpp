// Run a built command as a user does (through the shell, stdout and stderr together) and return
// its exit status and output; what such tests check of the files (a directory's entries, a
// file's bytes, the output lines naming something); and a fixture with a fresh directory per test
// for the files such a test writes. For the CLI tests of tests/cli, tests/io, tests/shade,
// tests/timing and rtl_ref/tests.
#pragma once

#include <unistd.h>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fxr::test {

struct RunResult {
  int status = -1;
  std::string output;  // stdout and stderr
};

// `cmd` through the shell, its stderr with its stdout.
inline RunResult run_command(const std::string& cmd) {
  RunResult r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p))
    r.output += buf;
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline RunResult run_fxraster(const std::string& args) {
  return run_command(std::string(FXR_BINARY_DIR) + "/model/fxraster " + args);
}

// Every entry under `dir` (recursively), relative, sorted; directories end in '/'.
inline std::vector<std::string> dir_entries(const std::filesystem::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    std::string n = std::filesystem::relative(e.path(), dir).string();
    if (e.is_directory()) n += "/";
    v.push_back(n);
  }
  std::sort(v.begin(), v.end());
  return v;
}

// The bytes of a file ("" when it cannot be read).
inline std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// How many lines of `output` name `what`.
inline int lines_naming(const std::string& output, const std::string& what) {
  int n = 0;
  std::size_t at = 0;
  while (at < output.size()) {
    const std::size_t end = std::min(output.find('\n', at), output.size());
    if (output.substr(at, end - at).find(what) != std::string::npos) ++n;
    at = end + 1;
  }
  return n;
}

// A directory of its own for each test, <tmp>/<prefix><test name>, removed after the test.
class TempDirTest : public ::testing::Test {
 protected:
  explicit TempDirTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    // The process id too: two test runs at once (two checkouts, ctest -j) never share a directory.
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // Writes `text` to the directory's file `name` and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return path(name);
  }
  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace fxr::test
