// The fused chunk kernel of back_end_lanes.hpp, in two loops over a chunk of quads.
//
// The first takes two quads a step: lane j holds pixel j & 3 of quad 2 * step + (j >> 2), pixel
// bit 0 at (x, y), 1 at (x + 1, y), 2 at (x, y + 1), 3 at (x + 1, y + 1) (fxr/raster/raster.hpp's
// mask order). It runs the depth stage (the plane, clamp, rounding, test, the coverage count and
// the depth write, each row of a quad one masked 64-bit access) and forms the perspective sums of
// the live pixels, which it packs (vpcompressq) with their pixel indices. The second runs the
// lambda kernel and the colour word over the packed lanes, eight a step, and scatters the colours.
// Packing pays: a quarter of the walk's quads are partial (quad occupancy 0.79 on the clip-space
// grid mesh), and the kernel's steps, independent of each other, overlap their seed-table gathers
// and long chains.
//
// Why each lane's integers are the scalar stages': the depth plane and the plane sums are sums of
// 64-bit products in two's complement (vpmullq keeps the low 64 bits, as the scalar int64
// arithmetic does; the scalar forms are proven not to overflow, so both are the exact values),
// the clamp, the rounding and the test are the same operations lane by lane, and the lambda
// kernel and the colour word are bary_simd.cpp's (fxr/interp/bary_avx512.hpp). A chunk's pixels
// are distinct, so reading ahead of the scalar loop's order reads the same values.
#include "back_end_lanes.hpp"

#include <cstdlib>

#include "fxr/interp/bary_avx512.hpp"

namespace fxr::back_end {

#ifdef FXR_BARY_AVX512

bool fixed_colour_lanes_cpu() {
  return interp_detail::simd_bary_cpu() && __builtin_cpu_supports("avx512vl") &&
         __builtin_cpu_supports("popcnt");
}

namespace {

using namespace interp_detail::avx512;

// The kernels' target: bary_avx512.hpp's, AVX-512 VL for the 128-bit masked accesses, and POPCNT
// for the lane masks' counts (__builtin_popcount is then the instruction).
#define FXR_AVX512VL __attribute__((target("avx512f,avx512dq,avx512cd,avx512vl,popcnt")))

// Writes the lanes of `mask` of v, eight pixels of two quads whose first pixels are at b0 and b1,
// each row of a quad one masked 64-bit store.
FXR_AVX512VL inline void store(std::uint32_t* buf, std::size_t width, std::size_t b0,
                               std::size_t b1, unsigned mask, __m256i v) {
  const __m128i a = _mm256_castsi256_si128(v), b = _mm256_extracti128_si256(v, 1);
  _mm_mask_storeu_epi32(buf + b0, mask & 3, a);
  _mm_mask_storeu_epi32(buf + b0 + width, (mask >> 2) & 3, _mm_unpackhi_epi64(a, a));
  _mm_mask_storeu_epi32(buf + b1, (mask >> 4) & 3, b);
  _mm_mask_storeu_epi32(buf + b1 + width, (mask >> 6) & 3, _mm_unpackhi_epi64(b, b));
}

// The depth stage of two quads a step: their pixels in lanes (px, py), covered and passing.
struct DepthStep {
  __m512i px, py;
  __mmask8 covered, pass;
};
class DepthLanes {
 public:
  // depth_quad's 64-bit form (depth_lanes_apply): Z = z_org + step_x (px - x0) + step_y
  // (py - y0), clamped to [zmin, zmax] (each below 2^62 there), rounded at `frac` (half to even
  // or truncated), at most the format's maximum; the test as depth_test_table.
  FXR_AVX512VL DepthLanes(const DepthConfig& cfg, const DepthQuadEval& ev, const Targets& t)
      : t_(t), write_(cfg.write) {
    const bool rne = cfg.rounding == fxp::Quant::RndConv;
    const unsigned test = depth_test_mask(cfg.func);
    bx_ = _mm512_set_epi64(1, 0, 1, 0, 1, 0, 1, 0);  // lane j: j & 1
    by_ = _mm512_set_epi64(1, 1, 0, 0, 1, 1, 0, 0);  // lane j: (j >> 1) & 1
    org_ = set1(ev.z_org64);
    sx_ = set1(ev.step_x64);
    sy_ = set1(ev.step_y64);
    x0_ = set1(ev.x0);
    y0_ = set1(ev.y0);
    lo_ = set1(std::int64_t(ev.zmin));
    hi_ = set1(std::int64_t(ev.zmax));
    half_ = set1(rne ? (std::int64_t(1) << (ev.frac - 1)) - 1 : 0);
    lsb_ = set1(rne ? 1 : 0);
    max_ = set1(depth_max_value(cfg.format));
    frac_ = _mm_cvtsi32_si128(ev.frac);
    // The test table's three outcomes (less, equal, greater) as all-or-none lane masks.
    lt_ = (test & 1u) ? 0xFF : 0;
    eq_ = (test & 2u) ? 0xFF : 0;
    gt_ = (test & 4u) ? 0xFF : 0;
  }

