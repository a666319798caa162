// fxr/interp/interp.hpp — fixed-point barycentrics from the edge values and perspective-correct
// (or affine) interpolation of the attribute channels through the reciprocal unit.
//
// lambda_i = E_i * q_i / sum_j(E_j * q_j), q_i the block-normalized 1/w of vertex i (affine:
// all q_i equal). The sum is normalized to a mantissa m in [1, 2) with M fraction bits, the
// reciprocal unit gives r ~ 1/m, and lambda_1, lambda_2 are rounded to u1.BF, clamped so that
// lambda_0 = 1 - lambda_1 - lambda_2 >= 0: every result is a convex combination of the vertex
// values, so it stays within their range whatever the w ratio. Formats, widths and the error
// bound are in docs/interp.md.
#pragma once

#include <array>
#include <cstdint>

#include "fxr/common/fields.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/interp/reciprocal.hpp"
#include "fxr/setup/setup.hpp"

namespace fxr {

// The interpolators' configuration: built once by make_interp_config(), immutable afterwards.
class InterpConfig {
 public:
  const PrecisionConfig precision;
  const int product_bits;  // signed width of the widest product E_i * q_i * r (at most 128)

 private:
  InterpConfig(const PrecisionConfig& p, int bits) : precision(p), product_bits(bits) {}
  friend InterpConfig make_interp_config(const PrecisionConfig&, const Budgets&);
};

// `budgets` must be derive_budgets(precision) (InternalError otherwise). Throws ConfigError
// ("precision.recip_output_bits") when E_i * q_i * r would need more than 128 bits.
InterpConfig make_interp_config(const PrecisionConfig& precision, const Budgets& budgets);

struct InterpStats {
  std::uint64_t fragments = 0, reciprocals = 0, clamped_outside = 0;
  InterpStats& operator+=(const InterpStats& o) { return add_counters(*this, o); }
};
inline constexpr CounterField<InterpStats> kInterpStatsFields[] = {
    {"fragments", &InterpStats::fragments, "samples", "samples whose barycentrics were formed"},
    {"reciprocals", &InterpStats::reciprocals, "operations", "reciprocal unit operations"},
    {"clamped_outside", &InterpStats::clamped_outside, "samples",
     "helper samples outside the triangle whose extrapolated sum(E_j * q_j) was <= 0: negative "
     "edge values clamped to 0 (docs/interp.md, \"Samples outside\")"},
};
constexpr std::span<const CounterField<InterpStats>> stat_fields(const InterpStats*) {
  return kInterpStatsFields;
}
static_assert(table_complete(kInterpStatsFields),
              "InterpStats: a member is missing from its field table");

class Interpolator {
 public:
  explicit Interpolator(const InterpConfig& cfg);
  // Barycentrics at the centre of pixel (px, py): u1.BF each, summing to exactly 2^BF.
  std::array<std::int64_t, 3> barycentrics(const SetupTriangle& tri, int px, int py,
                                           InterpStats& stats) const;
  // Barycentrics from the three unbiased edge values at a sample and the per-vertex q (the
  // datapath behind barycentrics(); q is ignored in affine mode).
  std::array<std::int64_t, 3> barycentrics_from_edges(const std::array<fxp::i128, 3>& e,
                                                      const std::array<std::int64_t, 3>& q,
                                                      InterpStats& stats) const;
  // Attribute channels (s15.AF) at the pixel, from barycentrics: round-half-even of
  // sum(l_i * a_i) / 2^BF; channels at or above tri.num_attributes are set to 0.
  void attributes(const SetupTriangle& tri, const std::array<std::int64_t, 3>& bary,
                  std::array<std::int32_t, kMaxAttributes>& out) const;
  const Reciprocal& reciprocal() const { return recip_; }
  // Signed width of the widest product E_i * q_i * r (at most 128).
  int product_bits() const { return cfg_.product_bits; }

 private:
  InterpConfig cfg_;
  Reciprocal recip_;
};

// RGBA8 from colour attributes 0..3 (s15.AF): round-half-even of clamp(c, 0, 1) * 255 — the
// exact product c * 255 (AF fraction bits) converted to Unorm8 (fxr/common/records.hpp); the
// fragment path's int64 form, checked against Unorm8::from_scaled by tests/interp.
std::array<std::uint8_t, 4> pack_rgba8(const std::array<std::int32_t, kMaxAttributes>& attr,
                                       int attr_frac_bits);

}  // namespace fxr
