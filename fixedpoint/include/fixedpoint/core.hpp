// fixedpoint/core.hpp — the runtime core of the bit-accurate number library.
//
// Every fixed-point value in fxraster is an integer `raw` with an implied scale 2^-frac.
// This header holds the two operations from which every conversion is built, in the shape of
// Algorithmic C's ac_fixed quantization (ac_q_mode) and overflow (ac_o_mode) modes:
//
//   quantize: drop low bits of an exact value with a named rounding mode (round_shift);
//   overflow: bring an exact value into a width with a named overflow mode (overflow_scaled);
//
// and convert(), which chains them and is the one place where a value loses precision or range.
// Arithmetic on raw values is exact in 128-bit integers; rounding and overflow happen only where
// a caller converts explicitly. The compile-time type `fxp::Fixed` (fixed.hpp) and the runtime
// `fxp::Format` (below) both call convert(), so there is one implementation of each mode.
// Semantics follow the Algorithmic C Datatypes reference (ac_fixed, "Quantization and Overflow
// Modes"); docs/fixedpoint.md has the table. No float arithmetic: doubles are decomposed exactly.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace fxp {

using i128 = __int128;
using u128 = unsigned __int128;

// Quantization (rounding) modes, named as in ac_fixed.
enum class Quant : std::uint8_t {
  Trn,        // truncate toward -inf (floor)                     ac: AC_TRN
  TrnZero,    // truncate toward zero                             ac: AC_TRN_ZERO
  Rnd,        // round half toward +inf ("half up")               ac: AC_RND
  RndZero,    // round half toward zero                           ac: AC_RND_ZERO
  RndMinInf,  // round half toward -inf                           ac: AC_RND_MIN_INF
  RndInf,     // round half away from zero                        ac: AC_RND_INF
  RndConv,    // round half to even (convergent)                  ac: AC_RND_CONV
};

// Overflow modes. Checked is not in ac_fixed: it throws fxp::OverflowError naming the value
// and the format, so that a budget violation fails loudly in tests and hard-case runs.
enum class Overflow : std::uint8_t {
  Wrap,     // keep the low `width` bits (two's complement)      ac: AC_WRAP
  Sat,      // clamp to [min, max]                                ac: AC_SAT
  SatSym,   // clamp to [-max, max] (signed), [0, max] unsigned   ac: AC_SAT_SYM
  Checked,  // throw OverflowError
};

class OverflowError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

const char* name(Quant q);
const char* name(Overflow o);
// Parse a mode by its name as printed by name(); returns false if unknown.
bool parse(const std::string& s, Quant& out);
bool parse(const std::string& s, Overflow& out);

// Decimal text of a 128-bit integer (for messages and reports).
std::string to_string(i128 v);
// Exact decimal text of raw * 2^-frac ("-18.75"); "raw*2^e" where the decimal would not fit
// 128-bit arithmetic (frac > 124, or a left shift past 127 bits).
std::string to_string(i128 raw, int frac);

// Number of bits needed to hold |v| (0 for v == 0).
constexpr int bit_length(u128 v) {
  const auto hi = static_cast<std::uint64_t>(v >> 64), lo = static_cast<std::uint64_t>(v);
  if (hi) return 128 - __builtin_clzll(hi);
  return lo ? 64 - __builtin_clzll(lo) : 0;
}

// |v| as an unsigned 128-bit value (exact also for the most negative i128).
constexpr u128 magnitude(i128 v) {
  return v < 0 ? u128(0) - static_cast<u128>(v) : u128(v);
}

// floor(v / 2^s) for s in [0, 127], without UB for negative v.
constexpr i128 floor_shift(i128 v, int s) {
  return s == 0 ? v : (v >> s);
}

