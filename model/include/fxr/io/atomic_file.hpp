// fxr/io/atomic_file.hpp — atomic writing of a single file: the file is written to a temporary in
// the destination's directory and renamed over the destination only when complete, so a failed
// or interrupted run never leaves a half-written file under the final name (rename(2) replaces
// the name atomically on POSIX file systems). On failure the temporary is removed. Each call is
// a transaction of one file (fxr/io/output_set.hpp); a run that writes several files stages them
// all in one OutputSet instead, so that they are renamed together or not at all.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace fxr {

// The temporary sits beside `path` as ".NAME.tmp-XXXXXX.EXT" (EXT: path's extension, so that
// writers choosing a format by extension see the right one), created with mode 0644.
//
// writer(os) writes the contents to a binary stream. An exception from the writer propagates
// unchanged after the temporary is removed; a destination that cannot be replaced (a directory,
// a missing directory), a stream or a rename failure throws fxr::OutputError (a
// std::runtime_error) naming `path`.
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& writer);

// For libraries that write by file name (OpenImageIO): writer(tmp) must write the complete file
// at `tmp` (it exists, empty, and may be overwritten); then it is renamed to `path`.
void write_file_atomic_by_name(const std::string& path,
                               const std::function<void(const std::string& tmp)>& writer);

}  // namespace fxr
