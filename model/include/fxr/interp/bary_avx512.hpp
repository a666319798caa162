// The AVX-512 steps of the perspective barycentrics and the fixed RGBA8 colours, eight samples
// in the 512-bit lanes (fxr/interp/bary_simd.hpp): for translation units whose kernels run them
// inside a function of their own (bary_simd.cpp's, and the fragment back end's fused chunk
// kernel, model/src/pipeline/back_end_lanes.cpp). Every function here carries FXR_AVX512 and
// may be called only from one that does, on a CPU where simd_bary_cpu() is true. The same
// integers as the scalar datapath: docs/interp.md, "Barycentrics in vector lanes".
#pragma once

#if defined(__x86_64__) && defined(__GNUC__)
// GCC 12's AVX-512 headers start some intrinsics from _mm512_undefined_epi32(), which its
// -Wuninitialized reports where they are inlined (GCC bug 105593); no value of ours is read
// uninitialized. Not popped: the helpers below are inlined into the includer's kernels, where
// the report is made (this header is included only by AVX-512 translation units).
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include <cstdint>

#include "fxr/interp/bary_simd.hpp"

#define FXR_BARY_AVX512 1
#define FXR_AVX512 __attribute__((target("avx512f,avx512dq,avx512cd")))

namespace fxr::interp_detail::avx512 {

FXR_AVX512 inline __m512i set1(std::int64_t v) {
  return _mm512_set1_epi64(v);
}
FXR_AVX512 inline __m512i srl(__m512i v, int s) {
  return _mm512_srl_epi64(v, _mm_cvtsi32_si128(s));
}
FXR_AVX512 inline __m512i sra(__m512i v, int s) {
  return _mm512_sra_epi64(v, _mm_cvtsi32_si128(s));
}
// Round half to even of v / 2^s, signed, s in [1, 62]: (v + 2^(s-1) - 1 + lsb) >> s (the
// reciprocal's rne(); no sum reaches 2^63 under proven64).
FXR_AVX512 inline __m512i rne_signed(__m512i v, int s) {
  const __m512i lsb = _mm512_and_si512(sra(v, s), set1(1));
  return sra(_mm512_add_epi64(_mm512_add_epi64(v, set1((std::int64_t(1) << (s - 1)) - 1)), lsb), s);
}

// lambda_i of eight samples: 0 for n_i <= 0; one where t = lead + 1 + renorm < 63 and
// n_i >= 2^t; else RNE(x * r / 2^s2), x = n_i * 2^up (64 bits), s2 = R + 62 - BF + renorm.
// `near` (optional): the lanes where x * r / 2^s2 lies within 2^-(s2 - 30) below the rounding's
// half point or on it, so that adding less than 2^R to x * r could change the result (the wide
// sums' lanes, Interpolator::quads_batch, take those again through the exact scalar path).
FXR_AVX512 inline __m512i lambda8(const SimdBary& p, __m512i ni, __m512i r, __m512i up, __m512i t,
                                  __m512i sp, __mmask8* near = nullptr) {
  const __m512i one = set1(1), zero = _mm512_setzero_si512();
  const __mmask8 clamp =
      _mm512_cmplt_epi64_mask(t, set1(63)) & _mm512_cmpge_epi64_mask(ni, _mm512_sllv_epi64(one, t));
  const __mmask8 nonpos = _mm512_cmple_epi64_mask(ni, zero);
  const __m512i x = _mm512_sllv_epi64(ni, up);
  // x * r = A * 2^32 + B with A = x_hi * r, B = x_lo * r (32 x 32 products; r <= 2^30), so
  // x * r = C * 2^32 + (B mod 2^32) with C = A + B / 2^32 < 2^62 exactly. The rounding at s2 >= 33
  // needs of the low word only whether it is zero: C2 = 2C + (B mod 2^32 != 0), rounded at
  // sp = s2 - 31, has the same kept part, round bit and sticky bits, so the same RNE.
  const __m512i A = _mm512_mul_epu32(_mm512_srli_epi64(x, 32), r);
  const __m512i B = _mm512_mul_epu32(x, r);
  const __m512i C = _mm512_add_epi64(A, _mm512_srli_epi64(B, 32));
  const __mmask8 sticky = _mm512_test_epi64_mask(B, set1(0xffffffff));
  const __m512i C2 = _mm512_or_si512(_mm512_slli_epi64(C, 1), _mm512_maskz_mov_epi64(sticky, one));
  const __m512i half = _mm512_sub_epi64(_mm512_sllv_epi64(one, _mm512_sub_epi64(sp, one)), one);
  if (near) {
    // C2 = 2 floor(x r / 2^32) + sticky stands for Y = x r / 2^31: Y = C2 exactly where C2 is
    // even, else Y in (C2 - 1, C2 + 1). Y + d with 0 <= d < 1/2 (d < 2^R / 2^31, R <= 30) rounds
    // at sp differently from Y only where Y mod 2^sp lies in (2^(sp-1) - 1/2, 2^(sp-1)]: possible
    // only where C2 mod 2^sp is 2^(sp-1) - 1 (= `half`) or 2^(sp-1).
    const __m512i f = _mm512_and_si512(C2, _mm512_sub_epi64(_mm512_sllv_epi64(one, sp), one));
    *near =
        _mm512_cmpeq_epi64_mask(f, half) | _mm512_cmpeq_epi64_mask(f, _mm512_add_epi64(half, one));
  }
  __m512i q = _mm512_srlv_epi64(_mm512_add_epi64(_mm512_add_epi64(C2, half),
                                                 _mm512_and_si512(_mm512_srlv_epi64(C2, sp), one)),
                                sp);
  const __m512i full = set1(std::int64_t(1) << p.BF);
  q = _mm512_min_epu64(q, full);
  q = _mm512_mask_mov_epi64(q, clamp, full);
  return _mm512_mask_mov_epi64(q, nonpos, zero);
}

// The lambda kernel's constants, formed once per call of a kernel (the widths p, the
// reciprocal's seed table).
struct Lambdas {
  FXR_AVX512 Lambdas(const SimdBary& widths, const std::uint64_t* seed_table)
      : p(widths),
        table(seed_table),
        ms(62 - widths.M),
        m_round(set1((std::int64_t(1) << (ms - 1)) - 1)),
        two_m(set1(std::int64_t(2) << widths.M)),
        idx_mask(set1((std::int64_t(1) << widths.T) - 1)),
        two(set1(std::int64_t(2) << widths.W)),
        r_lo(set1(std::int64_t(1) << (widths.R - 1))),
        r_hi(set1(std::int64_t(1) << widths.R)),
        sp0(set1(widths.R + 31 - widths.BF)),
        t0(set1(64)),
        // Where every operand of the reciprocal's products is below 2^32 (m < 2^(M+1); the
        // iterates and 2 - m r in [0, 2^(W+1)]: docs/interp.md, "The reciprocal's 64-bit
        // datapath") they are vpmuludq's, else vpmullq's (the same low 64 bits of products below
        // 2^62).
        narrow(widths.M + 1 <= 32 && widths.W + 1 <= 31) {}

