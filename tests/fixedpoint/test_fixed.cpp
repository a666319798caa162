// Tests of fxp::Fixed (fixed.hpp) against the exact oracle (oracle.hpp): the converting
// constructor in every mode pair for a set of small formats (exhaustive over a wider source),
// + - * and unary - exhaustive over pairs of small formats (results exact, result formats
// per ac_fixed's growth rules and at most one bit wider than needed), exact comparisons across
// formats, printing, format(), from_raw and the Checked error text.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <sstream>

#include "fixedpoint/fixed.hpp"
#include "fixedpoint/oracle.hpp"

namespace {

using fxp::Fixed;
using fxp::i128;
using fxp::Overflow;
using fxp::Quant;

// ---- conversions through the template, every Q x O for a few formats ----

template <class T>
std::optional<i128> try_construct(const Fixed<T::width + 4, T::frac + 3, true>& x) {
  try {
    return i128(T(x).raw());
  } catch (const fxp::OverflowError&) {
    return std::nullopt;
  }
}

// Every raw value of the source Fixed<W + 4, F + 3> converted into Fixed<W, F, S, Q, O>.
template <int W, int F, bool S, Quant Q, Overflow O>
std::uint64_t check_conversion() {
  using T = Fixed<W, F, S, Q, O>;
  using Src = Fixed<W + 4, F + 3, true>;
  std::uint64_t cases = 0;
  for (i128 raw = fxp::min_raw(W + 4, true); raw <= fxp::max_raw(W + 4, true); ++raw) {
    const std::optional<i128> want = oracle::convert(raw, F + 3, W, F, S, Q, O);
    const std::optional<i128> got = try_construct<T>(Src::from_raw(raw));
    EXPECT_EQ(got, want) << T::format().str() << " from raw " << oracle::str(raw);
    ++cases;
  }
  return cases;
}

template <int W, int F, bool S, Quant Q>
std::uint64_t check_quant() {
  return check_conversion<W, F, S, Q, Overflow::Wrap>() +
         check_conversion<W, F, S, Q, Overflow::Sat>() +
         check_conversion<W, F, S, Q, Overflow::SatSym>() +
         check_conversion<W, F, S, Q, Overflow::Checked>();
}

template <int W, int F, bool S>
std::uint64_t check_format() {
  return check_quant<W, F, S, Quant::Trn>() + check_quant<W, F, S, Quant::TrnZero>() +
         check_quant<W, F, S, Quant::Rnd>() + check_quant<W, F, S, Quant::RndZero>() +
         check_quant<W, F, S, Quant::RndMinInf>() + check_quant<W, F, S, Quant::RndInf>() +
         check_quant<W, F, S, Quant::RndConv>();
}

TEST(Fixed, ConvertingConstructorEveryModeMatchesOracle) {
  const std::uint64_t cases = check_format<1, 0, true>() + check_format<3, -2, false>() +
                              check_format<5, 7, true>() + check_format<8, 4, true>() +
                              check_format<8, 10, false>() + check_format<6, -3, true>();
  std::cout << "[ cases    ] Fixed conversions: " << cases << "\n";
}

// ---- + - * and unary - ----

struct Tally {
  std::uint64_t cases = 0;
};

// Exact value comparison, oracle side: a * 2^-fa == b * 2^-fb by scaling both to the finer grid.
bool same_value(i128 a, int fa, i128 b, int fb) {
  const int m = std::max(fa, fb);
  return a * oracle::pow2(m - fa) == b * oracle::pow2(m - fb);
}

// The fewest bits of a format with `is_signed` that hold every raw value in [lo, hi].
int min_width(i128 lo, i128 hi, bool is_signed) {
  for (int w = 1;; ++w) {
    const oracle::Range r = oracle::range(w, is_signed);
    if (lo >= r.lo && hi <= r.hi) return w;
  }
}

template <class R>
void check_result_format(const char* op, i128 lo, i128 hi, int want_frac, bool want_signed) {
  EXPECT_EQ(R::frac, want_frac) << op << " keeps every fraction bit";
  EXPECT_EQ(R::is_signed, want_signed) << op;
  const int need = min_width(lo, hi, R::is_signed);
  EXPECT_GE(R::width, need) << op;
  EXPECT_LE(R::width, need + 1) << op << ": result format " << R::format().str()
                                << " is more than one bit wider than its results need";
}

template <class A, class B>
void check_pair(Tally& t) {
  using Sum = decltype(A() + B());
  using Diff = decltype(A() - B());
  using Prod = decltype(A() * B());
  i128 lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool first = true;
  for (i128 ra = fxp::min_raw(A::width, A::is_signed); ra <= fxp::max_raw(A::width, A::is_signed);
       ++ra) {
    for (i128 rb = fxp::min_raw(B::width, B::is_signed); rb <= fxp::max_raw(B::width, B::is_signed);
         ++rb) {
      const A a = A::from_raw(ra);
      const B b = B::from_raw(rb);
      const i128 r[3] = {(a + b).raw(), (a - b).raw(), (a * b).raw()};
      // Oracle: the exact rational sum, difference and product.
      const int m = std::max(A::frac, B::frac);
      const i128 sa = ra * oracle::pow2(m - A::frac), sb = rb * oracle::pow2(m - B::frac);
      EXPECT_TRUE(same_value(r[0], Sum::frac, sa + sb, m))
          << oracle::str(ra) << "+" << oracle::str(rb) << " in " << Sum::format().str();
      EXPECT_TRUE(same_value(r[1], Diff::frac, sa - sb, m))
          << oracle::str(ra) << "-" << oracle::str(rb) << " in " << Diff::format().str();
      EXPECT_TRUE(same_value(r[2], Prod::frac, ra * rb, A::frac + B::frac))
          << oracle::str(ra) << "*" << oracle::str(rb) << " in " << Prod::format().str();
      for (int k = 0; k < 3; ++k) {
        lo[k] = first ? r[k] : std::min(lo[k], r[k]);
        hi[k] = first ? r[k] : std::max(hi[k], r[k]);
      }
      first = false;
      t.cases += 3;
    }
  }
  check_result_format<Sum>("+", lo[0], hi[0], std::max(A::frac, B::frac),
                           A::is_signed || B::is_signed);
  check_result_format<Diff>("-", lo[1], hi[1], std::max(A::frac, B::frac), true);
  check_result_format<Prod>("*", lo[2], hi[2], A::frac + B::frac, A::is_signed || B::is_signed);
}

template <class A>
void check_negate(Tally& t) {
  using Neg = decltype(-A());
  i128 lo = 0, hi = 0;
  for (i128 ra = fxp::min_raw(A::width, A::is_signed); ra <= fxp::max_raw(A::width, A::is_signed);
       ++ra) {
    const i128 r = (-A::from_raw(ra)).raw();
    EXPECT_TRUE(same_value(r, Neg::frac, -ra, A::frac)) << "-" << oracle::str(ra);
    lo = std::min(lo, r);
    hi = std::max(hi, r);
    ++t.cases;
  }
  check_result_format<Neg>("unary -", lo, hi, A::frac, true);
}

template <class A, class... Bs>
void check_row(Tally& t) {
  (check_pair<A, Bs>(t), ...);
  check_negate<A>(t);
}

template <class... Ts>
std::uint64_t check_all_pairs() {
  Tally t;
  (check_row<Ts, Ts...>(t), ...);
  return t.cases;
}

// from_scaled: a value of a format known only at run time (raw, from_frac) into Fixed<W, F, S, Q,
// O>, for every raw value of a 10-bit source and from_frac -2..12, against the oracle.
template <int W, int F, bool S, Quant Q, Overflow O>
void check_from_scaled() {
  using T = Fixed<W, F, S, Q, O>;
  for (int from_frac = -2; from_frac <= 12; ++from_frac) {
    for (i128 raw = -512; raw < 512; ++raw) {
      const std::optional<i128> want = oracle::convert(raw, from_frac, W, F, S, Q, O);
      if (!want) {
        EXPECT_THROW(T::from_scaled(raw, from_frac), fxp::OverflowError);
        continue;
      }
      EXPECT_EQ(T::from_scaled(raw, from_frac).raw(), *want)
          << T::format().str() << " from " << oracle::str(raw) << " * 2^-" << from_frac;
    }
  }
}

TEST(Fixed, FromScaledMatchesOracle) {
  check_from_scaled<8, 0, false, Quant::RndConv, Overflow::Sat>();  // fxr::Unorm8
  check_from_scaled<6, 2, true, Quant::Trn, Overflow::Wrap>();
  check_from_scaled<5, 3, false, Quant::Rnd, Overflow::SatSym>();
  check_from_scaled<7, -1, true, Quant::RndInf, Overflow::Checked>();
}

TEST(Fixed, ArithmeticExhaustiveSmallFormatsIsExact) {
  const std::uint64_t cases =
      check_all_pairs<Fixed<1, 0, true>, Fixed<1, 0, false>, Fixed<3, 1, true>, Fixed<3, -2, false>,
                      Fixed<4, 5, true>, Fixed<4, 2, false>, Fixed<5, 0, true>, Fixed<6, 3, false>,
                      Fixed<2, 4, false>>();
  std::cout << "[ cases    ] Fixed + - * and unary -: " << cases << "\n";
}

TEST(Fixed, WideOperandsGrowTo127Bits) {
  using S64 = Fixed<64, 0, true>;
  using S63 = Fixed<63, 0, true>;
  using U64 = Fixed<64, 0, false>;
  using U63 = Fixed<63, 0, false>;
  // min * min = 2^63 * 2^62 = 2^125, in a 127-bit signed product.
  const auto p = S64::min() * S63::min();
  static_assert(decltype(p)::width == 127 && decltype(p)::is_signed);
  EXPECT_EQ(p.raw(), oracle::pow2(125));
  // (2^64 - 1) * (2^63 - 1) = 2^127 - 2^64 - 2^63 + 1 in a 127-bit unsigned product.
  const auto q = U64::max() * U63::max();
  static_assert(decltype(q)::width == 127 && !decltype(q)::is_signed);
  EXPECT_EQ(q.raw(),
            oracle::pow2(126) - oracle::pow2(64) - oracle::pow2(63) + 1 + oracle::pow2(126));
  // u64 max + u64 max = 2^65 - 2 (65 bits); 0 - u64 max = -(2^64 - 1) (66 bits signed).
  const auto s = U64::max() + U64::max();
  static_assert(decltype(s)::width == 65 && !decltype(s)::is_signed);
  EXPECT_EQ(s.raw(), oracle::pow2(65) - 2);
  const auto d = U64() - U64::max();
  static_assert(decltype(d)::width == 65 && decltype(d)::is_signed);
  EXPECT_EQ(d.raw(), -(oracle::pow2(64) - 1));
  // -min of a signed 64-bit value is exact.
  EXPECT_EQ((-S64::min()).raw(), oracle::pow2(63));
  // Raw storage: int64 up to 64 signed / 63 unsigned bits, __int128 beyond.
  static_assert(std::is_same_v<S64::raw_type, std::int64_t>);
  static_assert(std::is_same_v<U63::raw_type, std::int64_t>);
  static_assert(std::is_same_v<U64::raw_type, i128>);
}

// ---- comparisons ----

template <class A, class B>
std::uint64_t check_compare() {
  std::uint64_t cases = 0;
  for (i128 ra = fxp::min_raw(A::width, A::is_signed); ra <= fxp::max_raw(A::width, A::is_signed);
       ++ra) {
    for (i128 rb = fxp::min_raw(B::width, B::is_signed); rb <= fxp::max_raw(B::width, B::is_signed);
         ++rb) {
      const int m = std::max(A::frac, B::frac);
      const i128 sa = ra * oracle::pow2(m - A::frac), sb = rb * oracle::pow2(m - B::frac);
      const A a = A::from_raw(ra);
      const B b = B::from_raw(rb);
      EXPECT_EQ(a == b, sa == sb);
      EXPECT_EQ(a != b, sa != sb);
      EXPECT_EQ(a < b, sa < sb);
      EXPECT_EQ(a <= b, sa <= sb);
      EXPECT_EQ(a > b, sa > sb);
      EXPECT_EQ(a >= b, sa >= sb);
      ++cases;
    }
  }
  return cases;
}

TEST(Fixed, ComparisonsExactAcrossFormats) {
  std::uint64_t cases = check_compare<Fixed<5, 2, true>, Fixed<4, -1, false>>() +
                        check_compare<Fixed<6, 6, false>, Fixed<5, 3, true>>() +
                        check_compare<Fixed<4, 0, true>, Fixed<4, 0, true>>();
  std::cout << "[ cases    ] Fixed comparisons: " << cases << "\n";
  // Scales 128 bits apart: 1 * 2^64 against 2^-64 and -2^127 * 2^-64 = -2^63.
  using Coarse = Fixed<64, -64, true>;
  using Fine = Fixed<64, 64, true>;
  EXPECT_GT(Coarse::from_raw(1), Fine::from_raw(1));
  EXPECT_LT(Coarse::from_raw(-1), Fine::from_raw(-1));
  EXPECT_LT(Coarse::from_raw(-1), Fine::min());
  EXPECT_EQ((Fixed<2, 0>::from_raw(-1)), (Fixed<64, 63>::min()));  // -1 == -2^63 * 2^-63
  // At the 127-bit limit: 2^120 < 2^126 - 1 < 64 * 2^120 = 2^126, and -64 * 2^120 = -2^126.
  EXPECT_LT((Fixed<8, -120>::from_raw(1)), (Fixed<127, 0>::max()));
  EXPECT_GT((Fixed<8, -120>::from_raw(64)), (Fixed<127, 0>::max()));
  EXPECT_EQ((Fixed<8, -120>::from_raw(-64)), (Fixed<127, 0>::min()));
}

// ---- the rest of the interface ----

TEST(Fixed, FormatAccessorAndPrinting) {
  using T = Fixed<16, 5, false, Quant::RndConv, Overflow::Sat>;
  const fxp::Format f = T::format();
  EXPECT_EQ(f.width, 16);
  EXPECT_EQ(f.frac, 5);
  EXPECT_FALSE(f.is_signed);
  EXPECT_EQ(f.quant, Quant::RndConv);
  EXPECT_EQ(f.ovf, Overflow::Sat);
  EXPECT_EQ(f.str(), "u11.5 rnd_conv/sat");
  EXPECT_EQ(T().format(), f);
  EXPECT_EQ((Fixed<8, 4>().format().str()), "s3.4 trn/wrap");  // defaults Trn/Wrap

  std::ostringstream os;
  os << Fixed<12, 4>::from_raw(-300) << ' ' << Fixed<8, 4>::from_raw(1) << ' '
     << Fixed<8, -3>::from_raw(-5) << ' ' << Fixed<8, 0>() << ' ' << Fixed<8, 10>::from_raw(-1);
  // -300/16, 1/16, -5*8, 0, -1/1024 (hand-computed)
  EXPECT_EQ(os.str(), "-18.75 0.0625 -40 0 -0.0009765625");
}

TEST(Fixed, FromRawAppliesTheOverflowMode) {
  EXPECT_EQ((Fixed<8, 0, true, Quant::Trn, Overflow::Wrap>::from_raw(200).raw()), 200 - 256);
  EXPECT_EQ((Fixed<8, 0, true, Quant::Trn, Overflow::Sat>::from_raw(200).raw()), 127);
  EXPECT_EQ((Fixed<8, 0, true, Quant::Trn, Overflow::SatSym>::from_raw(-128).raw()), -127);
  EXPECT_EQ((Fixed<8, 0, false, Quant::Trn, Overflow::Sat>::from_raw(-5).raw()), 0);
  EXPECT_THROW((Fixed<8, 0, true, Quant::Trn, Overflow::Checked>::from_raw(128)),
               fxp::OverflowError);
  EXPECT_EQ((Fixed<8, 0, true, Quant::Trn, Overflow::Checked>::from_raw(-128).raw()), -128);
}

std::string what_of(auto&& f) {
  try {
    f();
  } catch (const fxp::OverflowError& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(Fixed, CheckedErrorNamesValueAndFormat) {
  using S34 = Fixed<8, 4, true, Quant::Trn, Overflow::Checked>;
  // 300 / 16 = 18.75 against s3.4: [-128/16, 127/16] = [-8, 7.9375].
  EXPECT_EQ(what_of([] { (void)S34(Fixed<12, 4>::from_raw(300)); }),
            "fixed-point overflow: value = 18.75 (raw 300 * 2^-4) does not fit s3.4 (8 bits, "
            "range [-8, 7.9375])");
  EXPECT_EQ(what_of([] { (void)S34::from_raw(-129); }),
            "fixed-point overflow: raw = -8.0625 (raw -129 * 2^-4) does not fit s3.4 (8 bits, "
            "range [-8, 7.9375])");
  // Rounding up overflows: 4095/4096 rounds (rnd_conv) to 256/256 = 1 > u0.8's 255/256.
  using U08 = Fixed<8, 8, false, Quant::RndConv, Overflow::Checked>;
  EXPECT_EQ(what_of([] { (void)U08(Fixed<16, 12>::from_raw(4095)); }),
            "fixed-point overflow: value = 1 (raw 256 * 2^-8) does not fit u0.8 (8 bits, range "
            "[0, 0.99609375])");
  // A coarse source scaled up: 100 * 2^10 = 102400.
  EXPECT_EQ(what_of([] { (void)S34(Fixed<8, -10>::from_raw(100)); }),
            "fixed-point overflow: value = 102400 (raw 100 * 2^10) does not fit s3.4 (8 bits, "
            "range [-8, 7.9375])");
  // Negative fraction bits: s5.-2 holds multiples of 4 in [-32, 28]; 40 = 10 * 4.
  using Coarse = Fixed<4, -2, true, Quant::Trn, Overflow::Checked>;
  EXPECT_EQ(what_of([] { (void)Coarse(Fixed<8, 0>::from_raw(40)); }),
            "fixed-point overflow: value = 40 (raw 10 * 2^2) does not fit s5.-2 (4 bits, range "
            "[-32, 28])");
  // Past 127 bits the value is named as raw * 2^k: 2^62 * 2^100.
  EXPECT_EQ(what_of([] { (void)S34(Fixed<64, -100>::from_raw(i128(1) << 62)); }),
            "fixed-point overflow: value = 4611686018427387904*2^100 (raw 4611686018427387904 * "
            "2^100) does not fit s3.4 (8 bits, range [-8, 7.9375])");
  // The runtime Format path names its quantity.
  const fxp::Format f{24, 0, false, Quant::Trn, Overflow::Checked};
  EXPECT_EQ(what_of([&] { (void)f.convert(-1, 0, "depth"); }),
            "fixed-point overflow: depth = -1 (raw -1 * 2^0) does not fit u24.0 (24 bits, range "
            "[0, 16777215])");
}

TEST(Fixed, ConversionsBetweenWideFormats) {
  // Far scale differences go through the exact path: s63.0 from a value 2^-200 below the LSB.
  using Tiny = Fixed<8, 200, true>;
  EXPECT_EQ((Fixed<64, 0, true, Quant::Trn>(Tiny::from_raw(-1)).raw()), -1);
  EXPECT_EQ((Fixed<64, 0, true, Quant::TrnZero>(Tiny::from_raw(-1)).raw()), 0);
  EXPECT_EQ((Fixed<64, 0, true, Quant::RndInf>(Tiny::from_raw(-128)).raw()), 0);  // -2^-193
  // Growing by 200 bits: wraps to 0 (the low 64 bits of raw * 2^200 are zero), saturates.
  using Huge = Fixed<8, -200, true>;
  EXPECT_EQ((Fixed<64, 0, true, Quant::Trn, Overflow::Wrap>(Huge::from_raw(3)).raw()), 0);
  EXPECT_EQ((Fixed<64, 0, true, Quant::Trn, Overflow::Sat>(Huge::from_raw(-3)).raw()),
            fxp::min_raw(64, true));
  EXPECT_EQ((Fixed<64, 0, false, Quant::Trn, Overflow::SatSym>(Huge::from_raw(3)).raw()),
            fxp::max_raw(64, false));
  // Growing by 60 bits wraps into the low bits: 3 * 2^60 in 62 signed bits = 3 * 2^60 - 2^62.
  EXPECT_EQ((Fixed<62, 0, true, Quant::Trn, Overflow::Wrap>(Fixed<8, -60>::from_raw(3)).raw()),
            3 * oracle::pow2(60) - oracle::pow2(62));
}

}  // namespace
