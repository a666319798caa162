// fxr/interp/interp.hpp — fixed-point barycentrics from the edge values and perspective-correct
// (or affine) interpolation of the attribute channels through the reciprocal unit.
//
// lambda_i = E_i * q_i / sum_j(E_j * q_j), q_i the block-normalized 1/w of vertex i (affine:
// all q_i equal). The sum is normalized to a mantissa m in [1, 2) with M fraction bits, the
// reciprocal unit gives r ~ 1/m, and lambda_1, lambda_2 are rounded to u1.BF, clamped so that
// lambda_0 = 1 - lambda_1 - lambda_2 >= 0: every result is a convex combination of the vertex
// values, so it stays within their range whatever the w ratio. Formats, widths and the error
// bound are in docs/interp.md.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "fxr/common/fields.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/interp/bary_simd.hpp"
#include "fxr/interp/reciprocal.hpp"
#include "fxr/setup/setup.hpp"

namespace fxr {

// The interpolators' configuration: built once by make_interp_config(), immutable afterwards.
class InterpConfig {
 public:
  const PrecisionConfig precision;
  const int product_bits;  // signed width of the widest product E_i * q_i * r (at most 128)

 private:
  InterpConfig(const PrecisionConfig& p, int bits) : precision(p), product_bits(bits) {}
  friend InterpConfig make_interp_config(const PrecisionConfig&, const Budgets&);
};

// `budgets` must be derive_budgets(precision) (InternalError otherwise). Throws ConfigError
// ("precision.recip_output_bits") when E_i * q_i * r would need more than 128 bits.
InterpConfig make_interp_config(const PrecisionConfig& precision, const Budgets& budgets);

struct InterpStats {
  std::uint64_t fragments = 0, reciprocals = 0, clamped_outside = 0;
  InterpStats& operator+=(const InterpStats& o) { return add_counters(*this, o); }
};
inline constexpr CounterField<InterpStats> kInterpStatsFields[] = {
    {"fragments", &InterpStats::fragments, "samples", "samples whose barycentrics were formed"},
    {"reciprocals", &InterpStats::reciprocals, "operations", "reciprocal unit operations"},
    {"clamped_outside", &InterpStats::clamped_outside, "samples",
     "helper samples outside the triangle whose extrapolated sum(E_j * q_j) was <= 0: negative "
     "edge values clamped to 0 (docs/interp.md, \"Samples outside\")"},
};
constexpr std::span<const CounterField<InterpStats>> stat_fields(const InterpStats*) {
  return kInterpStatsFields;
}
static_assert(table_complete(kInterpStatsFields),
              "InterpStats: a member is missing from its field table");

// The perspective sums of one triangle as planes, for stepping them from pixel to pixel: at the
// sample (xs, ys), n_i = E_i * q_i = (a_i q_i) xs + (b_i q_i) ys + c_i q_i, exactly (affine:
// q_i = 1). Every term and sum fits 128 bits: |a_i xs|, |b_i ys|, |c_i| < 2^(edge_value_bits-1)
// and q_i < 2^QF, so each product is below 2^(persp_sum_bits - 2) <= 2^124 (derive_budgets refuses
// wider). The same exact integers as barycentrics() forms per sample, so the same results.
struct BaryPlanes {
  std::array<fxp::i128, 3> a{}, b{}, c{};  // q_i-weighted edge coefficients
  std::array<fxp::i128, 3> dx{}, dy{};     // n_i's change over one pixel in x, in y
  // The narrow form: where |n_i| <= 2^61 at the four corners of the pixel range [x0, x1] x
  // [y0, y1] (the bounding box widened to whole quads), it holds at every pixel of the range (n_i
  // is linear), and n_i = n_org_i + dx_i (px - x0) + dy_i (py - y0) is formed in 64 bits: each
  // partial sum is a difference of two such values, below 2^62, and sum(n_i) below 2^63. The
  // same integers, so the same results.
  bool narrow = false;
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  std::array<std::int64_t, 3> n_org{}, dx64{}, dy64{};
};

// The attribute blend sum_i(l_i * a_i) as a0 * 2^BF + l1 * (a1 - a0) + l2 * (a2 - a0) (the same
// integer, since l0 = 2^BF - l1 - l2), per channel: |the sum| <= 2^BF * 2^31 <= 2^61 (BF <= 30),
// formed in 64-bit two's complement, whose wrap-around leaves the exact result.
struct AttrBlend {
  int count = 0;
  std::array<std::uint64_t, kMaxAttributes> base{}, d1{}, d2{};
};

namespace interp_detail {

// Round half to even of v / 2^s for v >= 0, s in [1, 127]: floor((v + 2^(s-1) - 1 + lsb) / 2^s)
// with lsb the kept part's lowest bit (a tie carries only onto an odd kept part); no overflow for
// v < 2^127. fxp::round_shift(v, s, RndConv) for these arguments.
inline fxp::u128 rne_u128(fxp::u128 v, int s) {
  return (v + ((fxp::u128(1) << (s - 1)) - 1) + ((v >> s) & 1)) >> s;
}
// The same for s in [64, 127], from 64-bit shifts of the high word (the kept part's lowest bit is
// bit s - 64 of the high word; the sum v + 2^(s-1) - 1 + lsb is formed in 128 bits).
inline std::uint64_t rne_u128_high(fxp::u128 v, int s) {
  const int sh = s - 64;
  const std::uint64_t lsb = (std::uint64_t(v >> 64) >> sh) & 1;
  const fxp::u128 t = v + ((fxp::u128(1) << (s - 1)) - 1) + lsb;
  return std::uint64_t(t >> 64) >> sh;
}
// The same for a signed 64-bit v with |v| < 2^62, s in [1, 62] (the shift is the arithmetic floor).
inline std::int64_t rne_i64(std::int64_t v, int s) {
  return (v + ((std::int64_t(1) << (s - 1)) - 1) + ((v >> s) & 1)) >> s;
}
// v * r for 0 <= v < 2^127 and r < 2^64 whose product is below 2^127: two 64 x 64 products.
inline fxp::u128 mul_u128_u64(fxp::u128 v, std::uint64_t r) {
  const fxp::u128 lo = fxp::u128(std::uint64_t(v)) * r;
  const std::uint64_t hi = std::uint64_t(v >> 64) * r;  // the product is below 2^127
  return lo + (fxp::u128(hi) << 64);
}
inline int bit_length_u128(fxp::u128 v) {
  const std::uint64_t hi = std::uint64_t(v >> 64), lo = std::uint64_t(v);
  return hi ? 128 - __builtin_clzll(hi) : (lo ? 64 - __builtin_clzll(lo) : 0);
}

// A sample whose sum is 2^63 or more, narrowed for the lambda kernel (bary_simd.hpp): with
// lead = bit_length(sum) - 1 and k = lead - 62 >= 1, h_i = floor(n_i / 2^k) (0 for n_i <= 0) and
// sum' = floor(sum / 2^k) | (sum mod 2^k != 0), in [2^62, 2^63). False where some n_i >=
// 2^(lead+1) (a helper pixel outside the triangle), which the scalar path takes.
// Why the kernel then gives from_sums()' results (docs/interp.md, "Wide sums in the lanes"): the
// sum's rounding to M + 1 bits is at bit 62 - M >= 2 of sum', so the shifted-out bits matter only
// as its sticky bit, and m, the renormalization and r are the same; s - k is the kernel's s2, so
// lambda_i = RNE(n_i r / 2^s) = RNE((h_i r + e) / 2^s2) with e = (n_i mod 2^k) r / 2^k in
// [0, 2^R): the kernel's RNE(h_i r / 2^s2) is the same unless h_i r / 2^s2 lies just below the
// half point or on it, the lanes the kernel reports `near`, which the caller takes again through
// the scalar path. No clamp to one is lost: n_i < 2^(lead+1) <= 2^(lead+1+renorm).
// In 64-bit words (sum in [2^63, 2^127), so k in [1, 64]): a value x < 2^(k+63) with words
// (hi, lo) has floor(x / 2^k) = hi * 2^(64-k) + floor(lo / 2^k), which is (hi << up) | ((lo >> 1)
// >> (63 - up)) with up = 64 - k in [0, 63] (no shift by 64), and x mod 2^k != 0 iff lo << up is
// not 0; x >= 2^(k+63) iff hi >> (k - 1) is not 0.
inline bool narrow_wide_sums(fxp::i128 n1, fxp::i128 n2, fxp::i128 sum, std::int64_t& h1,
                             std::int64_t& h2, std::int64_t& s) {
  const std::uint64_t shi = std::uint64_t(fxp::u128(sum) >> 64), slo = std::uint64_t(sum);
  const int lead = shi ? 127 - __builtin_clzll(shi) : 63;
  const int k = lead - 62, up = 64 - k;
  auto narrow = [&](fxp::i128 n, std::int64_t& h) {
    const std::int64_t nhi = std::int64_t(fxp::u128(n) >> 64);
    const std::uint64_t nlo = std::uint64_t(n);
    if (nhi < 0 || (std::uint64_t(nhi) | nlo) == 0) {  // n <= 0
      h = 0;
      return true;
    }
    if ((std::uint64_t(nhi) >> (k - 1)) != 0) return false;  // n >= 2^(lead+1)
    h = std::int64_t((std::uint64_t(nhi) << up) | ((nlo >> 1) >> (63 - up)));
    return true;
  };
  if (!narrow(n1, h1) || !narrow(n2, h2)) return false;
  s = std::int64_t((shi << up) | ((slo >> 1) >> (63 - up))) | std::int64_t((slo << up) != 0);
  return true;
}

}  // namespace interp_detail

class Interpolator {
 public:
  explicit Interpolator(const InterpConfig& cfg);
  // Barycentrics at the centre of pixel (px, py): u1.BF each, summing to exactly 2^BF.
  std::array<std::int64_t, 3> barycentrics(const SetupTriangle& tri, int px, int py,
                                           InterpStats& stats) const;
  // Barycentrics from the three unbiased edge values at a sample and the per-vertex q (the
  // datapath behind barycentrics(); q is ignored in affine mode).
  std::array<std::int64_t, 3> barycentrics_from_edges(const std::array<fxp::i128, 3>& e,
                                                      const std::array<std::int64_t, 3>& q,
                                                      InterpStats& stats) const;
  // Attribute channels (s15.AF) at the pixel, from barycentrics: round-half-even of
  // sum(l_i * a_i) / 2^BF; channels at or above tri.num_attributes are set to 0.
  void attributes(const SetupTriangle& tri, const std::array<std::int64_t, 3>& bary,
                  std::array<std::int32_t, kMaxAttributes>& out) const;