  // Quads q0 and q1 (pixels 0..3 and 4..7; m1: q1's mask, 0 where there is none): the coverage
  // count, the depth plane, clamp, rounding, test and write, as DepthStage::run. The framebuffer
  // words of a quad are two rows of two pixels, each row one masked 64-bit access (a masked-off
  // pixel is neither read nor written, so a partial quad at the framebuffer's edge touches
  // nothing outside it).
  FXR_AVX512VL DepthStep operator()(const Quad& q0, const Quad& q1, unsigned m1, std::size_t& b0,
                                    std::size_t& b1) const {
    DepthStep s;
    const unsigned m0 = q0.mask & 0xFu;
    m1 &= 0xFu;
    s.covered = __mmask8(m0 | m1 << 4);
    s.px = _mm512_add_epi64(_mm512_mask_blend_epi64(0xF0, set1(q0.x), set1(q1.x)), bx_);
    s.py = _mm512_add_epi64(_mm512_mask_blend_epi64(0xF0, set1(q0.y), set1(q1.y)), by_);
    b0 = t_.base(q0);
    b1 = t_.base(q1);
    const std::size_t w = t_.width;
    auto load = [&](const std::uint32_t* buf) FXR_AVX512VL {
      const __m128i a = _mm_unpacklo_epi64(_mm_maskz_loadu_epi32(m0 & 3, buf + b0),
                                           _mm_maskz_loadu_epi32(m0 >> 2, buf + b0 + w));
      const __m128i b = _mm_unpacklo_epi64(_mm_maskz_loadu_epi32(m1 & 3, buf + b1),
                                           _mm_maskz_loadu_epi32(m1 >> 2, buf + b1 + w));
      return _mm256_inserti128_si256(_mm256_castsi128_si256(a), b, 1);
    };
    __m512i z = _mm512_add_epi64(
        org_, _mm512_add_epi64(_mm512_mullo_epi64(sx_, _mm512_sub_epi64(s.px, x0_)),
                               _mm512_mullo_epi64(sy_, _mm512_sub_epi64(s.py, y0_))));
    z = _mm512_min_epi64(_mm512_max_epi64(z, lo_), hi_);  // lo >= 0: z >= 0 from here
    z = _mm512_add_epi64(
        z, _mm512_add_epi64(half_, _mm512_and_si512(_mm512_srl_epi64(z, frac_), lsb_)));
    z = _mm512_min_epu64(_mm512_srl_epi64(z, frac_), max_);
    const __m512i stored = _mm512_cvtepu32_epi64(load(t_.depth));
    s.pass = s.covered & ((_mm512_cmplt_epu64_mask(z, stored) & lt_) |
                          (_mm512_cmpeq_epu64_mask(z, stored) & eq_) |
                          (_mm512_cmpgt_epu64_mask(z, stored) & gt_));
    store(t_.coverage, w, b0, b1, s.covered,
          _mm256_add_epi32(load(t_.coverage), _mm256_set1_epi32(1)));
    if (write_) store(t_.depth, w, b0, b1, s.pass, _mm512_cvtepi64_epi32(z));
    return s;
  }

