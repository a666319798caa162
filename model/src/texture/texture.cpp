// The texture unit's fixed-function core (fxr/texture/texture.hpp): pyramid construction,
// addressing and wrap, LOD, and the 2D entry points of the filter (filter.hpp). Integer only.
#include "fxr/texture/texture.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "filter.hpp"
#include "fxr/common/host_cpu.hpp"
#include "fxr/common/precision.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
// GCC 12's AVX-512 headers start some intrinsics from _mm512_undefined_epi32(), which its
// -Wuninitialized reports where they are inlined (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#define FXR_TEXTURE_LANES 1
#endif

namespace fxr {
namespace {

using u128 = unsigned __int128;

std::runtime_error tex_error(const std::string& name, const std::string& why) {
  return std::runtime_error("texture '" + name + "': " + why);
}

bool is_pow2(int v) {
  return v > 0 && (v & (v - 1)) == 0;
}

// i mod n in [0, n), n > 0: a mask where n is a power of two (every mipmapped level, and most
// textures), which in two's complement is the same residue as the division's.
[[gnu::always_inline]] inline std::int64_t floor_mod(std::int64_t i, std::int64_t n) {
  if ((n & (n - 1)) == 0) return i & (n - 1);
  const std::int64_t m = i % n;
  return m < 0 ? m + n : m;
}

// Vulkan §"Wrapping Operation" on an integer texel coordinate.
[[gnu::always_inline]] inline int wrap_coord(Wrap w, std::int64_t i, int size) {
  switch (w) {
    case Wrap::Repeat:
      return int(floor_mod(i, size));
    case Wrap::ClampToEdge:
      return int(std::clamp<std::int64_t>(i, 0, size - 1));
    case Wrap::MirroredRepeat: {
      const std::int64_t two = 2 * std::int64_t(size);
      const std::int64_t m = floor_mod(i, two);
      const std::int64_t a = m - size;
      const std::int64_t mirror = a >= 0 ? a : -(1 + a);
      return int(size - 1 - mirror);
    }
  }
  return 0;
}

// A 2D texture's texels with the sampler's wrap modes (the filter's Texels policy,
// texture_detail in filter.hpp). The texels read are reported to `sink` (when set) in the order
// read.
class PlaneTexels {
 public:
  PlaneTexels(const Texture& tex, const SamplerConfig& cfg, TexelSink* sink)
      : tex_(tex), ws_(cfg.wrap_s), wt_(cfg.wrap_t), sink_(sink) {}
  int num_levels() const { return tex_.num_levels(); }
  const MipLevel& level(int k) const { return tex_.level(k); }
  [[gnu::always_inline]] Texel nearest(int k, std::int64_t i, std::int64_t j) const {
    const MipLevel& l = tex_.level(k);
    const int x = wrap_coord(ws_, i, l.width), y = wrap_coord(wt_, j, l.height);
    if (sink_) sink_->texel(tex_, k, x, y);
    return tex_.texel(k, x, y);
  }
  [[gnu::always_inline]] int bilinear(int k, std::int64_t i0, std::int64_t j0,
                                      std::array<Texel, 4>& c) const {
    const MipLevel& l = tex_.level(k);
    const int x0 = wrap_coord(ws_, i0, l.width), x1 = wrap_coord(ws_, i0 + 1, l.width);
    const int y0 = wrap_coord(wt_, j0, l.height), y1 = wrap_coord(wt_, j0 + 1, l.height);
    c = {tex_.texel(k, x0, y0), tex_.texel(k, x1, y0), tex_.texel(k, x0, y1),
         tex_.texel(k, x1, y1)};
    if (sink_) sink_->footprint(tex_, k, x0, x1, y0, y1);
    return 4;
  }