// v / 2^s rounded by mode q, for any s >= 0 (s <= 0 returns v unchanged). Exact: the result is
// the integer nearest to the rational v/2^s under the mode's tie rule (or its floor/truncation
// for Trn/TrnZero).
constexpr i128 round_shift(i128 v, int s, Quant q) {
  if (s <= 0) return v;
  if (s > 127) {
    // |v / 2^s| <= 1/2. Fold into s = 127 keeping floor, exactness and the comparison with 1/2:
    // for s = 128 by one sticky right shift (the shifted-out bit is ORed into the new LSB, which
    // lies below the half bit), for s > 128 (|v / 2^s| <= 1/4) by the sign alone.
    v = s == 128 ? ((v >> 1) | (v & 1)) : i128((v > 0) - (v < 0));
    s = 127;
  }
  const i128 fl = v >> s;                                        // floor
  const u128 rem = static_cast<u128>(v) & ((u128(1) << s) - 1);  // v - fl * 2^s, in [0, 2^s)
  const u128 half = u128(1) << (s - 1);
  const bool exact = rem == 0;
  const bool neg = v < 0;
  switch (q) {
    case Quant::Trn:
      return fl;
    case Quant::TrnZero:
      return (neg && !exact) ? fl + 1 : fl;
    case Quant::Rnd:
      return rem >= half ? fl + 1 : fl;
    case Quant::RndZero:  // ties toward zero
      if (rem != half) return rem > half ? fl + 1 : fl;
      return neg ? fl + 1 : fl;
    case Quant::RndMinInf:
      return rem > half ? fl + 1 : fl;
    case Quant::RndInf:  // ties away from zero
      if (rem != half) return rem > half ? fl + 1 : fl;
      return neg ? fl : fl + 1;
    case Quant::RndConv:
      if (rem != half) return rem > half ? fl + 1 : fl;
      return (fl & 1) ? fl + 1 : fl;
  }
  return fl;
}

// n / d rounded by mode q, for d != 0 and n, d != the most negative i128. Exact rational
// rounding. Where n and d (d made positive) both fit 64 bits, the quotient and remainder come
// from one 64-bit division: the same integers as the 128-bit operators give (d > 0, so no
// quotient overflows), without the library call.
constexpr i128 div_round(i128 n, i128 d, Quant q) {
  if (d < 0) {
    n = -n;
    d = -d;
  }
  i128 fl, rem;
  if (n == i128(std::int64_t(n)) && d == i128(std::int64_t(d))) {
    fl = std::int64_t(n) / std::int64_t(d);
    rem = std::int64_t(n) % std::int64_t(d);
  } else {
    fl = n / d;
    rem = n % d;
  }
  if (rem < 0) {  // make floor and rem in [0, d)
    fl -= 1;
    rem += d;
  }
  const bool exact = rem == 0;
  const bool neg = (n < 0);
  const i128 rest = d - rem;  // compare rem with d/2 exactly as rem <=> d - rem (no overflow)
  switch (q) {
    case Quant::Trn:
      return fl;
    case Quant::TrnZero:
      return (neg && !exact) ? fl + 1 : fl;
    case Quant::Rnd:
      return rem >= rest ? fl + 1 : fl;
    case Quant::RndZero:
      if (rem != rest) return rem > rest ? fl + 1 : fl;
      return neg ? fl + 1 : fl;
    case Quant::RndMinInf:
      return rem > rest ? fl + 1 : fl;
    case Quant::RndInf:
      if (rem != rest) return rem > rest ? fl + 1 : fl;
      return neg ? fl : fl + 1;
    case Quant::RndConv:
      if (rem != rest) return rem > rest ? fl + 1 : fl;
      return (fl & 1) ? fl + 1 : fl;
  }
  return fl;
}

// Change the scale of an exact value from 2^-from_frac to 2^-to_frac (exact when growing; the
// grown value must fit 128 bits — convert() has no such precondition).
constexpr i128 requantize(i128 v, int from_frac, int to_frac, Quant q) {
  if (to_frac >= from_frac) return v * (i128(1) << (to_frac - from_frac));
  return round_shift(v, from_frac - to_frac, q);
}