  // The stepped form of the same datapath, for the fragment back end: a triangle's planes and
  // attribute blend once, then the quads. quad_barycentrics() gives, for each pixel of the quad
  // at (qx, qy) whose bit is set in `mask` (fxr/raster/raster.hpp order), exactly
  // barycentrics(tri, px, py) with the same counts; blend() gives exactly attributes().
  // tests/interp checks both against the per-sample forms over random triangles and
  // configurations.
  BaryPlanes planes(const SetupTriangle& tri) const;
  AttrBlend attr_blend(const SetupTriangle& tri) const;
  // The same into an existing object, every member assigned (the fragment back end keeps one of
  // each for all its triangles instead of zeroing and copying a new one per triangle).
  void planes_into(const SetupTriangle& tri, BaryPlanes& p) const;
  void attr_blend_into(const SetupTriangle& tri, AttrBlend& ab) const;
  void quad_barycentrics(const SetupTriangle& tri, const BaryPlanes& p, int qx, int qy,
                         unsigned mask, std::array<std::array<std::int64_t, 3>, 4>& out,
                         InterpStats& stats) const;
  // The same for n <= kBatchQuads quads at once (QuadT: a quad position .x, .y): out[k] for
  // quads[k] and masks[k], exactly quad_barycentrics() of each, with the same counts. Where the
  // CPU and the widths allow (bary_simd.hpp), the samples whose sums fit 64 bits are formed eight
  // at a time in vector lanes; the rest as quad_barycentrics() forms them.
  static constexpr int kBatchQuads = interp_detail::kSimdBaryLanes / 4;
  using QuadBary = std::array<std::array<std::int64_t, 3>, 4>;
  template <class QuadT>
  void quads_barycentrics(const SetupTriangle& tri, const BaryPlanes& p, const QuadT* quads,
                          const std::uint8_t* masks, int n, QuadBary* out,
                          InterpStats& stats) const;
  // The same barycentrics as lanes for the colour kernel (colours_rgba8): lambda_1 and lambda_2
  // of pixel `bit` of quad k in l1[4k + bit], l2[4k + bit], 0 for the pixels not in masks[k]
  // and for the lanes from 4n up to the next multiple of 8 (the arrays hold that many). Exactly
  // quads_barycentrics()'s [1] and [2], with the same counts, without the arrays between.
  template <class QuadT>
  void quads_lambda_lanes(const SetupTriangle& tri, const BaryPlanes& p, const QuadT* quads,
                          const std::uint8_t* masks, int n, std::int64_t* l1, std::int64_t* l2,
                          InterpStats& stats) const;
  // The barycentrics of `count` samples from their perspective sums n_1, n_2, sum = n_0 + n_1 +
  // n_2 (sum > 0; BaryPlanes' values at the samples): exactly what quad_barycentrics() gives
  // for those sums, with the same counts, through the same lanes as quads_barycentrics() (the
  // sums below 2^63, and the wider ones narrowed: interp_detail::narrow_wide_sums). For tests of
  // the lanes on sums no triangle of a test would hit.
  void sums_barycentrics(const fxp::i128* n1, const fxp::i128* n2, const fxp::i128* sum, int count,
                         std::array<std::int64_t, 3>* out, InterpStats& stats) const;
  // Whether quads_barycentrics() uses the vector lanes (for tests and reports).
  bool vector_barycentrics() const { return simd_; }
  // The widths the lanes run (bary_simd.hpp), where vector_barycentrics().
  const interp_detail::SimdBary& simd_widths() const { return simd_widths_; }
  // RGBA8 of `count` samples from their lambda_1, lambda_2 (count rounded up to 8: the arrays
  // hold that many): pack_rgba8() of blend<4>() of each, R in the low byte; in vector lanes,
  // only where vector_barycentrics() (bary_simd.hpp, simd_blend_rgba8).
  void colours_rgba8(const AttrBlend& ab, int attr_frac_bits, const std::int64_t* l1,
                     const std::int64_t* l2, int count, std::uint32_t* out) const;
  // Channels 0..n-1 of the blend (n <= ab.count), s15.AF.
  template <int N>
  void blend(const AttrBlend& ab, const std::array<std::int64_t, 3>& bary,
             std::array<std::int32_t, N>& out) const;
  void blend(const AttrBlend& ab, const std::array<std::int64_t, 3>& bary,
             std::array<std::int32_t, kMaxAttributes>& out) const;

