// fxr/interp/reciprocal.hpp — the bit-accurate reciprocal unit: a seed table indexed by the top
// T fraction bits of a normalized mantissa, then k Newton-Raphson steps r' = r * (2 - m * r),
// each product rounded (ties to even) to the working format of R + 2 fraction bits, and a final
// rounding to R fraction bits. The error bound (a formula of T, k, M, R) is in docs/interp.md
// and is tested exhaustively over every input of small configurations (tests/interp).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace fxr {

struct RecipConfig {
  int input_bits = 24;   // M: m = 1.f with M fraction bits, as an integer in [2^M, 2^(M+1))
  int table_bits = 8;    // T
  int iterations = 1;    // k
  int output_bits = 24;  // R: r ~ 1/m in (0.5, 1] as an integer with R fraction bits
};

class Reciprocal {
 public:
  // Guard bits of the working format above the output: W = R + kGuardBits fraction bits.
  static constexpr int kGuardBits = 2;

  // Throws fxr::ConfigError ("precision.recip_*") for M, R outside [1, 40], T outside
  // [1, min(16, M)] or k outside [0, 4].
  explicit Reciprocal(const RecipConfig& cfg);
  const RecipConfig& config() const { return cfg_; }
  int working_bits() const { return cfg_.output_bits + kGuardBits; }
  // m_raw in [2^M, 2^(M+1)); returns r with R fraction bits, r in [2^(R-1), 2^R]. Formed in
  // 64 bits where every product and sum provably fits (each checked exactly), else in 128.
  std::uint64_t operator()(std::uint64_t m_raw) const;
  // The same result through the 128-bit datapath always (for the test that the two agree).
  std::uint64_t wide(std::uint64_t m_raw) const;
  // True where M + W + 2 <= 62 and 2W + 2 <= 62: every product and rounding sum then provably
  // fits 64 bits and operator() skips its overflow checks. The bound (docs/interp.md, "The
  // reciprocal's 64-bit datapath"): every iterate r lies in [0, 2^W + 1] and m * r / 2^M stays
  // below 2 * 2^W, so m * r < 2^(M+W+2) and r * (2 - m r) < 2^(2W+2).
  bool proven64() const { return proven64_; }
  // Seed table: entry i ~ 1/(1 + (2i + 1) / 2^(T+1)) with W fraction bits (ties to even).
  const std::vector<std::uint64_t>& table() const { return table_; }

 private:
  RecipConfig cfg_;
  std::vector<std::uint64_t> table_;
  bool proven64_ = false;
};

namespace recip_detail {

// round_shift(v, s, RndConv) in 64 bits for s in [1, 62]: floor((v + 2^(s-1) - 1 + lsb) / 2^s),
// lsb the kept part's lowest bit (a tie carries only onto an odd kept part), for either sign
// (the shift is the arithmetic floor). false where v + 2^(s-1) overflows.
inline bool rne_shift64(std::int64_t v, int s, std::int64_t& out) {
  std::int64_t t = 0;
  if (__builtin_add_overflow(v, (std::int64_t(1) << (s - 1)) - 1 + ((v >> s) & 1), &t))
    return false;
  out = t >> s;
  return true;
}

}  // namespace recip_detail

// Inline: the interpolators call it once per sample.
inline std::uint64_t Reciprocal::operator()(std::uint64_t m_raw) const {
  using recip_detail::rne_shift64;
  const int M = cfg_.input_bits, T = cfg_.table_bits, R = cfg_.output_bits;
  const int W = working_bits();
  // The shifts M, W and W - R = kGuardBits all lie in [1, 42] (the constructor's ranges).
  const std::int64_t m = std::int64_t(m_raw);
  std::int64_t r = std::int64_t(table_[std::size_t((m_raw >> (M - T)) & ((1u << T) - 1))]);
  const std::int64_t two = std::int64_t(2) << W;
  if (proven64_) {  // the same roundings without the checks (every sum below 2^62)
    auto rne = [](std::int64_t v, int sh) {
      return (v + ((std::int64_t(1) << (sh - 1)) - 1) + ((v >> sh) & 1)) >> sh;
    };
    for (int it = 0; it < cfg_.iterations; ++it)
      r = rne(r * (two - rne(m * r, M)), W);
    return std::uint64_t(
        std::clamp(rne(r, W - R), std::int64_t(1) << (R - 1), std::int64_t(1) << R));
  }
  bool ok = m >= 0;
  for (int it = 0; ok && it < cfg_.iterations; ++it) {
    std::int64_t mr = 0, p = 0, q = 0;
    ok = !__builtin_mul_overflow(m, r, &mr) && rne_shift64(mr, M, p) &&
         !__builtin_mul_overflow(r, two - p, &q) && rne_shift64(q, W, r);
  }
  std::int64_t out = 0;
  if (ok && rne_shift64(r, W - R, out))
    return std::uint64_t(std::clamp(out, std::int64_t(1) << (R - 1), std::int64_t(1) << R));
  return wide(m_raw);  // some product or sum left 64 bits
}

}  // namespace fxr
