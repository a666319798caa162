// The mode definitions by hand (docs/fixedpoint.md, "Modes"): the classic rounding table of
// ties and near-ties for every quantization mode, and the overflow modes on a 3-bit format,
// each expected value worked out by hand from the ac_fixed definitions, not by a program.
#include <gtest/gtest.h>

#include "fixedpoint/fixed.hpp"

namespace {

using fxp::Fixed;
using fxp::Overflow;
using fxp::Quant;

template <Quant Q>
long long to_int(double x) {
  // x is a multiple of 1/4: exact in Fixed<8, 2>.
  return static_cast<long long>(Fixed<8, 0, true, Q>(Fixed<8, 2>::from_double(x)).raw());
}

TEST(Modes, RoundingTableByHand) {
  struct Row {
    double x;
    long long trn, trn_zero, rnd, rnd_zero, rnd_min_inf, rnd_inf, rnd_conv;
  };
  const Row rows[] = {
      //  x     trn trn_zero rnd rnd_zero rnd_min_inf rnd_inf rnd_conv
      {-2.5, -3, -2, -2, -2, -3, -3, -2},  {-1.5, -2, -1, -1, -1, -2, -2, -2},
      {-0.5, -1, 0, 0, 0, -1, -1, 0},      {0.5, 0, 0, 1, 0, 0, 1, 0},
      {1.5, 1, 1, 2, 1, 1, 2, 2},          {2.5, 2, 2, 3, 2, 2, 3, 2},
      {-1.25, -2, -1, -1, -1, -1, -1, -1}, {-1.75, -2, -1, -2, -2, -2, -2, -2},
      {1.25, 1, 1, 1, 1, 1, 1, 1},         {1.75, 1, 1, 2, 2, 2, 2, 2},
      {-3.0, -3, -3, -3, -3, -3, -3, -3},  {0.0, 0, 0, 0, 0, 0, 0, 0},
  };
  for (const Row& r : rows) {
    EXPECT_EQ(to_int<Quant::Trn>(r.x), r.trn) << r.x;
    EXPECT_EQ(to_int<Quant::TrnZero>(r.x), r.trn_zero) << r.x;
    EXPECT_EQ(to_int<Quant::Rnd>(r.x), r.rnd) << r.x;
    EXPECT_EQ(to_int<Quant::RndZero>(r.x), r.rnd_zero) << r.x;
    EXPECT_EQ(to_int<Quant::RndMinInf>(r.x), r.rnd_min_inf) << r.x;
    EXPECT_EQ(to_int<Quant::RndInf>(r.x), r.rnd_inf) << r.x;
    EXPECT_EQ(to_int<Quant::RndConv>(r.x), r.rnd_conv) << r.x;
  }
}

template <bool S, Overflow O>
long long to_3bit(int n) {
  return static_cast<long long>(Fixed<3, 0, S, Quant::Trn, O>(Fixed<8, 0>::from_raw(n)).raw());
}

TEST(Modes, OverflowTableByHand) {
  // Signed 3 bits: [-4, 3]. Wrap adds a multiple of 8; SatSym's range is [-3, 3].
  struct Row {
    int n;
    long long wrap, sat, sat_sym;
    bool checked_throws;
  };
  const Row signed_rows[] = {
      {-9, -1, -4, -3, true},  {-5, 3, -4, -3, true}, {-4, -4, -4, -3, false},
      {-3, -3, -3, -3, false}, {3, 3, 3, 3, false},   {4, -4, 3, 3, true},
      {8, 0, 3, 3, true},
  };
  for (const Row& r : signed_rows) {
    EXPECT_EQ((to_3bit<true, Overflow::Wrap>(r.n)), r.wrap) << r.n;
    EXPECT_EQ((to_3bit<true, Overflow::Sat>(r.n)), r.sat) << r.n;
    EXPECT_EQ((to_3bit<true, Overflow::SatSym>(r.n)), r.sat_sym) << r.n;
    if (r.checked_throws) {
      EXPECT_THROW((to_3bit<true, Overflow::Checked>(r.n)), fxp::OverflowError) << r.n;
    } else {
      EXPECT_EQ((to_3bit<true, Overflow::Checked>(r.n)), r.n);
    }
  }
  // Unsigned 3 bits: [0, 7]; SatSym is Sat.
  const Row unsigned_rows[] = {
      {-9, 7, 0, 0, true}, {-1, 7, 0, 0, true}, {0, 0, 0, 0, false},
      {7, 7, 7, 7, false}, {8, 0, 7, 7, true},  {9, 1, 7, 7, true},
  };
  for (const Row& r : unsigned_rows) {
    EXPECT_EQ((to_3bit<false, Overflow::Wrap>(r.n)), r.wrap) << r.n;
    EXPECT_EQ((to_3bit<false, Overflow::Sat>(r.n)), r.sat) << r.n;
    EXPECT_EQ((to_3bit<false, Overflow::SatSym>(r.n)), r.sat_sym) << r.n;
    if (r.checked_throws) {
      EXPECT_THROW((to_3bit<false, Overflow::Checked>(r.n)), fxp::OverflowError) << r.n;
    } else {
      EXPECT_EQ((to_3bit<false, Overflow::Checked>(r.n)), r.n);
    }
  }
}

TEST(Modes, NamesRoundTrip) {
  for (Quant q : {Quant::Trn, Quant::TrnZero, Quant::Rnd, Quant::RndZero, Quant::RndMinInf,
                  Quant::RndInf, Quant::RndConv}) {
    Quant back = Quant::Trn;
    ASSERT_TRUE(fxp::parse(fxp::name(q), back));
    EXPECT_EQ(back, q);
  }
  for (Overflow o : {Overflow::Wrap, Overflow::Sat, Overflow::SatSym, Overflow::Checked}) {
    Overflow back = Overflow::Wrap;
    ASSERT_TRUE(fxp::parse(fxp::name(o), back));
    EXPECT_EQ(back, o);
  }
  Quant q = Quant::Trn;
  EXPECT_FALSE(fxp::parse("round", q));
  EXPECT_STREQ(fxp::name(Quant::RndConv), "rnd_conv");
  EXPECT_STREQ(fxp::name(Overflow::SatSym), "sat_sym");
}

// bit_length against a bit-by-bit count, at every power of two, its neighbours, and all-ones.
TEST(Core, BitLengthAgainstBitCount) {
  auto count = [](fxp::u128 v) {
    int n = 0;
    for (; v; v >>= 1)
      ++n;
    return n;
  };
  EXPECT_EQ(fxp::bit_length(0), 0);
  EXPECT_EQ(fxp::bit_length(~fxp::u128(0)), 128);
  for (int k = 0; k < 128; ++k) {
    const fxp::u128 p = fxp::u128(1) << k;
    for (const fxp::u128 v : {p, p - 1, p + 1, p | (p >> 1)}) {
      EXPECT_EQ(fxp::bit_length(v), count(v)) << "k = " << k;
    }
  }
}

}  // namespace
