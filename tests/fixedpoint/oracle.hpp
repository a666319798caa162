// tests/fixedpoint/oracle.hpp — an exact reference for the fixed-point library's rounding and
// overflow, written independently of fixedpoint/core.hpp (it includes core.hpp only for the
// mode enums and the i128 alias).
//
// Rounding: the value is the rational r / d (d > 0). The oracle never shifts or masks: it takes
// C++'s truncating quotient t = r / d, and tests the candidates t-1, t, t+1 with the exact
// integer error e(n) = 2 * (r - n * d), i.e. 2 * d * (value - n):
//   n <= value < n + 1        <=>  0 <= e(n) < 2d        (floor)
//   |value - n| < 1/2         <=>  |e(n)| < d            (nearest)
//   |value - n| = 1/2         <=>  |e(n)| = d            (a tie)
// and picks by the definition of each mode (ac_fixed reference, "Quantization modes").
// Overflow: the range [lo, hi] and the wrap modulus 2^W are built by repeated doubling, the
// wrapped value by the mathematical modulo.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include "common/seed.hpp"

#include "fixedpoint/core.hpp"

namespace oracle {

using fxp::i128;
using fxp::Overflow;
using fxp::Quant;

inline i128 pow2(int k) {
  i128 p = 1;
  for (int i = 0; i < k; ++i)
    p *= 2;
  return p;
}

inline i128 abs128(i128 v) {
  return v < 0 ? -v : v;
}

// round(r / d) by mode q, d > 0, |r|, d < 2^120.
inline i128 round_div(i128 r, i128 d, Quant q) {
  const i128 t = r / d;  // truncated toward zero: floor and ceiling are among t-1, t, t+1
  auto err = [&](i128 n) { return 2 * (r - n * d); };
  if (q == Quant::Trn || (q == Quant::TrnZero && r >= 0)) {
    for (i128 n = t - 1; n <= t + 1; ++n) {
      if (err(n) >= 0 && err(n) < 2 * d) return n;  // floor
    }
  } else if (q == Quant::TrnZero) {
    for (i128 n = t - 1; n <= t + 1; ++n) {
      if (err(n) <= 0 && err(n) > -2 * d) return n;  // ceiling (r < 0)
    }
  } else {
    for (i128 n = t - 1; n <= t + 1; ++n) {
      if (abs128(err(n)) < d) return n;  // the unique nearest integer
    }
    // A tie: value = lo + 1/2.
    i128 lo = 0;
    bool found = false;
    for (i128 n = t - 1; n <= t + 1 && !found; ++n) {
      if (err(n) == d) {
        lo = n;
        found = true;
      }
    }
    if (!found) std::abort();
    const i128 hi = lo + 1;
    switch (q) {
      case Quant::Rnd:
        return hi;  // toward +inf
      case Quant::RndMinInf:
        return lo;  // toward -inf
      case Quant::RndZero:
        return abs128(lo) < abs128(hi) ? lo : hi;  // toward zero
      case Quant::RndInf:
        return abs128(lo) > abs128(hi) ? lo : hi;  // away from zero
      case Quant::RndConv:
        return (lo % 2 == 0) ? lo : hi;  // to even
      default:
        break;
    }
  }
  std::abort();
}

// The integer n = round(r * 2^-shift) for shift >= 0 or exactly r * 2^|shift| for shift < 0.
inline i128 round_pow2(i128 r, int shift, Quant q) {
  if (shift <= 0) return r * pow2(-shift);
  return round_div(r, pow2(shift), q);
}

struct Range {
  i128 lo, hi, modulus;
};
inline Range range(int width, bool is_signed) {
  const i128 m = pow2(width);
  if (is_signed) return {-(m / 2), m / 2 - 1, m};
  return {0, m - 1, m};
}

// The result of overflow mode o on the exact integer n, or nullopt where Checked must throw.
inline std::optional<i128> overflow(i128 n, int width, bool is_signed, Overflow o) {
  const Range r = range(width, is_signed);
  switch (o) {
    case Overflow::Wrap: {
      i128 w = ((n % r.modulus) + r.modulus) % r.modulus;
      if (w > r.hi) w -= r.modulus;
      return w;
    }
    case Overflow::Sat:
      return n < r.lo ? r.lo : (n > r.hi ? r.hi : n);
    case Overflow::SatSym: {
      const i128 lo = is_signed ? -r.hi : 0;  // symmetric: the most negative value is excluded
      return n < lo ? lo : (n > r.hi ? r.hi : n);
    }
    case Overflow::Checked:
      if (n < r.lo || n > r.hi) return std::nullopt;
      return n;
  }
  std::abort();
}

// The whole conversion of raw * 2^-from_frac into (width, frac, is_signed, q, o).
inline std::optional<i128> convert(i128 raw, int from_frac, int width, int frac, bool is_signed,
                                   Quant q, Overflow o) {
  return overflow(round_pow2(raw, from_frac - frac, q), width, is_signed, o);
}

inline const Quant kQuants[] = {Quant::Trn,       Quant::TrnZero, Quant::Rnd,    Quant::RndZero,
                                Quant::RndMinInf, Quant::RndInf,  Quant::RndConv};
inline const Overflow kOverflows[] = {Overflow::Wrap, Overflow::Sat, Overflow::SatSym,
                                      Overflow::Checked};

using fxr::test::test_seed;

// splitmix64: a small, portable generator (identical streams on every platform).
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  int uniform(int lo, int hi) { return lo + int(next() % std::uint64_t(hi - lo + 1)); }
};

inline std::string str(i128 v) {  // decimal text, written here to keep the oracle standalone
  if (v == 0) return "0";
  std::string s;
  const bool neg = v < 0;
  while (v != 0) {
    const int d = int(v % 10);
    s.insert(s.begin(), char('0' + (d < 0 ? -d : d)));
    v /= 10;
  }
  return neg ? "-" + s : s;
}

}  // namespace oracle
