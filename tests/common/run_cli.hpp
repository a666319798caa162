// Run the built fxraster command as a user does (through the shell, stdout and stderr together)
// and return its exit status and output. For the tests of tests/cli and tests/shade.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace fxr::test {

struct RunResult {
  int status = -1;
  std::string output;  // stdout and stderr
};

inline RunResult run_fxraster(const std::string& args) {
  const std::string cmd = std::string(FXR_BINARY_DIR) + "/model/fxraster " + args + " 2>&1";
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p))
    r.output += buf;
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace fxr::test
