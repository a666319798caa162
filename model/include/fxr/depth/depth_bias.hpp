// fxr/depth/depth_bias.hpp — depth bias (polygon offset), applied to the depth plane at setup.
// Integer only: the factors are converted to fixed point once, at configuration time.
//
// Follows the Vulkan spec, `primsrast` § "Depth Bias": o = m * depthBiasSlopeFactor +
// r * depthBiasConstantFactor, then clamped by depthBiasClamp (clamp > 0: min(o, clamp); clamp
// < 0: max(o, clamp); 0: no clamp), with m = sqrt((dz/dx)^2 + (dz/dy)^2) or its approximation
// max(|dz/dx|, |dz/dy|) (PrecisionConfig::depth_bias_slope), and r per DepthBiasR. The offset is
// added to the plane (z0 and the clamp range [zmin, zmax], the latter then clamped to the
// format's [0, 1]), so the fragment path (depth_quad) is unchanged. Formats, budget and the
// rounding are in docs/depth.md, "Depth bias".
#pragma once

#include <cstdint>

#include "fxr/common/precision.hpp"
#include "fxr/depth/depth.hpp"

namespace fxr {

// Fixed-point formats of the factors (docs/depth.md): constant s24.16, slope s16.16, clamp
// s1.48 in window depth; each is the double rounded to nearest even at configuration time.
inline constexpr int kDepthBiasFactorFrac = 16;
inline constexpr int kDepthBiasClampFrac = 48;
inline constexpr double kDepthBiasConstantMax = 16777216.0;  // |constant| <= 2^24
inline constexpr double kDepthBiasSlopeMax = 65536.0;        // |slope| <= 2^16

struct DepthBiasFactors {
  std::int64_t constant_q = 0;  // constant factor * 2^16
  std::int64_t slope_q = 0;     // slope factor * 2^16
  std::int64_t clamp_q = 0;     // clamp * 2^48, in [-2^48, 2^48]; 0: no clamp
  bool enabled() const { return constant_q != 0 || slope_q != 0; }
};

// The doubles of a scene's depth_bias block in fixed point. Throws ConfigError naming
// "depth_bias.constant" / ".slope" / ".clamp" for a non-finite or out-of-range value.
DepthBiasFactors depth_bias_factors(double constant, double slope, double clamp);

// Per-configuration state of the bias unit (made once by RasterCore).
struct DepthBiasSetup {
  bool enabled = false;
  DepthBiasFactors factors;
  DepthFormat format = DepthFormat::D24;
  DepthBiasR r = DepthBiasR::Exact;
  DepthBiasSlope slope = DepthBiasSlope::Max;
  int n = 24;                 // Budgets::depth_out_bits (ZF for D32F)
  int P = 0;                  // plane fraction bits below the output LSB
  int S = 8;                  // subpixel bits: one pixel is 2^(S+1) internal units
  int zf = 32;                // ZF (D32F scale)
  fxp::i128 clamp_plane = 0;  // the clamp in plane units (RNE), 0: none
  fxp::i128 full = 0;         // plane value of depth 1.0: (2^n - 1) 2^P, D32F 2^(ZF+P)
  fxp::i128 sat = 0;          // 2^(n+P): |o| saturates here (beyond the whole range)
};

// Throws ConfigError("depth_bias", ...) when the bias budget (n + P <= 107, constant term
// <= 2^107) does not hold for an enabled bias.
DepthBiasSetup make_depth_bias(const DepthBiasFactors& f, const PrecisionConfig& p,
                               const Budgets& b);

// The intermediate values of one offset computation, for the tests.
struct DepthBiasTrace {
  fxp::u128 mx = 0, my = 0, m = 0;  // slopes per pixel (plane units), m
  fxp::i128 r_num = 0;              // r = r_num * 2^r_exp plane units
  int r_exp = 0;
  bool slope_saturated = false;
  fxp::i128 slope_term = 0, const_term = 0;  // each rounded to nearest even, plane units
  fxp::i128 unclamped = 0;                   // slope_term + const_term
  fxp::i128 o = 0;                           // after depthBiasClamp and saturation to +-sat
};

// The offset o of a plane (plane units, 2^-P output LSB).
fxp::i128 depth_bias_offset(const DepthBiasSetup& s, const DepthPlane& plane,
                            DepthBiasTrace* trace = nullptr);

// Adds o to the plane: z0 += o, [zmin, zmax] += o then clamped to [0, full].
void apply_depth_bias(const DepthBiasSetup& s, DepthPlane& plane);

// round(sqrt(a^2 + b^2)) (to nearest; a tie cannot occur), exact for all a, b < 2^127.
fxp::u128 hypot_round(fxp::u128 a, fxp::u128 b);

}  // namespace fxr
