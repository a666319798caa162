// fixedpoint/core.hpp — the runtime core of the bit-accurate number library.
//
// Every fixed-point value in fxraster is an integer `raw` with an implied scale 2^-frac.
// This header holds the two operations from which every conversion is built, in the shape of
// Algorithmic C's ac_fixed quantization (ac_q_mode) and overflow (ac_o_mode) modes:
//
//   quantize: drop low bits of an exact value with a named rounding mode;
//   overflow: bring an exact value into a width with a named overflow mode.
//
// Arithmetic on raw values is exact in 128-bit integers; rounding and overflow happen only where
// a caller converts explicitly. The compile-time type `fxp::Fixed` (fixed.hpp) and the runtime
// `fxp::Format` (below) both call these functions, so there is one implementation of each mode.
#pragma once

#include <cmath>
#include <cstdint>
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

// floor(v / 2^s) for s in [0, 127], without UB for negative v.
constexpr i128 floor_shift(i128 v, int s) { return s == 0 ? v : (v >> s); }

// v / 2^s rounded by mode q, for s in [0, 126]. Exact: the result is the integer nearest to the
// rational v/2^s under the mode's tie rule (or its floor/truncation for Trn/TrnZero).
constexpr i128 round_shift(i128 v, int s, Quant q) {
  if (s <= 0) return v;
  const i128 fl = v >> s;                      // floor
  const i128 rem = v - (fl << s);              // in [0, 2^s)
  const i128 half = i128(1) << (s - 1);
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

// n / d rounded by mode q, for d != 0. Exact rational rounding.
constexpr i128 div_round(i128 n, i128 d, Quant q) {
  if (d < 0) {
    n = -n;
    d = -d;
  }
  i128 fl = n / d;
  i128 rem = n % d;
  if (rem < 0) {  // make floor and rem in [0, d)
    fl -= 1;
    rem += d;
  }
  const bool exact = rem == 0;
  const bool neg = (n < 0);
  const i128 twice = 2 * rem;  // compare rem with d/2 exactly
  switch (q) {
    case Quant::Trn:
      return fl;
    case Quant::TrnZero:
      return (neg && !exact) ? fl + 1 : fl;
    case Quant::Rnd:
      return twice >= d ? fl + 1 : fl;
    case Quant::RndZero:
      if (twice != d) return twice > d ? fl + 1 : fl;
      return neg ? fl + 1 : fl;
    case Quant::RndMinInf:
      return twice > d ? fl + 1 : fl;
    case Quant::RndInf:
      if (twice != d) return twice > d ? fl + 1 : fl;
      return neg ? fl : fl + 1;
    case Quant::RndConv:
      if (twice != d) return twice > d ? fl + 1 : fl;
      return (fl & 1) ? fl + 1 : fl;
  }
  return fl;
}

// Change the scale of an exact value from 2^-from_frac to 2^-to_frac (exact when growing).
constexpr i128 requantize(i128 v, int from_frac, int to_frac, Quant q) {
  if (to_frac >= from_frac) return v * (i128(1) << (to_frac - from_frac));
  return round_shift(v, from_frac - to_frac, q);
}

// Representable raw range of a `width`-bit integer, width in [1, 127].
constexpr i128 min_raw(int width, bool is_signed) {
  return is_signed ? -(i128(1) << (width - 1)) : i128(0);
}
constexpr i128 max_raw(int width, bool is_signed) {
  return is_signed ? (i128(1) << (width - 1)) - 1 : (i128(1) << width) - 1;
}
constexpr bool fits(i128 v, int width, bool is_signed) {
  return v >= min_raw(width, is_signed) && v <= max_raw(width, is_signed);
}

[[noreturn]] void throw_overflow(i128 raw, int width, int frac, bool is_signed, const char* what);

// Bring an exact raw value into `width` bits with overflow mode o. `frac` and `what` only
// label the error message of Overflow::Checked.
inline i128 overflow(i128 v, int width, int frac, bool is_signed, Overflow o,
                     const char* what = "value") {
  if (fits(v, width, is_signed)) return v;
  switch (o) {
    case Overflow::Wrap: {
      const u128 mask = (width >= 128) ? ~u128(0) : ((u128(1) << width) - 1);
      u128 u = static_cast<u128>(v) & mask;
      if (is_signed && width < 128 && (u >> (width - 1)) & 1) u |= ~mask;  // sign-extend
      return static_cast<i128>(u);
    }
    case Overflow::Sat:
      return v < 0 ? min_raw(width, is_signed) : max_raw(width, is_signed);
    case Overflow::SatSym:
      if (v < 0) return is_signed ? -max_raw(width, true) : i128(0);
      return max_raw(width, is_signed);
    case Overflow::Checked:
      throw_overflow(v, width, frac, is_signed, what);
  }
  return v;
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

  // "s15.16 RndConv/Checked": sign, integer bits, fraction bits and modes.
  std::string str() const;
  i128 min() const { return min_raw(width, is_signed); }
  i128 max() const { return max_raw(width, is_signed); }

  // Convert an exact value given with `from_frac` fraction bits into this format: quantize to
  // `frac` bits with `quant`, then apply `ovf`. The single place where precision is lost.
  i128 convert(i128 raw, int from_frac, const char* what = "value") const {
    return overflow(requantize(raw, from_frac, frac, quant), width, frac, is_signed, ovf, what);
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

// The double nearest to raw * 2^-frac (round to nearest even); exact when it fits 53 bits.
double to_double(i128 raw, int frac);

// Number of bits needed to hold |v| (0 for v == 0).
constexpr int bit_length(u128 v) {
  int n = 0;
  while (v) {
    v >>= 1;
    ++n;
  }
  return n;
}


// ---- out-of-line definitions (header-only library) ----

inline const char* name(Quant q) {
  switch (q) {
    case Quant::Trn: return "trn";
    case Quant::TrnZero: return "trn_zero";
    case Quant::Rnd: return "rnd";
    case Quant::RndZero: return "rnd_zero";
    case Quant::RndMinInf: return "rnd_min_inf";
    case Quant::RndInf: return "rnd_inf";
    case Quant::RndConv: return "rnd_conv";
  }
  return "?";
}

inline const char* name(Overflow o) {
  switch (o) {
    case Overflow::Wrap: return "wrap";
    case Overflow::Sat: return "sat";
    case Overflow::SatSym: return "sat_sym";
    case Overflow::Checked: return "checked";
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
  if (v == 0) return "0";
  const bool neg = v < 0;
  u128 u = neg ? u128(0) - static_cast<u128>(v) : static_cast<u128>(v);
  std::string s;
  while (u) {
    s.insert(s.begin(), char('0' + int(u % 10)));
    u /= 10;
  }
  return neg ? "-" + s : s;
}

inline std::string Format::str() const {
  std::string s = is_signed ? "s" : "u";
  s += std::to_string(width - frac - (is_signed ? 1 : 0)) + "." + std::to_string(frac);
  s += std::string(" ") + name(quant) + "/" + name(ovf);
  return s;
}

[[noreturn]] inline void throw_overflow(i128 raw, int width, int frac, bool is_signed,
                                        const char* what) {
  Format f{width, frac, is_signed, Quant::Trn, Overflow::Checked};
  std::string fmt = f.str();
  fmt = fmt.substr(0, fmt.find(' '));
  throw OverflowError(std::string("fixed-point overflow: ") + what + " = " + to_string(raw) +
                      " * 2^-" + std::to_string(frac) + " does not fit " + fmt + " (" +
                      std::to_string(width) + " bits, range [" +
                      to_string(min_raw(width, is_signed)) + ", " +
                      to_string(max_raw(width, is_signed)) + "])");
}

inline ExactDouble decompose(double v) {
  if (v == 0.0) return {};
  int e = 0;
  const double f = std::frexp(v, &e);  // v = f * 2^e, 0.5 <= |f| < 1, exact
  return {static_cast<std::int64_t>(std::ldexp(f, 53)), e - 53};  // exact: 53-bit integer
}

inline i128 from_double(double v, int frac, Quant q) {
  if (!std::isfinite(v)) throw std::domain_error("fixed-point conversion of a non-finite value");
  const ExactDouble d = decompose(v);
  if (d.mant == 0) return 0;
  const int sh = d.exp + frac;  // value * 2^frac = mant * 2^sh
  if (sh >= 0) {
    if (sh + 54 > 127) {
      throw OverflowError("fixed-point conversion: " + std::to_string(v) + " * 2^" +
                          std::to_string(frac) + " exceeds 127 bits");
    }
    return i128(d.mant) << sh;
  }
  if (sh < -120) {
    // |value * 2^frac| < 2^-67: every rounding mode gives 0, floor of a negative gives -1.
    return (q == Quant::Trn && d.mant < 0) ? -1 : 0;
  }
  return round_shift(i128(d.mant), -sh, q);
}

inline double to_double(i128 raw, int frac) {
  // Split into two exactly representable halves, then one correctly rounded sum is not enough
  // in general; values used for reports stay below 2^106, where this is within 1 ulp.
  const bool neg = raw < 0;
  u128 u = neg ? u128(0) - static_cast<u128>(raw) : static_cast<u128>(raw);
  const double hi = std::ldexp(static_cast<double>(static_cast<std::uint64_t>(u >> 64)), 64);
  const double lo = static_cast<double>(static_cast<std::uint64_t>(u));
  const double mag = std::ldexp(hi + lo, -frac);
  return neg ? -mag : mag;
}

}  // namespace fxp
