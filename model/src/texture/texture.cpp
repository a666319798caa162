// The texture unit's fixed-function core (fxr/texture/texture.hpp): pyramid construction,
// addressing and wrap, LOD, nearest / bilinear / trilinear filtering. Integer only.
#include "fxr/texture/texture.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "fxr/common/precision.hpp"

namespace fxr {
namespace {

using u128 = unsigned __int128;

std::runtime_error tex_error(const std::string& name, const std::string& why) {
  return std::runtime_error("texture '" + name + "': " + why);
}

bool is_pow2(int v) {
  return v > 0 && (v & (v - 1)) == 0;
}

// Round half up of x / 2^n (x >= 0), n >= 0.
std::int64_t rnd_shift(std::int64_t x, int n) {
  return n == 0 ? x : (x + (std::int64_t(1) << (n - 1))) >> n;
}

// i mod n in [0, n), n > 0: a mask where n is a power of two (every mipmapped level, and most
// textures), which in two's complement is the same residue as the division's.
std::int64_t floor_mod(std::int64_t i, std::int64_t n) {
  if ((n & (n - 1)) == 0) return i & (n - 1);
  const std::int64_t m = i % n;
  return m < 0 ? m + n : m;
}

// Vulkan §"Wrapping Operation" on an integer texel coordinate.
int wrap_coord(Wrap w, std::int64_t i, int size) {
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

// Per-channel filtered sum of one level with 2*SB fraction bits (nearest: texel << 2SB). The
// texels read are reported to `sink` (when set) after the arithmetic, in the order read.
using Sum = std::array<std::int64_t, 4>;

Sum filter_level(const Texture& tex, const SamplerConfig& cfg, Filter f, int level, std::int32_t s,
                 std::int32_t t, TextureStats& stats, TexelSink* sink) {
  const MipLevel& l = tex.level(level);
  const int cf = cfg.precision.coord_frac_bits;
  const int sb = cfg.precision.subtexel_bits;
  // Texel-space coordinates with CF fraction bits: |u| < 2^31 * 2^15.
  const std::int64_t u = std::int64_t(s) * l.width;
  const std::int64_t v = std::int64_t(t) * l.height;
  Sum out{};
  ++stats.level_samples[std::size_t(level)];
  if (f == Filter::Nearest) {
    const int x = wrap_coord(cfg.wrap_s, u >> cf, l.width);
    const int y = wrap_coord(cfg.wrap_t, v >> cf, l.height);
    const Texel& c = tex.texel(level, x, y);
    for (int ch = 0; ch < 4; ++ch)
      out[std::size_t(ch)] = std::int64_t(c[std::size_t(ch)]) << (2 * sb);
    stats.texel_fetches += 1;
    if (sink) sink->texel(tex, level, x, y);
    return out;
  }
  // Linear: i0 = floor(u - 1/2), alpha = frac(u - 1/2) quantized to u0.SB, round half up.
  const std::int64_t half = std::int64_t(1) << (cf - 1);
  const std::int64_t mask = (std::int64_t(1) << cf) - 1;
  const std::int64_t us = u - half, vs = v - half;
  auto quant = [&](std::int64_t frac) -> std::int64_t {
    if (sb >= cf) return frac << (sb - cf);
    return rnd_shift(frac, cf - sb);  // in [0, 2^SB]
  };
  const std::int64_t a = quant(us & mask), b = quant(vs & mask);
  const std::int64_t one = std::int64_t(1) << sb;
  const int x0 = wrap_coord(cfg.wrap_s, us >> cf, l.width);
  const int x1 = wrap_coord(cfg.wrap_s, (us >> cf) + 1, l.width);
  const int y0 = wrap_coord(cfg.wrap_t, vs >> cf, l.height);
  const int y1 = wrap_coord(cfg.wrap_t, (vs >> cf) + 1, l.height);
  const std::int64_t w00 = (one - a) * (one - b), w10 = a * (one - b);
  const std::int64_t w01 = (one - a) * b, w11 = a * b;
  const Texel& c00 = tex.texel(level, x0, y0);
  const Texel& c10 = tex.texel(level, x1, y0);
  const Texel& c01 = tex.texel(level, x0, y1);
  const Texel& c11 = tex.texel(level, x1, y1);
  for (std::size_t ch = 0; ch < 4; ++ch)
    out[ch] = w00 * c00[ch] + w10 * c10[ch] + w01 * c01[ch] + w11 * c11[ch];
  stats.texel_fetches += 4;
  if (sink) {
    sink->texel(tex, level, x0, y0);
    sink->texel(tex, level, x1, y0);
    sink->texel(tex, level, x0, y1);
    sink->texel(tex, level, x1, y1);
  }
  return out;
}

Texel sample_one(const Texture& tex, const SamplerConfig& cfg, std::int32_t s, std::int32_t t,
                 std::int32_t lod, TextureStats& stats, TexelSink* sink) {
  const int sb = cfg.precision.subtexel_bits;
  const int lf = cfg.precision.lod_frac_bits;
  ++stats.samples;
  Texel res{};
  auto finish = [&](const Sum& sum, int shift) {
    for (std::size_t ch = 0; ch < 4; ++ch)
      res[ch] = std::uint8_t(std::min<std::int64_t>(rnd_shift(sum[ch], shift), 255));
    return res;
  };
  if (lod <= 0) {  // magnification (Vulkan: λ <= 0)
    ++stats.magnified;
    return finish(filter_level(tex, cfg, cfg.mag, 0, s, t, stats, sink), 2 * sb);
  }
  ++stats.minified;
  const int q = tex.num_levels() - 1;
  const std::int64_t one = std::int64_t(1) << lf;
  if (cfg.mip == MipFilter::None || q == 0)
    return finish(filter_level(tex, cfg, cfg.min, 0, s, t, stats, sink), 2 * sb);
  if (cfg.mip == MipFilter::Nearest) {
    // d = ceil(λ + 1/2) − 1 = ceil((2λq + 2^LF) / 2^(LF+1)) − 1, clamped to q.
    const std::int64_t num = 2 * std::int64_t(lod) + one, den = 2 * one;
    const std::int64_t d = std::min<std::int64_t>((num + den - 1) / den - 1, q);
    return finish(filter_level(tex, cfg, cfg.min, int(d), s, t, stats, sink), 2 * sb);
  }
  // Linear: d_lo = floor(λ), δ = frac(λ) as u0.LF; λ >= q uses level q alone.
  if (std::int64_t(lod) >= std::int64_t(q) * one)
    return finish(filter_level(tex, cfg, cfg.min, q, s, t, stats, sink), 2 * sb);
  const int d = int(lod >> lf);
  const std::int64_t delta = lod & (one - 1);
  const Sum s0 = filter_level(tex, cfg, cfg.min, d, s, t, stats, sink);
  if (delta == 0) return finish(s0, 2 * sb);
  ++stats.trilinear;
  const Sum s1 = filter_level(tex, cfg, cfg.min, d + 1, s, t, stats, sink);
  Sum blend{};
  for (std::size_t ch = 0; ch < 4; ++ch)
    blend[ch] = (one - delta) * s0[ch] + delta * s1[ch];
  return finish(blend, 2 * sb + lf);
}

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
    for (int y = 0; y < dst.height; ++y) {
      for (int x = 0; x < dst.width; ++x) {
        Texel out{};
        for (std::size_t ch = 0; ch < 4; ++ch) {
          int sum = 0;
          for (int j = 0; j < fy; ++j)
            for (int i = 0; i < fx; ++i)
              sum += tex.texels_[src.offset + std::size_t(fy * y + j) * std::size_t(src.width) +
                                 std::size_t(fx * x + i)][ch];
          out[ch] = std::uint8_t((sum + n / 2) >> shift);  // round half up
        }
        tex.texels_[dst.offset + std::size_t(y) * std::size_t(dst.width) + std::size_t(x)] = out;
      }
    }
  }
  return tex;
}

Texture Texture::checkerboard(int size, int cells, Texel a, Texel b, bool mipmaps) {
  const std::string name = "checkerboard " + std::to_string(size) + "/" + std::to_string(cells);
  if (size < 1 || size > (1 << kMaxTextureSizeLog2)) throw tex_error(name, "size must be 1..32768");
  if (cells < 1 || cells > size) throw tex_error(name, "cells must be 1..size");
  std::vector<Texel> px(std::size_t(size) * std::size_t(size));
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const std::int64_t cx = std::int64_t(x) * cells / size, cy = std::int64_t(y) * cells / size;
      px[std::size_t(y) * std::size_t(size) + std::size_t(x)] = ((cx + cy) % 2 == 0) ? a : b;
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
    if (m >= (std::uint64_t(1) << 63)) {
      r |= std::int64_t(1) << i;
      m >>= 1;
    }
  }
  return std::int32_t(r);
}

