// Tests of the double conversions: fxp::from_double (core.hpp), Fixed::from_double and
// from_double(v, Format) against the exact oracle, with the double's exact binary value read
// from its IEEE-754 bits (std::bit_cast); core's decompose against frexp/ldexp; NaN and
// infinities; and to_double against the hardware's correctly rounded integer-to-double
// conversion and hand-derived subnormal and overflow cases.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "fixedpoint/fixed.hpp"
#include "fixedpoint/oracle.hpp"

namespace {

using fxp::Fixed;
using fxp::i128;
using fxp::Overflow;
using fxp::Quant;

// v = mant * 2^exp exactly, from the IEEE-754 binary64 fields.
struct Binary {
  i128 mant;
  int exp;
};
Binary binary(double v) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  const int biased = int((bits >> 52) & 0x7ff);
  const std::uint64_t field = bits & ((std::uint64_t(1) << 52) - 1);
  i128 m = biased == 0 ? i128(field) : i128(field | (std::uint64_t(1) << 52));
  if (bits >> 63) m = -m;
  return {m, biased == 0 ? -1074 : biased - 1075};
}

// round(v * 2^frac) by q; nullopt if it needs more than 127 bits. Tiny values (more than 100
// bits below 1, so |v * 2^frac| < 2^-47) are decided by the definition: floor of a negative is
// -1, every other mode gives 0.
std::optional<i128> oracle_from_double(double v, int frac, Quant q) {
  const Binary b = binary(v);
  if (b.mant == 0) return 0;
  const int shift = -(b.exp + frac);  // v * 2^frac = mant / 2^shift
  if (shift > 100) return (q == Quant::Trn && b.mant < 0) ? -1 : 0;
  if (shift < 0) {
    int bits = 0;
    for (i128 m = oracle::abs128(b.mant); m != 0; m /= 2)
      ++bits;
    if (bits - shift > 127) return std::nullopt;
  }
  return oracle::round_pow2(b.mant, shift, q);
}

// decompose() reads the fields with integer operations; frexp/ldexp (the C library's exact
// decomposition) is its oracle: the same mantissa and exponent, normalized to [2^52, 2^53), for
// zeros, subnormals (every leading-bit position), normals, the extremes and random bit patterns.
TEST(Decompose, EqualsFrexp) {
  auto frexp_form = [](double v) -> fxp::ExactDouble {
    if (v == 0.0) return {};
    int e = 0;
    const double f = std::frexp(v, &e);
    return {static_cast<std::int64_t>(std::ldexp(f, 53)), e - 53};
  };
  std::vector<double> vs{0.0,
                         -0.0,
                         1.0,
                         -1.0,
                         0.5,
                         3.0,
                         std::numeric_limits<double>::max(),
                         -std::numeric_limits<double>::max(),
                         std::numeric_limits<double>::min(),
                         std::numeric_limits<double>::denorm_min(),
                         -std::numeric_limits<double>::denorm_min()};
  for (int b = 0; b < 52; ++b)
    vs.push_back(std::bit_cast<double>(std::uint64_t(1) << b));  // subnormal, leading bit b
  std::mt19937_64 rng(5);
  for (int i = 0; i < 200000; ++i) {
    const double v = std::bit_cast<double>(rng());
    if (std::isfinite(v)) vs.push_back(v);
    vs.push_back(std::bit_cast<double>(rng() & ~(std::uint64_t(0x7ff) << 52)));  // subnormal
  }
  for (const double v : vs) {
    const fxp::ExactDouble a = fxp::decompose(v), b = frexp_form(v);
    ASSERT_EQ(a.mant, b.mant) << v;
    ASSERT_EQ(a.exp, b.exp) << v;
  }
}

std::optional<i128> try_from_double(double v, int frac, Quant q) {
  try {
    return fxp::from_double(v, frac, q);
  } catch (const fxp::OverflowError&) {
    return std::nullopt;
  }
}

TEST(FromDouble, ExactAndInexactValues) {
  std::uint64_t cases = 0;
  std::vector<double> values = {0.1,   -0.1,       1.0 / 3, -2.0 / 3, M_PI, -M_E, 1e-5,
                                -1e-5, 123456.789, 0.5,     -0.5,     1.5,  -2.5, -0.0};
  for (int k = -64; k <= 64; ++k) {
    for (int j = -10; j <= 10; ++j)
      values.push_back(std::ldexp(double(k), j));  // exact k * 2^j
  }
  for (double v : values) {
    for (int frac = -8; frac <= 60; ++frac) {
      for (Quant q : oracle::kQuants) {
        EXPECT_EQ(try_from_double(v, frac, q), oracle_from_double(v, frac, q))
            << v << " * 2^" << frac << " " << fxp::name(q);
        ++cases;
      }
    }
  }
  std::cout << "[ cases    ] from_double exact/inexact: " << cases << "\n";
}

