// Reciprocal unit: seed table plus Newton-Raphson, every step an exact integer product rounded
// half-to-even back to the working format (docs/interp.md, "Reciprocal unit"). Integer only.
//
// Formats: input m is u1.M in [1, 2); the table and the iterates are u1.W with W = R + 2; the
// output is u1.R in [1/2, 1]. Widest intermediate: m * r with (M + 1) + (W + 1) <= 84 bits.
#include "fxr/interp/reciprocal.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "fixedpoint/core.hpp"
#include "fxr/common/precision.hpp"

namespace fxr {

using fxp::i128;

namespace {

void check(const char* key, int v, int lo, int hi) {
  if (v < lo || v > hi) {
    throw ConfigError(std::string("precision.") + key,
                      "value " + std::to_string(v) + " is out of range [" + std::to_string(lo) +
                          ", " + std::to_string(hi) + "] for the reciprocal unit");
  }
}

}  // namespace

Reciprocal::Reciprocal(const RecipConfig& cfg) : cfg_(cfg) {
  check("recip_input_bits", cfg.input_bits, 1, 40);
  check("recip_table_bits", cfg.table_bits, 1, std::min(16, cfg.input_bits));
  check("recip_iterations", cfg.iterations, 0, 4);
  check("recip_output_bits", cfg.output_bits, 1, 40);
  const int T = cfg.table_bits, W = working_bits();
  proven64_ = cfg.input_bits + W + 2 <= 62 && 2 * W + 2 <= 62;
  // Entry i: 1 / midpoint of [1 + i/2^T, 1 + (i+1)/2^T) = 2^(T+1) / (2^(T+1) + 2i + 1), the
  // constant with the smallest worst relative error over the interval, rounded to W bits.
  table_.resize(std::size_t(1) << T);
  const i128 one = i128(1) << (T + 1);
  for (std::size_t i = 0; i < table_.size(); ++i) {
    const i128 den = one + 2 * i128(i) + 1;
    table_[i] = std::uint64_t(fxp::div_round(one << W, den, fxp::Quant::RndConv));
  }
}

std::uint64_t Reciprocal::wide(std::uint64_t m_raw) const {
  const int M = cfg_.input_bits, T = cfg_.table_bits, R = cfg_.output_bits;
  const int W = working_bits();
  const i128 m = i128(m_raw);
  const std::size_t idx = std::size_t((m_raw >> (M - T)) & ((std::uint64_t(1) << T) - 1));
  i128 r = table_[idx];
  const i128 two = i128(2) << W;
  for (int it = 0; it < cfg_.iterations; ++it) {
    const i128 p = fxp::round_shift(m * r, M, fxp::Quant::RndConv);  // m * r as u1.W
    r = fxp::round_shift(r * (two - p), W, fxp::Quant::RndConv);     // r * (2 - m r) as u1.W
  }
  const i128 out = fxp::round_shift(r, W - R, fxp::Quant::RndConv);
  return std::uint64_t(std::clamp(out, i128(1) << (R - 1), i128(1) << R));
}

}  // namespace fxr
