// The vector lanes of the interpolators (fxr/interp/bary_simd.hpp; docs/interp.md, "Barycentrics
// in vector lanes") against the general datapath: the lambdas of the AVX-512 kernel against
// Interpolator::barycentrics_from_edges (the 128-bit form, sharing none of the kernel's
// normalization or its split products) over random and adversarial sums, ties to even counted
// from the exact product; the colour kernel against blend<4>() and pack_rgba8(). Where the CPU
// has no AVX-512 the kernel tests are skipped (and say so); the width gate is checked anywhere.
#include <gtest/gtest.h>

#include <iostream>
#include <limits>
#include <random>

#include "common/blocks.hpp"
#include "common/seed.hpp"
#include "fxr/interp/bary_simd.hpp"
#include "fxr/interp/interp.hpp"

namespace fxr::test {
namespace {

using Rng = std::mt19937_64;
using i128 = __int128;
using u128 = unsigned __int128;

std::int64_t uniform(Rng& rng, std::int64_t lo, std::int64_t hi) {
  return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
}

struct Widths {
  int BF, M, T, k, R;
};
// Every width the kernel takes a path for: its 32-bit reciprocal products (M + 1 <= 32,
// W + 1 <= 31) and its 64-bit ones (M = 32), 0 to 4 iterations, R at its proven64 limit (28).
const Widths kVectorWidths[] = {
    {16, 24, 8, 1, 24}, {16, 16, 4, 1, 16}, {12, 8, 2, 0, 8},    {24, 24, 6, 2, 28},
    {16, 32, 8, 1, 26}, {4, 20, 10, 3, 20}, {30, 26, 12, 4, 28}, {20, 12, 12, 2, 22},
};

PrecisionConfig precision(const Widths& w) {
  PrecisionConfig p;
  p.interpolation = InterpMode::Perspective;
  p.bary_frac_bits = w.BF;
  p.recip_input_bits = w.M;
  p.recip_table_bits = w.T;
  p.recip_iterations = w.k;
  p.recip_output_bits = w.R;
  return p;
}

std::string name(const Widths& w) {
  return "BF" + std::to_string(w.BF) + " M" + std::to_string(w.M) + " T" + std::to_string(w.T) +
         " k" + std::to_string(w.k) + " R" + std::to_string(w.R);
}

// A sum in [1, 2^63): log-uniform, or at a power of two, one below it, or (renorm) with its top
// M + 1 bits all ones so that m rounds up to 2.
std::int64_t random_sum(Rng& rng, int M) {
  const int lead = int(uniform(rng, 0, 62));
  const std::int64_t top = std::int64_t(1) << lead;
  switch (uniform(rng, 0, 5)) {
    case 0:
      return top;
    case 1:
      return lead > 0 ? top - 1 : 1;
    case 2: {
      if (lead <= M) return top | (top - 1);
      const std::int64_t ones = top | (top - (std::int64_t(1) << (lead - M)));
      return ones |
             uniform(rng, std::int64_t(1) << (lead - M - 1), (std::int64_t(1) << (lead - M)) - 1);
    }
    default:
      return uniform(rng, top, lead == 62 ? std::numeric_limits<std::int64_t>::max() : 2 * top - 1);
  }
}

// n_i for a sum: in [0, sum], at 0 or sum, negative, above the sum (helper pixels), at the clamp
// threshold 2^t and one below it.
std::int64_t random_n(Rng& rng, std::int64_t sum) {
  const std::int64_t lim = std::int64_t(1) << 62;
  const int lead = 63 - __builtin_clzll(std::uint64_t(sum));
  switch (uniform(rng, 0, 7)) {
    case 0:
      return 0;
    case 1:
      return sum;
    case 2:
      return -uniform(rng, 1, lim);
    case 3:
      return uniform(rng, sum, lim);
    case 4:
      return lead + 1 < 62 ? std::int64_t(1) << (lead + 1) : lim;
    case 5:
      return lead + 1 < 62 ? (std::int64_t(1) << (lead + 1)) - 1 : lim - 1;
    default:
      return uniform(rng, 0, sum);
  }
}

// The reciprocal's input u1.M for a sum (docs/interp.md): the sum rounded half to even to M + 1
// significant bits, or shifted up to them; `ren` = 1 where it rounded up to 2 (then halved).
u128 recip_input(std::int64_t sum, int M, int& ren) {
  const int lead = 63 - __builtin_clzll(std::uint64_t(sum));
  u128 m = u128(sum);
  ren = 0;
  if (lead <= M) return m << (M - lead);
  const int sh = lead - M;
  const u128 rest = m & ((u128(1) << sh) - 1), half = u128(1) << (sh - 1);
  m >>= sh;
  if (rest > half || (rest == half && (m & 1))) ++m;
  if (m == (u128(2) << M)) {
    m >>= 1;
    ren = 1;
  }
  return m;
}

int bit_length(u128 v) {
  int n = 0;
  for (; v; v >>= 1)
    ++n;
  return n;
}

// recip_input() for a sum of any width below 2^127.
u128 recip_input_wide(u128 sum, int M, int& ren) {
  const int lead = bit_length(sum) - 1;
  ren = 0;
  if (lead <= M) return sum << (M - lead);
  const int sh = lead - M;
  const u128 rest = sum & ((u128(1) << sh) - 1), half = u128(1) << (sh - 1);
  u128 m = sum >> sh;
  if (rest > half || (rest == half && (m & 1))) ++m;
  if (m == (u128(2) << M)) {
    m >>= 1;
    ren = 1;
  }
  return m;
}

TEST(VectorLanes, WidthGate) {
  // The kernel's widths: the reciprocal's proven 64-bit datapath and R <= 30.
  for (const Widths& w : kVectorWidths) {
    interp_detail::SimdBary s;
    EXPECT_TRUE(
        interp_detail::simd_bary_fits(make_interpolator(precision(w)).reciprocal(), w.BF, s))
        << name(w);
  }
  for (const Widths w :
       {Widths{20, 32, 8, 2, 30}, Widths{30, 40, 16, 2, 40}, Widths{16, 34, 8, 1, 26}}) {
    interp_detail::SimdBary s;
    EXPECT_FALSE(
        interp_detail::simd_bary_fits(make_interpolator(precision(w)).reciprocal(), w.BF, s))
        << name(w);
  }
}

TEST(VectorLanes, LambdasEqualTheGeneralDatapath) {
  if (!interp_detail::simd_bary_cpu()) GTEST_SKIP() << "this CPU has no AVX-512 F/DQ/CD";
  const std::uint64_t seed = test_seed(2026);
  std::uint64_t samples = 0, ties = 0, renorms = 0, clamped = 0, outside_n = 0;
  for (const Widths& w : kVectorWidths) {
    SCOPED_TRACE(name(w));
    const PrecisionConfig pc = precision(w);
    const Interpolator ip = make_interpolator(pc);
    interp_detail::SimdBary widths;
    ASSERT_TRUE(interp_detail::simd_bary_fits(ip.reciprocal(), w.BF, widths));
    Rng rng(seed);
    InterpStats st;
    const std::int64_t one = std::int64_t(1) << w.BF;
    for (int round = 0; round < 400; ++round) {
      interp_detail::SimdBaryLanes lanes;
      const int count = int(uniform(rng, 1, interp_detail::kSimdBaryLanes));
      for (int j = 0; j < count; ++j) {
        // Small sums in a quarter of the rounds: there the rounding's modulus is small and
        // exact ties are common.
        const std::int64_t sum = round % 4 == 0 ? uniform(rng, 1, 1 << 12) : random_sum(rng, w.M);
        lanes.sum[j] = sum;
        lanes.n1[j] = random_n(rng, sum);
        lanes.n2[j] = random_n(rng, sum);
      }
      for (int j = count; j % 8 != 0; ++j) {
        lanes.n1[j] = lanes.n2[j] = 0;
        lanes.sum[j] = 1;
      }
      lanes.count = count;
      interp_detail::simd_bary_lambdas(widths, ip.reciprocal().table().data(), lanes);
      for (int j = 0; j < count; ++j) {
        const i128 n1 = lanes.n1[j], n2 = lanes.n2[j], sum = lanes.sum[j];
        const auto want = ip.barycentrics_from_edges({sum - n1 - n2, n1, n2}, {1, 1, 1}, st);
        const std::int64_t l1 = lanes.l1[j];
        const std::int64_t l2 = l1 + lanes.l2[j] > one ? one - l1 : lanes.l2[j];
        const std::array<std::int64_t, 3> got{one - l1 - l2, l1, l2};
        ASSERT_EQ(got, want) << "sum " << std::int64_t(sum) << " n1 " << std::int64_t(n1) << " n2 "
                             << std::int64_t(n2);
        ++samples;
        // What the case exercised, from the exact arithmetic (not from the kernel): the sum
        // rounded to u1.M (renormalized where it rounds up to 2), and per lambda the product
        // v = n * 2^(62 - lead) * r, a tie where v mod 2^s2 is exactly 2^(s2 - 1).
        const int lead = 63 - __builtin_clzll(std::uint64_t(sum));
        int ren = 0;
        const u128 m = recip_input(std::int64_t(sum), w.M, ren);
        renorms += std::uint64_t(ren);
        const u128 r = ip.reciprocal()(std::uint64_t(m));
        const int s2 = w.R + 62 - w.BF + ren;
        for (const i128 n : {n1, n2}) {
          if (n <= 0) {
            ++outside_n;
          } else if (lead + 1 + ren < 63 && n >= (i128(1) << (lead + 1 + ren))) {
            ++clamped;
          } else {
            const u128 v = (u128(n) << (62 - lead)) * r;
            if ((v & ((u128(1) << s2) - 1)) == u128(1) << (s2 - 1)) ++ties;
          }
        }
      }
    }
  }
  std::cout << "[vector lanes] " << samples << " samples equal to the general datapath; " << renorms
            << " renormalized sums, " << ties << " exact ties, " << clamped
            << " lambdas clamped to one, " << outside_n << " n_i <= 0\n";
  EXPECT_GT(renorms, 100u);
  EXPECT_GT(ties, 100u);
  EXPECT_GT(clamped, 1000u);
  EXPECT_GT(outside_n, 1000u);
}

// The kernel keeps of the product's low 32 bits only whether they are zero (a sticky bit); it
// decides the rounding alone where every bit between them and the round bit is zero. Such
// products are rare at random, so they are made: for a sum with up = 62 - lead < 32 and an odd
// r, n = x / 2^up with x = (2^(s2-1) + j 2^up) r^-1 mod 2^s2 (x below 2^(63 + renorm) and a
// multiple of 2^up), so that x r mod 2^s2 = 2^(s2-1) + j 2^up: the round bit set, the bits above
// j 2^up zero. Each is checked against the general datapath.
TEST(VectorLanes, TheStickyBitDecidesTheRounding) {
  if (!interp_detail::simd_bary_cpu()) GTEST_SKIP() << "this CPU has no AVX-512 F/DQ/CD";
  Rng rng(test_seed(2026));
  std::uint64_t made = 0;
  for (const Widths& w : kVectorWidths) {
    SCOPED_TRACE(name(w));
    const Interpolator ip = make_interpolator(precision(w));
    interp_detail::SimdBary widths;
    ASSERT_TRUE(interp_detail::simd_bary_fits(ip.reciprocal(), w.BF, widths));
    InterpStats st;
    const std::int64_t one = std::int64_t(1) << w.BF;
    for (int tries = 0; tries < 4000 && made < 2000 * std::uint64_t(&w - kVectorWidths + 1);
         ++tries) {
      const int lead = int(uniform(rng, 31, 61));
      const std::int64_t sum = uniform(rng, std::int64_t(1) << lead, (std::int64_t(2) << lead) - 1);
      int ren = 0;
      const u128 m = recip_input(sum, w.M, ren);
      const u128 r = ip.reciprocal()(std::uint64_t(m));
      if (!(r & 1)) continue;
      const int up = 62 - lead, s2 = w.R + 62 - w.BF + ren;
      const u128 mod = (u128(1) << s2) - 1;
      u128 inv = r;  // r^-1 mod 2^128 by Newton's iteration (exact for odd r)
      for (int i = 0; i < 7; ++i)
        inv *= 2 - r * inv;
      for (std::uint64_t j = 1; (j << up) < (std::uint64_t(1) << 32); ++j) {
        const u128 x = (((u128(1) << (s2 - 1)) + (u128(j) << up)) * inv) & mod;
        if (x >= (u128(1) << (63 + ren)) || (x & ((u128(1) << up) - 1))) continue;
        const std::int64_t n = std::int64_t(x >> up);
        if (n <= 0 || (lead + 1 + ren < 63 && n >= (std::int64_t(1) << (lead + 1 + ren)))) continue;
        ASSERT_EQ((x * r) & mod, (u128(1) << (s2 - 1)) + (u128(j) << up));  // as made
        interp_detail::SimdBaryLanes lanes;
        for (int k = 0; k < 8; ++k) {
          lanes.sum[k] = sum;
          lanes.n1[k] = n;
          lanes.n2[k] = 0;
        }
        lanes.count = 8;
        interp_detail::simd_bary_lambdas(widths, ip.reciprocal().table().data(), lanes);
        const auto want = ip.barycentrics_from_edges({sum - n, n, 0}, {1, 1, 1}, st);
        const std::int64_t l1 = lanes.l1[0], l2 = l1 + lanes.l2[0] > one ? one - l1 : lanes.l2[0];
        ASSERT_EQ((std::array<std::int64_t, 3>{one - l1 - l2, l1, l2}), want)
            << "sum " << sum << " n " << n;
        ++made;
        break;
      }
    }
  }
  std::cout << "[vector lanes] " << made << " products whose low word alone decides the rounding\n";
  EXPECT_GT(made, 1000u);
}

// Sums of 2^63 and more (perspective sums of large triangles with a wide 1/w range: the
// textured floors of the gallery) go into the lanes narrowed by a shift
// (interp_detail::narrow_wide_sums), and the lanes the kernel reports near a rounding's half
// point again through the scalar path. Interpolator::sums_barycentrics() against the general
// datapath (barycentrics_from_edges, 128 bits) over random wide sums and three kinds made so that
// a wrong narrowing shows: n_i just above a rounding's half point, n_i * r = B for B = (j + 1/2)
// 2^s rounded up to a multiple of r with bits below the shift (the narrowed product lies below
// B: without the second pass it rounds down where the exact one rounds up); n_i whose narrowed
// product is exactly on a half point with bits below the shift; sums whose rounding
// to M + 1 bits is a tie but for their shifted-out bits (without the sticky bit m rounds to
// even); n_i at and above 2^(lead+1) (helper pixels, the scalar path).
TEST(VectorLanes, WideSumsEqualTheGeneralDatapath) {
  if (!interp_detail::simd_bary_cpu()) GTEST_SKIP() << "this CPU has no AVX-512 F/DQ/CD";
  Rng rng(test_seed(2026));
  std::uint64_t samples = 0, crossings = 0, narrowed_ties = 0, sticky = 0, scalar_n = 0;
  for (const Widths& w : kVectorWidths) {
    SCOPED_TRACE(name(w));
    const Interpolator ip = make_interpolator(precision(w));
    if (!ip.vector_barycentrics()) GTEST_SKIP() << "FXR_SCALAR is set";
    const int max_lead = std::min(120, 126 - w.R);  // n r below 2^127 in the general datapath
    for (int round = 0; round < 300; ++round) {
      constexpr int kCount = 150;  // more than one batch of lanes
      i128 n1[kCount], n2[kCount], sum[kCount];
      for (int j = 0; j < kCount; ++j) {
        const int lead = int(uniform(rng, 63, max_lead)), k = lead - 62;
        const u128 top = u128(1) << lead;
        auto below = [&](int bits) {  // in [1, 2^bits): bits below the shift, some set
          return u128(uniform(rng, 1, (std::int64_t(1) << std::min(bits, 62)) - 1));
        };
        u128 s = top | (u128(std::uint64_t(rng())) << 64 | rng()) % top;
        const int kind = int(uniform(rng, 0, 6));
        if (kind == 1) {
          // The sum's rounding at bit lead - M a tie but for bits below k: m even, then half,
          // then 0 < d < 2^k. Without the sticky bit it rounds down, exactly it rounds up.
          const int sh = lead - w.M;  // >= k + 1 (M <= 61)
          const u128 m = (s >> sh) & ~u128(1);
          s = (m << sh) | (u128(1) << (sh - 1)) | below(k);
          if ((s & ((u128(1) << k) - 1)) != 0) ++sticky;
        }
        sum[j] = i128(s);
        auto random_wide_n = [&]() -> i128 {
          switch (uniform(rng, 0, 6)) {
            case 0:
              return 0;
            case 1:
              return i128(s);
            case 2:
              return -i128(uniform(rng, 1, std::int64_t(1) << 62));
            case 3:  // at or above 2^(lead+1): the scalar path
              ++scalar_n;
              return i128(u128(2) << lead) + i128(uniform(rng, 0, 5));
            default:
              return i128(((u128(std::uint64_t(rng())) << 64) | rng()) % (s + 1));
          }
        };
        n1[j] = random_wide_n();
        n2[j] = random_wide_n();
        if (kind == 2) {
          // n_1 r just above a half point B = (i + 1/2) 2^s: n_1 = ceil(B / r), with bits below
          // k, so that floor(n_1 / 2^k) 2^k r < B <= n_1 r.
          int ren = 0;
          const u128 m = recip_input_wide(s, w.M, ren);
          const u128 r = ip.reciprocal()(std::uint64_t(m));
          const int sh = w.R + lead + ren - w.BF;  // the lambda's rounding shift s
          const u128 span = (u128(s) * r) >> sh;   // lambda_1 * 2^BF at n_1 = sum: about one
          if (span < 2) continue;
          const u128 i = u128(uniform(rng, 0, std::int64_t(std::min<u128>(span - 1, 1u << 30))));
          const u128 B = (i << sh) + (u128(1) << (sh - 1));
          const u128 n = (B + r - 1) / r;
          if ((n & ((u128(1) << k) - 1)) == 0 || n > s) continue;
          n1[j] = i128(n);
          n2[j] = 0;
          // The narrowed product below the half point, the exact one at or above it.
          const u128 h = (n >> k) << k;
          if ((h * r) >> (sh - 1) != (n * r) >> (sh - 1)) ++crossings;
        } else if (kind == 3) {
          // The narrowed product h r exactly on a half point (h = 2^(s2-1) r^-1 mod 2^s2, r odd,
          // s2 = s - k), n_1 = h 2^k + d with 0 < d < 2^k: the narrowed lambda is a tie (to
          // even), the exact one above it.
          int ren = 0;
          const u128 m = recip_input_wide(s, w.M, ren);
          const u128 r = ip.reciprocal()(std::uint64_t(m));
          const int s2 = w.R + 62 + ren - w.BF;
          if (!(r & 1) || s2 > 126) continue;
          u128 inv = r;  // r^-1 mod 2^128 (Newton's iteration, exact for odd r)
          for (int it = 0; it < 7; ++it)
            inv *= 2 - r * inv;
          const u128 h = ((u128(1) << (s2 - 1)) * inv) & ((u128(1) << s2) - 1);
          const u128 n = (h << k) | below(k);
          if ((h >> 63) != 0 || n > s) continue;
          n1[j] = i128(n);
          n2[j] = 0;
          ++narrowed_ties;
        }
      }
      std::array<std::int64_t, 3> got[kCount];
      InterpStats st;
      ip.sums_barycentrics(n1, n2, sum, kCount, got, st);
      EXPECT_EQ(st.fragments, std::uint64_t(kCount));
      EXPECT_EQ(st.reciprocals, std::uint64_t(kCount));
      InterpStats ref;
      for (int j = 0; j < kCount; ++j) {
        const auto want =
            ip.barycentrics_from_edges({sum[j] - n1[j] - n2[j], n1[j], n2[j]}, {1, 1, 1}, ref);
        ASSERT_EQ(got[j], want) << "sum " << std::uint64_t(u128(sum[j]) >> 64) << ":"
                                << std::uint64_t(sum[j]) << " lead "
                                << bit_length(u128(sum[j])) - 1;
        ++samples;
      }
    }
  }
  std::cout << "[vector lanes] " << samples << " wide-sum samples equal to the general datapath; "
            << crossings << " made across a half point below the shift, " << narrowed_ties
            << " whose narrowed product is a tie, " << sticky
            << " sums rounded by their shifted-out bits, " << scalar_n
            << " n_i at or above 2^(lead+1)\n";
  EXPECT_GT(crossings, 1000u);
  EXPECT_GT(narrowed_ties, 20u);
  EXPECT_GT(sticky, 1000u);
  EXPECT_GT(scalar_n, 1000u);
}

// Interpolator::blend() of every channel in vector lanes against attributes(), the 128-bit sum of
// l_i a_i that shares none of the blend's form (a0 2^BF + l1 (a1 - a0) + l2 (a2 - a0) in 64-bit
// two's complement): 0 to 16 channels, attributes over the whole int32 range and small ones,
// barycentrics at the corners, on the edges and inside, BF 4 to 30 (the key's range).
TEST(VectorLanes, AttributeBlendEqualsTheWideSum) {
  if (!interp_detail::simd_bary_cpu()) GTEST_SKIP() << "this CPU has no AVX-512 F/DQ/CD";
  Rng rng(test_seed(2026));
  std::uint64_t channels = 0;
  for (const int BF : {4, 5, 12, 16, 24, 30}) {
    SCOPED_TRACE("BF" + std::to_string(BF));
    PrecisionConfig pc;
    pc.bary_frac_bits = BF;
    const Interpolator ip = make_interpolator(pc);
    const std::int64_t one = std::int64_t(1) << BF;
    for (int round = 0; round < 2000; ++round) {
      SetupTriangle tri;
      tri.num_attributes = int(uniform(rng, 0, kMaxAttributes));
      const bool full_range = round % 2 == 0;
      for (int c = 0; c < tri.num_attributes; ++c)
        for (int i = 0; i < 3; ++i)
          tri.attr[std::size_t(i)][std::size_t(c)] =
              std::int32_t(full_range ? uniform(rng, std::numeric_limits<std::int32_t>::min(),
                                                std::numeric_limits<std::int32_t>::max())
                                      : uniform(rng, -300, 300));
      const AttrBlend ab = ip.attr_blend(tri);
      const int kind = int(uniform(rng, 0, 6));
      const std::int64_t l1 = kind == 0 ? 0 : kind == 1 ? one : uniform(rng, 0, one);
      const std::int64_t l2 = kind == 2 ? one - l1 : uniform(rng, 0, one - l1);
      const std::array<std::int64_t, 3> bary{one - l1 - l2, l1, l2};
      std::array<std::int32_t, kMaxAttributes> got{}, want{};
      got.fill(-7);
      ip.blend(ab, bary, got);
      ip.attributes(tri, bary, want);
      ASSERT_EQ(got, want) << "round " << round << ", " << tri.num_attributes << " channels";
      channels += std::uint64_t(tri.num_attributes);
    }
  }
  std::cout << "[vector lanes] " << channels << " attribute channels equal to the 128-bit sum\n";
}

// The colour kernel against blend<4>() and pack_rgba8(), per BF and AF: attributes over the
// whole int32 range and within [0, 1] (where the colours are not all clamped), lambdas at 0, at
// one and random with l1 + l2 <= one.
TEST(VectorLanes, ColoursEqualTheScalarBlendAndPack) {
  if (!interp_detail::simd_bary_cpu()) GTEST_SKIP() << "this CPU has no AVX-512 F/DQ/CD";
  Rng rng(test_seed(2026));
  std::uint64_t pixels = 0, mid = 0;  // mid: a channel strictly between 0 and 255
  for (const int BF : {4, 12, 16, 24, 30}) {
    for (const int AF : {4, 8, 16}) {
      SCOPED_TRACE("BF" + std::to_string(BF) + " AF" + std::to_string(AF));
      PrecisionConfig pc;
      pc.bary_frac_bits = BF;
      pc.attr_frac_bits = AF;
      const Interpolator ip = make_interpolator(pc);
      const std::int64_t one = std::int64_t(1) << BF;
      for (int round = 0; round < 200; ++round) {
        AttrBlend ab;
        ab.count = 4;
        const bool full_range = round % 2 == 0;
        for (int c = 0; c < 4; ++c) {
          std::int64_t a[3];
          for (std::int64_t& v : a)
            v = full_range ? uniform(rng, std::numeric_limits<std::int32_t>::min(),
                                     std::numeric_limits<std::int32_t>::max())
                           : uniform(rng, -8, (std::int64_t(1) << AF) + 8);
          ab.base[std::size_t(c)] = std::uint64_t(a[0]) << BF;  // Interpolator::attr_blend
          ab.d1[std::size_t(c)] = std::uint64_t(a[1] - a[0]);
          ab.d2[std::size_t(c)] = std::uint64_t(a[2] - a[0]);
        }
        const int count = int(uniform(rng, 1, 64));
        alignas(64) std::int64_t l1[64], l2[64];
        for (int j = 0; j < 64; ++j) {
          const int kind = int(uniform(rng, 0, 6));
          l1[j] = kind == 0 ? 0 : kind == 1 ? one : uniform(rng, 0, one);
          l2[j] = kind == 2 ? one - l1[j] : uniform(rng, 0, one - l1[j]);
        }
        alignas(64) std::uint32_t px[64];
        interp_detail::simd_blend_rgba8(ab.base.data(), ab.d1.data(), ab.d2.data(), BF, AF, l1, l2,
                                        count, px);
        for (int j = 0; j < count; ++j) {
          std::array<std::int32_t, 4> c4;
          ip.blend<4>(ab, {one - l1[j] - l2[j], l1[j], l2[j]}, c4);
          const std::array<std::uint8_t, 4> want = pack_rgba8(c4, AF);
          for (int c = 0; c < 4; ++c) {
            const std::uint8_t got = std::uint8_t(px[j] >> (8 * c));
            ASSERT_EQ(got, want[std::size_t(c)]) << "pixel " << j << " channel " << c;
            mid += got > 0 && got < 255 ? 1 : 0;
          }
          ++pixels;
        }
      }
    }
  }
  std::cout << "[vector lanes] " << pixels << " colours equal to blend<4> + pack_rgba8, " << mid
            << " channels strictly inside (0, 255)\n";
  EXPECT_GT(mid, 10000u);
}

}  // namespace
}  // namespace fxr::test
