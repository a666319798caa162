// tests/texture/oracle.hpp — independent exact oracles for the texture unit tests: a small
// arbitrary-precision unsigned integer (for exact floor(2^F * log2 q) as bit lengths of powers),
// floor division, and a texel filter written from the Vulkan spec's formulas with exact
// rationals (numerator / power-of-two denominator), separately from the model.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "fxr/texture/texture.hpp"

namespace fxr::test {

// A w x h texture of random RGBA8 texels (with mipmaps when `mips`).
inline Texture random_texture(std::mt19937_64& rng, int w, int h, bool mips) {
  std::vector<Texel> px(std::size_t(w) * std::size_t(h));
  for (auto& c : px)
    for (auto& v : c)
      v = std::uint8_t(rng() & 0xFF);
  return Texture::from_rgba8(w, h, std::move(px), mips, "random");
}

// A random sampler: SB, LF and CF drawn from the given sets, then every wrap, filter and mip mode.
template <std::size_t A, std::size_t B, std::size_t C>
SamplerConfig random_sampler(std::mt19937_64& rng, const std::array<int, A>& sbs,
                             const std::array<int, B>& lfs, const std::array<int, C>& cfs) {
  SamplerConfig cfg;
  cfg.precision.subtexel_bits = sbs[rng() % sbs.size()];
  cfg.precision.lod_frac_bits = lfs[rng() % lfs.size()];
  cfg.precision.coord_frac_bits = cfs[rng() % cfs.size()];
  cfg.wrap_s = Wrap(rng() % 3);
  cfg.wrap_t = Wrap(rng() % 3);
  cfg.mag = Filter(rng() % 2);
  cfg.min = Filter(rng() % 2);
  cfg.mip = MipFilter(rng() % 3);
  return cfg;
}

// The texture budget's widest configuration (docs/texture.md): SB = LF = 16, CF = 4.
inline SamplerConfig widest_sampler() {
  SamplerConfig cfg;
  cfg.precision.subtexel_bits = 16;
  cfg.precision.lod_frac_bits = 16;
  cfg.precision.coord_frac_bits = 4;
  return cfg;
}

// A texture coordinate with CF fraction bits: within ±3 repeats mostly, sometimes anywhere in
// int32.
inline std::int32_t random_coord(std::mt19937_64& rng, int cf) {
  if (rng() % 8 == 0) return std::int32_t(std::uint32_t(rng()));
  return std::int32_t(std::int64_t(rng() % (6u << cf)) - (3 << cf));
}

// Unsigned big integer, little-endian 32-bit limbs.
struct BigU {
  std::vector<std::uint32_t> limb;
  static BigU from(unsigned __int128 v) {
    BigU b;
    while (v) {
      b.limb.push_back(std::uint32_t(v));
      v >>= 32;
    }
    return b;
  }
  BigU mul(const BigU& o) const {
    BigU r;
    r.limb.assign(limb.size() + o.limb.size(), 0);
    for (std::size_t i = 0; i < limb.size(); ++i) {
      std::uint64_t carry = 0;
      for (std::size_t j = 0; j < o.limb.size(); ++j) {
        const std::uint64_t cur = std::uint64_t(limb[i]) * o.limb[j] + r.limb[i + j] + carry;
        r.limb[i + j] = std::uint32_t(cur);
        carry = cur >> 32;
      }
      std::size_t k = i + o.limb.size();
      while (carry) {
        const std::uint64_t cur = std::uint64_t(r.limb[k]) + carry;
        r.limb[k++] = std::uint32_t(cur);
        carry = cur >> 32;
      }
    }
    while (!r.limb.empty() && r.limb.back() == 0)
      r.limb.pop_back();
    return r;
  }
  // Number of bits (0 for zero).
  int bit_length() const {
    if (limb.empty()) return 0;
    int b = 32 * int(limb.size() - 1);
    std::uint32_t top = limb.back();
    while (top) {
      ++b;
      top >>= 1;
    }
    return b;
  }
};

// floor(2^F * log2(q)) for q >= 1, exactly: the bit length of q^(2^F), minus one.
inline std::int64_t exact_floor_log2_scaled(unsigned __int128 q, int f) {
  BigU p = BigU::from(q);
  for (int i = 0; i < f; ++i)
    p = p.mul(p);
  return p.bit_length() - 1;
}

inline std::int64_t floor_div(std::int64_t a, std::int64_t b) {  // b > 0
  std::int64_t q = a / b;
  if ((a % b) != 0 && a < 0) --q;
  return q;
}

// Texel index after wrapping, from the geometric definition of each mode (not Vulkan's
// formula): repeat tiles the texture, clamp holds the edge texel, mirrored repeat reflects every
// other tile.
inline int oracle_wrap(Wrap w, std::int64_t i, int n) {
  switch (w) {
    case Wrap::Repeat:
      return int(i - floor_div(i, n) * n);
    case Wrap::ClampToEdge:
      return int(i < 0 ? 0 : (i >= n ? n - 1 : i));
    case Wrap::MirroredRepeat: {
      const std::int64_t k = floor_div(i, n);
      const std::int64_t r = i - k * n;
      return int((k % 2 != 0) ? n - 1 - r : r);
    }
  }
  return 0;
}

// One texel the filter reads: its level and coordinates after wrapping.
struct OracleTap {
  int level, x, y;
};

// A level's filtered value per channel as an exact rational: num / 2^den_log2.
struct Rational4 {
  std::array<std::int64_t, 4> num{};
  int den_log2 = 0;
};

// The weight α quantized to SB bits from u (texel units, as num / 2^cf): i0 = floor(u − 1/2),
// α = u − 1/2 − i0 ∈ [0, 1), α_q = floor(α·2^SB + 1/2) (round half up).
inline void oracle_linear_coord(std::int64_t num, int cf, int sb, std::int64_t& i0,
                                std::int64_t& aq) {
  // u − 1/2 = (2·num − 2^cf) / 2^(cf+1)
  const std::int64_t n2 = 2 * num - (std::int64_t(1) << cf);
  const std::int64_t d2 = std::int64_t(1) << (cf + 1);
  i0 = floor_div(n2, d2);
  const std::int64_t frac_num = n2 - i0 * d2;  // α = frac_num / d2
  // floor(α·2^SB + 1/2) = floor((2·frac_num·2^SB + d2) / (2·d2))
  aq = floor_div(2 * frac_num * (std::int64_t(1) << sb) + d2, 2 * d2);
}

// `taps` (optional) gets the texels read: nearest 1, bilinear 4 in the spec's order (i0j0, i1j0,
// i0j1, i1j1).
inline Rational4 oracle_level(const Texture& tex, int level, Filter f, Wrap ws, Wrap wt,
                              std::int32_t s, std::int32_t t, const TexturePrecision& p,
                              std::vector<OracleTap>* taps = nullptr) {
  const int w = tex.level(level).width, h = tex.level(level).height;
  const std::int64_t un = std::int64_t(s) * w, vn = std::int64_t(t) * h;  // / 2^cf
  Rational4 r;
  if (f == Filter::Nearest) {
    const int x = oracle_wrap(ws, floor_div(un, std::int64_t(1) << p.coord_frac_bits), w);
    const int y = oracle_wrap(wt, floor_div(vn, std::int64_t(1) << p.coord_frac_bits), h);
    if (taps) taps->push_back({level, x, y});
    for (int c = 0; c < 4; ++c)
      r.num[std::size_t(c)] = tex.texel(level, x, y)[std::size_t(c)];
    r.den_log2 = 0;
    return r;
  }
  std::int64_t i0, j0, a, b;
  oracle_linear_coord(un, p.coord_frac_bits, p.subtexel_bits, i0, a);
  oracle_linear_coord(vn, p.coord_frac_bits, p.subtexel_bits, j0, b);
  const std::int64_t one = std::int64_t(1) << p.subtexel_bits;
  const int x0 = oracle_wrap(ws, i0, w), x1 = oracle_wrap(ws, i0 + 1, w);
  const int y0 = oracle_wrap(wt, j0, h), y1 = oracle_wrap(wt, j0 + 1, h);
  if (taps)
    taps->insert(taps->end(), {{level, x0, y0}, {level, x1, y0}, {level, x0, y1}, {level, x1, y1}});
  for (std::size_t c = 0; c < 4; ++c) {
    // Vulkan: τ = (1−α)(1−β)τ_i0j0 + α(1−β)τ_i1j0 + (1−α)βτ_i0j1 + αβτ_i1j1
    r.num[c] = (one - a) * (one - b) * tex.texel(level, x0, y0)[c] +
               a * (one - b) * tex.texel(level, x1, y0)[c] +
               (one - a) * b * tex.texel(level, x0, y1)[c] + a * b * tex.texel(level, x1, y1)[c];
  }
  r.den_log2 = 2 * p.subtexel_bits;
  return r;
}

// Round half up of num / 2^d to an integer.
inline std::int64_t oracle_round(std::int64_t num, int d) {
  return floor_div(2 * num + (std::int64_t(1) << d), std::int64_t(1) << (d + 1));
}

// The whole sample with an explicit λ (lod / 2^LF), from the Vulkan spec's selection rules.
// `taps` (optional) gets the texels read, level by level; a second level of blend weight δ = 0
// is not read (it contributes nothing).
inline Texel oracle_sample(const Texture& tex, const SamplerConfig& cfg, std::int32_t s,
                           std::int32_t t, std::int32_t lod,
                           std::vector<OracleTap>* taps = nullptr) {
  const TexturePrecision& p = cfg.precision;
  const std::int64_t one = std::int64_t(1) << p.lod_frac_bits;
  const int q = tex.num_levels() - 1;
  auto level_value = [&](int level, Filter f) {
    return oracle_level(tex, level, f, cfg.wrap_s, cfg.wrap_t, s, t, p, taps);
  };
  Texel out{};
  auto round_out = [&](const Rational4& r) {
    for (std::size_t c = 0; c < 4; ++c)
      out[c] = std::uint8_t(oracle_round(r.num[c], r.den_log2));
    return out;
  };
  if (lod <= 0) return round_out(level_value(0, cfg.mag));  // magnification
  if (cfg.mip == MipFilter::None || q == 0) return round_out(level_value(0, cfg.min));
  // λ clamped to [0, q]
  const std::int64_t lam = std::min<std::int64_t>(lod, std::int64_t(q) * one);
  if (cfg.mip == MipFilter::Nearest) {
    // d = ceil(λ + 1/2) − 1: the smallest integer k with k >= λ + 1/2, minus one.
    std::int64_t k = 0;
    while (2 * k * one < 2 * lam + one)
      ++k;
    return round_out(level_value(int(k - 1), cfg.min));
  }
  const int d = int(floor_div(lam, one));
  const std::int64_t delta = lam - d * one;
  const Rational4 lo = level_value(d, cfg.min);
  if (d >= q) return round_out(lo);
  const Rational4 hi = delta == 0 ? lo : level_value(d + 1, cfg.min);
  // Both have the same denominator (the same filter): blend = ((1−δ)·lo + δ·hi).
  Rational4 r;
  for (std::size_t c = 0; c < 4; ++c)
    r.num[c] = (one - delta) * lo.num[c] + delta * hi.num[c];
  r.den_log2 = lo.den_log2 + p.lod_frac_bits;
  return round_out(r);
}

// A texel sink that keeps every tap in the order the unit read it.
struct Recorded {
  const Texture* tex;
  int level, x, y;
};
class RecordingSink final : public TexelSink {
 public:
  void texel(const Texture& tex, int level, int x, int y) override {
    taps.push_back({&tex, level, x, y});
  }
  std::vector<Recorded> taps;
};

}  // namespace fxr::test
