// Perspective barycentrics in AVX-512 integer lanes (fxr/interp/bary_simd.hpp): the same
// roundings as the scalar 64-bit datapath (Interpolator::from_sums, Reciprocal::operator()), lane
// by lane, eight samples a step.
#include "fxr/interp/bary_simd.hpp"

#include "fxr/interp/bary_avx512.hpp"

#ifdef FXR_BARY_AVX512
#define FXR_BARY_SIMD 1  // (bary_avx512.hpp turns off GCC 12's false -Wuninitialized reports)
#endif

namespace fxr::interp_detail {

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

using namespace avx512;

FXR_AVX512 void simd_bary_lambdas(const SimdBary& p, const std::uint64_t* table, SimdBaryLanes& s) {
  const Lambdas lambdas(p, table);
  s.near = 0;
  for (int i = 0; i < s.count; i += 8) {
    __m512i l1, l2;
    __mmask8 near = 0;
    lambdas(_mm512_load_si512(s.n1 + i), _mm512_load_si512(s.n2 + i), _mm512_load_si512(s.sum + i),
            l1, l2, &near);
    _mm512_store_si512(s.l1 + i, l1);
    _mm512_store_si512(s.l2 + i, l2);
    s.near |= std::uint64_t(near) << i;
  }
}

FXR_AVX512 void simd_blend_rgba8(const std::uint64_t* base, const std::uint64_t* d1,
                                 const std::uint64_t* d2, int bary_frac_bits, int attr_frac_bits,
                                 const std::int64_t* l1, const std::int64_t* l2, int count,
                                 std::uint32_t* out) {
  const Rgba8 rgba8(base, d1, d2, bary_frac_bits, attr_frac_bits);
  for (int i = 0; i < count; i += 8) {
    const __m512i word = rgba8(_mm512_loadu_si512(l1 + i), _mm512_loadu_si512(l2 + i));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), _mm512_cvtepi64_epi32(word));
  }
}

FXR_AVX512 void simd_blend_attrs(const std::uint64_t* base, const std::uint64_t* d1,
                                 const std::uint64_t* d2, int count, int bary_frac_bits,
                                 std::int64_t l1, std::int64_t l2, std::int32_t* out) {
  const __m512i L1 = set1(l1), L2 = set1(l2);
  // Channels 8-15 when there are none: zeros (as the loop would round them), without the work.
  const int halves = count > 8 ? 2 : 1;
  if (halves == 1) _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + 8), _mm256_setzero_si256());
  for (int h = 0; h < halves; ++h) {
    const int n = count - 8 * h;
    const __mmask8 m = n >= 8 ? __mmask8(0xFF) : n <= 0 ? __mmask8(0) : __mmask8((1u << n) - 1);
    // The scalar loop's uint64 sums (the low 64 bits of each product), its rounding, its cast.
    const __m512i acc = _mm512_add_epi64(
        _mm512_maskz_loadu_epi64(m, base + 8 * h),
        _mm512_add_epi64(_mm512_mullo_epi64(L1, _mm512_maskz_loadu_epi64(m, d1 + 8 * h)),
                         _mm512_mullo_epi64(L2, _mm512_maskz_loadu_epi64(m, d2 + 8 * h))));
    // The channels from count on load as 0, so they round to 0.
    const __m512i v = rne_signed(acc, bary_frac_bits);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + 8 * h), _mm512_cvtepi64_epi32(v));
  }
}

#else

bool simd_bary_cpu() {
  return false;
}
void simd_bary_lambdas(const SimdBary&, const std::uint64_t*, SimdBaryLanes&) {}
void simd_blend_rgba8(const std::uint64_t*, const std::uint64_t*, const std::uint64_t*, int, int,
                      const std::int64_t*, const std::int64_t*, int, std::uint32_t*) {}
void simd_blend_attrs(const std::uint64_t*, const std::uint64_t*, const std::uint64_t*, int, int,
                      std::int64_t, std::int64_t, std::int32_t*) {}

#endif

}  // namespace fxr::interp_detail