  // lambda_1 and lambda_2 of eight samples with sums in [1, 2^63), each as the scalar datapath's
  // lambda() gives it, clamped to [0, 2^BF] (the final l2 <= 2^BF - l1 is the caller's).
  // `near` (optional): lambda8's near lanes of either lambda.
  FXR_AVX512 void operator()(__m512i n1, __m512i n2, __m512i sum, __m512i& l1, __m512i& l2,
                             __mmask8* near = nullptr) const {
    const __m512i one = set1(1);
    // lead = 63 - clz(sum), up = 62 - lead: sum' = sum * 2^up in [2^62, 2^63).
    const __m512i lz = _mm512_lzcnt_epi64(sum);  // 1..63 (0 < sum < 2^63)
    const __m512i up = _mm512_sub_epi64(lz, one);
    const __m512i sn = _mm512_sllv_epi64(sum, up);
    // m = RNE(sum' / 2^(62 - M)), renormalized where it rounded up to 2.
    __m512i m = srl(
        _mm512_add_epi64(_mm512_add_epi64(sn, m_round), _mm512_and_si512(srl(sn, ms), one)), ms);
    const __mmask8 renorm = _mm512_cmpeq_epi64_mask(m, two_m);
    m = _mm512_mask_srli_epi64(m, renorm, m, 1);
    const __m512i ren = _mm512_maskz_mov_epi64(renorm, one);
    // The reciprocal: the seed, then Newton-Raphson, each product rounded back to u1.W.
    const __m512i idx = _mm512_and_si512(srl(m, p.M - p.T), idx_mask);
    __m512i r = _mm512_i64gather_epi64(idx, reinterpret_cast<const long long*>(table), 8);
    for (int it = 0; it < p.iterations; ++it) {
      if (narrow) {
        const __m512i pr = rne_signed(_mm512_mul_epu32(m, r), p.M);
        r = rne_signed(_mm512_mul_epu32(r, _mm512_sub_epi64(two, pr)), p.W);
      } else {
        const __m512i pr = rne_signed(_mm512_mullo_epi64(m, r), p.M);
        r = rne_signed(_mm512_mullo_epi64(r, _mm512_sub_epi64(two, pr)), p.W);
      }
    }
    r = _mm512_min_epi64(_mm512_max_epi64(rne_signed(r, p.W - p.R), r_lo), r_hi);
    const __m512i t = _mm512_add_epi64(_mm512_sub_epi64(t0, lz), ren);  // lead + 1 + renorm
    const __m512i sp = _mm512_add_epi64(sp0, ren);                      // s2 - 31, in [2, 58]
    if (near) {
      __mmask8 a = 0, b = 0;
      l1 = lambda8(p, n1, r, up, t, sp, &a);
      l2 = lambda8(p, n2, r, up, t, sp, &b);
      *near = a | b;
      return;
    }
    l1 = lambda8(p, n1, r, up, t, sp);
    l2 = lambda8(p, n2, r, up, t, sp);
  }

