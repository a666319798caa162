// Boundary and random tests of conversions into wide formats (16, 24, 32, 48, 64 bits) against
// the exact oracle (oracle.hpp): min, max, one LSB and half an LSB either side, just outside,
// far outside, in every quantization and overflow mode, through both the runtime Format and
// the Fixed template; then random formats and values with a printed seed (FXR_SEED replays).
#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>
#include <vector>

#include "fixedpoint/fixed.hpp"
#include "fixedpoint/oracle.hpp"

namespace {

using fxp::Fixed;
using fxp::i128;
using fxp::Overflow;
using fxp::Quant;

constexpr int kExtra = 3;  // source fraction bits below the target LSB

// Source raws (at frac F + kExtra) around the edges of (W, S): lo, hi, +-1 and +-4 source units
// (a half LSB), +-8 (one LSB), and far outside.
std::vector<i128> edge_values(int w, bool s) {
  const oracle::Range r = oracle::range(w, s);
  const i128 lsb = oracle::pow2(kExtra), half = lsb / 2;
  const i128 lo = r.lo * lsb, hi = r.hi * lsb;
  std::vector<i128> v;
  for (i128 base : {lo, hi, i128(0)}) {
    for (i128 d : {i128(0), i128(1), half - 1, half, half + 1, lsb - 1, lsb, lsb + 1, 2 * lsb}) {
      v.push_back(base + d);
      v.push_back(base - d);
    }
  }
  for (i128 far : {oracle::pow2(100), 5 * r.modulus * lsb + 3, r.modulus * lsb}) {
    v.push_back(far);
    v.push_back(-far);
  }
  return v;
}

std::optional<i128> try_convert(const fxp::Format& f, i128 raw, int from_frac) {
  try {
    return f.convert(raw, from_frac);
  } catch (const fxp::OverflowError&) {
    return std::nullopt;
  }
}

TEST(Boundary, WideFormatsEveryModeRuntime) {
  std::uint64_t cases = 0;
  for (int w : {16, 24, 32, 48, 64}) {
    for (bool s : {false, true}) {
      for (int f : {0, w / 2, w, -5, w + 7}) {
        for (i128 raw : edge_values(w, s)) {
          for (Quant q : oracle::kQuants) {
            for (Overflow o : oracle::kOverflows) {
              const fxp::Format fmt{w, f, s, q, o};
              EXPECT_EQ(try_convert(fmt, raw, f + kExtra),
                        oracle::convert(raw, f + kExtra, w, f, s, q, o))
                  << fmt.str() << " from raw " << oracle::str(raw);
              ++cases;
            }
          }
        }
      }
    }
  }
  std::cout << "[ cases    ] boundary conversions (runtime Format): " << cases << "\n";
}

template <class T>
std::optional<i128> try_fixed(i128 raw) {
  using Src = Fixed<100, T::frac + kExtra, true>;
  try {
    return i128(T(Src::from_raw(raw)).raw());
  } catch (const fxp::OverflowError&) {
    return std::nullopt;
  }
}

template <int W, int F, bool S, Quant Q, Overflow O>
void check_fixed(std::uint64_t& cases) {
  using T = Fixed<W, F, S, Q, O>;
  for (i128 raw : edge_values(W, S)) {
    if (!fxp::fits(raw, 100, true)) continue;  // the 100-bit source holds all but 2^100
    EXPECT_EQ(try_fixed<T>(raw), oracle::convert(raw, F + kExtra, W, F, S, Q, O))
        << T::format().str() << " from raw " << oracle::str(raw);
    ++cases;
  }
}

template <int W, int F, bool S, Quant Q>
void check_fixed_q(std::uint64_t& cases) {
  check_fixed<W, F, S, Q, Overflow::Wrap>(cases);
  check_fixed<W, F, S, Q, Overflow::Sat>(cases);
  check_fixed<W, F, S, Q, Overflow::SatSym>(cases);
  check_fixed<W, F, S, Q, Overflow::Checked>(cases);
}

template <int W, int F, bool S>
void check_fixed_format(std::uint64_t& cases) {
  check_fixed_q<W, F, S, Quant::Trn>(cases);
  check_fixed_q<W, F, S, Quant::TrnZero>(cases);
  check_fixed_q<W, F, S, Quant::Rnd>(cases);
  check_fixed_q<W, F, S, Quant::RndZero>(cases);
  check_fixed_q<W, F, S, Quant::RndMinInf>(cases);
  check_fixed_q<W, F, S, Quant::RndInf>(cases);
  check_fixed_q<W, F, S, Quant::RndConv>(cases);
}

TEST(Boundary, WideFormatsEveryModeFixed) {
  std::uint64_t cases = 0;
  check_fixed_format<16, 8, true>(cases);
  check_fixed_format<24, 0, false>(cases);
  check_fixed_format<32, 16, true>(cases);
  check_fixed_format<48, -5, false>(cases);
  check_fixed_format<64, 32, true>(cases);
  check_fixed_format<64, 71, false>(cases);
  std::cout << "[ cases    ] boundary conversions (Fixed): " << cases << "\n";
}

TEST(Boundary, Fixed64MinMaxAndLsb) {
  // Hand-derived: s63.0 and u64.0 limits, one LSB in and out.
  using S = Fixed<64, 0, true, Quant::Trn, Overflow::Sat>;
  using U = Fixed<64, 0, false, Quant::Trn, Overflow::Sat>;
  using Wide = Fixed<80, 0, true>;
  const i128 two63 = oracle::pow2(63), two64 = oracle::pow2(64);
  EXPECT_EQ(S(Wide::from_raw(two63 - 1)).raw(), INT64_MAX);
  EXPECT_EQ(S(Wide::from_raw(two63)).raw(), INT64_MAX);
  EXPECT_EQ(S(Wide::from_raw(-two63)).raw(), INT64_MIN);
  EXPECT_EQ(S(Wide::from_raw(-two63 - 1)).raw(), INT64_MIN);
  EXPECT_EQ(U(Wide::from_raw(two64 - 1)).raw(), two64 - 1);
  EXPECT_EQ(U(Wide::from_raw(two64)).raw(), two64 - 1);
  EXPECT_EQ(U(Wide::from_raw(-1)).raw(), 0);
  using SW = Fixed<64, 0, true, Quant::Trn, Overflow::Wrap>;
  EXPECT_EQ(SW(Wide::from_raw(two63)).raw(), INT64_MIN);
  EXPECT_EQ(SW(Wide::from_raw(-two63 - 1)).raw(), INT64_MAX);
  using SC = Fixed<64, 0, true, Quant::Trn, Overflow::Checked>;
  EXPECT_THROW(SC(Wide::from_raw(two63)), fxp::OverflowError);
  EXPECT_EQ(SC(Wide::from_raw(-two63)).raw(), INT64_MIN);
}

TEST(Random, WideFormatsAgainstOracle) {
  oracle::Rng rng{oracle::test_seed("Random.WideFormatsAgainstOracle", 20240611)};
  std::uint64_t cases = 0, failures = 0;
  for (int i = 0; i < 200000; ++i) {
    const int w = rng.uniform(1, 64);
    const bool s = rng.next() & 1;
    const int f = rng.uniform(-20, 80);
    const Quant q = oracle::kQuants[rng.uniform(0, 6)];
    const Overflow o = oracle::kOverflows[rng.uniform(0, 3)];
    const int from_frac = f + rng.uniform(-20, 30);
    // A raw value of random length (up to 99 bits, so that the oracle's scaling by up to 2^20
    // stays below its 2^120 limit), random sign.
    const int bits = rng.uniform(0, 99);
    const fxp::u128 r128 = fxp::u128(rng.next()) << 64 | rng.next();
    i128 raw = static_cast<i128>(r128 & fxp::u128(oracle::pow2(bits) - 1));
    if (rng.next() & 1) raw = -raw;
    const fxp::Format fmt{w, f, s, q, o};
    const std::optional<i128> got = try_convert(fmt, raw, from_frac);
    const std::optional<i128> want = oracle::convert(raw, from_frac, w, f, s, q, o);
    ++cases;
    if (got != want && failures++ < 10) {
      ADD_FAILURE() << fmt.str() << " (" << w << " bits) from raw " << oracle::str(raw) << " * 2^-"
                    << from_frac << ": got " << (got ? oracle::str(*got) : "OverflowError")
                    << ", want " << (want ? oracle::str(*want) : "OverflowError");
    }
  }
  std::cout << "[ cases    ] random wide conversions: " << cases << "\n";
  EXPECT_EQ(failures, 0u);
}

TEST(Boundary, RoundShiftPast127Bits) {
  // Hand-derived: for s >= 128, |v / 2^s| <= 1/2 with the tie only at v = -2^127, s = 128.
  const i128 min = -oracle::pow2(126) * 2, max = -(min + 1);
  const i128 h = oracle::pow2(126);
  struct Case {
    i128 v;
    int s;
    i128 want[7];  // Trn, TrnZero, Rnd, RndZero, RndMinInf, RndInf, RndConv
  };
  const Case cases[] = {
      {min, 128, {-1, 0, 0, 0, -1, -1, 0}},      // exactly -1/2
      {min + 1, 128, {-1, 0, 0, 0, 0, 0, 0}},    // just above -1/2
      {max, 128, {0, 0, 0, 0, 0, 0, 0}},         // just below 1/2
      {min, 200, {-1, 0, 0, 0, 0, 0, 0}},        // -2^-73
      {1, 1000, {0, 0, 0, 0, 0, 0, 0}},          // 2^-1000
      {-1, 1000, {-1, 0, 0, 0, 0, 0, 0}},        // -2^-1000
      {h, 127, {0, 0, 1, 0, 0, 1, 0}},           // exactly 1/2
      {-h, 127, {-1, 0, 0, 0, -1, -1, 0}},       // exactly -1/2
      {h + 1, 127, {0, 0, 1, 1, 1, 1, 1}},       // just above 1/2
      {min, 127, {-1, -1, -1, -1, -1, -1, -1}},  // exactly -1
      {max, 127, {0, 0, 1, 1, 1, 1, 1}},         // just below 1
  };
  for (const Case& c : cases) {
    for (int k = 0; k < 7; ++k) {
      EXPECT_EQ(fxp::round_shift(c.v, c.s, oracle::kQuants[k]), c.want[k])
          << oracle::str(c.v) << " / 2^" << c.s << " " << fxp::name(oracle::kQuants[k]);
    }
  }
}

TEST(Boundary, DivRoundLargeDivisor) {
  // d = 2^127 - 1: 2 * rem overflows a naive comparison. Hand-derived: 2^126 / d is just above
  // 1/2, (2^126 - 1) / d just below.
  const i128 d = oracle::pow2(126) - 1 + oracle::pow2(126);
  const i128 h = oracle::pow2(126);
  for (Quant q : oracle::kQuants) {
    const bool rounds = q != Quant::Trn && q != Quant::TrnZero;
    EXPECT_EQ(fxp::div_round(h, d, q), rounds ? 1 : 0) << fxp::name(q);
    EXPECT_EQ(fxp::div_round(h - 1, d, q), 0) << fxp::name(q);
    EXPECT_EQ(fxp::div_round(-h, d, q), q == Quant::Trn ? -1 : (rounds ? -1 : 0)) << fxp::name(q);
  }
  // An exact tie with a large even divisor: 2^125 / 2^126 = 1/2.
  EXPECT_EQ(fxp::div_round(oracle::pow2(125), h, Quant::RndConv), 0);
  EXPECT_EQ(fxp::div_round(oracle::pow2(125), h, Quant::Rnd), 1);
  EXPECT_EQ(fxp::div_round(-oracle::pow2(125), h, Quant::RndInf), -1);
}

// div_round's two datapaths meet where n or d leaves 64 bits (core.hpp): every mode, every
// sign, on numerators and divisors at and next to +-2^63 (inside, on and past the edge: a
// 64-bit division, or the 128-bit one), with small, tie-making and random partners, against
// the oracle (which takes d > 0: n / d = (-n) / (-d)).
TEST(Boundary, DivRoundAtTheSixtyFourBitEdge) {
  const i128 e = oracle::pow2(63);
  std::vector<i128> ns{0, 1, 2, 3, 5, 7, 1000003, oracle::pow2(62), oracle::pow2(62) + 1};
  for (i128 k = -3; k <= 3; ++k)
    ns.push_back(e + k);
  std::uint64_t state = 0x9e3779b97f4a7c15u;
  for (int k = 0; k < 24; ++k) {
    state = state * 6364136223846793005u + 1442695040888963407u;
    ns.push_back(i128(state >> (k % 40)));
  }
  const std::size_t half = ns.size();
  for (std::size_t i = 0; i < half; ++i)
    ns.push_back(-ns[i]);
  std::vector<i128> ds{1, 2, 3, 4, 7, 10, 65536, 1000003, oracle::pow2(32) + 1, oracle::pow2(62)};
  for (i128 k = -2; k <= 2; ++k)
    ds.push_back(e + k);
  const std::size_t dn = ds.size();
  for (std::size_t i = 0; i < dn; ++i)
    ds.push_back(-ds[i]);
  std::size_t cases = 0, wide = 0;
  for (Quant q : oracle::kQuants) {
    for (const i128 n : ns) {
      for (const i128 d : ds) {
        const i128 want = d > 0 ? oracle::round_div(n, d, q) : oracle::round_div(-n, -d, q);
        ASSERT_EQ(fxp::div_round(n, d, q), want)
            << oracle::str(n) << " / " << oracle::str(d) << " " << fxp::name(q);
        // Ties: n = (2m + 1) d / 2 for even d, where the modes part.
        if (d % 2 == 0 && oracle::abs128(n) < oracle::pow2(60) && oracle::abs128(d) < e) {
          const i128 t = (2 * n + 1) * (d / 2);
          const i128 tw = d > 0 ? oracle::round_div(t, d, q) : oracle::round_div(-t, -d, q);
          ASSERT_EQ(fxp::div_round(t, d, q), tw)
              << oracle::str(t) << " / " << oracle::str(d) << " " << fxp::name(q);
          ++cases;
        }
        ++cases;
        wide += oracle::abs128(n) >= e || oracle::abs128(d) >= e;
      }
    }
  }
  EXPECT_GT(wide, 1000u);  // both datapaths ran
  EXPECT_GT(cases - wide, 1000u);
}

}  // namespace
