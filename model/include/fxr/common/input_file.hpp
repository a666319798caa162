// fxr/common/input_file.hpp — the one bounded reader of every input file the model reads itself
// (scene, timing configuration, OBJ mesh, triangle list, golden-vector file), the checks made
// before a library reads a file on its own (texture images, through OpenImageIO), and the
// helpers that keep an input's bytes out of a message's line structure.
//
// A file is read only when it is a regular file (a directory, a device such as /dev/zero or
// /dev/urandom, a FIFO or a socket is refused before a byte is read: reading one may never end)
// and at most its limit long; the read stops at the limit even if the file grows meanwhile. The
// limits are listed here once and in docs/cli.md ("Input limits and option ranges"). Every
// refusal is a ConfigError whose message starts with the file's path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fxr/common/errors.hpp"

namespace fxr {

inline constexpr std::uint64_t kMiB = std::uint64_t(1) << 20;

// What an input is, for the messages, and how long it may be.
struct InputKind {
  const char* what;     // "a scene file"
  std::uint64_t limit;  // bytes
};

inline constexpr InputKind kSceneFile{"a scene file", 64 * kMiB};
inline constexpr InputKind kTimingFile{"a timing configuration", 64 * kMiB};
inline constexpr InputKind kObjFile{"an OBJ file", 512 * kMiB};
inline constexpr InputKind kTriangleFile{"a triangle list", 256 * kMiB};
inline constexpr InputKind kVectorFile{"a vector file",
                                       2048 * kMiB};  // 10^7 lines of the widest unit
inline constexpr InputKind kVectorSidecar{"a vector sidecar", 64 * kMiB};
inline constexpr InputKind kTextureFile{"a texture image", 1024 * kMiB};

// "67108864 bytes (64 MiB)".
std::string bytes_str(std::uint64_t n);

// The whole of `path`, a regular file of at most kind.limit bytes. ConfigError with the message
// "PATH: cannot open: REASON", "PATH: not a regular file ...", "PATH: N bytes, more than the
// limit ..." or "PATH: read error: REASON".
std::string read_input_file(const std::string& path, const InputKind& kind);

// The same checks without reading (for a file a library opens itself): it exists, is a regular
// file and is at most kind.limit bytes long.
void check_input_file(const std::string& path, const InputKind& kind);

// The 1-based line of the first NUL byte of `text`, 0 when it has none: every text input refuses
// NUL (a parser that stops at one would silently ignore what follows it).
std::size_t nul_line(std::string_view text);

// `s` for a message: control bytes and DEL escaped (\n, \r, \t, \0, \xHH), so that the message
// stays one line; cut to `max` characters with "..." when longer.
std::string printable(std::string_view s, std::size_t max = 64);

// Runs `load`, the reading of one input named `source`, and turns what a library throws on a
// hostile input into a ConfigError naming the source: std::bad_alloc ("not enough memory"),
// std::invalid_argument, std::out_of_range, std::length_error. ConfigError and InternalError
// pass unchanged, and so does every other exception: only the reading of an input is guarded,
// so that a bug elsewhere is never reported as bad input.
[[noreturn]] void rethrow_as_input_error(const std::string& source);

template <class F>
auto guard_input(const std::string& source, F&& load) -> decltype(load()) {
  try {
    return load();
  } catch (const ConfigError&) {
    throw;
  } catch (const InternalError&) {
    throw;
  } catch (...) {
    rethrow_as_input_error(source);
  }
}

}  // namespace fxr
