// fxr/io/image_io.hpp — image files through OpenImageIO: colour as PNG RGBA8, depth as a 16-bit
// grayscale visualisation PNG and as a float32 OpenEXR of window depth. Files on disk have row 0
// at the top; the framebuffer and Image8 have row 0 at the bottom, so every writer flips (and
// read_png flips back). Each writer comes twice: writing one file atomically on its own
// (fxr/io/atomic_file.hpp), and staging it in an OutputSet, the transaction of a run's outputs
// (fxr/io/output_set.hpp), renamed into place with the others on commit(). Failures throw
// std::runtime_error (fxr::OutputError) naming the file. Layouts and mappings: docs/outputs.md.
#pragma once

#include <string>

#include "fxr/io/output_set.hpp"
#include "fxr/pipeline/framebuffer.hpp"
#include "fxr/reference/compare.hpp"

namespace fxr {

// RGBA8 PNG of an image (row 0 = bottom in memory, written top row first).
void write_png(const std::string& path, const Image8& img);
void write_png(OutputSet& out, const std::string& path, const Image8& img);
// The framebuffer's colour buffer as RGBA8 PNG.
void write_color_png(const std::string& path, const Framebuffer& fb);
void write_color_png(OutputSet& out, const std::string& path, const Framebuffer& fb);

// 16-bit grayscale PNG of the depth buffer: pixels with no fragment (coverage 0) are 0; covered
// pixels map their window depth d linearly onto [1, 65535], the smallest covered depth (nearest,
// for a `less` test) to 65535 and the largest to 1: v = 1 + round(65534 * (dmax - d) / (dmax -
// dmin)), round half to even; all covered pixels are 65535 when dmax = dmin.
void write_depth_png(const std::string& path, const Framebuffer& fb);
void write_depth_png(OutputSet& out, const std::string& path, const Framebuffer& fb);

// One-channel ("Z") float32 OpenEXR, ZIP compression, of every pixel's window depth in [0, 1]:
// UNORM stored / (2^n - 1) rounded to float, D32F the stored float itself.
void write_depth_exr(const std::string& path, const Framebuffer& fb);
void write_depth_exr(OutputSet& out, const std::string& path, const Framebuffer& fb);

// Read an 8-bit image (any channel count: gray, gray+alpha, RGB, RGBA; missing alpha is 255)
// back into row 0 = bottom. Throws std::runtime_error naming the file.
Image8 read_png(const std::string& path);

// Window depth in [0, 1] that a stored depth value represents (UNORM stored / (2^n - 1), D32F the
// float's value), in double.
double stored_depth_to_window(DepthFormat format, std::uint32_t stored);

}  // namespace fxr