// Representable raw range of a `width`-bit integer, width in [1, 127].
constexpr i128 min_raw(int width, bool is_signed) {
  return is_signed ? -(i128(1) << (width - 1)) : i128(0);
}
constexpr i128 max_raw(int width, bool is_signed) {  // in u128: 2^127 - 1 for u127 is no overflow
  return static_cast<i128>((u128(1) << (is_signed ? width - 1 : width)) - 1);
}
constexpr bool fits(i128 v, int width, bool is_signed) {
  return v >= min_raw(width, is_signed) && v <= max_raw(width, is_signed);
}

// Throws OverflowError for the value raw * 2^-raw_frac that does not fit the format
// (width, frac, is_signed); `what` names the quantity. The message names the value (exact
// decimal and raw), the format and its range.
[[noreturn]] void throw_overflow(i128 raw, int raw_frac, int width, int frac, bool is_signed,
                                 const char* what);
// The same for a raw value already at the format's scale 2^-frac.
[[noreturn]] void throw_overflow(i128 raw, int width, int frac, bool is_signed, const char* what);
// The text of that error.
std::string overflow_message(i128 raw, int raw_frac, int width, int frac, bool is_signed,
                             const char* what);

// Bring the exact raw value v * 2^shift (shift >= 0; the value may exceed 128 bits) into
// `width` bits (width in [1, 127]) with overflow mode o. `frac` and `what` only label the error
// message of Overflow::Checked. SatSym treats the most negative raw value as an overflow (as
// ac_fixed's AC_SAT_SYM does), so its results stay in [-max, max].
constexpr i128 overflow_scaled(i128 v, int shift, int width, int frac, bool is_signed, Overflow o,
                               const char* what = "value") {
  if (v == 0) return 0;
  // The grown value is exactly representable in an i128 when |v| * 2^shift < 2^127; otherwise
  // |v * 2^shift| >= 2^127 lies outside every format of at most 127 bits.
  if (bit_length(magnitude(v)) + shift <= 127) {
    const i128 x = static_cast<i128>(static_cast<u128>(v) << shift);
    const i128 lo = min_raw(width, is_signed) + (o == Overflow::SatSym && is_signed ? 1 : 0);
    if (x >= lo && x <= max_raw(width, is_signed)) return x;
  }
  switch (o) {
    case Overflow::Wrap: {  // the low `width` bits of v * 2^shift, sign-extended when signed
      if (shift >= width) return 0;
      const u128 mask = (u128(1) << width) - 1;
      u128 u = (static_cast<u128>(v) << shift) & mask;
      if (is_signed && ((u >> (width - 1)) & 1)) u |= ~mask;
      return static_cast<i128>(u);
    }
    case Overflow::Sat:
      return v < 0 ? min_raw(width, is_signed) : max_raw(width, is_signed);
    case Overflow::SatSym:
      if (v < 0) return is_signed ? -max_raw(width, true) : i128(0);
      return max_raw(width, is_signed);
    case Overflow::Checked:
      throw_overflow(v, frac - shift, width, frac, is_signed, what);
  }
  return v;
}

// Bring an exact raw value into `width` bits with overflow mode o (see overflow_scaled).
constexpr i128 overflow(i128 v, int width, int frac, bool is_signed, Overflow o,
                        const char* what = "value") {
  return overflow_scaled(v, 0, width, frac, is_signed, o, what);
}

// THE conversion: the exact value raw * 2^-from_frac into the format (width, frac, is_signed):
// quantize to `frac` fraction bits with q, then apply o to the exact rounded value. Any frac
// and from_frac (|frac|, |from_frac| < 2^30); width in [1, 127]. Fixed and Format both use it.
constexpr i128 convert(i128 raw, int from_frac, int width, int frac, bool is_signed, Quant q,
                       Overflow o, const char* what = "value") {
  if (frac <= from_frac) {
    return overflow(round_shift(raw, from_frac - frac, q), width, frac, is_signed, o, what);
  }
  return overflow_scaled(raw, frac - from_frac, width, frac, is_signed, o, what);
}

