// The perspective barycentrics and the fixed RGBA8 colours of many samples at once, eight in the
// 512-bit integer lanes of AVX-512 where the CPU has them: the same integers as the scalar
// datapath (Interpolator::from_sums' 64-bit form, blend<4>, pack_rgba8; docs/interp.md,
// "Barycentrics in vector lanes"). Integer only; chosen once per Interpolator (the CPU, the
// widths and FXR_SCALAR), never per sample.
#pragma once

#include <cstdint>

#include "fxr/interp/reciprocal.hpp"

namespace fxr::interp_detail {

// The widths the kernel takes: the reciprocal's 64-bit datapath (Reciprocal::proven64), its
// output r <= 2^R in one 32-bit multiplier operand with the products' high words below 2^62
// (R <= 30).
struct SimdBary {
  int M = 0, R = 0, BF = 0, W = 0, T = 0, iterations = 0;
};

// Up to kSimdBaryLanes samples' perspective sums n_1, n_2 and sum = n_0 + n_1 + n_2, each sum in
// [1, 2^63) and each n_i in int64; the kernel reads them in groups of 8 (the count rounded up:
// the caller sets the lanes past it to sum 1, n_i 0).
inline constexpr int kSimdBaryLanes = 64;
struct SimdBaryLanes {
  alignas(64) std::int64_t n1[kSimdBaryLanes];
  alignas(64) std::int64_t n2[kSimdBaryLanes];
  alignas(64) std::int64_t sum[kSimdBaryLanes];
  alignas(64) std::int64_t l1[kSimdBaryLanes];  // out: lambda_1, clamped to [0, 2^BF]
  alignas(64) std::int64_t l2[kSimdBaryLanes];  // out: lambda_2, clamped to [0, 2^BF]
  // out: bit j where lambda_1 or lambda_2 of lane j lies near its rounding's half point, so
  // that n_i * r smaller than the exact product by less than 2^R could have rounded otherwise
  // (the lanes of sums wider than 64 bits, narrowed by a shift: Interpolator::quads_batch).
  std::uint64_t near = 0;
  int count = 0;
};

// True where this CPU runs the kernel (AVX-512 F, DQ and CD, with the OS saving the registers).
bool simd_bary_cpu();
// True where the kernel computes these widths exactly (above); fills `out`.
bool simd_bary_fits(const Reciprocal& recip, int bary_frac_bits, SimdBary& out);
// lambda_1 and lambda_2 of samples 0..count-1, each as the scalar datapath's lambda() gives it,
// clamped to [0, 2^BF] (the final l2 <= 2^BF - l1 and l0 are the caller's). Only where
// simd_bary_cpu() and simd_bary_fits(); `table` is the reciprocal's seed table.
void simd_bary_lambdas(const SimdBary& p, const std::uint64_t* table, SimdBaryLanes& s);

// RGBA8 of samples 0..count-1 (count rounded up to 8: the arrays hold that many) from their
// lambda_1, lambda_2 and a blend's colour channels 0..3 (AttrBlend's base, d1, d2): per channel
// RNE(base + l1 d1 + l2 d2, BF) as int32 (Interpolator::blend), then pack_rgba8's
// RNE(clamp(c, 0, 2^AF) * 255, AF); R in the low byte of out[j]. Only where simd_bary_cpu().
void simd_blend_rgba8(const std::uint64_t* base, const std::uint64_t* d1, const std::uint64_t* d2,
                      int bary_frac_bits, int attr_frac_bits, const std::int64_t* l1,
                      const std::int64_t* l2, int count, std::uint32_t* out);

// Channels 0..count-1 (count <= 16) of one sample's attribute blend from its lambda_1, lambda_2
// (Interpolator::blend): RNE(base + l1 d1 + l2 d2, BF) as int32, each sum in 64-bit two's
// complement, out[count..15] = 0. Only where simd_bary_cpu().
void simd_blend_attrs(const std::uint64_t* base, const std::uint64_t* d1, const std::uint64_t* d2,
                      int count, int bary_frac_bits, std::int64_t l1, std::int64_t l2,
                      std::int32_t* out);

}  // namespace fxr::interp_detail
