// The texture unit's filter datapath (fxr/texture/texture.hpp), shared by 2D textures
// (texture.cpp) and cube maps (cube.cpp): per level nearest or bilinear, level selection and the
// trilinear blend, integer only. Where a level's texels come from is the `Texels` policy: one
// texture with the sampler's wrap modes, or a cube face with its edge handling. A policy has
//
//   int num_levels() const;                 // levels of the (face) pyramid
//   const MipLevel& level(int k) const;     // its size
//   Texel nearest(int k, std::int64_t i, std::int64_t j) const;
//       // the texel at integer coordinates (i, j) of level k (any values: the policy wraps or
//       // clamps them); reads one texel and reports it to the sink, if any
//   int bilinear(int k, std::int64_t i0, std::int64_t j0, std::array<Texel, 4>& c) const;
//       // the 2x2 block (i0, j0), (i0+1, j0), (i0, j0+1), (i0+1, j0+1) into c[0..3]; reads and
//       // reports the texels it needs in that order, returns how many it read
//
// so the arithmetic (weights, blends, rounding) is written once.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "fxr/texture/texture.hpp"

namespace fxr::texture_detail {

// Round half up of x / 2^n (x >= 0), n >= 0.
inline std::int64_t rnd_shift(std::int64_t x, int n) {
  return n == 0 ? x : (x + (std::int64_t(1) << (n - 1))) >> n;
}

// Per-channel filtered sum of one level with 2*SB fraction bits (nearest: texel << 2SB).
using Sum = std::array<std::int64_t, 4>;

template <class Texels>
[[gnu::always_inline]] inline Sum filter_level(const Texels& tx, const TexturePrecision& p,
                                               Filter f, int level, std::int32_t s, std::int32_t t,
                                               TextureStats& stats) {
  const MipLevel& l = tx.level(level);
  const int cf = p.coord_frac_bits;
  const int sb = p.subtexel_bits;
  // Texel-space coordinates with CF fraction bits: |u| < 2^31 * 2^15.
  const std::int64_t u = std::int64_t(s) * l.width;
  const std::int64_t v = std::int64_t(t) * l.height;
  Sum out{};
  ++stats.level_samples[std::size_t(level)];
  if (f == Filter::Nearest) {
    const Texel c = tx.nearest(level, u >> cf, v >> cf);
    for (int ch = 0; ch < 4; ++ch)
      out[std::size_t(ch)] = std::int64_t(c[std::size_t(ch)]) << (2 * sb);
    stats.texel_fetches += 1;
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
  std::array<Texel, 4> c;
  stats.texel_fetches += std::uint64_t(tx.bilinear(level, us >> cf, vs >> cf, c));
  const std::int64_t w00 = (one - a) * (one - b), w10 = a * (one - b);
  const std::int64_t w01 = (one - a) * b, w11 = a * b;
  for (std::size_t ch = 0; ch < 4; ++ch)
    out[ch] = w00 * c[0][ch] + w10 * c[1][ch] + w01 * c[2][ch] + w11 * c[3][ch];
  return out;
}

// The levels a sample at λ reads, which depend on λ alone (one per quad for sample_quad):
// magnification or minification, one level or two blended by δ = frac(λ) (u0.LF).
struct LevelPlan {
  bool magnified = false;
  Filter filter = Filter::Nearest;
  int level = 0;
  bool blend = false;  // trilinear: level and level + 1, weights 1 - δ and δ
  std::int64_t delta = 0;
  int shift = 0;  // of the final rounding
};

template <class Texels>
LevelPlan plan_levels(const Texels& tx, const SamplerConfig& cfg, std::int32_t lod) {
  const TexturePrecision& p = cfg.precision;
  const int sb = p.subtexel_bits;
  const int lf = p.lod_frac_bits;
  LevelPlan pl;
  pl.shift = 2 * sb;
  if (lod <= 0) {  // magnification (Vulkan: λ <= 0)
    pl.magnified = true;
    pl.filter = cfg.mag;
    return pl;
  }
  pl.filter = cfg.min;
  const int q = tx.num_levels() - 1;
  const std::int64_t one = std::int64_t(1) << lf;
  if (cfg.mip == MipFilter::None || q == 0) return pl;
  if (cfg.mip == MipFilter::Nearest) {
    // d = ceil(λ + 1/2) − 1 = ceil((2λq + 2^LF) / 2^(LF+1)) − 1, clamped to q.
    const std::int64_t num = 2 * std::int64_t(lod) + one, den = 2 * one;
    pl.level = int(std::min<std::int64_t>((num + den - 1) / den - 1, q));
    return pl;
  }
  // Linear: d_lo = floor(λ), δ = frac(λ) as u0.LF; λ >= q uses level q alone.
  if (std::int64_t(lod) >= std::int64_t(q) * one) {
    pl.level = q;
    return pl;
  }
  pl.level = int(lod >> lf);
  pl.delta = lod & (one - 1);
  if (pl.delta != 0) {
    pl.blend = true;
    pl.shift = 2 * sb + lf;
  }
  return pl;
}

// One sample at (s, t) with the levels of `pl` (plan_levels of its λ).
template <class Texels>
[[gnu::always_inline]] inline Texel sample_planned(const Texels& tx, const SamplerConfig& cfg,
                                                   const LevelPlan& pl, std::int32_t s,
                                                   std::int32_t t, TextureStats& stats) {
  const TexturePrecision& p = cfg.precision;
  ++stats.samples;
  ++(pl.magnified ? stats.magnified : stats.minified);
  Sum sum = filter_level(tx, p, pl.filter, pl.level, s, t, stats);
  if (pl.blend) {
    ++stats.trilinear;
    const Sum s1 = filter_level(tx, p, pl.filter, pl.level + 1, s, t, stats);
    const std::int64_t one = std::int64_t(1) << p.lod_frac_bits;
    for (std::size_t ch = 0; ch < 4; ++ch)
      sum[ch] = (one - pl.delta) * sum[ch] + pl.delta * s1[ch];
  }
  Texel res{};
  for (std::size_t ch = 0; ch < 4; ++ch)
    res[ch] = std::uint8_t(std::min<std::int64_t>(rnd_shift(sum[ch], pl.shift), 255));
  return res;
}

template <class Texels>
Texel sample_one(const Texels& tx, const SamplerConfig& cfg, std::int32_t s, std::int32_t t,
                 std::int32_t lod, TextureStats& stats) {
  return sample_planned(tx, cfg, plan_levels(tx, cfg, lod), s, t, stats);
}

// sample_planned() of a quad's live pixels (bit p of `live`: pixel p) of `tex` with the
// sampler's wrap modes, in vector lanes where they apply (tex.vector_lanes(), a linear plan):
// true when taken, with the scalar loop's results, counts and sink calls (a footprint per level
// per pixel, in its order); false, and nothing done, where not (texture.cpp).
bool sample_planned_lanes(const Texture& tex, const SamplerConfig& cfg, const LevelPlan& pl,
                          const std::array<std::int32_t, 4>& s,
                          const std::array<std::int32_t, 4>& t, std::uint8_t live,
                          std::array<Texel, 4>& out, TextureStats& stats, TexelSink* sink);

}  // namespace fxr::texture_detail
