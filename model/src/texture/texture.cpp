// The texture unit's fixed-function core (fxr/texture/texture.hpp): pyramid construction,
// addressing and wrap, LOD, and the 2D entry points of the filter (filter.hpp). Integer only.
#include "fxr/texture/texture.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "filter.hpp"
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
  const PlaneTexels tx(tex, cfg, sink);
  const texture_detail::LevelPlan pl =
      texture_detail::plan_levels(tx, cfg, quad_lod(tex, cfg.precision, s, t));
  for (std::size_t i = 0; i < 4; ++i)
    if (live_mask & (1u << i))
      rgba_out[i] = texture_detail::sample_planned(tx, cfg, pl, s[i], t[i], stats);
}

Texel sample_lod(const Texture& tex, const SamplerConfig& cfg, std::int32_t s, std::int32_t t,
                 std::int32_t lod, TextureStats& stats, TexelSink* sink) {
  if (tex.empty()) return Texel{};
  return texture_detail::sample_one(PlaneTexels(tex, cfg, sink), cfg, s, t, lod, stats);
}

}  // namespace fxr
