// fxr/io/triangles.hpp — raw triangle lists in plain text, the input of `fxraster raster` and of
// hand-written hard cases. One triangle per line; `#` starts a comment (to the end of the line);
// blank lines are skipped; fields are separated by spaces or tabs; CRLF line ends are accepted.
//
//   clip space:   x0 y0 z0 w0  x1 y1 z1 w1  x2 y2 z2 w2  r g b      (15 fields, flat colour)
//   window space: x0 y0 z0  x1 y1 z1  x2 y2 z2  r g b               (12 fields, flat colour)
//   clip space:   x0 y0 z0 w0 r0 g0 b0  x1 ... b1  x2 ... b2        (21 fields, per-vertex colour)
//   window space: x0 y0 z0 r0 g0 b0  x1 ... b1  x2 ... b2           (18 fields, per-vertex colour)
//
// Window x, y are pixels (GL convention: origin bottom-left, pixel centres at half-integers), z
// is window depth in [0, 1], 1/w = 1. r, g, b are reals in [0, 1], stored as flat_rgba with
// round(c * 255) half to even, computed exactly from the decimal value's binary double; alpha is
// 255. Per-vertex colours become colour attributes 0..3 (r, g, b rounded to the nearest FP32,
// alpha 1), interpolated perspective-correctly by the interpolators (affine where every w is 1)
// and packed to RGBA8 per pixel. The layout is chosen per line by its field count. Numbers are
// decimal (optional sign, fraction, exponent), rounded to the nearest FP32. Clip-space positions
// may be nan or inf (so that hard cases can feed the clipper's rejection); every other field must
// be finite. Triangles get ids 0, 1, 2, ... in file order. Errors throw ConfigError with the
// message "FILE:LINE: field NAME: reason" (or "FILE:LINE: reason" for a wrong field count);
// docs/outputs.md lists them.
#pragma once

#include <istream>
#include <string>
#include <vector>

#include "fxr/common/precision.hpp"  // ConfigError
#include "fxr/common/records.hpp"
#include "fxr/pipeline/pipeline.hpp"
#include "fxr/reference/reference.hpp"

namespace fxr {

std::vector<ClipTriangle> parse_clip_triangles(std::istream& in, const std::string& source);
std::vector<WindowTriangle> parse_window_triangles(std::istream& in, const std::string& source);

// Open and parse a file; ConfigError naming the file when it cannot be read.
std::vector<ClipTriangle> load_clip_triangles(const std::string& path);
std::vector<WindowTriangle> load_window_triangles(const std::string& path);
// The same lists for the FP64 front end (precision.vertex_arithmetic = fp64): each number is kept
// as the double it reads as (and must still be a finite FP32 value, as above).
std::vector<ClipTriangle64> load_clip_triangles64(const std::string& path);
std::vector<WindowTriangle64> load_window_triangles64(const std::string& path);

// The list for the float64 reference (render_reference_triangles): each line's numbers as the
// doubles they read as, accepted and refused as the loaders above accept and refuse them.
std::vector<ReferenceTriangle> load_reference_triangles(const std::string& path, bool window);

// A list file as `fxraster raster` renders it: read in the arithmetic of
// cfg.precision.vertex_arithmetic, window-space lines straight into the raster core, clip-space
// lines through clipping (viewport and guard band from cfg). `rec`, `passes`: as
// render_clip_triangles.
RenderResult render_triangle_file(const std::string& path, bool window, const RasterCoreConfig& cfg,
                                  timing::WorkRecorder* rec = nullptr, int passes = 1);

}  // namespace fxr
