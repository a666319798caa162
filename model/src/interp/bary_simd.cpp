// Perspective barycentrics in AVX-512 integer lanes (fxr/interp/bary_simd.hpp): the same
// roundings as the scalar 64-bit datapath (Interpolator::from_sums, Reciprocal::operator()), lane
// by lane, eight samples a step.
#include "fxr/interp/bary_simd.hpp"

#include <cstdlib>
#include <string_view>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define FXR_BARY_SIMD 1
// GCC 12's AVX-512 headers start some intrinsics from _mm512_undefined_epi32(), which its
// -Wuninitialized reports where they are inlined (GCC bug 105593); no value of ours is read
// uninitialized.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace fxr::interp_detail {

bool scalar_only() {
  const char* v = std::getenv("FXR_SCALAR");
  return v && *v && std::string_view(v) != "0";
}

bool simd_bary_fits(const Reciprocal& recip, int bary_frac_bits, SimdBary& out) {
  const RecipConfig& c = recip.config();
  // r <= 2^R must be one 32-bit operand of vpmuludq and x * r / 2^32 stay below 2^62, x < 2^64
  // (so the sticky-bit form below cannot overflow): R <= 30. The reciprocal's own products in
  // 64 bits: its proven64 bound.
  if (!recip.proven64() || c.output_bits > 30) return false;
  out = SimdBary{c.input_bits,         c.output_bits, bary_frac_bits,
                 recip.working_bits(), c.table_bits,  c.iterations};
  return true;
}

#ifdef FXR_BARY_SIMD

bool simd_bary_cpu() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512cd");
}

namespace {

#define FXR_AVX512 __attribute__((target("avx512f,avx512dq,avx512cd")))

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
FXR_AVX512 inline __m512i lambda8(const SimdBary& p, __m512i ni, __m512i r, __m512i up, __m512i t,
                                  __m512i sp) {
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
  __m512i q = _mm512_srlv_epi64(_mm512_add_epi64(_mm512_add_epi64(C2, half),
                                                 _mm512_and_si512(_mm512_srlv_epi64(C2, sp), one)),
                                sp);
  const __m512i full = set1(std::int64_t(1) << p.BF);
  q = _mm512_min_epu64(q, full);
  q = _mm512_mask_mov_epi64(q, clamp, full);
  return _mm512_mask_mov_epi64(q, nonpos, zero);
}

}  // namespace

FXR_AVX512 void simd_bary_lambdas(const SimdBary& p, const std::uint64_t* table, SimdBaryLanes& s) {
  const __m512i one = set1(1);
  const int ms = 62 - p.M;
  const __m512i m_round = set1((std::int64_t(1) << (ms - 1)) - 1);
  const __m512i two_m = set1(std::int64_t(2) << p.M);
  const __m512i idx_mask = set1((std::int64_t(1) << p.T) - 1);
  const __m512i two = set1(std::int64_t(2) << p.W);
  const __m512i r_lo = set1(std::int64_t(1) << (p.R - 1)), r_hi = set1(std::int64_t(1) << p.R);
  const __m512i sp0 = set1(p.R + 31 - p.BF), t0 = set1(64);
  // Where every operand of the reciprocal's products is below 2^32 (m < 2^(M+1); the iterates
  // and 2 - m r in [0, 2^(W+1)]: docs/interp.md, "The reciprocal's 64-bit datapath") they are
  // vpmuludq's, else vpmullq's (the same low 64 bits of products below 2^62).
  const bool narrow = p.M + 1 <= 32 && p.W + 1 <= 31;
  for (int i = 0; i < s.count; i += 8) {
    const __m512i sum = _mm512_load_si512(s.sum + i);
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
    _mm512_store_si512(s.l1 + i, lambda8(p, _mm512_load_si512(s.n1 + i), r, up, t, sp));
    _mm512_store_si512(s.l2 + i, lambda8(p, _mm512_load_si512(s.n2 + i), r, up, t, sp));
  }
}

FXR_AVX512 void simd_blend_rgba8(const std::uint64_t* base, const std::uint64_t* d1,
                                 const std::uint64_t* d2, int bary_frac_bits, int attr_frac_bits,
                                 const std::int64_t* l1, const std::int64_t* l2, int count,
                                 std::uint32_t* out) {
  const __m512i zero = _mm512_setzero_si512();
  const __m512i full = set1(std::int64_t(1) << attr_frac_bits);
  __m512i b[4], x[4], y[4];
  for (int c = 0; c < 4; ++c) {
    b[c] = set1(std::int64_t(base[c]));
    x[c] = set1(std::int64_t(d1[c]));
    y[c] = set1(std::int64_t(d2[c]));
  }
  for (int i = 0; i < count; i += 8) {
    const __m512i L1 = _mm512_loadu_si512(l1 + i), L2 = _mm512_loadu_si512(l2 + i);
    __m512i word = zero;
    for (int c = 0; c < 4; ++c) {
      // The blend in 64-bit two's complement (the same low 64 bits as the scalar products'),
      // |sum| <= 2^61; its rounding as int32 (the scalar cast: the low 32 bits, sign-extended).
      const __m512i acc = _mm512_add_epi64(
          b[c], _mm512_add_epi64(_mm512_mullo_epi64(L1, x[c]), _mm512_mullo_epi64(L2, y[c])));
      __m512i v = rne_signed(acc, bary_frac_bits);
      v = _mm512_srai_epi64(_mm512_slli_epi64(v, 32), 32);
      v = _mm512_min_epi64(_mm512_max_epi64(v, zero), full);
      v = _mm512_sub_epi64(_mm512_slli_epi64(v, 8), v);  // * 255
      word = _mm512_or_si512(word, _mm512_sllv_epi64(rne_signed(v, attr_frac_bits), set1(8 * c)));
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), _mm512_cvtepi64_epi32(word));
  }
}

#else

bool simd_bary_cpu() {
  return false;
}
void simd_bary_lambdas(const SimdBary&, const std::uint64_t*, SimdBaryLanes&) {}
void simd_blend_rgba8(const std::uint64_t*, const std::uint64_t*, const std::uint64_t*, int, int,
                      const std::int64_t*, const std::int64_t*, int, std::uint32_t*) {}

#endif

}  // namespace fxr::interp_detail
