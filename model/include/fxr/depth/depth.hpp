// fxr/depth/depth.hpp — depth plane evaluation, depth format conversion, depth test and write.
// Integer only (D32F values are produced as IEEE bits by integer rounding).
//
// Follows the Vulkan spec, `fundamentals` ("Fixed-Point Data Conversions": UNORM d = round(f *
// (2^n - 1))) and `fragops` (depth test, depth comparison functions). The stored value is the
// correctly rounded depth of the plane through the snapped vertices (vertex depth quantized to
// u0.ZF) at the pixel centre, or at most 1 LSB from it; the proof is in docs/depth.md.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "fxr/common/fields.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/common/records.hpp"

namespace fxr {

// The depth plane of a triangle (made by setup with make_depth_plane()) in output units: Z(x, y) =
// z0 + dzdx*(x - x_ref) + dzdy*(y - y_ref), scaled by 2^frac (P below one output LSB). Clamped to
// [zmin, zmax], the vertices' own range.
struct DepthPlane {
  fxp::i128 z0 = 0, dzdx = 0, dzdy = 0;
  std::int64_t x_ref = 0, y_ref = 0;
  fxp::i128 zmin = 0, zmax = 0;
  int frac = 0;
};

// The depth unit's configuration: built once by make_depth_config(), immutable afterwards.
class DepthConfig {
 public:
  const DepthFormat format;
  const fxp::Quant rounding;  // UNORM: rnd_conv or trn; D32F always rounds to nearest even
  const DepthFunc func;
  const bool write;            // depth write mask
  const double clear;          // clear depth in [0, 1]
  const int vertex_frac_bits;  // ZF

