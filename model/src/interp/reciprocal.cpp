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
  // Entry i: 1 / midpoint of [1 + i/2^T, 1 + (i+1)/2^T) = 2^(T+1) / (2^(T+1) + 2i + 1), the
  // constant with the smallest worst relative error over the interval, rounded to W bits.
  table_.resize(std::size_t(1) << T);
  const i128 one = i128(1) << (T + 1);
  for (std::size_t i = 0; i < table_.size(); ++i) {
    const i128 den = one + 2 * i128(i) + 1;
    table_[i] = std::uint64_t(fxp::div_round(one << W, den, fxp::Quant::RndConv));
  }
}

namespace {

// round_shift(v, s, RndConv) in 64 bits for s in [1, 62]: floor((v + 2^(s-1) - 1 + lsb) / 2^s),
// lsb the kept part's lowest bit (a tie carries only onto an odd kept part), for either sign
// (the shift is the arithmetic floor). false where v + 2^(s-1) overflows.
bool rne_shift64(std::int64_t v, int s, std::int64_t& out) {
  std::int64_t t = 0;
  if (__builtin_add_overflow(v, (std::int64_t(1) << (s - 1)) - 1 + ((v >> s) & 1), &t))
    return false;
  out = t >> s;
  return true;
}

}  // namespace

std::uint64_t Reciprocal::operator()(std::uint64_t m_raw) const {
  const int M = cfg_.input_bits, T = cfg_.table_bits, R = cfg_.output_bits;
  const int W = working_bits();
  // The shifts M, W and W - R = kGuardBits all lie in [1, 42] (the constructor's ranges).
  const std::int64_t m = std::int64_t(m_raw);
  std::int64_t r = std::int64_t(table_[std::size_t((m_raw >> (M - T)) & ((1u << T) - 1))]);
  const std::int64_t two = std::int64_t(2) << W;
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