TEST(FromDouble, RandomDoubles) {
  oracle::Rng rng{oracle::test_seed("FromDouble.RandomDoubles", 7)};
  std::uint64_t failures = 0;
  for (int i = 0; i < 100000; ++i) {
    // A random significand and sign with a binary exponent in [-80, 80].
    const std::uint64_t exp_field = std::uint64_t(1023 + rng.uniform(-80, 80));
    const std::uint64_t bits = (rng.next() & (std::uint64_t(1) << 63)) | exp_field << 52 |
                               (rng.next() & ((std::uint64_t(1) << 52) - 1));
    const double v = std::bit_cast<double>(bits);
    const int frac = rng.uniform(-20, 100);
    const Quant q = oracle::kQuants[rng.uniform(0, 6)];
    if (try_from_double(v, frac, q) != oracle_from_double(v, frac, q) && failures++ < 10) {
      ADD_FAILURE() << std::hexfloat << v << " * 2^" << std::dec << frac << " " << fxp::name(q);
    }
  }
  EXPECT_EQ(failures, 0u);
}

TEST(FromDouble, SubnormalsAndLimits) {
  const double tiny = std::numeric_limits<double>::denorm_min();  // 2^-1074
  for (Quant q : oracle::kQuants) {
    EXPECT_EQ(fxp::from_double(tiny, 0, q), 0) << fxp::name(q);
    EXPECT_EQ(fxp::from_double(-tiny, 0, q), q == Quant::Trn ? -1 : 0) << fxp::name(q);
    EXPECT_EQ(fxp::from_double(tiny, 1074, q), 1);
    EXPECT_EQ(fxp::from_double(-3 * tiny, 1075, q), -6);
    EXPECT_EQ(try_from_double(3 * tiny, 1073, q), oracle_from_double(3 * tiny, 1073, q));  // 1.5
  }
  // The 127-bit limit: 2^126 fits, -2^126 fits, 2^127 and 1e300 do not.
  EXPECT_EQ(fxp::from_double(std::ldexp(1.0, 126), 0, Quant::Trn), oracle::pow2(126));
  EXPECT_EQ(fxp::from_double(-std::ldexp(1.0, 120), 6, Quant::Trn), -oracle::pow2(126));
  EXPECT_THROW(fxp::from_double(std::ldexp(1.0, 127), 0, Quant::Trn), fxp::OverflowError);
  EXPECT_THROW(fxp::from_double(1e300, 0, Quant::RndConv), fxp::OverflowError);
}

TEST(FromDouble, NonFiniteIsAnError) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : {nan, inf, -inf}) {
    EXPECT_THROW(fxp::from_double(v, 8, Quant::RndConv), std::domain_error);
    EXPECT_THROW((Fixed<16, 8, true, Quant::Trn, Overflow::Sat>::from_double(v)),
                 std::domain_error);
  }
  try {
    (void)fxp::from_double(-inf, 0, Quant::Trn);
    FAIL() << "no exception";
  } catch (const std::domain_error& e) {
    EXPECT_STREQ(e.what(), "fixed-point conversion of a non-finite value: -Inf");
  }
  try {
    (void)fxp::from_double(nan, 0, Quant::Trn);
    FAIL() << "no exception";
  } catch (const std::domain_error& e) {
    EXPECT_STREQ(e.what(), "fixed-point conversion of a non-finite value: NaN");
  }
}

template <class T>
std::optional<i128> try_fixed_from_double(double v) {
  try {
    return i128(T::from_double(v).raw());
  } catch (const fxp::OverflowError&) {
    return std::nullopt;
  }
}

template <int W, int F, bool S, Quant Q, Overflow O>
void check_fixed_from_double(oracle::Rng& rng) {
  using T = Fixed<W, F, S, Q, O>;
  for (int i = 0; i < 2000; ++i) {
    // Values spread over the format's range and beyond: exponent in [-F - 4, W - F + 4].
    const int e = rng.uniform(-F - 4, W - F + 4);
    const double v =
        std::ldexp(double(std::int64_t(rng.next() >> 11)) * ((rng.next() & 1) ? -1 : 1), e - 53);
    const Binary b = binary(v);
    EXPECT_EQ(try_fixed_from_double<T>(v), oracle::convert(b.mant, -b.exp, W, F, S, Q, O))
        << T::format().str() << " from " << std::hexfloat << v;
  }
  // Far beyond 127 bits (1e300 = m * 2^944): Sat and SatSym clamp, Wrap keeps the low W bits
  // of m * 2^(944 + F), all zero, Checked throws.
  const oracle::Range r = oracle::range(W, S);
  for (double v : {1e300, -1e300}) {
    std::optional<i128> want;
    switch (O) {
      case Overflow::Wrap:
        want = 0;
        break;
      case Overflow::Sat:
        want = v > 0 ? r.hi : r.lo;
        break;
      case Overflow::SatSym:
        want = v > 0 ? r.hi : (S ? -r.hi : 0);
        break;
      case Overflow::Checked:
        break;
    }
    EXPECT_EQ(try_fixed_from_double<T>(v), want) << T::format().str() << " from " << v;
  }
  const fxp::Format f = T::format();
  EXPECT_EQ(fxp::from_double(0.1, f), i128(T::from_double(0.1).raw()));
}