  SimdBary p;
  const std::uint64_t* table;
  int ms;
  __m512i m_round, two_m, idx_mask, two, r_lo, r_hi, sp0, t0;
  bool narrow;
};

// The fixed colour path's RGBA8 of eight samples from their lambda_1, lambda_2: per channel
// RNE(base + l1 d1 + l2 d2, BF) as int32 (Interpolator::blend), then pack_rgba8's
// RNE(clamp(c, 0, 2^AF) * 255, AF); R in the low byte of each lane's low word.
struct Rgba8 {
  FXR_AVX512 Rgba8(const std::uint64_t* base, const std::uint64_t* d1, const std::uint64_t* d2,
                   int bary_frac_bits, int attr_frac_bits)
      : BF(bary_frac_bits), AF(attr_frac_bits), full(set1(std::int64_t(1) << attr_frac_bits)) {
    for (int c = 0; c < 4; ++c) {
      b[c] = set1(std::int64_t(base[c]));
      x[c] = set1(std::int64_t(d1[c]));
      y[c] = set1(std::int64_t(d2[c]));
    }
  }

  FXR_AVX512 __m512i operator()(__m512i L1, __m512i L2) const {
    const __m512i zero = _mm512_setzero_si512();
    __m512i word = zero;
    for (int c = 0; c < 4; ++c) {
      // The blend in 64-bit two's complement (the same low 64 bits as the scalar products'),
      // |sum| <= 2^61; its rounding as int32 (the scalar cast: the low 32 bits, sign-extended).
      const __m512i acc = _mm512_add_epi64(
          b[c], _mm512_add_epi64(_mm512_mullo_epi64(L1, x[c]), _mm512_mullo_epi64(L2, y[c])));
      __m512i v = rne_signed(acc, BF);
      v = _mm512_srai_epi64(_mm512_slli_epi64(v, 32), 32);
      v = _mm512_min_epi64(_mm512_max_epi64(v, zero), full);
      v = _mm512_sub_epi64(_mm512_slli_epi64(v, 8), v);  // * 255
      word = _mm512_or_si512(word, _mm512_sllv_epi64(rne_signed(v, AF), set1(8 * c)));
    }
    return word;
  }

  // The same words where l1, l2 and l0 = 2^BF - l1 - l2 all lie in [0, 2^BF] (the fused chunk
  // kernel's lanes): the blend is then a convex combination of three int32 attributes, so its
  // rounding lies between two of them and the int32 cast changes nothing; the clamp, the product
  // by 255 and the second rounding run two channels to a vector in 32-bit lanes (every value
  // there is below 2^(AF + 8) <= 2^24, and the operations are the same on it).
  FXR_AVX512 __m512i convex(__m512i L1, __m512i L2) const {
    __m512i v[4];
    for (int c = 0; c < 4; ++c)
      v[c] = rne_signed(_mm512_add_epi64(b[c], _mm512_add_epi64(_mm512_mullo_epi64(L1, x[c]),
                                                                _mm512_mullo_epi64(L2, y[c]))),
                        BF);
    // Channels c and c + 1 in a lane's low and high 32 bits.
    __m512i p[2] = {_mm512_mask_blend_epi32(0xAAAA, v[0], _mm512_slli_epi64(v[1], 32)),
                    _mm512_mask_blend_epi32(0xAAAA, v[2], _mm512_slli_epi64(v[3], 32))};
    const __m512i zero = _mm512_setzero_si512(), one = _mm512_set1_epi32(1);
    const __m512i full32 = _mm512_set1_epi32(1 << AF);
    const __m512i half32 = _mm512_set1_epi32((1 << (AF - 1)) - 1);
    const __m128i af = _mm_cvtsi32_si128(AF);
    for (__m512i& q : p) {
      q = _mm512_min_epi32(_mm512_max_epi32(q, zero), full32);
      q = _mm512_sub_epi32(_mm512_slli_epi32(q, 8), q);  // * 255
      const __m512i lsb = _mm512_and_si512(_mm512_srl_epi32(q, af), one);
      q = _mm512_srl_epi32(_mm512_add_epi32(_mm512_add_epi32(q, half32), lsb), af);
    }
    const __m512i w =
        _mm512_or_si512(_mm512_sllv_epi32(p[0], _mm512_set1_epi64(std::int64_t(8) << 32)),
                        _mm512_sllv_epi32(p[1], _mm512_set1_epi64(std::int64_t(24) << 32 | 16)));
    return _mm512_or_si512(w, _mm512_srli_epi64(w, 32));  // R | G << 8 | B << 16 | A << 24
  }

  int BF, AF;
  __m512i full, b[4], x[4], y[4];
};

}  // namespace fxr::interp_detail::avx512

#endif
