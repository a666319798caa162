// fixedpoint/fixed.hpp — fxp::Fixed, the compile-time bit-accurate fixed-point type.
//
// Fixed<W, F, S, Q, O> is a W-bit two's-complement (S) or unsigned integer `raw` with the value
// raw * 2^-F, in the shape of Algorithmic C's ac_fixed<W, I = W - F, S, Q, O>:
//   - + - * and unary - return a wider Fixed that holds every result exactly (the growth rules
//     of ac_fixed, docs/fixedpoint.md); their results carry the default modes Trn/Wrap;
//   - precision and range are lost only in an explicit conversion: the converting constructor,
//     from_raw() and from_double(), which quantize with this type's Q and then apply this type's
//     O through fxp::convert() (core.hpp), the one implementation of each mode;
//   - comparisons are exact across formats.
// Declared types should keep W <= 64 so that a product of two of them fits; results may grow
// to 127 bits (raw storage __int128 beyond 64 bits) and a wider result fails to compile.
#pragma once

#include <compare>
#include <cstdint>
#include <ostream>
#include <type_traits>

#include "fixedpoint/core.hpp"

namespace fxp {

template <int W, int F, bool S = true, Quant Q = Quant::Trn, Overflow O = Overflow::Wrap>
class Fixed {
  static_assert(W >= 1 && W <= 127, "fxp::Fixed: width must be in [1, 127] bits");
  static_assert(F > -(1 << 20) && F < (1 << 20), "fxp::Fixed: fraction bits out of range");

 public:
  // int64 where the range fits it, else __int128.
  using raw_type = std::conditional_t<(S ? W <= 64 : W <= 63), std::int64_t, i128>;

  static constexpr int width = W;
  static constexpr int frac = F;
  static constexpr int int_bits = W - F;  // ac_fixed's I (includes the sign bit)
  static constexpr bool is_signed = S;
  static constexpr Quant quant = Q;
  static constexpr Overflow ovf = O;

  static constexpr Format format() { return Format{W, F, S, Q, O}; }

  constexpr Fixed() = default;  // zero

  // The value raw * 2^-F; a raw value outside W bits is brought in by O (Checked throws).
  static constexpr Fixed from_raw(i128 raw) {
    return Fixed(Tag{}, overflow(raw, W, F, S, O, "raw"));
  }
  // The exact value raw * 2^-from_frac of a format chosen at run time (e.g. an attribute with a
  // configured number of fraction bits), quantized with Q and brought into range with O.
  static constexpr Fixed from_scaled(i128 raw, int from_frac) {
    return Fixed(Tag{}, convert(raw, from_frac, W, F, S, Q, O, "value"));
  }
  // The exact binary value of v, quantized with Q and brought into range with O.
  // Throws std::domain_error for NaN and infinities.
  static Fixed from_double(double v) { return Fixed(Tag{}, fxp::from_double(v, format())); }

  static constexpr Fixed min() { return Fixed(Tag{}, min_raw(W, S)); }
  static constexpr Fixed max() { return Fixed(Tag{}, max_raw(W, S)); }

  // Conversion from any other Fixed: quantize with this Q, then overflow with this O.
  template <int W2, int F2, bool S2, Quant Q2, Overflow O2>
  constexpr explicit Fixed(const Fixed<W2, F2, S2, Q2, O2>& x)
      : raw_(static_cast<raw_type>(convert(x.raw(), F2, W, F, S, Q, O))) {}

  constexpr raw_type raw() const { return raw_; }
  // The nearest double (exact when the value fits 53 significant bits).
  double to_double() const { return fxp::to_double(raw_, F); }

 private:
  struct Tag {};
  constexpr Fixed(Tag, i128 raw) : raw_(static_cast<raw_type>(raw)) {}

