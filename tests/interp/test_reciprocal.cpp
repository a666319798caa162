// Reciprocal unit (docs/interp.md, "Reciprocal unit"): exhaustive over every input of small
// configurations against the exact rational 1/m, hand-derived values, the seed table, the
// default configuration exhaustively, and the refused configurations.
#include <gtest/gtest.h>

#include <cstdio>
#include <iostream>
#include <random>

#include "fxr/common/precision.hpp"
#include "fxr/interp/reciprocal.hpp"
#include "interp/recip_bound.hpp"

namespace fxr::test {
namespace {

using i128 = __int128;

// Worst |r - 2^R / m| in output ulps over every input, as the exact rational num / den
// (num = |r * m_raw - 2^(R+M)|, den = m_raw), and whether every r lies in [2^(R-1), 2^R].
struct Sweep {
  i128 num = 0, den = 1;
  bool in_range = true;
  double ulps() const { return double(num) / double(den); }
};

Sweep sweep(const Reciprocal& rc) {
  const RecipConfig& c = rc.config();
  const int M = c.input_bits, R = c.output_bits;
  Sweep s;
  const i128 target = i128(1) << (R + M);
  for (std::uint64_t m = std::uint64_t(1) << M; m < (std::uint64_t(2) << M); ++m) {
    const std::uint64_t r = rc(m);
    if (r < (std::uint64_t(1) << (R - 1)) || r > (std::uint64_t(1) << R)) s.in_range = false;
    i128 e = i128(r) * i128(m) - target;
    if (e < 0) e = -e;
    if (e * s.den > s.num * i128(m)) {  // e / m > num / den, exactly
      s.num = e;
      s.den = i128(m);
    }
  }
  return s;
}

TEST(Reciprocal, HandDerivedValues) {
  // M=4, T=2, R=8 (W=10). m = 1.0: seed 2^13 / 9 = 910.2 -> 910; k=0: 910 / 4 = 227.5, a tie,
  // even 228. k=1: p = 16 * 910 / 16 = 910, t = 2048 - 910 = 1138, r = 910 * 1138 / 1024 =
  // 1011.3 -> 1011, output 1011 / 4 = 252.75 -> 253.
  Reciprocal k0({4, 2, 0, 8}), k1({4, 2, 1, 8});
  EXPECT_EQ(k0.table()[0], 910u);
  EXPECT_EQ(k0(16), 228u);
  EXPECT_EQ(k1(16), 253u);
  // m = 1.9375 (31/16): index 3, seed 2^13 / 15 = 546.13 -> 546; k=0 output 546/4 = 136.5 ->
  // even 136.
  EXPECT_EQ(k0.table()[3], 546u);
  EXPECT_EQ(k0(31), 136u);
}

TEST(Reciprocal, SeedTableIsNearestToTheMidpointReciprocal) {
  for (int T : {1, 4, 8, 12, 16}) {
    for (int R : {8, 24, 40}) {
      Reciprocal rc({std::max(T, 16), T, 1, R});
      const int W = rc.working_bits();
      ASSERT_EQ(rc.table().size(), std::size_t(1) << T);
      for (std::size_t i = 0; i < rc.table().size(); ++i) {
        // |entry * den - 2^(W+T+1)| <= den / 2 with den = 2^(T+1) + 2i + 1.
        const i128 den = (i128(1) << (T + 1)) + 2 * i128(i) + 1;
        i128 d = i128(rc.table()[i]) * den - (i128(1) << (W + T + 1));
        if (d < 0) d = -d;
        ASSERT_LE(2 * d, den) << "T " << T << " i " << i;
      }
    }
  }
}

// Every input of every configuration with M in {8, 11, 14}, T in 2..8, k in 0..2, R in 8..16,
// against the exact 1/m; the measured worst error is printed beside the proven bound.
TEST(Reciprocal, ExhaustiveSmallConfigsWithinTheBound) {
  std::cout << "[recip] max |r - 1/m| in output ulps, exhaustive (bound in brackets)\n";
  for (int M : {8, 11, 14}) {
    for (int k = 0; k <= 2; ++k) {
      for (int T = 2; T <= 8; ++T) {
        char line[512];
        int pos = std::snprintf(line, sizeof line, "[recip] M=%2d k=%d T=%d:", M, k, T);
        for (int R = 8; R <= 16; ++R) {
          const Reciprocal rc({M, T, k, R});
          const Sweep s = sweep(rc);
          const double bound = recip_bound_ulps(T, k, R);
          EXPECT_TRUE(s.in_range) << "M " << M << " T " << T << " k " << k << " R " << R;
          EXPECT_LE(s.ulps(), bound) << "M " << M << " T " << T << " k " << k << " R " << R;
          pos +=
              std::snprintf(line + pos, sizeof line - pos, " R%d %.3g [%.3g]", R, s.ulps(), bound);
        }
        std::cout << line << "\n";
      }
    }
  }
}

// The default configuration (M=24, T=8, k=1, R=24) over all 2^24 inputs, and two others near it.
TEST(Reciprocal, DefaultConfigExhaustive) {
  for (RecipConfig c :
       {RecipConfig{24, 8, 1, 24}, RecipConfig{24, 8, 2, 24}, RecipConfig{20, 10, 1, 20}}) {
    const Reciprocal rc(c);
    const Sweep s = sweep(rc);
    const double bound = recip_bound_ulps(c.table_bits, c.iterations, c.output_bits);
    std::cout << "[recip] M=" << c.input_bits << " T=" << c.table_bits << " k=" << c.iterations
              << " R=" << c.output_bits << ": max error " << s.ulps() << " ulp (bound " << bound
              << ")\n";
    EXPECT_TRUE(s.in_range);
    EXPECT_LE(s.ulps(), bound);
  }
}

// The 64-bit datapath of operator() (each product and sum overflow-checked, falling back to 128
// bits) equals the 128-bit one: over every input of small configurations, and over random
// inputs of wide ones, up to M = R = 40 with k = 4 (W = 42: m * r needs 84 bits, so those take
// the fallback).
TEST(Reciprocal, SixtyFourBitPathEqualsTheWideOne) {
  for (int M : {8, 12})
    for (int k = 0; k <= 4; ++k)
      for (int T : {1, 4, 8}) {
        const Reciprocal rc({M, T, k, M});
        for (std::uint64_t m = std::uint64_t(1) << M; m < (std::uint64_t(2) << M); ++m)
          ASSERT_EQ(rc(m), rc.wide(m)) << "M " << M << " T " << T << " k " << k << " m " << m;
      }
  std::mt19937_64 rng(77);
  for (const RecipConfig c :
       {RecipConfig{24, 8, 1, 24}, RecipConfig{24, 8, 3, 24}, RecipConfig{30, 12, 2, 30},
        RecipConfig{40, 16, 4, 40}, RecipConfig{40, 8, 1, 20}, RecipConfig{16, 16, 0, 40}}) {
    const Reciprocal rc(c);
    const std::uint64_t one = std::uint64_t(1) << c.input_bits;
    for (int n = 0; n < 20000; ++n) {
      const std::uint64_t m = n < 2 ? one + (n ? one - 1 : 0) : one + rng() % one;
      ASSERT_EQ(rc(m), rc.wide(m)) << "M " << c.input_bits << " R " << c.output_bits << " m " << m;
    }
  }
}

// The bound behind proven64(): every iterate r in [0, 2^W + 1], 2 - m r never negative, so that
// m * r < 2^(M+W+2) and r * (2 - m r) < 2^(2W+2). Checked on the iteration re-done in 128 bits
// (the intermediates the 64-bit path forms unchecked) over every input of small configurations
// and random inputs of the widest proven ones (M = 30, R = 28: M + W + 2 = 2W + 2 = 62, the
// limit), with the worst seeds (T = 1) among them; one bit more in M or R leaves the proven path.
TEST(Reciprocal, ProvenSixtyFourBitBound) {
  struct Peaks {
    i128 r = 0, mr = 0, q = 0, r_min = 0, two_minus_p_min = 0;
  };
  auto run = [](const Reciprocal& rc, std::uint64_t m_raw, Peaks& pk) {
    const RecipConfig& c = rc.config();
    const int M = c.input_bits, T = c.table_bits, W = rc.working_bits();
    const i128 m = i128(m_raw), two = i128(2) << W;
    i128 r = rc.table()[std::size_t((m_raw >> (M - T)) & ((std::uint64_t(1) << T) - 1))];
    auto rne = [](i128 v, int sh) {
      return (v + ((i128(1) << (sh - 1)) - 1) + ((v >> sh) & 1)) >> sh;
    };
    for (int it = 0; it < c.iterations; ++it) {
      const i128 mr = m * r, p = rne(mr, M), q = r * (two - p);
      pk.mr = std::max(pk.mr, mr);
      pk.q = std::max(pk.q, q);
      pk.two_minus_p_min = std::min(pk.two_minus_p_min, two - p);
      r = rne(q, W);
      pk.r = std::max(pk.r, r);
      pk.r_min = std::min(pk.r_min, r);
    }
  };
  auto check = [](const Reciprocal& rc, const Peaks& pk) {
    const RecipConfig& c = rc.config();
    const int M = c.input_bits, W = rc.working_bits();
    EXPECT_LE(pk.r, (i128(1) << W) + 1) << "M " << M << " T " << c.table_bits;
    EXPECT_GE(pk.r_min, 0);
    EXPECT_GE(pk.two_minus_p_min, 0);
    EXPECT_LT(pk.mr, i128(1) << (M + W + 2));
    EXPECT_LT(pk.q, i128(1) << (2 * W + 2));
  };
  for (int M : {8, 12})
    for (int R : {4, M, 2 * M})
      for (int T = 1; T <= M; T += 3)
        for (int k = 1; k <= 4; ++k) {
          const Reciprocal rc({M, T, k, R});
          ASSERT_TRUE(rc.proven64());
          Peaks pk{0, 0, 0, i128(1) << 100, i128(1) << 100};
          for (std::uint64_t m = std::uint64_t(1) << M; m < (std::uint64_t(2) << M); ++m) {
            run(rc, m, pk);
            ASSERT_EQ(rc(m), rc.wide(m)) << "M " << M << " T " << T << " k " << k << " m " << m;
          }
          check(rc, pk);
        }
  std::mt19937_64 rng(2027);
  for (int T : {1, 2, 8, 16}) {
    const Reciprocal rc({30, T, 4, 28});
    ASSERT_TRUE(rc.proven64());
    Peaks pk{0, 0, 0, i128(1) << 100, i128(1) << 100};
    const std::uint64_t one = std::uint64_t(1) << 30;
    for (int n = 0; n < 50000; ++n) {
      // Both ends of each seed interval (where the seed's error peaks), then random inputs.
      const std::uint64_t idx = rng() % (std::uint64_t(1) << T), w = one >> T;
      const std::uint64_t m = n % 3 == 0   ? one + idx * w
                              : n % 3 == 1 ? one + (idx + 1) * w - 1
                                           : one + rng() % one;
      run(rc, m, pk);
      ASSERT_EQ(rc(m), rc.wide(m)) << "T " << T << " m " << m;
    }
    check(rc, pk);
  }
  EXPECT_FALSE(Reciprocal({31, 8, 1, 28}).proven64());  // M + W + 2 = 63
  EXPECT_FALSE(Reciprocal({30, 8, 1, 29}).proven64());  // 2W + 2 = 64
}

TEST(Reciprocal, EndpointsAndRange) {
  const Reciprocal rc({24, 8, 2, 24});
  EXPECT_EQ(rc(std::uint64_t(1) << 24), std::uint64_t(1) << 24);        // 1/1 = 1
  EXPECT_EQ(rc((std::uint64_t(2) << 24) - 1), std::uint64_t(1) << 23);  // 1/(2 - 2^-24) ~ 1/2
}

TEST(Reciprocal, RefusesOutOfRangeConfigs) {
  EXPECT_THROW(Reciprocal({24, 0, 1, 24}), ConfigError);
  EXPECT_THROW(Reciprocal({8, 9, 1, 24}), ConfigError);   // T > M
  EXPECT_THROW(Reciprocal({24, 8, 5, 24}), ConfigError);  // k > 4
  EXPECT_THROW(Reciprocal({41, 8, 1, 24}), ConfigError);
  EXPECT_THROW(Reciprocal({24, 8, 1, 41}), ConfigError);
  try {
    Reciprocal({24, 17, 1, 24});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "precision.recip_table_bits");
  }
}

}  // namespace
}  // namespace fxr::test
