// ports.hpp — reading and writing bit fields of Verilated ports (CData/SData/IData/QData, or
// VlWide<N> for ports wider than 64 bits), two's complement, up to 128 bits per field.
#pragma once

#include <verilated.h>

#include <cstdint>
#include <type_traits>

#include "fixedpoint/core.hpp"

namespace fxr::rtl {

using fxp::i128;
using fxp::u128;

inline u128 low_mask(int width) {
  return width >= 128 ? ~u128(0) : (u128(1) << width) - 1;
}

// Write `value`'s low `width` bits into bits [lsb + width - 1 : lsb] of the port.
template <class P>
void put_bits(P& port, int lsb, int width, i128 value) {
  const u128 bits = u128(value) & low_mask(width);
  if constexpr (std::is_integral_v<P>) {
    const u128 m = low_mask(width) << lsb;
    port = P((u128(port) & ~m) | (bits << lsb));
  } else {
    for (int b = 0; b < width;) {  // word by word
      const int pos = lsb + b, word = pos / 32, off = pos % 32;
      const int n = std::min(32 - off, width - b);
      const std::uint32_t m = (n == 32 ? 0xffffffffu : ((1u << n) - 1)) << off;
      const std::uint32_t v = std::uint32_t(bits >> b) << off;
      port[word] = (port[word] & ~m) | (v & m);
      b += n;
    }
  }
}

// Read bits [lsb + width - 1 : lsb] of the port, sign-extended when is_signed.
template <class P>
i128 get_bits(const P& port, int lsb, int width, bool is_signed = false) {
  u128 bits = 0;
  if constexpr (std::is_integral_v<P>) {
    bits = (u128(port) >> lsb) & low_mask(width);
  } else {
    for (int b = 0; b < width;) {
      const int pos = lsb + b, word = pos / 32, off = pos % 32;
      const int n = std::min(32 - off, width - b);
      const u128 v = (u128(port[word]) >> off) & low_mask(n);
      bits |= v << b;
      b += n;
    }
  }
  if (is_signed && width < 128 && ((bits >> (width - 1)) & 1)) bits |= ~low_mask(width);
  return i128(bits);
}

}  // namespace fxr::rtl
