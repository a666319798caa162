// fxr/common/errors.hpp — the two kinds of failure the model reports, kept apart as gem5 keeps
// `fatal` (the user's input is wrong) from `panic` (the model is wrong):
//
//   ConfigError    bad input: a configuration key, a scene value, a file's line. Carries the
//                  key path or FILE:LINE; the CLI prints it as one line and exits with status 2.
//   InternalError  an internal invariant of the model failed (a bug, whatever the input): the
//                  CLI prints "internal error: ..." and exits with status 70 (docs/cli.md).
#pragma once

#include <stdexcept>
#include <string>

namespace fxr {

// The exit status of the commands for a broken invariant (BSD sysexits' EX_SOFTWARE); bad input
// exits with 2, an output that could not be written with 1 (docs/cli.md).
inline constexpr int kExitInternal = 70;

// Error in a configuration or input, carrying the path of the offending key ("precision.x").
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string path, const std::string& msg)
      : std::runtime_error(path.empty() ? msg : path + ": " + msg), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A broken invariant of the model itself (e.g. a block handed a configuration that was not built
// by its make_*_config(), a datapath value outside its proven budget). Not caused by input.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error(what) {}
};

}  // namespace fxr
