// fxr/timing/logic_depth.hpp — the logic-depth model of the datapath units whose widths depend on
// the precision (docs/timing.md, "Logic depth"): each unit's critical path as a chain of adders,
// multipliers and table look-ups sized by the PrecisionConfig and its Budgets (the same units as
// the datapath cost model of docs/accuracy-vs-cost.md, along the path instead of summed), counted
// in logic levels. A stage's latency follows from its levels against a calibration point: at the
// RTL units' own widths (the default precision) the model gives the RTL's latency
// (unit_timing.hpp), and every levels_per_cycle levels more cost one pipeline register more.
// Integers only.
#pragma once

#include "fxr/common/precision.hpp"

namespace fxr::timing {

// Levels of one n-bit carry-lookahead adder, subtractor or comparator: ceil(log2 n), 1 for n <= 2.
int add_levels(int n);
// The 3:2 (carry-save) stages that reduce `rows` partial products to two: each stage turns every
// three rows into two and passes the rest, rows -> 2 * (rows / 3) + rows % 3; 0 for rows <= 2.
int wallace_stages(int rows);
// An n x m multiplier: the Wallace tree of min(n, m) rows and the final (n + m)-bit adder.
int mul_levels(int n, int m);
// A ROM addressed by `address_bits` bits: the address decode (a tree of add_levels(address_bits)
// levels), the word line and the bit-line read (1 each).
int rom_levels(int address_bits);

// The critical path of each unit, in levels (logic_depth.cpp spells every term out).
struct UnitLevels {
  int tile_walk = 0;   // tile classification: a x + b y + c at the tile's corners, the sign tests
  int coverage = 0;    // 2x2 quad coverage: the first sample's edge values, the one-pixel steps
  int depth = 0;       // depth plane at a sample, clamp, UNORM / float rounding, the depth test
  int reciprocal = 0;  // seed table, recip_iterations Newton-Raphson steps, output rounding
  int interp = 0;      // n_i = E_i q_i and their sum (perspective), lambda = n_i r, the blend
  int texture = 0;     // bilinear weights, texel x weight, the 4-term sum, the trilinear blend
  bool operator==(const UnitLevels&) const = default;
};
// `b` must be derive_budgets(p).
UnitLevels unit_levels(const PrecisionConfig& p, const Budgets& b);
UnitLevels unit_levels(const PrecisionConfig& p);  // derive_budgets(p) first

// The calibration point of `p`: the default precision (the RTL units' widths, docs/rtl.md) with
// p's structural choices, which select a different unit rather than a wider one and are
// calibrated on their own: vertex arithmetic, snap rounding, tie rule, depth format and rounding,
// depth bias forms, interpolation mode and the reciprocal's iteration count.
PrecisionConfig calibration_precision(const PrecisionConfig& p);

// calibration_latency + ceil((levels - calibration_levels) / levels_per_cycle) (a signed ceil:
// a shallower path saves a register only for every whole levels_per_cycle levels it loses), at
// least 1. levels_per_cycle >= 1.
int latency_from_levels(int calibration_latency, int levels, int calibration_levels,
                        int levels_per_cycle);

}  // namespace fxr::timing