 private:
  const Texture& tex_;
  Wrap ws_, wt_;
  TexelSink* sink_;
};

}  // namespace

TextureStats& TextureStats::operator+=(const TextureStats& o) {
  for (std::size_t i = 0; i < level_samples.size(); ++i)
    level_samples[i] += o.level_samples[i];
  for (std::size_t i = 0; i < cube_faces.size(); ++i)
    cube_faces[i] += o.cube_faces[i];
  return add_counters(*this, o);
}

// ---- the pyramid ----

Texture Texture::from_rgba8(int width, int height, std::vector<Texel> level0, bool mipmaps,
                            const std::string& name) {
  const int max_size = 1 << kMaxTextureSizeLog2;
  if (width < 1 || height < 1 || width > max_size || height > max_size)
    throw tex_error(name, "size " + std::to_string(width) + "x" + std::to_string(height) +
                              " is outside 1..32768");
  if (level0.size() != std::size_t(width) * std::size_t(height))
    throw tex_error(name, std::to_string(level0.size()) + " texels for a " + std::to_string(width) +
                              "x" + std::to_string(height) + " texture");
  if (mipmaps && !(is_pow2(width) && is_pow2(height)))
    throw tex_error(name, "is " + std::to_string(width) + "x" + std::to_string(height) +
                              ": mipmaps need power-of-two width and height (use mip filter "
                              "none, or resize the image)");
  Texture tex;
  tex.name_ = name;
  tex.levels_.push_back({width, height, 0});
  std::size_t total = level0.size();
  if (mipmaps) {
    int w = width, h = height;
    while (w > 1 || h > 1) {
      w = std::max(w / 2, 1);
      h = std::max(h / 2, 1);
      tex.levels_.push_back({w, h, total});
      total += std::size_t(w) * std::size_t(h);
    }
  }
  tex.texels_ = std::move(level0);
  tex.texels_.resize(total);
  for (std::size_t k = 1; k < tex.levels_.size(); ++k) {
    const MipLevel& src = tex.levels_[k - 1];
    const MipLevel& dst = tex.levels_[k];
    const int fx = src.width > 1 ? 2 : 1, fy = src.height > 1 ? 2 : 1;
    const int n = fx * fy;  // 4, or 2 where one dimension is already 1
    const int shift = n == 4 ? 2 : 1;
    // Each destination texel the rounded mean of its fx x fy source block, channel by channel.
    const Texel* in = tex.texels_.data() + src.offset;
    Texel* out = tex.texels_.data() + dst.offset;
    const std::size_t sw = std::size_t(src.width);
    for (int y = 0; y < dst.height; ++y) {
      const Texel* row0 = in + std::size_t(fy * y) * sw;
      const Texel* row1 = fy == 2 ? row0 + sw : row0;
      for (int x = 0; x < dst.width; ++x) {
        const std::size_t x0 = std::size_t(fx * x), x1 = x0 + std::size_t(fx - 1);
        Texel t{};
        for (std::size_t ch = 0; ch < 4; ++ch) {
          int sum = row0[x0][ch] + (fx == 2 ? row0[x1][ch] : 0);
          if (fy == 2) sum += row1[x0][ch] + (fx == 2 ? row1[x1][ch] : 0);
          t[ch] = std::uint8_t((sum + n / 2) >> shift);  // round half up
        }
        out[std::size_t(y) * std::size_t(dst.width) + std::size_t(x)] = t;
      }
    }
  }
#ifdef FXR_TEXTURE_LANES
  tex.lanes_ = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
               !scalar_only() &&
               std::all_of(tex.levels_.begin(), tex.levels_.end(),
                           [](const MipLevel& l) { return is_pow2(l.width) && is_pow2(l.height); });
#endif
  return tex;
}

Texture Texture::checkerboard(int size, int cells, Texel a, Texel b, bool mipmaps) {
  const std::string name = "checkerboard " + std::to_string(size) + "/" + std::to_string(cells);
  if (size < 1 || size > (1 << kMaxTextureSizeLog2)) throw tex_error(name, "size must be 1..32768");
  if (cells < 1 || cells > size) throw tex_error(name, "cells must be 1..size");
  std::vector<Texel> px(std::size_t(size) * std::size_t(size));
  // Texel (x, y) is in cell (x * cells / size, y * cells / size): the parity of each column's
  // cell once, then each row is that pattern or its complement.
  std::vector<std::uint8_t> odd(std::size_t(size), 0);
  for (int x = 0; x < size; ++x)
    odd[std::size_t(x)] = std::uint8_t((std::int64_t(x) * cells / size) % 2);
  for (int y = 0; y < size; ++y) {
    const std::uint8_t row = std::uint8_t((std::int64_t(y) * cells / size) % 2);
    Texel* line = px.data() + std::size_t(y) * std::size_t(size);
    for (int x = 0; x < size; ++x)
      line[x] = (odd[std::size_t(x)] ^ row) == 0 ? a : b;
  }
  return from_rgba8(size, size, std::move(px), mipmaps, name);
}

Texture Texture::grid(int size, int cells, int line_width, Texel bg, Texel line, bool mipmaps) {
  const std::string name = "grid " + std::to_string(size) + "/" + std::to_string(cells);
  if (size < 1 || size > (1 << kMaxTextureSizeLog2)) throw tex_error(name, "size must be 1..32768");
  if (cells < 1 || cells > size || size % cells != 0)
    throw tex_error(name, "cells must divide size");
  const int cell = size / cells;
  if (line_width < 0 || line_width > cell) throw tex_error(name, "line width must be 0..cell size");
  std::vector<Texel> px(std::size_t(size) * std::size_t(size));
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      px[std::size_t(y) * std::size_t(size) + std::size_t(x)] =
          (x % cell < line_width || y % cell < line_width) ? line : bg;
  return from_rgba8(size, size, std::move(px), mipmaps, name);
}

// ---- LOD ----

std::int32_t log2_fixed(u128 q, int frac_bits) {
  if (frac_bits < 0 || frac_bits > 24) throw std::invalid_argument("log2_fixed: frac_bits 0..24");
  if (q == 0) return kLodMinusInfinity;
  const std::uint64_t hi = std::uint64_t(q >> 64), lo = std::uint64_t(q);
  const int msb = hi ? 127 - std::countl_zero(hi) : 63 - std::countl_zero(lo);
  // Mantissa m / 2^62 in [1, 2): the leading one at bit 62 (truncating bits below, if any).
  std::uint64_t m = msb > 62 ? std::uint64_t(q >> (msb - 62)) : std::uint64_t(q) << (62 - msb);
  std::int64_t r = std::int64_t(msb) << frac_bits;
  for (int i = frac_bits - 1; i >= 0; --i) {
    m = std::uint64_t((u128(m) * m) >> 62);  // m^2 / 2^62 in [2^62, 2^64), truncated
    // m >= 2^63: bit i is set and m halved (without a branch: the bits are data).
    const std::uint64_t top = m >> 63;
    r |= std::int64_t(top) << i;
    m >>= top;
  }
  return std::int32_t(r);
}

namespace {

// ρmax² with 2·CF fraction bits from the four derivatives (texels per pixel, CF fraction bits).
u128 rho_max2(std::int64_t dudx, std::int64_t dvdx, std::int64_t dudy, std::int64_t dvdy) {
  auto sq = [](std::int64_t d) {
    const u128 a = u128(d < 0 ? -d : d);
    return a * a;
  };
  return std::max(sq(dudx) + sq(dvdx), sq(dudy) + sq(dvdy));
}

}  // namespace

std::int32_t lod_from_derivatives(std::int64_t dudx, std::int64_t dvdx, std::int64_t dudy,
                                  std::int64_t dvdy, const TexturePrecision& p) {
  const u128 q = rho_max2(dudx, dvdx, dudy, dvdy);
  if (q == 0) return kLodMinusInfinity;
  const int lf = p.lod_frac_bits;
  // λ·2^LF = log2(q)·2^(LF−1) − CF·2^LF = floor(L / 4) − CF·2^LF with L = log2 q to LF+1 bits.
  // log2_fixed finds its fraction bits in order, one squaring each, so log2_fixed(q, F + 2) >> 2
  // is log2_fixed(q, F) bit for bit (the same first F squarings): floor(L / 4) is
  // log2_fixed(q, LF − 1), two squarings fewer, and for LF = 0 floor((2 msb + b) / 4) =
  // floor(msb / 2) = log2_fixed(q, 0) >> 1.
  const std::int32_t l4 = lf >= 1 ? log2_fixed(q, lf - 1) : log2_fixed(q, 0) >> 1;
  return l4 - (p.coord_frac_bits << lf);
}

namespace {

// The quad's coarse derivatives in level-0 texels: d/dx = p1 - p0, d/dy = p2 - p0 (du/dx, dv/dx,
// du/dy, dv/dy).
std::array<std::int64_t, 4> quad_derivatives(const Texture& tex,
                                             const std::array<std::int32_t, 4>& s,
                                             const std::array<std::int32_t, 4>& t) {
  const std::int64_t w = tex.width(), h = tex.height();
  return {(std::int64_t(s[1]) - s[0]) * w, (std::int64_t(t[1]) - t[0]) * h,
          (std::int64_t(s[2]) - s[0]) * w, (std::int64_t(t[2]) - t[0]) * h};
}

}  // namespace

std::int32_t quad_lod(const Texture& tex, const TexturePrecision& p,
                      const std::array<std::int32_t, 4>& s, const std::array<std::int32_t, 4>& t) {
  const std::array<std::int64_t, 4> d = quad_derivatives(tex, s, t);
  return lod_from_derivatives(d[0], d[1], d[2], d[3], p);
}

std::int32_t quad_plan_lod(const Texture& tex, const TexturePrecision& p,
                           const std::array<std::int32_t, 4>& s,
                           const std::array<std::int32_t, 4>& t) {
  const std::array<std::int64_t, 4> d = quad_derivatives(tex, s, t);
  // ρmax < 1 (ρmax² below 2^(2 CF)): λ < 0 whatever its fraction bits, magnification.
  if (rho_max2(d[0], d[1], d[2], d[3]) < (u128(1) << (2 * p.coord_frac_bits))) return 0;
  return lod_from_derivatives(d[0], d[1], d[2], d[3], p);
}

// ---- sampling ----

#ifdef FXR_TEXTURE_LANES
namespace {

// An AVX-512 form of a wrap mode on eight integer texel coordinates, every size a power of two:
// wrap_coord()'s floor_mod as the mask, the clamp and the mirror as its integers.
__attribute__((target("avx512f,avx512dq"))) __m512i wrap_lanes(Wrap w, __m512i i, __m512i size) {
  const __m512i one = _mm512_set1_epi64(1);
  switch (w) {
    case Wrap::Repeat:
      return _mm512_and_si512(i, _mm512_sub_epi64(size, one));
    case Wrap::ClampToEdge:
      return _mm512_min_epi64(_mm512_max_epi64(i, _mm512_setzero_si512()),
                              _mm512_sub_epi64(size, one));
    case Wrap::MirroredRepeat: {
      // m = i mod 2 size, a = m - size, mirror = a >= 0 ? a : -(1 + a) = a ^ (a >> 63).
      const __m512i m = _mm512_and_si512(i, _mm512_sub_epi64(_mm512_slli_epi64(size, 1), one));
      const __m512i a = _mm512_sub_epi64(m, size);
      const __m512i mirror = _mm512_xor_si512(a, _mm512_srai_epi64(a, 63));
      return _mm512_sub_epi64(_mm512_sub_epi64(size, one), mirror);
    }
  }
  return _mm512_setzero_si512();
}

// The bilinear weight u0.SB from a CF-bit fraction, round half up (filter_level's quant).
__attribute__((target("avx512f,avx512dq"))) __m512i quant_lanes(__m512i frac, int sb, int cf) {
  if (sb >= cf) return _mm512_sllv_epi64(frac, _mm512_set1_epi64(sb - cf));
  const int n = cf - sb;
  return _mm512_srlv_epi64(_mm512_add_epi64(frac, _mm512_set1_epi64(std::int64_t(1) << (n - 1))),
                           _mm512_set1_epi64(n));
}

// The RGBA8 texels at eight texel indices, each in a 64-bit lane (R in the low byte).
__attribute__((target("avx512f,avx512dq"))) __m512i gather_texels(const void* base, __m512i idx) {
  return _mm512_cvtepu32_epi64(_mm512_i64gather_epi32(idx, base, 4));
}

// sample_planned() of the four pixels of a quad with a bilinear plan (pl.filter linear), the
// texture's every level a power of two in size: lane p holds pixel p at pl.level, lane
// 4 + p pixel p at the next level (the trilinear blend's; pl.level again without it). Each
// lane's integers are filter_level()'s: u = s * width, the footprint's corner and weights from
// u - 1/2, the four texels' wrapped coordinates, the weighted sums per channel (below 2^40,
// 64-bit lanes), then the blend (below 2^56), the rounding and the clamp of sample_planned();
// the counts are those the scalar loop adds per live pixel, and a sink gets the footprints in
// the scalar loop's order.
__attribute__((target("avx512f,avx512dq"))) void bilinear_quad_lanes(
    const Texture& tex, const SamplerConfig& cfg, const texture_detail::LevelPlan& pl,
    const std::array<std::int32_t, 4>& s, const std::array<std::int32_t, 4>& t, std::uint8_t live,
    std::array<Texel, 4>& out, TextureStats& stats, TexelSink* sink) {
  const TexturePrecision& p = cfg.precision;
  const int cf = p.coord_frac_bits, sb = p.subtexel_bits;
  const int k0 = pl.level, k1 = pl.blend ? pl.level + 1 : pl.level;
  const MipLevel& A = tex.level(k0);
  const MipLevel& B = tex.level(k1);
  const __mmask8 upper = 0xF0;
  const __m512i W =
      _mm512_mask_blend_epi64(upper, _mm512_set1_epi64(A.width), _mm512_set1_epi64(B.width));
  const __m512i H =
      _mm512_mask_blend_epi64(upper, _mm512_set1_epi64(A.height), _mm512_set1_epi64(B.height));
  const __m512i O = _mm512_mask_blend_epi64(upper, _mm512_set1_epi64(std::int64_t(A.offset)),
                                            _mm512_set1_epi64(std::int64_t(B.offset)));
  const __m512i S = _mm512_set_epi64(s[3], s[2], s[1], s[0], s[3], s[2], s[1], s[0]);
  const __m512i T = _mm512_set_epi64(t[3], t[2], t[1], t[0], t[3], t[2], t[1], t[0]);
  const __m512i half = _mm512_set1_epi64(std::int64_t(1) << (cf - 1));
  const __m512i fmask = _mm512_set1_epi64((std::int64_t(1) << cf) - 1);
  const __m512i us = _mm512_sub_epi64(_mm512_mullo_epi64(S, W), half);
  const __m512i vs = _mm512_sub_epi64(_mm512_mullo_epi64(T, H), half);
  const __m512i a = quant_lanes(_mm512_and_si512(us, fmask), sb, cf);
  const __m512i b = quant_lanes(_mm512_and_si512(vs, fmask), sb, cf);
  const __m512i ocf = _mm512_set1_epi64(cf), one = _mm512_set1_epi64(1);
  const __m512i i0 = _mm512_srav_epi64(us, ocf), j0 = _mm512_srav_epi64(vs, ocf);
  const __m512i x0 = wrap_lanes(cfg.wrap_s, i0, W);
  const __m512i x1 = wrap_lanes(cfg.wrap_s, _mm512_add_epi64(i0, one), W);
  const __m512i y0 = wrap_lanes(cfg.wrap_t, j0, H);
  const __m512i y1 = wrap_lanes(cfg.wrap_t, _mm512_add_epi64(j0, one), H);
  const __m512i r0 = _mm512_add_epi64(O, _mm512_mullo_epi64(y0, W));
  const __m512i r1 = _mm512_add_epi64(O, _mm512_mullo_epi64(y1, W));
  if (sink) {
    // The footprints in the scalar loop's order: per live pixel its level's, then the next's.
    alignas(64) std::int64_t fx0[8], fx1[8], fy0[8], fy1[8];
    _mm512_store_si512(fx0, x0);
    _mm512_store_si512(fx1, x1);
    _mm512_store_si512(fy0, y0);
    _mm512_store_si512(fy1, y1);
    for (int q = 0; q < 4; ++q) {
      if (!((live >> q) & 1)) continue;
      sink->footprint(tex, k0, int(fx0[q]), int(fx1[q]), int(fy0[q]), int(fy1[q]));
      if (pl.blend)
        sink->footprint(tex, k1, int(fx0[4 + q]), int(fx1[4 + q]), int(fy0[4 + q]),
                        int(fy1[4 + q]));
    }
  }
  const void* base = tex.texels().data();
  const __m512i c00 = gather_texels(base, _mm512_add_epi64(r0, x0));
  const __m512i c10 = gather_texels(base, _mm512_add_epi64(r0, x1));
  const __m512i c01 = gather_texels(base, _mm512_add_epi64(r1, x0));
  const __m512i c11 = gather_texels(base, _mm512_add_epi64(r1, x1));
  const __m512i full = _mm512_set1_epi64(std::int64_t(1) << sb);
  const __m512i na = _mm512_sub_epi64(full, a), nb = _mm512_sub_epi64(full, b);
  const __m512i w00 = _mm512_mullo_epi64(na, nb), w10 = _mm512_mullo_epi64(a, nb);
  const __m512i w01 = _mm512_mullo_epi64(na, b), w11 = _mm512_mullo_epi64(a, b);
  const __m512i byte = _mm512_set1_epi64(0xFF), max = _mm512_set1_epi64(255);
  const std::int64_t lone = std::int64_t(1) << p.lod_frac_bits;
  const __m512i d1 = _mm512_set1_epi64(pl.delta), d0 = _mm512_set1_epi64(lone - pl.delta);
  const __m512i round = _mm512_set1_epi64(pl.shift > 0 ? std::int64_t(1) << (pl.shift - 1) : 0);
  const __m512i shift = _mm512_set1_epi64(pl.shift);
  __m512i word = _mm512_setzero_si512();
  for (int ch = 0; ch < 4; ++ch) {
    const __m512i sh = _mm512_set1_epi64(8 * ch);
    const __m512i k00 = _mm512_and_si512(_mm512_srlv_epi64(c00, sh), byte);
    const __m512i k10 = _mm512_and_si512(_mm512_srlv_epi64(c10, sh), byte);
    const __m512i k01 = _mm512_and_si512(_mm512_srlv_epi64(c01, sh), byte);
    const __m512i k11 = _mm512_and_si512(_mm512_srlv_epi64(c11, sh), byte);
    __m512i sum = _mm512_add_epi64(
        _mm512_add_epi64(_mm512_mullo_epi64(w00, k00), _mm512_mullo_epi64(w10, k10)),
        _mm512_add_epi64(_mm512_mullo_epi64(w01, k01), _mm512_mullo_epi64(w11, k11)));
    if (pl.blend) {  // lanes 0..3: (1 - delta) * level k0 + delta * level k0 + 1
      const __m512i next = _mm512_shuffle_i64x2(sum, sum, 0x4E);
      sum = _mm512_add_epi64(_mm512_mullo_epi64(d0, sum), _mm512_mullo_epi64(d1, next));
    }
    const __m512i v = _mm512_min_epi64(_mm512_srlv_epi64(_mm512_add_epi64(sum, round), shift), max);
    word = _mm512_or_si512(word, _mm512_sllv_epi64(v, sh));
  }
  alignas(64) std::uint64_t w[8];
  _mm512_store_si512(w, word);
  const std::uint64_t n = std::uint64_t(__builtin_popcount(live & 0xFu));
  for (int q = 0; q < 4; ++q) {
    if (!((live >> q) & 1)) continue;
    for (int ch = 0; ch < 4; ++ch)
      out[std::size_t(q)][std::size_t(ch)] = std::uint8_t(w[q] >> (8 * ch));
  }
  stats.samples += n;
  (pl.magnified ? stats.magnified : stats.minified) += n;
  stats.level_samples[std::size_t(k0)] += n;
  stats.texel_fetches += 4 * n;
  if (pl.blend) {
    stats.trilinear += n;
    stats.level_samples[std::size_t(k1)] += n;
    stats.texel_fetches += 4 * n;
  }
}

}  // namespace
#endif

void sample_quad(const Texture& tex, const SamplerConfig& cfg, const std::array<std::int32_t, 4>& s,
                 const std::array<std::int32_t, 4>& t, std::uint8_t live_mask,
                 std::array<Texel, 4>& rgba_out, TextureStats& stats, TexelSink* sink) {
  rgba_out = {};
  if ((live_mask & 0xF) == 0 || tex.empty()) return;
  ++stats.quads;
  const PlaneTexels tx(tex, cfg, sink);
  const texture_detail::LevelPlan pl =
      texture_detail::plan_levels(tx, cfg, quad_plan_lod(tex, cfg.precision, s, t));
  if (texture_detail::sample_planned_lanes(tex, cfg, pl, s, t, live_mask, rgba_out, stats, sink))
    return;
  for (std::size_t i = 0; i < 4; ++i)
    if (live_mask & (1u << i))
      rgba_out[i] = texture_detail::sample_planned(tx, cfg, pl, s[i], t[i], stats);
}

bool texture_detail::sample_planned_lanes(const Texture& tex, const SamplerConfig& cfg,
                                          const LevelPlan& pl, const std::array<std::int32_t, 4>& s,
                                          const std::array<std::int32_t, 4>& t, std::uint8_t live,
                                          std::array<Texel, 4>& out, TextureStats& stats,
                                          TexelSink* sink) {
#ifdef FXR_TEXTURE_LANES
  if (tex.vector_lanes() && pl.filter == Filter::Linear) {
    bilinear_quad_lanes(tex, cfg, pl, s, t, live, out, stats, sink);
    return true;
  }
#else
  (void)tex, (void)cfg, (void)pl, (void)s, (void)t, (void)live, (void)out, (void)stats, (void)sink;
#endif
  return false;
}

Texel sample_lod(const Texture& tex, const SamplerConfig& cfg, std::int32_t s, std::int32_t t,
                 std::int32_t lod, TextureStats& stats, TexelSink* sink) {
  if (tex.empty()) return Texel{};
  return texture_detail::sample_one(PlaneTexels(tex, cfg, sink), cfg, s, t, lod, stats);
}

void sample_lod_sets(const Texture& tex, const SamplerConfig& cfg,
                     const std::array<std::int32_t, 4>* s, const std::array<std::int32_t, 4>* t,
                     int k, std::int32_t lod, std::uint8_t live_mask, std::array<Texel, 4>* out,
                     TextureStats& stats, TexelSink* sink) {
  for (int j = 0; j < k; ++j)
    out[j] = {};
  if (k <= 0 || (live_mask & 0xF) == 0 || tex.empty()) return;
  const PlaneTexels tx(tex, cfg, sink);
  const texture_detail::LevelPlan pl = texture_detail::plan_levels(tx, cfg, lod);
  // Whether the lanes take a set depends on the texture and the plan alone: all sets or none.
  if (!sink && texture_detail::sample_planned_lanes(tex, cfg, pl, s[0], t[0], live_mask, out[0],
                                                    stats, nullptr)) {
    for (int j = 1; j < k; ++j)
      texture_detail::sample_planned_lanes(tex, cfg, pl, s[j], t[j], live_mask, out[j], stats,
                                           nullptr);
    return;
  }
  for (std::size_t p = 0; p < 4; ++p) {
    if (!(live_mask & (1u << p))) continue;
    for (int j = 0; j < k; ++j)
      out[j][p] = texture_detail::sample_planned(tx, cfg, pl, s[j][p], t[j][p], stats);
  }
}

}  // namespace fxr

#ifdef FXR_TEXTURE_LANES
#pragma GCC diagnostic pop
#endif