// Exact comparison of a * 2^-fa with b * 2^-fb: -1, 0 or +1 (any scales, |fa|, |fb| < 2^30).
constexpr int compare(i128 a, int fa, i128 b, int fb) {
  if (fa > fb) return -compare(b, fb, a, fa);
  const int k = fb - fa;  // a must be scaled up by 2^k to share b's scale
  if (a == 0 || k == 0 || bit_length(magnitude(a)) + k <= 127) {
    const i128 x = a == 0 ? 0 : static_cast<i128>(static_cast<u128>(a) << k);
    return x < b ? -1 : (x > b ? 1 : 0);
  }
  // |a * 2^k| >= 2^127 >= |b|: the sign of a decides, except that both may equal -2^127.
  if (a > 0) return 1;
  const i128 most_negative = static_cast<i128>(u128(1) << 127);
  const bool equal = b == most_negative && k <= 127 && a == -(i128(1) << (127 - k));
  return equal ? 0 : -1;
}

// A fixed-point format chosen at run time (from a configuration): width bits in all, `frac` of
// them fraction bits (frac may exceed width or be negative, as in ac_fixed's W and I = W-frac),
// signed or unsigned, with its quantization and overflow modes.
struct Format {
  int width = 32;
  int frac = 0;
  bool is_signed = true;
  Quant quant = Quant::RndConv;
  Overflow ovf = Overflow::Checked;

  // "s15.16 rnd_conv/checked": sign, integer bits (without the sign bit), fraction bits, modes.
  std::string str() const;
  constexpr i128 min() const { return min_raw(width, is_signed); }
  constexpr i128 max() const { return max_raw(width, is_signed); }
  constexpr bool operator==(const Format&) const = default;

  // Convert an exact value given with `from_frac` fraction bits into this format: quantize to
  // `frac` bits with `quant`, then apply `ovf`. The single place where precision is lost.
  constexpr i128 convert(i128 raw, int from_frac, const char* what = "value") const {
    return fxp::convert(raw, from_frac, width, frac, is_signed, quant, ovf, what);
  }
};

// The exact binary value of a finite double, as m * 2^e with integer m (|m| < 2^53).
struct ExactDouble {
  std::int64_t mant = 0;
  int exp = 0;
};
ExactDouble decompose(double v);  // v must be finite

// round(v * 2^frac) by mode q, computed exactly from v's binary value (no float arithmetic).
// Throws std::domain_error for NaN/Inf and OverflowError when the result needs more than 127 bits.
i128 from_double(double v, int frac, Quant q);
// v converted exactly into format f (quantize with f.quant, then f.ovf): any finite double, so
// Sat and Wrap formats clamp or wrap values far beyond 127 bits. Throws std::domain_error for
// NaN/Inf.
i128 from_double(double v, const Format& f, const char* what = "value");

// The double nearest to raw * 2^-frac (round to nearest, ties to even, also for subnormal and
// overflowing results); exact when the value fits 53 significant bits.
double to_double(i128 raw, int frac);

// ---- out-of-line definitions (header-only library) ----

inline const char* name(Quant q) {
  switch (q) {
    case Quant::Trn:
      return "trn";
    case Quant::TrnZero:
      return "trn_zero";
    case Quant::Rnd:
      return "rnd";
    case Quant::RndZero:
      return "rnd_zero";
    case Quant::RndMinInf:
      return "rnd_min_inf";
    case Quant::RndInf:
      return "rnd_inf";
    case Quant::RndConv:
      return "rnd_conv";
  }
  return "?";
}

inline const char* name(Overflow o) {
  switch (o) {
    case Overflow::Wrap:
      return "wrap";
    case Overflow::Sat:
      return "sat";
    case Overflow::SatSym:
      return "sat_sym";
    case Overflow::Checked:
      return "checked";
  }
  return "?";
}

inline bool parse(const std::string& s, Quant& out) {
  for (Quant q : {Quant::Trn, Quant::TrnZero, Quant::Rnd, Quant::RndZero, Quant::RndMinInf,
                  Quant::RndInf, Quant::RndConv}) {
    if (s == name(q)) {
      out = q;
      return true;
    }
  }
  return false;
}