  raw_type raw_ = 0;
};

namespace detail {

constexpr int max_int(int a, int b) {
  return a > b ? a : b;
}

// Result formats of + and -, as ac_fixed's rt<>::plus / rt<>::minus: the integer part (I,
// sign bit included) of an unsigned operand grows by one when the other operand is signed,
// then the larger integer part grows by the carry bit; the difference is always signed.
template <int W1, int F1, bool S1, int W2, int F2, bool S2>
struct SumFormat {
  static constexpr int frac = max_int(F1, F2);
  static constexpr int int_bits = max_int(W1 - F1 + (!S1 && S2), W2 - F2 + (!S2 && S1)) + 1;
  static constexpr int width = int_bits + frac;
  static constexpr bool sum_signed = S1 || S2;
};

// a * 2^k for k >= 0, where the caller knows the product fits 127 bits.
constexpr i128 scale_up(i128 a, int k) {
  return a * (i128(1) << k);
}

}  // namespace detail

template <int W1, int F1, bool S1, Quant Q1, Overflow O1, int W2, int F2, bool S2, Quant Q2,
          Overflow O2>
constexpr auto operator+(const Fixed<W1, F1, S1, Q1, O1>& a, const Fixed<W2, F2, S2, Q2, O2>& b) {
  using R = detail::SumFormat<W1, F1, S1, W2, F2, S2>;
  static_assert(R::width <= 127, "fxp::Fixed +: result wider than 127 bits; convert first");
  using Out = Fixed<R::width, R::frac, R::sum_signed>;
  return Out::from_raw(detail::scale_up(a.raw(), R::frac - F1) +
                       detail::scale_up(b.raw(), R::frac - F2));
}

template <int W1, int F1, bool S1, Quant Q1, Overflow O1, int W2, int F2, bool S2, Quant Q2,
          Overflow O2>
constexpr auto operator-(const Fixed<W1, F1, S1, Q1, O1>& a, const Fixed<W2, F2, S2, Q2, O2>& b) {
  using R = detail::SumFormat<W1, F1, S1, W2, F2, S2>;
  static_assert(R::width <= 127, "fxp::Fixed -: result wider than 127 bits; convert first");
  using Out = Fixed<R::width, R::frac, true>;
  return Out::from_raw(detail::scale_up(a.raw(), R::frac - F1) -
                       detail::scale_up(b.raw(), R::frac - F2));
}

// Product: W1 + W2 bits, F1 + F2 fraction bits, signed if either operand is.
template <int W1, int F1, bool S1, Quant Q1, Overflow O1, int W2, int F2, bool S2, Quant Q2,
          Overflow O2>
constexpr auto operator*(const Fixed<W1, F1, S1, Q1, O1>& a, const Fixed<W2, F2, S2, Q2, O2>& b) {
  static_assert(W1 + W2 <= 127, "fxp::Fixed *: product wider than 127 bits; convert first");
  using Out = Fixed<W1 + W2, F1 + F2, S1 || S2>;
  return Out::from_raw(i128(a.raw()) * i128(b.raw()));
}

// Negation: one bit wider and signed, so -min and -(unsigned max) are exact.
template <int W, int F, bool S, Quant Q, Overflow O>
constexpr auto operator-(const Fixed<W, F, S, Q, O>& a) {
  static_assert(W + 1 <= 127, "fxp::Fixed unary -: result wider than 127 bits; convert first");
  return Fixed<W + 1, F, true>::from_raw(-i128(a.raw()));
}

// Exact comparison across formats.
template <int W1, int F1, bool S1, Quant Q1, Overflow O1, int W2, int F2, bool S2, Quant Q2,
          Overflow O2>
constexpr bool operator==(const Fixed<W1, F1, S1, Q1, O1>& a, const Fixed<W2, F2, S2, Q2, O2>& b) {
  return compare(a.raw(), F1, b.raw(), F2) == 0;
}

template <int W1, int F1, bool S1, Quant Q1, Overflow O1, int W2, int F2, bool S2, Quant Q2,
          Overflow O2>
constexpr std::strong_ordering operator<=>(const Fixed<W1, F1, S1, Q1, O1>& a,
                                           const Fixed<W2, F2, S2, Q2, O2>& b) {
  return compare(a.raw(), F1, b.raw(), F2) <=> 0;
}

// Prints the exact decimal value ("-18.75").
template <int W, int F, bool S, Quant Q, Overflow O>
std::ostream& operator<<(std::ostream& os, const Fixed<W, F, S, Q, O>& x) {
  return os << to_string(x.raw(), F);
}

}  // namespace fxp
