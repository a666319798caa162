// fxr/interp/reciprocal.hpp — the bit-accurate reciprocal unit: a seed table indexed by the top
// T fraction bits of a normalized mantissa, then k Newton-Raphson steps r' = r * (2 - m * r),
// each product rounded (ties to even) to the working format of R + 2 fraction bits, and a final
// rounding to R fraction bits. The error bound (a formula of T, k, M, R) is in docs/interp.md
// and is tested exhaustively over every input of small configurations (tests/interp).
#pragma once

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
  // Seed table: entry i ~ 1/(1 + (2i + 1) / 2^(T+1)) with W fraction bits (ties to even).
  const std::vector<std::uint64_t>& table() const { return table_; }

 private:
  RecipConfig cfg_;
  std::vector<std::uint64_t> table_;
};

}  // namespace fxr