inline bool parse(const std::string& s, Overflow& out) {
  for (Overflow o : {Overflow::Wrap, Overflow::Sat, Overflow::SatSym, Overflow::Checked}) {
    if (s == name(o)) {
      out = o;
      return true;
    }
  }
  return false;
}

inline std::string to_string(i128 v) {
  const bool neg = v < 0;
  u128 u = magnitude(v);
  if (u <= UINT64_MAX) {  // 64-bit division is far cheaper than the 128-bit library call
    std::string s = neg ? "-" : "";
    s += std::to_string(static_cast<std::uint64_t>(u));
    return s;
  }
  std::string s;
  while (u) {
    s += char('0' + int(u % 10));
    u /= 10;
  }
  if (neg) s += '-';
  return std::string(s.rbegin(), s.rend());
}

inline std::string to_string(i128 raw, int frac) {
  if (raw == 0) return "0";
  if (frac <= 0) {
    if (bit_length(magnitude(raw)) - frac <= 127) {
      return to_string(static_cast<i128>(static_cast<u128>(raw) << -frac));
    }
    return to_string(raw) + "*2^" + std::to_string(-frac);
  }
  if (frac > 124) return to_string(raw) + "*2^-" + std::to_string(frac);
  // Each fraction digit: multiply the remainder (< 2^frac) by 10, the digit is what reaches
  // bit `frac` and above; it terminates after at most `frac` digits (2^-frac = 5^frac / 10^frac).
  const u128 mask = (u128(1) << frac) - 1;
  const u128 m = magnitude(raw);
  u128 rest = m & mask;
  std::string s = raw < 0 ? "-" : "";
  s += to_string(static_cast<i128>(m >> frac));
  if (rest != 0) s += '.';
  while (rest != 0) {
    rest *= 10;
    s += char('0' + int(rest >> frac));
    rest &= mask;
  }
  return s;
}

inline std::string Format::str() const {
  std::string s = is_signed ? "s" : "u";
  s += std::to_string(width - frac - (is_signed ? 1 : 0)) + "." + std::to_string(frac);
  s += std::string(" ") + name(quant) + "/" + name(ovf);
  return s;
}

[[gnu::noinline]] inline std::string overflow_message(i128 raw, int raw_frac, int width, int frac,
                                                      bool is_signed, const char* what) {
  const Format f{width, frac, is_signed, Quant::Trn, Overflow::Checked};
  std::string fmt = f.str();
  fmt = fmt.substr(0, fmt.find(' '));
  return std::string("fixed-point overflow: ") + what + " = " + to_string(raw, raw_frac) +
         " (raw " + to_string(raw) + " * 2^" + std::to_string(-raw_frac) + ") does not fit " + fmt +
         " (" + std::to_string(width) + " bits, range [" +
         to_string(min_raw(width, is_signed), frac) + ", " +
         to_string(max_raw(width, is_signed), frac) + "])";
}

// The message is built in its own function so that the throwing frame stays small: unwinding
// through a frame full of string temporaries costs several times the throw itself.
[[noreturn]] inline void throw_overflow(i128 raw, int raw_frac, int width, int frac, bool is_signed,
                                        const char* what) {
  throw OverflowError(overflow_message(raw, raw_frac, width, frac, is_signed, what));
}

[[noreturn]] inline void throw_overflow(i128 raw, int width, int frac, bool is_signed,
                                        const char* what) {
  throw_overflow(raw, frac, width, frac, is_signed, what);
}

// From the IEEE-754 binary64 fields, integer operations only: |mant| in [2^52, 2^53) (frexp's
// normalization, f * 2^53; subnormals are normalized the same way), 0 for +-0.
inline ExactDouble decompose(double v) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  const int biased = int((bits >> 52) & 0x7ff);
  std::uint64_t m = bits & ((std::uint64_t(1) << 52) - 1);
  int exp = biased - 1075;
  if (biased == 0) {
    if (m == 0) return {};
    const int shift = __builtin_clzll(m) - 11;  // the leading one to bit 52
    m <<= shift;
    exp = -1074 - shift;
  } else {
    m |= std::uint64_t(1) << 52;
  }
  return {(bits >> 63) ? -static_cast<std::int64_t>(m) : static_cast<std::int64_t>(m), exp};
}