  const Reciprocal& reciprocal() const { return recip_; }
  // Signed width of the widest product E_i * q_i * r (at most 128).
  int product_bits() const { return cfg_.product_bits; }

 private:
  // The barycentrics of one sample from its perspective sums n_i (sum > 0); as
  // barycentrics_from_edges() without the outside fallback.
  // T: fxp::i128, or std::int64_t for the narrow form (every n_i and the sum provably fit).
  template <class T>
  std::array<std::int64_t, 3> from_sums(T n1, T n2, T sum, InterpStats& stats) const;
  // The perspective sums of each pixel of `mask` of the quad at (qx, qy): narrow(bit, n1, n2,
  // sum) with int64 values in BaryPlanes' 64-bit form, else wide(bit, ...) with i128 ones.
  template <class Narrow, class Wide>
  void quad_sums(const BaryPlanes& p, int qx, int qy, unsigned mask, Narrow&& narrow,
                 Wide&& wide) const;
  // quads_barycentrics() and quads_lambda_lanes(): each pixel's barycentrics handed to
  // put(k, bit, l) (l: {l0, l1, l2}) in an order of their own.
  template <class QuadT, class Put>
  void quads_batch(const SetupTriangle& tri, const BaryPlanes& p, const QuadT* quads,
                   const std::uint8_t* masks, int n, InterpStats& stats, Put&& put) const;
  // The lanes quads_batch() and sums_barycentrics() fill: a sample's sums go into a lane (its
  // 64-bit form, or the narrowed form of a wider sum, whose exact sums are kept), or to the
  // scalar path; finish() runs the kernel and hands each lane's barycentrics to put(j, l).
  struct LaneBatch {
    interp_detail::SimdBaryLanes lanes;
    std::uint64_t wide = 0;  // bit j: lane j holds narrowed sums, wide_n[j] the exact ones
    std::array<fxp::i128, 3> wide_n[interp_detail::kSimdBaryLanes];
    int count = 0;
  };
  // Puts (n1, n2, sum), sum > 0, into lane b.count (and returns true), or returns false where
  // only the scalar path takes them.
  static bool add_lane(LaneBatch& b, fxp::i128 n1, fxp::i128 n2, fxp::i128 sum);
  template <class Put>
  void finish_lanes(LaneBatch& b, InterpStats& stats, Put&& put) const;

