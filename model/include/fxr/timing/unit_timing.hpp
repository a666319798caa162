// fxr/timing/unit_timing.hpp — the cycle timing of the raster datapath units, as the model states
// it: latency (cycles from an accepted input to its output being valid) and initiation interval
// (cycles between accepted inputs when the output is never stalled). These are the numbers the
// SystemVerilog reference units in rtl_ref/ must meet; the lockstep cosimulation measures the RTL
// and checks it against them (docs/rtl.md). A timing model of the whole raster core will read the
// same constants.
#pragma once

namespace fxr::timing {

struct UnitTiming {
  int latency = 0;              // cycles: input handshake in cycle c -> output valid in c + latency
  int initiation_interval = 1;  // cycles between accepted inputs (1: one per cycle)
};

// 2x2 quad coverage: products, edge values at the four pixel centres, biased compare.
constexpr UnitTiming coverage_quad_timing() {
  return {3, 1};
}

// Tile classification (the walk's trivial reject / accept of one tile): products and corner
// offsets, each edge's largest and smallest corner value, sign tests.
constexpr UnitTiming tile_class_timing() {
  return {3, 1};
}

// Depth unit: sample offsets, products, sum, clamp, UNORM rounding, compare and write select.
constexpr UnitTiming depth_unit_timing() {
  return {6, 1};
}

// Reciprocal: table look-up, two stages per Newton-Raphson step (m*r, then r*(2 - m*r)), output
// rounding.
constexpr UnitTiming reciprocal_timing(int iterations) {
  return {2 * iterations + 2, 1};
}

}  // namespace fxr::timing
