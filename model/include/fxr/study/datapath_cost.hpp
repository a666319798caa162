// fxr/study/datapath_cost.hpp — a proxy for the hardware cost of a precision configuration:
// the adders and multipliers the raster core's datapath forms, sized by the configuration's
// fields and the widths derive_budgets() proves for it, counted in full-adder equivalents.
//
// What is counted, the formulas per block, the rules (an n-bit adder ~ n, an n x m multiplier
// ~ n*m, a rounding ~ an adder as wide as the value rounded) and the limits of the proxy are in
// docs/accuracy-vs-cost.md, "The datapath cost model"; tests/study derives the numbers of two
// configurations by hand. It is for comparing configurations with each other (a sweep's cost
// column), not a synthesis result: no timing closure, no sharing, no control or registers.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fxr/common/precision.hpp"

namespace fxr {

// A proxy for the datapath's hardware cost (docs/accuracy-vs-cost.md, "The datapath cost model"):
// full-adder equivalents (an n-bit adder ~ n, an n x m multiplier ~ n*m) per block, ROM bits
// separately, and framebuffer traffic in bytes per covered sample. Units that work per sample are
// counted four times, once per sample of a 2x2 quad (the quad's samples in parallel); setup's
// units once (one triangle at a time).
struct DatapathCost {
  std::uint64_t edge_fa = 0;         // setup's edge coefficient products + the rasterizer's
                                     // per-sample edge evaluators
  std::uint64_t depth_fa = 0;        // depth plane evaluation (and its setup products)
  std::uint64_t persp_fa = 0;        // E_i * q_i products and the perspective sum (affine: none)
  std::uint64_t recip_fa = 0;        // the reciprocal unit's multipliers and adders (k steps,
                                     // unrolled; four units in perspective mode, one in affine)
  std::uint64_t recip_rom_bits = 0;  // 2^T x W: the seed table's contents, one copy
  std::uint64_t interp_fa = 0;       // lambda products and an RGBA (4-channel) attribute blend
  std::uint64_t texture_fa = 0;      // one bilinear RGBA filter and the trilinear level blend
                                     // (not the LOD unit: see the doc)
  std::uint64_t total_fa = 0;        // the sum of the *_fa fields
  int depth_bytes = 0;  // depth bytes read + written per covered sample: D16 2 + 2; D24 4 + 4
                        // (a 32-bit word, as X8_D24 / D24S8 and the model's depth buffer);
                        // D32F 4 + 4
  int color_bytes = 0;  // colour bytes written per covered sample (RGBA8, no blending: 4)
};

// The cost of the datapath that `p` describes. `b` must be derive_budgets(p) (InternalError
// otherwise, as make_interp_config checks it).
DatapathCost datapath_cost(const PrecisionConfig& p, const Budgets& b);

// The cost as named columns in a fixed order, for CSV output: cost_edge_fa, cost_depth_fa,
// cost_persp_fa, cost_recip_fa, cost_interp_fa, cost_texture_fa, cost_total_fa,
// cost_recip_rom_bits, bytes_depth, bytes_color.
std::vector<std::pair<std::string, std::uint64_t>> datapath_cost_columns(const DatapathCost& c);

}  // namespace fxr