  InterpConfig cfg_;
  Reciprocal recip_;
  bool simd_ = false;
  bool blend_lanes_ = false;  // blend() of all channels in vector lanes (the CPU, FXR_SCALAR)
  interp_detail::SimdBary simd_widths_{};
};

template <class T>
inline std::array<std::int64_t, 3> Interpolator::from_sums(T n1, T n2, T sum,
                                                           InterpStats& stats) const {
  using fxp::u128;
  using namespace interp_detail;
  const PrecisionConfig& p = cfg_.precision;
  const int M = p.recip_input_bits, R = p.recip_output_bits, BF = p.bary_frac_bits;
  const std::int64_t one = std::int64_t(1) << BF;
  ++stats.fragments;
  std::array<std::int64_t, 3> l{};
  bool sum64 = true;  // an int64 sum always fits; a 128-bit one where below 2^63
  if constexpr (sizeof(T) > 8) sum64 = sum < (T(1) << 63);
  if (sum64) {
    // The normalized 64-bit datapath (a leading-zero count and a shift, as a hardware
    // normalizer): sum' = sum * 2^(62 - lead) in [2^62, 2^63), n_i' = n_i * 2^(62 - lead). Every
    // rounding below is the one of the general path with both operands scaled by the same power
    // of two, so its floor and its remainder against one half are the same: the same integers.
    const std::uint64_t s64 = std::uint64_t(sum);
    const int lead = 63 - __builtin_clzll(s64);
    const int up = 62 - lead;
    const std::uint64_t sn = s64 << up;
    // m = RNE(sum / 2^(lead - M)) = RNE(sum' / 2^(62 - M)); no rounding where lead <= M.
    const int ms = 62 - M;
    std::uint64_t m = (sn + ((std::uint64_t(1) << (ms - 1)) - 1) + ((sn >> ms) & 1)) >> ms;
    int renorm = 0;
    if (m == (std::uint64_t(2) << M)) {  // rounded up to 2: renormalize
      m >>= 1;
      renorm = 1;
    }
    const std::uint64_t r = recip_(m);  // ~ 2^R / m, r in [2^(R-1), 2^R]
    ++stats.reciprocals;
    // lambda_i = RNE(n_i * r / 2^s), s = R + lead + renorm - BF, = RNE(n_i' * r / 2^s').
    const int s2 = R + 62 - BF + renorm;  // >= 1 + 62 - 30 + 0 > 0
    auto lambda = [&](T ni) -> std::int64_t {
      if (ni <= 0) return 0;
      // n_i >= 2^(lead + 1 + renorm) (> sum; helper pixels only): n_i * r / 2^s >=
      // 2^(lead + 1 + renorm) * 2^(R-1) / 2^(R + lead + renorm - BF) = 2^BF: clamped to one. (A
      // threshold beyond T's range is one no n_i reaches.)
      const int t = lead + 1 + renorm;
      if (t < int(sizeof(T) * 8) - 1 && ni >= (T(1) << t)) return one;
      const u128 v = u128(std::uint64_t(ni) << up) * r;  // n_i' < 2^(63 + renorm), r <= 2^40
      if (s2 > 127) return 0;
      if (s2 >= 64) {  // the usual case (R + 62 - BF >= 64 for R + 2 >= BF)
        const std::uint64_t q = rne_u128_high(v, s2);
        return q >= std::uint64_t(one) ? one : std::int64_t(q);
      }
      const u128 q = rne_u128(v, s2);
      return q >= u128(one) ? one : std::int64_t(q);
    };
    l[1] = lambda(n1);
    l[2] = lambda(n2);
  } else {
    // sum = m * 2^lead with m in [1, 2) as u1.M, rounded half-to-even.
    const u128 us = u128(sum);
    int lead = bit_length_u128(us) - 1;
    u128 t = rne_u128(us, lead - M);  // lead >= 63 > M
    if (t == (u128(2) << M)) {        // rounded up to 2: renormalize
      t >>= 1;
      ++lead;
    }
    const std::uint64_t r = recip_(std::uint64_t(t));  // ~ 2^R / m, r <= 2^R
    ++stats.reciprocals;
    const int s = R + lead - BF;  // >= 1 + 63 - 30 > 0
    auto lambda = [&](T ni) -> std::int64_t {
      if (ni <= 0) return 0;
      const u128 v = mul_u128_u64(u128(ni), r);  // < 2^(product_bits - 1) <= 2^127
      if (s > 127) return 0;                     // v / 2^s < 1/2
      const u128 q = rne_u128(v, s);
      return q >= u128(one) ? one : std::int64_t(q);
    };
    l[1] = lambda(n1);
    l[2] = lambda(n2);
  }
  if (l[1] + l[2] > one) l[2] = one - l[1];
  l[0] = one - l[1] - l[2];
  return l;
}

template <class Narrow, class Wide>
[[gnu::always_inline]] inline void Interpolator::quad_sums(const BaryPlanes& p, int qx, int qy,
                                                           unsigned mask, Narrow&& narrow,
                                                           Wide&& wide) const {
  if (p.narrow && qx >= p.x0 && qx + 1 <= p.x1 && qy >= p.y0 && qy + 1 <= p.y1) {
    std::array<std::int64_t, 3> n0{};
    for (int i = 0; i < 3; ++i)
      n0[i] = p.n_org[i] + p.dx64[i] * (qx - p.x0) + p.dy64[i] * (qy - p.y0);
    for (int bit = 0; bit < 4; ++bit) {
      if (!(mask & (1u << bit))) continue;
      std::array<std::int64_t, 3> n = n0;
      for (int i = 0; i < 3; ++i)
        n[i] += (bit & 1 ? p.dx64[i] : 0) + (bit & 2 ? p.dy64[i] : 0);
      narrow(bit, n[1], n[2], n[0] + n[1] + n[2]);
    }
    return;
  }
  const int S = cfg_.precision.subpixel_bits;
  const fxp::i128 xs = sample_coord(qx, S), ys = sample_coord(qy, S);
  std::array<fxp::i128, 3> n0{};
  for (int i = 0; i < 3; ++i)
    n0[i] = p.a[i] * xs + p.b[i] * ys + p.c[i];
  for (int bit = 0; bit < 4; ++bit) {
    if (!(mask & (1u << bit))) continue;
    std::array<fxp::i128, 3> n = n0;
    if (bit & 1)
      for (int i = 0; i < 3; ++i)
        n[i] += p.dx[i];
    if (bit & 2)
      for (int i = 0; i < 3; ++i)
        n[i] += p.dy[i];
    wide(bit, n[1], n[2], n[0] + n[1] + n[2]);
  }
}

inline void Interpolator::quad_barycentrics(const SetupTriangle& tri, const BaryPlanes& p, int qx,
                                            int qy, unsigned mask,
                                            std::array<std::array<std::int64_t, 3>, 4>& out,
                                            InterpStats& stats) const {
  // sum <= 0 only outside the triangle (helper pixels): the per-sample path and its fallback.
  auto one = [&](int bit, auto n1, auto n2, auto sum) {
    out[std::size_t(bit)] = sum > 0 ? from_sums(n1, n2, sum, stats)
                                    : barycentrics(tri, qx + (bit & 1), qy + (bit >> 1), stats);
  };
  quad_sums(p, qx, qy, mask, one, one);
}

template <class QuadT>
inline void Interpolator::quads_barycentrics(const SetupTriangle& tri, const BaryPlanes& p,
                                             const QuadT* quads, const std::uint8_t* masks, int n,
                                             QuadBary* out, InterpStats& stats) const {
  if (!simd_) {
    for (int k = 0; k < n; ++k)
      quad_barycentrics(tri, p, quads[k].x, quads[k].y, masks[k], out[k], stats);
    return;
  }
  quads_batch(
      tri, p, quads, masks, n, stats,
      [&](int k, int bit, const std::array<std::int64_t, 3>& l) { out[k][std::size_t(bit)] = l; });
}

template <class QuadT>
inline void Interpolator::quads_lambda_lanes(const SetupTriangle& tri, const BaryPlanes& p,
                                             const QuadT* quads, const std::uint8_t* masks, int n,
                                             std::int64_t* l1, std::int64_t* l2,
                                             InterpStats& stats) const {
  for (int j = 0; j < 4 * n || j % 8 != 0; ++j)
    l1[j] = l2[j] = 0;
  auto put = [&](int k, int bit, const std::array<std::int64_t, 3>& l) {
    l1[4 * k + bit] = l[1];
    l2[4 * k + bit] = l[2];
  };
  if (!simd_) {
    for (int k = 0; k < n; ++k) {
      QuadBary b;
      quad_barycentrics(tri, p, quads[k].x, quads[k].y, masks[k], b, stats);
      for (int bit = 0; bit < 4; ++bit)
        if ((masks[k] >> bit) & 1) put(k, bit, b[std::size_t(bit)]);
    }
    return;
  }
  quads_batch(tri, p, quads, masks, n, stats, put);
}

template <class QuadT, class Put>
[[gnu::always_inline]] inline void Interpolator::quads_batch(const SetupTriangle& tri,
                                                             const BaryPlanes& p,
                                                             const QuadT* quads,
                                                             const std::uint8_t* masks, int n,
                                                             InterpStats& stats, Put&& put) const {
  LaneBatch b;
  std::uint8_t dest[interp_detail::kSimdBaryLanes];  // 4 * quad + pixel
  for (int k = 0; k < n; ++k) {
    const int qx = quads[k].x, qy = quads[k].y;
    auto outside = [&](int bit) {  // the per-sample path and its fallback
      put(k, bit, barycentrics(tri, qx + (bit & 1), qy + (bit >> 1), stats));
    };
    quad_sums(
        p, qx, qy, masks[k],
        [&](int bit, std::int64_t n1, std::int64_t n2, std::int64_t sum) {
          if (sum > 0) {
            const int c = b.count++;
            b.lanes.n1[c] = n1;
            b.lanes.n2[c] = n2;
            b.lanes.sum[c] = sum;
            dest[c] = std::uint8_t(4 * k + bit);
          } else {
            outside(bit);
          }
        },
        [&](int bit, fxp::i128 n1, fxp::i128 n2, fxp::i128 sum) {
          if (sum <= 0) {
            outside(bit);
          } else if (add_lane(b, n1, n2, sum)) {
            dest[b.count - 1] = std::uint8_t(4 * k + bit);
          } else {
            put(k, bit, from_sums(n1, n2, sum, stats));
          }
        });
  }
  finish_lanes(b, stats, [&](int j, const std::array<std::int64_t, 3>& l) {
    put(dest[j] >> 2, dest[j] & 3, l);
  });
}

[[gnu::always_inline]] inline bool Interpolator::add_lane(LaneBatch& b, fxp::i128 n1, fxp::i128 n2,
                                                          fxp::i128 sum) {
  const fxp::i128 lo = -(fxp::i128(1) << 63), hi = (fxp::i128(1) << 63) - 1;  // int64's range
  const int c = b.count;
  if (sum <= hi) {
    // from_sums<i128> with a sum below 2^63 and n_1, n_2 in int64 is from_sums<int64>: its clamp
    // n_i >= 2^t (t <= 64) is the same test, the rest the same datapath.
    if (n1 < lo || n1 > hi || n2 < lo || n2 > hi) return false;
    b.lanes.n1[c] = std::int64_t(n1);
    b.lanes.n2[c] = std::int64_t(n2);
    b.lanes.sum[c] = std::int64_t(sum);
  } else {
    if (!interp_detail::narrow_wide_sums(n1, n2, sum, b.lanes.n1[c], b.lanes.n2[c], b.lanes.sum[c]))
      return false;
    b.wide |= std::uint64_t(1) << c;
    b.wide_n[c] = {n1, n2, sum};
  }
  b.count = c + 1;
  return true;
}

template <class Put>
[[gnu::always_inline]] inline void Interpolator::finish_lanes(LaneBatch& b, InterpStats& stats,
                                                              Put&& put) const {
  const int c = b.count;
  if (c == 0) return;
  interp_detail::SimdBaryLanes& lanes = b.lanes;
  for (int j = c; j % 8 != 0; ++j) {  // the last group's spare lanes: a valid sum
    lanes.n1[j] = lanes.n2[j] = 0;
    lanes.sum[j] = 1;
  }
  lanes.count = c;
  interp_detail::simd_bary_lambdas(simd_widths_, recip_.table().data(), lanes);
  const std::int64_t one = std::int64_t(1) << cfg_.precision.bary_frac_bits;
  const std::uint64_t again = b.wide & lanes.near;  // narrowed lanes near a half point
  for (int j = 0; j < c; ++j) {
    if ((again >> j) & 1) [[unlikely]] {
      InterpStats counted;  // this lane's sample is counted below, with the others
      const std::array<fxp::i128, 3>& w = b.wide_n[j];
      put(j, from_sums(w[0], w[1], w[2], counted));
      continue;
    }
    const std::int64_t l1 = lanes.l1[j], l2 = l1 + lanes.l2[j] > one ? one - l1 : lanes.l2[j];
    put(j, {one - l1 - l2, l1, l2});
  }
  stats.fragments += std::uint64_t(c);
  stats.reciprocals += std::uint64_t(c);
}

inline void Interpolator::colours_rgba8(const AttrBlend& ab, int attr_frac_bits,
                                        const std::int64_t* l1, const std::int64_t* l2, int count,
                                        std::uint32_t* out) const {
  interp_detail::simd_blend_rgba8(ab.base.data(), ab.d1.data(), ab.d2.data(),
                                  cfg_.precision.bary_frac_bits, attr_frac_bits, l1, l2, count,
                                  out);
}

template <int N>
inline void Interpolator::blend(const AttrBlend& ab, const std::array<std::int64_t, 3>& bary,
                                std::array<std::int32_t, N>& out) const {
  const int BF = cfg_.precision.bary_frac_bits;
  const std::uint64_t l1 = std::uint64_t(bary[1]), l2 = std::uint64_t(bary[2]);
  for (int c = 0; c < N; ++c) {
    const std::int64_t acc = std::int64_t(ab.base[std::size_t(c)] + l1 * ab.d1[std::size_t(c)] +
                                          l2 * ab.d2[std::size_t(c)]);
    out[std::size_t(c)] = std::int32_t(interp_detail::rne_i64(acc, BF));
  }
}

// RGBA8 from colour attributes 0..3 (s15.AF): round-half-even of clamp(c, 0, 1) * 255 — the
// exact product c * 255 (AF fraction bits) converted to Unorm8 (fxr/common/records.hpp); the
// fragment path's int64 form, checked against Unorm8::from_scaled by tests/interp.
std::array<std::uint8_t, 4> pack_rgba8(const std::array<std::int32_t, kMaxAttributes>& attr,
                                       int attr_frac_bits);
// The same from channels 0..3 alone (inline: the fixed colour path's per-pixel step).
inline std::array<std::uint8_t, 4> pack_rgba8(const std::array<std::int32_t, 4>& c4,
                                              int attr_frac_bits) {
  std::array<std::uint8_t, 4> px{};
  const std::int64_t one = std::int64_t(1) << attr_frac_bits;
  for (int c = 0; c < 4; ++c) {
    const std::int64_t v = std::clamp<std::int64_t>(c4[std::size_t(c)], 0, one);
    px[std::size_t(c)] = std::uint8_t(interp_detail::rne_i64(v * 255, attr_frac_bits));
  }
  return px;
}

}  // namespace fxr