namespace detail {
[[noreturn]] inline void throw_non_finite(double v) {
  throw std::domain_error(std::string("fixed-point conversion of a non-finite value: ") +
                          (std::isnan(v) ? "NaN" : (v > 0 ? "+Inf" : "-Inf")));
}

// from_double's general form, from v's binary value (out of line: the fast form below is inlined).
[[gnu::noinline]] inline i128 from_double_exact(double v, int frac, Quant q) {
  if (!std::isfinite(v)) throw_non_finite(v);
  const ExactDouble d = decompose(v);
  if (d.mant == 0) return 0;
  const int sh = d.exp + frac;  // value * 2^frac = mant * 2^sh
  if (sh <= 0) return round_shift(i128(d.mant), -sh, q);
  if (bit_length(magnitude(d.mant)) + sh > 127) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", v);
    throw OverflowError(std::string("fixed-point conversion: ") + text + " * 2^" +
                        std::to_string(frac) + " exceeds 127 bits");
  }
  return static_cast<i128>(static_cast<u128>(i128(d.mant)) << sh);
}
}  // namespace detail

[[gnu::always_inline]] inline i128 from_double(double v, int frac, Quant q) {
  // The common case in double arithmetic, the same integers: v * 2^frac for 0 <= frac <= 1023
  // is exact (a power-of-two scale; an overflow gives inf, a NaN stays NaN: both fail the test
  // below), and where |v * 2^frac| < 2^52 the addition of 2^52 rounds it half to even (the
  // sum's spacing is 1, the subtraction exact; a fused multiply-add changes nothing, the product
  // being exact), and the conversion to int64 truncates toward zero, which the floor corrects.
  if ((q == Quant::RndConv || q == Quant::Trn) && frac >= 0 && frac <= 1023) {
    const double x = v * std::bit_cast<double>(std::uint64_t(1023 + frac) << 52);
    constexpr double k52 = 4503599627370496.0;  // 2^52
    if (std::fabs(x) < k52) {
      if (q == Quant::RndConv) {
        const double c = std::copysign(k52, x);
        return i128(static_cast<std::int64_t>((x + c) - c));
      }
      const std::int64_t t = static_cast<std::int64_t>(x);
      return i128(t - (double(t) > x ? 1 : 0));
    }
  }
  return detail::from_double_exact(v, frac, q);
}

inline i128 from_double(double v, const Format& f, const char* what) {
  if (!std::isfinite(v)) detail::throw_non_finite(v);
  const ExactDouble d = decompose(v);
  return f.convert(d.mant, -d.exp, what);
}

inline double to_double(i128 raw, int frac) {
  if (raw == 0) return 0.0;
  const bool neg = raw < 0;
  if (magnitude(raw) == u128(1) << 127) return std::ldexp(-1.0, 127 - frac);  // a power of two
  // Round |raw| once, ties to even, to p significant bits: p = 53, or fewer where the result is
  // subnormal (its lowest bit is 2^-1074). The rounded significand (at most 2^p) and its
  // scaling are then exact in double arithmetic; ldexp returns inf past the largest double.
  const i128 m = static_cast<i128>(magnitude(raw));
  const int bl = bit_length(magnitude(raw));
  const int top = bl - 1 - frac;  // exponent of the value's leading bit
  const int p = top >= -1022 ? 53 : 1075 + top;
  const int drop = bl > p ? bl - p : 0;
  const i128 sig = round_shift(m, drop, Quant::RndConv);
  const double mag = std::ldexp(static_cast<double>(sig), drop - frac);
  return neg ? -mag : mag;
}

}  // namespace fxp