 private:
  Targets t_;
  bool write_;
  __m512i bx_, by_, org_, sx_, sy_, x0_, y0_, lo_, hi_, half_, lsb_, max_;
  __m128i frac_;
  __mmask8 lt_, eq_, gt_;
};

}  // namespace

FXR_AVX512VL void depth_lanes(const DepthConfig& cfg, const DepthQuadEval& ev, const Targets& t,
                              const Quad* qs, int n, std::uint8_t* live, LaneCounts& counts) {
  const DepthLanes depth(cfg, ev, t);
  std::uint64_t tested = 0, passed = 0;
  for (int k = 0; k < n; k += 2) {
    const bool pair = k + 1 < n;
    std::size_t b0, b1;
    const DepthStep s = depth(qs[k], qs[pair ? k + 1 : k], pair ? qs[k + 1].mask : 0u, b0, b1);
    tested += unsigned(__builtin_popcount(s.covered));
    passed += unsigned(__builtin_popcount(s.pass));
    live[k] = std::uint8_t(s.pass & 0xF);
    if (pair) live[k + 1] = std::uint8_t(s.pass >> 4);
  }
  counts.tested += tested;
  counts.passed += passed;
}

FXR_AVX512VL std::uint64_t fixed_colour_lanes(const interp_detail::SimdBary& widths,
                                              const std::uint64_t* seed_table,
                                              const DepthConfig& cfg, const DepthQuadEval& ev,
                                              const BaryPlanes& p, const AttrBlend& blend,
                                              int attr_frac_bits, const Targets& t, const Quad* qs,
                                              int n, std::uint8_t* live, LaneCounts& counts) {
  const Lambdas lambdas(widths, seed_table);
  const Rgba8 rgba8(blend.base.data(), blend.d1.data(), blend.d2.data(), widths.BF, attr_frac_bits);
  const DepthLanes depth(cfg, ev, t);
  const __m512i zero = _mm512_setzero_si512();
  __m512i n_org[3], n_dx[3], n_dy[3];
  for (int i = 0; i < 3; ++i) {
    n_org[i] = set1(p.n_org[i]);
    n_dx[i] = set1(p.dx64[i]);
    n_dy[i] = set1(p.dy64[i]);
  }
  const __m512i p_x0 = set1(p.x0), p_y0 = set1(p.y0);
  const std::int64_t bf_one = std::int64_t(1) << widths.BF;
  const __m512i l_one = set1(bf_one);
  std::uint64_t outside = 0;
  std::uint64_t tested = 0, passed = 0, lanes = 0;
  constexpr int kLanes = 4 * Interpolator::kBatchQuads + 8;  // a full vector past the last
  alignas(64) std::int64_t n1s[kLanes], n2s[kLanes], sums[kLanes], idxs[kLanes];
  const __m512i width = set1(std::int64_t(t.width));
  int c = 0;  // packed lanes
  for (int k = 0; k < n; k += 2) {
    const bool pair = k + 1 < n;
    std::size_t b0, b1;
    const DepthStep step = depth(qs[k], qs[pair ? k + 1 : k], pair ? qs[k + 1].mask : 0u, b0, b1);
    const __mmask8 covered = step.covered, pass = step.pass;
    const __m512i px = step.px, py = step.py;
    tested += unsigned(__builtin_popcount(covered));
    passed += unsigned(__builtin_popcount(pass));
    live[k] = std::uint8_t(pass & 0xF);
    if (pair) live[k + 1] = std::uint8_t(pass >> 4);
    if (!pass) continue;

    // The perspective sums of the live pixels.
    const __m512i rx = _mm512_sub_epi64(px, p_x0), ry = _mm512_sub_epi64(py, p_y0);
    __m512i nv[3];
    for (int i = 0; i < 3; ++i)
      nv[i] = _mm512_add_epi64(n_org[i], _mm512_add_epi64(_mm512_mullo_epi64(n_dx[i], rx),
                                                          _mm512_mullo_epi64(n_dy[i], ry)));
    const __m512i sum = _mm512_add_epi64(_mm512_add_epi64(nv[0], nv[1]), nv[2]);
    const __mmask8 valid = pass & _mm512_cmpgt_epi64_mask(sum, zero);
    outside |= std::uint64_t(pass & ~valid & 0xFF) << k * 4;
    // Kept for the second loop, the valid lanes packed: the lambda kernel's operands and the
    // pixel's index.
    const __m512i idx = _mm512_add_epi64(_mm512_mul_epu32(py, width), px);
    _mm512_storeu_si512(n1s + c, _mm512_maskz_compress_epi64(valid, nv[1]));
    _mm512_storeu_si512(n2s + c, _mm512_maskz_compress_epi64(valid, nv[2]));
    _mm512_storeu_si512(sums + c, _mm512_maskz_compress_epi64(valid, sum));
    _mm512_storeu_si512(idxs + c, _mm512_maskz_compress_epi64(valid, idx));
    c += __builtin_popcount(valid);
  }
  lanes += std::uint64_t(c);
  // The lambdas and colours of the packed lanes, eight a step, the steps independent of each
  // other (the seed table's gathers and the kernel's long chain overlap the next step's); the
  // last step's spare lanes a valid sum, not written.
  for (int j = c; j % 8 != 0; ++j) {
    n1s[j] = n2s[j] = 0;
    sums[j] = 1;
  }
  for (int i = 0; i < c; i += 8) {
    __m512i l1, l2;
    lambdas(_mm512_load_si512(n1s + i), _mm512_load_si512(n2s + i), _mm512_load_si512(sums + i), l1,
            l2);
    // l2 <= 2^BF - l1 (quads_batch's final step).
    l2 = _mm512_mask_sub_epi64(l2, _mm512_cmpgt_epi64_mask(_mm512_add_epi64(l1, l2), l_one), l_one,
                               l1);
    const __mmask8 m = c - i >= 8 ? 0xFF : __mmask8((1u << (c - i)) - 1);
    _mm512_mask_i64scatter_epi32(reinterpret_cast<std::uint32_t*>(t.color), m,
                                 _mm512_load_si512(idxs + i),
                                 _mm512_cvtepi64_epi32(rgba8.convex(l1, l2)), 4);
  }
  counts.tested += tested;
  counts.passed += passed;
  counts.lanes += lanes;
  return outside;
}

#else

bool fixed_colour_lanes_cpu() {
  return false;
}
std::uint64_t fixed_colour_lanes(const interp_detail::SimdBary&, const std::uint64_t*,
                                 const DepthConfig&, const DepthQuadEval&, const BaryPlanes&,
                                 const AttrBlend&, int, const Targets&, const Quad*, int,
                                 std::uint8_t*, LaneCounts&) {
  std::abort();  // never called: Interpolator::vector_barycentrics() is false on this host
}
void depth_lanes(const DepthConfig&, const DepthQuadEval&, const Targets&, const Quad*, int,
                 std::uint8_t*, LaneCounts&) {
  std::abort();  // never called: as above
}

#endif

}  // namespace fxr::back_end
