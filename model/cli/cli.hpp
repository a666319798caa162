// cli.hpp — what the fxraster subcommands share. Each subcommand lives in its own cmd_*.cpp and
// is added by one function of the form `Command add_NAME(CLI::App& app)`, listed in main.cpp.
//
// Exit status: 0 success, 2 bad input (one line naming the file / key / line), 1 other failure
// (an output could not be written), 70 internal error (fxr::InternalError, a broken invariant of
// the model). Outputs are written atomically (fxr/io/atomic_file.hpp).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "fxr/common/precision.hpp"

namespace fxr {
struct PipelineStats;
struct PassTime;
}  // namespace fxr

namespace fxr::cli {

// Bad input: reported as one line, exit status 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A registered subcommand: its CLI11 node and what runs when it was chosen. The options a
// subcommand binds live in `state`, owned here so they outlive the parse.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
  std::shared_ptr<void> state;
};

template <class E>
E parse_enum(const std::string& flag, const std::string& value) {
  E e{};
  if (!fxr::parse(value, e)) {
    throw InputError(flag + ": unknown value '" + value + "' (expected one of " +
                     fxr::names_of<E>() + ")");
  }
  return e;
}

// An integer option, strictly: decimal digits only (no sign, space, 0x, exponent or fraction:
// CLI11 would take "-1" for an unsigned option as 2^64 - 1), within [lo, hi]. InputError naming
// the option and the range otherwise (docs/cli.md, "Input limits and option ranges").
std::uint64_t parse_uint(const std::string& option, const std::string& text, std::uint64_t lo,
                         std::uint64_t hi);

// {"fxraster": version, "command": ..., "input": ...}: the head of every stats/sidecar JSON.
nlohmann::ordered_json run_header(const std::string& command, const std::string& input);

// The few lines every rendering command prints.
void print_summary(const fxr::PipelineStats& s);

// Host times depend on the allocator: glibc raises its mmap threshold as large blocks are
// freed, so the first renders of a process page-fault fresh memory that later renders may or may
// not reuse. A fixed threshold (the largest, 32 MiB) and no trimming give every repeated render
// the same allocator (sweep, and render / raster with --repeat; no output depends on it).
void steady_allocator();

// stats.json host.repeat of `raster --repeat` / `render --repeat`: the passes' back-end and
// whole-pass times, min and median, and the covered pixels per second they give (`fragments`:
// one pass's, the same in every pass); print_repeat() prints it as one line.
nlohmann::ordered_json repeat_json(const std::vector<fxr::PassTime>& passes,
                                   std::uint64_t fragments);
void print_repeat(const nlohmann::ordered_json& rep);

// The process's peak resident set so far, in bytes (getrusage's ru_maxrss; 0 where unavailable):
// stats.json host.peak_rss_bytes.
std::uint64_t peak_rss_bytes();

Command add_render(CLI::App& app);
Command add_raster(CLI::App& app);
Command add_info(CLI::App& app);
Command add_zfight(CLI::App& app);  // cmd_zfight.cpp: the depth-precision study
Command add_vectors(CLI::App& app);
Command add_sweep(CLI::App& app);        // cmd_sweep.cpp: the accuracy / cost sweep
Command add_sweep_merge(CLI::App& app);  // cmd_sweep.cpp: its shards combined

}  // namespace fxr::cli