 private:
  DepthConfig(DepthFormat f, fxp::Quant r, DepthFunc fn, bool w, double c, int zf)
      : format(f), rounding(r), func(fn), write(w), clear(c), vertex_frac_bits(zf) {}
  friend DepthConfig make_depth_config(const PrecisionConfig&, DepthFunc, bool, double);
};

// From the precision block (depth_format, depth_rounding, depth_vertex_frac_bits: checked by
// derive_budgets(), a ConfigError naming the key) and the depth state; `clear` must be in
// [0, 1] (ConfigError "clear.depth").
DepthConfig make_depth_config(const PrecisionConfig& precision, DepthFunc func = DepthFunc::Less,
                              bool write = true, double clear = 1.0);

struct DepthStats {
  std::uint64_t tested = 0, passed = 0, failed = 0, written = 0;
  DepthStats& operator+=(const DepthStats& o) { return add_counters(*this, o); }
};
inline constexpr CounterField<DepthStats> kDepthStatsFields[] = {
    {"tested", &DepthStats::tested, "samples", "covered samples tested against the stored depth"},
    {"passed", &DepthStats::passed, "samples", "passed the depth test (live)"},
    {"failed", &DepthStats::failed, "samples", "failed the depth test"},
    {"written", &DepthStats::written, "samples",
     "depth values written (passed, with depth writes on)"},
};
constexpr std::span<const CounterField<DepthStats>> stat_fields(const DepthStats*) {
  return kDepthStatsFields;
}
static_assert(table_complete(kDepthStatsFields),
              "DepthStats: a member is missing from its field table");

// The largest stored value of an UNORM format (2^n - 1); for D32F the bits of 1.0f.
inline std::uint32_t depth_max_value(DepthFormat f) {
  if (f == DepthFormat::D32F) return 0x3f800000u;  // 1.0f
  return f == DepthFormat::D16 ? 0xFFFFu : 0xFFFFFFu;
}
// Stored value of a window depth d in [0, 1] (clamped; NaN gives 0), e.g. for the clear value:
// UNORM: round(d * (2^n - 1)) by `rounding`, from d's exact binary value; D32F: the bits of the
// float nearest to d (ties to even). Integer arithmetic only.
std::uint32_t depth_from_double(DepthFormat f, fxp::Quant rounding, double d);
// Window depth in [0, 1] that a stored value represents: UNORM stored / (2^n - 1) correctly
// rounded to a double (built from integer division); D32F the float's value, exactly.
double depth_to_double(DepthFormat f, std::uint32_t stored);

// Stored depth at the centre of pixel (px, py), evaluated from the triangle's depth plane.
std::uint32_t depth_at(const DepthConfig& cfg, const DepthPlane& plane, int px, int py,
                       int subpixel_bits);

// depth_at through 64-bit arithmetic wherever that is exact: for an UNORM format with trn or
// rnd_conv, a plane whose coefficients and clamp range fit int64, and products and sums that do
// not overflow (each checked exactly, with the compiler's overflow builtins); anything else goes
// to depth_at. Bit-identical to depth_at by construction (tests/depth checks it as well). The
// per-transaction form of the fragment path's 64-bit datapath, for the depth unit's vectors and
// the RTL cosimulation; the fragment path itself uses depth_quad.
std::uint32_t depth_at64(const DepthConfig& cfg, const DepthPlane& plane, int px, int py,
                         int subpixel_bits);

// The partial sums of one plane evaluation, in the order the datapath forms them (for the bit
// budget tests: each must stay below 2^(Budgets::depth_eval_bits - 1) in magnitude).
struct DepthEvalTrace {
  fxp::i128 dx = 0, dy = 0;          // sample minus the plane's reference vertex (internal units)
  fxp::i128 term_x = 0, term_y = 0;  // dzdx * dx, dzdy * dy
  fxp::i128 sum_x = 0;               // z0 + term_x
  fxp::i128 sum = 0;                 // z0 + term_x + term_y: the unclamped plane value
};

// Unclamped plane value at the internal-unit sample (xs, ys), with plane.frac fraction bits
// below the output LSB. Throws fxp::OverflowError if a partial sum leaves 127 bits (a sample far
// outside the range the budget covers); fills *trace when given.
fxp::i128 depth_plane_value(const DepthPlane& plane, std::int64_t xs, std::int64_t ys,
                            DepthEvalTrace* trace = nullptr);

// Per-triangle state of the fragment path's depth evaluation. The plane is re-expressed per
// pixel step from the bounding box origin: Z(px, py) = z_org + step_x*(px - x0) + step_y*(py - y0)
// with step = slope * 2^(S+1), the same exact integers as depth_at. When the plane's values at
// the four corners of the pixels the box's quads reach (one before its first column and row to
// one past its last) lie within +-2^62, every partial sum there does too (the plane is linear),
// and the 64-bit path is proven bit-identical (the steps and the clamp range [zmin, zmax] must
// fit as well); otherwise 128 bits are used.
struct DepthQuadEval {
  bool narrow = false;
  int x0 = 0, y0 = 0;  // bounding box origin (pixels)
  fxp::i128 z_org = 0, step_x = 0, step_y = 0;
  std::int64_t z_org64 = 0, step_x64 = 0, step_y64 = 0;
  fxp::i128 zmin = 0, zmax = 0;
  int frac = 0;
};
DepthQuadEval depth_quad_setup(const DepthPlane& plane, const Rect& bbox, int subpixel_bits);

// Stored encoding of a plane value z >= 0 with `frac` fraction bits below the output LSB:
// UNORM: round(z / 2^frac) by cfg.rounding, clamped to [0, 2^n - 1]; D32F: z is depth *
// 2^(ZF + frac) and the result is the binary32 bits of its nearest float (ties to even).
std::uint32_t depth_encode(const DepthConfig& cfg, fxp::i128 z, int frac);

// UNORM rounding of v / 2^frac in 64 bits, for the two modes derive_budgets allows (the same
// results as fxp::round_shift: trn is the floor; rnd_conv adds half - 1 plus the kept LSB, which
// carries exactly when the remainder exceeds one half, or equals it with an odd kept part).
inline bool unorm64_ok(fxp::Quant q, int frac) {
  return (q == fxp::Quant::Trn || q == fxp::Quant::RndConv) && frac >= 1 && frac < 62;
}
inline std::uint32_t unorm_round64(std::uint64_t v, int frac, bool rne, std::uint32_t max) {
  const std::uint64_t r =
      rne ? (v + ((std::uint64_t(1) << (frac - 1)) - 1) + ((v >> frac) & 1)) >> frac : v >> frac;
  return std::uint32_t(std::min<std::uint64_t>(r, max));
}

// Stored depth of the four pixels of the 2x2 quad whose first pixel is (qx, qy), in the mask bit
// order of raster.hpp; equal to depth_at on each pixel (tests/depth checks it). Inline: it is the
// fragment path's hot loop.
inline void depth_quad(const DepthConfig& cfg, const DepthQuadEval& ev, int qx, int qy,
                       std::array<std::uint32_t, 4>& out) {
  if (ev.narrow && cfg.format != DepthFormat::D32F && unorm64_ok(cfg.rounding, ev.frac)) {
    // Everything in 64 bits: the plane (proven by depth_quad_setup) and its clamp range, whose
    // bounds are plane values at the vertices, 0 <= zmin <= zmax <= 2^(n + P) < 2^62 here.
    const std::int64_t lo = std::int64_t(ev.zmin), hi = std::int64_t(ev.zmax);
    const std::int64_t z00 = ev.z_org64 + ev.step_x64 * (qx - ev.x0) + ev.step_y64 * (qy - ev.y0);
    const std::int64_t z[4] = {z00, z00 + ev.step_x64, z00 + ev.step_y64,
                               z00 + ev.step_x64 + ev.step_y64};
    const bool rne = cfg.rounding == fxp::Quant::RndConv;
    const std::uint32_t max = depth_max_value(cfg.format);
    for (int i = 0; i < 4; ++i)
      out[i] = unorm_round64(std::uint64_t(std::clamp(z[i], lo, hi)), ev.frac, rne, max);
    return;
  }
  fxp::i128 z[4];
  if (ev.narrow) {
    const std::int64_t z00 = ev.z_org64 + ev.step_x64 * (qx - ev.x0) + ev.step_y64 * (qy - ev.y0);
    z[0] = z00;
    z[1] = z00 + ev.step_x64;
    z[2] = z00 + ev.step_y64;
    z[3] = z00 + ev.step_x64 + ev.step_y64;
  } else {
    const fxp::i128 z00 = ev.z_org + ev.step_x * (qx - ev.x0) + ev.step_y * (qy - ev.y0);
    z[0] = z00;
    z[1] = z00 + ev.step_x;
    z[2] = z00 + ev.step_y;
    z[3] = z00 + ev.step_x + ev.step_y;
  }
  for (int i = 0; i < 4; ++i)
    out[i] = depth_encode(cfg, std::clamp(z[i], ev.zmin, ev.zmax), ev.frac);
}

// IEEE-754 binary32 bits of the float nearest to v * 2^-frac (ties to even), for v >= 0 and
// any frac: subnormal results and overflow to +inf included. Integer arithmetic only.
std::uint32_t f32_bits_round(fxp::i128 v, int frac);

// Setup's part: the plane through the snapped vertices in output units (called by setup).
// zv are the vertex depths as u0.ZF; x, y the snapped vertices in internal units (ccw).
DepthPlane make_depth_plane(const Budgets& budgets, const PrecisionConfig& p,
                            const std::array<std::int64_t, 3>& x,
                            const std::array<std::int64_t, 3>& y,
                            const std::array<std::int64_t, 3>& zv, std::int64_t area2);

// Vertex depth quantization: clamp to [0, 1], then u0.ZF with round-to-nearest-even.
std::int64_t quantize_vertex_depth(double z, int vertex_frac_bits);  // an FP32 z exactly

// Does `incoming` pass against `stored` under func? (Both in the same stored encoding; D32F
// values are compared as floats, which for non-negative floats equals unsigned bit order.)
inline bool depth_test(DepthFunc func, std::uint32_t incoming, std::uint32_t stored) {
  switch (func) {
    case DepthFunc::Never:
      return false;
    case DepthFunc::Less:
      return incoming < stored;
    case DepthFunc::Equal:
      return incoming == stored;
    case DepthFunc::LEqual:
      return incoming <= stored;
    case DepthFunc::Greater:
      return incoming > stored;
    case DepthFunc::NotEqual:
      return incoming != stored;
    case DepthFunc::GEqual:
      return incoming >= stored;
    case DepthFunc::Always:
      return true;
  }
  return false;
}

// The same test as a 3-bit truth table over (incoming < stored, ==, >), for a branch-free test
// per sample: depth_test(f, a, b) == depth_test_table(depth_test_mask(f), a, b) for every f, a, b
// (tests/depth checks it).
inline unsigned depth_test_mask(DepthFunc func) {
  unsigned m = 0;
  for (unsigned c = 0; c < 3; ++c)  // c: 0 less, 1 equal, 2 greater
    m |= unsigned(depth_test(func, c == 2 ? 2u : 1u, c == 0 ? 2u : 1u)) << c;
  return m;
}
inline bool depth_test_table(unsigned mask, std::uint32_t incoming, std::uint32_t stored) {
  return (mask >> (unsigned(incoming >= stored) + unsigned(incoming > stored))) & 1u;
}

class DepthBuffer {
 public:
  DepthBuffer() = default;
  DepthBuffer(int width, int height, std::uint32_t clear_value)
      : width_(width), height_(height), data_(std::size_t(width) * height, clear_value) {}
  int width() const { return width_; }
  int height() const { return height_; }
  // Row 0 is the bottom row (GL window convention).
  std::uint32_t& at(int x, int y) { return data_[std::size_t(y) * width_ + x]; }
  std::uint32_t at(int x, int y) const { return data_[std::size_t(y) * width_ + x]; }
  const std::vector<std::uint32_t>& data() const { return data_; }
  std::uint32_t* data_ptr() { return data_.data(); }

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::uint32_t> data_;
};

}  // namespace fxr