TEST(FromDouble, FixedAndFormatEveryMode) {
  oracle::Rng rng{oracle::test_seed("FromDouble.FixedAndFormatEveryMode", 99)};
  check_fixed_from_double<16, 8, true, Quant::Trn, Overflow::Wrap>(rng);
  check_fixed_from_double<16, 8, true, Quant::RndConv, Overflow::Sat>(rng);
  check_fixed_from_double<24, 24, false, Quant::Rnd, Overflow::SatSym>(rng);
  check_fixed_from_double<32, -4, true, Quant::RndInf, Overflow::Checked>(rng);
  check_fixed_from_double<64, 32, true, Quant::TrnZero, Overflow::Sat>(rng);
  check_fixed_from_double<64, 0, false, Quant::RndZero, Overflow::Wrap>(rng);
  check_fixed_from_double<7, 9, true, Quant::RndMinInf, Overflow::Checked>(rng);
  EXPECT_EQ((Fixed<8, 0, true, Quant::Trn, Overflow::Sat>::from_double(1e300).raw()), 127);
  EXPECT_EQ((Fixed<8, 0, true, Quant::Trn, Overflow::Sat>::from_double(-1e300).raw()), -128);
  EXPECT_EQ((Fixed<8, 0, true, Quant::Trn, Overflow::Wrap>::from_double(1e300).raw()), 0);
  EXPECT_THROW((Fixed<8, 0, true, Quant::Trn, Overflow::Checked>::from_double(1e300)),
               fxp::OverflowError);
}

TEST(ToDouble, MatchesCorrectlyRoundedConversion) {
  oracle::Rng rng{oracle::test_seed("ToDouble.MatchesCorrectlyRoundedConversion", 3)};
  for (int i = 0; i < 100000; ++i) {
    const int bits = rng.uniform(1, 126);
    const fxp::u128 r128 = fxp::u128(rng.next()) << 64 | rng.next();
    i128 raw = static_cast<i128>(r128 & fxp::u128(oracle::pow2(bits) - 1));
    if (rng.next() & 1) raw = -raw;
    const int frac = rng.uniform(-200, 200);
    // The compiler's __int128 -> double conversion rounds to nearest even; scaling by a power
    // of two is exact here (results stay far from the subnormal and overflow ranges).
    const double want = std::ldexp(static_cast<double>(raw), -frac);
    ASSERT_EQ(fxp::to_double(raw, frac), want) << oracle::str(raw) << " * 2^-" << frac;
  }
}

TEST(ToDouble, SubnormalTiesAndOverflow) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(fxp::to_double(1, 1074), tiny);
  EXPECT_EQ(fxp::to_double(1, 1075), 0.0);              // 1/2 ulp: tie to even (0)
  EXPECT_EQ(fxp::to_double(3, 1075), 2 * tiny);         // 3/2 ulp: tie to even (2)
  EXPECT_EQ(fxp::to_double(3, 1076), tiny);             // 3/4 ulp: nearest is 1
  EXPECT_EQ(fxp::to_double(5, 1076), tiny);             // 5/4 ulp: nearest is 1
  EXPECT_TRUE(std::signbit(fxp::to_double(-1, 1075)));  // -0
  // 2^-1075 + 2^-1135 is just above half an ulp: one rounding gives 2^-1074, while rounding to
  // 53 bits first would land on the tie 2^-1075 and then round to even (0).
  EXPECT_EQ(fxp::to_double(oracle::pow2(60) + 1, 1135), tiny);
  EXPECT_EQ(fxp::to_double(-oracle::pow2(60) - 1, 1135), -tiny);
  EXPECT_EQ(fxp::to_double(1, 1022), std::ldexp(1.0, -1022));  // smallest normal
  // 2^53 + 1 is a tie between 2^53 and 2^53 + 2: to even (2^53); 2^53 + 3 rounds up.
  const i128 t53 = oracle::pow2(53);
  EXPECT_EQ(fxp::to_double(t53 + 1, 0), std::ldexp(1.0, 53));
  EXPECT_EQ(fxp::to_double(t53 + 3, 0), std::ldexp(1.0, 53) + 4);
  EXPECT_EQ(fxp::to_double(-oracle::pow2(126) * 2, 0), -std::ldexp(1.0, 127));  // most negative
  EXPECT_EQ(fxp::to_double(1, -1024), std::numeric_limits<double>::infinity());
  EXPECT_EQ(fxp::to_double(-1, -1023), -std::ldexp(1.0, 1023));
  EXPECT_EQ((Fixed<12, 4>::from_raw(-300).to_double()), -18.75);
}

}  // namespace