std::int32_t lod_from_derivatives(std::int64_t dudx, std::int64_t dvdx, std::int64_t dudy,
                                  std::int64_t dvdy, const TexturePrecision& p) {
  auto sq = [](std::int64_t d) {
    const u128 a = u128(d < 0 ? -d : d);
    return a * a;
  };
  const u128 qx = sq(dudx) + sq(dvdx), qy = sq(dudy) + sq(dvdy);
  const u128 q = std::max(qx, qy);  // ρmax² with 2·CF fraction bits
  if (q == 0) return kLodMinusInfinity;
  const int lf = p.lod_frac_bits;
  // λ·2^LF = log2(q)·2^(LF−1) − CF·2^LF = floor(L / 4) − CF·2^LF with L = log2 q to LF+1 bits.
  const std::int32_t l = log2_fixed(q, lf + 1);
  return (l >> 2) - (p.coord_frac_bits << lf);
}

std::int32_t quad_lod(const Texture& tex, const TexturePrecision& p,
                      const std::array<std::int32_t, 4>& s, const std::array<std::int32_t, 4>& t) {
  const std::int64_t w = tex.width(), h = tex.height();
  return lod_from_derivatives((std::int64_t(s[1]) - s[0]) * w, (std::int64_t(t[1]) - t[0]) * h,
                              (std::int64_t(s[2]) - s[0]) * w, (std::int64_t(t[2]) - t[0]) * h, p);
}

// ---- sampling ----

void sample_quad(const Texture& tex, const SamplerConfig& cfg, const std::array<std::int32_t, 4>& s,
                 const std::array<std::int32_t, 4>& t, std::uint8_t live_mask,
                 std::array<Texel, 4>& rgba_out, TextureStats& stats, TexelSink* sink) {
  rgba_out = {};
  if ((live_mask & 0xF) == 0 || tex.empty()) return;
  ++stats.quads;
  const std::int32_t lod = quad_lod(tex, cfg.precision, s, t);
  for (std::size_t i = 0; i < 4; ++i)
    if (live_mask & (1u << i)) rgba_out[i] = sample_one(tex, cfg, s[i], t[i], lod, stats, sink);
}

Texel sample_lod(const Texture& tex, const SamplerConfig& cfg, std::int32_t s, std::int32_t t,
                 std::int32_t lod, TextureStats& stats, TexelSink* sink) {
  if (tex.empty()) return Texel{};
  return sample_one(tex, cfg, s, t, lod, stats, sink);
}

}  // namespace fxr
