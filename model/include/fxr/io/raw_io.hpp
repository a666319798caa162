// fxr/io/raw_io.hpp — raw per-pixel dumps for verification: PREFIX.cov.raw (fragments per pixel
// before the depth test) and PREFIX.depth.raw (stored depth: UNORM value, or the D32F float's
// bits). Each is width*height uint32 little-endian, no header, row-major, row 0 = the bottom row
// (index y*width + x), the framebuffer's own order. Writes are atomic: alone, or staged in a
// run's OutputSet (fxr/io/output_set.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fxr/io/output_set.hpp"
#include "fxr/pipeline/framebuffer.hpp"

namespace fxr {

// uint32 little-endian values, no header. Throws std::runtime_error naming the file.
void write_raw_u32(const std::string& path, const std::vector<std::uint32_t>& values);
void write_raw_u32(OutputSet& out, const std::string& path,
                   const std::vector<std::uint32_t>& values);
// Reads a file written by write_raw_u32 (its size must be a multiple of 4).
std::vector<std::uint32_t> read_raw_u32(const std::string& path);

void write_coverage_raw(const std::string& path, const Framebuffer& fb);
void write_coverage_raw(OutputSet& out, const std::string& path, const Framebuffer& fb);
void write_depth_raw(const std::string& path, const Framebuffer& fb);
void write_depth_raw(OutputSet& out, const std::string& path, const Framebuffer& fb);
// Both dumps: PREFIX.cov.raw and PREFIX.depth.raw (alone: both or neither).
void write_raw_dumps(const std::string& prefix, const Framebuffer& fb);
void write_raw_dumps(OutputSet& out, const std::string& prefix, const Framebuffer& fb);

}  // namespace fxr
