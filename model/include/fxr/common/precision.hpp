// fxr/common/precision.hpp — every precision knob of the raster core, and the bit budgets
// derived from them.
//
// The scene's `precision` block and the CLI's `--set precision.KEY=VALUE` fill a
// PrecisionConfig; derive_budgets() proves that every integer datapath fits its width for that
// configuration, or refuses it with a message naming the key. The derivations are written out in
// docs/formats.md; the tests in tests/setup and tests/depth drive each budget to its limit.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "fixedpoint/core.hpp"
#include "fxr/common/errors.hpp"

namespace fxr {

// The texture unit's precision knobs (PrecisionConfig::texture, scene key precision.texture;
// fxr/texture/texture.hpp uses them).
struct TexturePrecision {
  int subtexel_bits = 8;     // SB, 0..16: bilinear weights α, β as u0.SB (Vulkan
                             // subTexelPrecisionBits), round half up from the CF-bit fraction
  int lod_frac_bits = 8;     // LF, 0..16: λ as signed fixed point with LF fraction bits, and the
                             // trilinear blend weight δ = frac(λ) as u0.LF (mipmapPrecisionBits)
  int coord_frac_bits = 16;  // CF, 4..24: fraction bits of the incoming s, t (int32)
};

// Throws ConfigError naming `key_prefix` + ".subtexel_bits" etc. when a knob is out of the range
// of its key (visit_texture_keys).
void validate(const TexturePrecision& p, const std::string& key_prefix = "precision.texture");

// Which edges own the samples that lie exactly on them.
enum class TieRule : std::uint8_t {
  TopLeft,       // D3D11 / Vulkan top-left rule in framebuffer memory order (row 0 first):
                 // in GL's y-up window coordinates, left and bottom edges are inclusive.
  TopLeftYUp,    // top-left rule read in y-up window coordinates: left and top edges inclusive.
  BottomRight,   // the mirror of TopLeft: right and top edges inclusive (y-up).
  AllInclusive,  // every edge inclusive: shared-edge samples are drawn twice (for study).
  AllExclusive,  // every edge exclusive: shared-edge samples are dropped (for study).
};

enum class CullMode : std::uint8_t { None, Back, Front };
enum class DepthFormat : std::uint8_t { D16, D24, D32F };
enum class DepthFunc : std::uint8_t {
  Never,
  Less,
  Equal,
  LEqual,
  Greater,
  NotEqual,
  GEqual,
  Always
};
enum class InterpMode : std::uint8_t { Perspective, Affine };
enum class ViewportConvention : std::uint8_t {
  GL,         // x_w = (x_n + 1) * W/2 + x0 (pixel centres at half-integers)
  SeedMinus1  // the seed's x_w = x_n * W/2 + (W-1)/2 + x0
};
enum class ClipDepth : std::uint8_t {
  NegOneToOne,  // GL: z_w = (z_n + 1)/2 mapped into the depth range
  ZeroToOne     // Vulkan / D3D: z_w = z_n mapped into the depth range
};
// Depth bias (polygon offset, fxr/depth/depth_bias.hpp): r, the minimum resolvable difference
// the constant factor multiplies. UNORM n bits / D32F with e the exponent of the primitive's
// largest depth: Exact 2^-n / 2^(e-23); Double 2*2^-n / 2*2^(e-23) (Vulkan's upper bound);
// Vendor 2^-(n-1) / 2^(e-22) (the same number as Double, written as some drivers document
// it); Lsb 1/(2^n - 1), one UNORM step (D3D's "smallest representable value"; D32F: 2^(e-23)).
enum class DepthBiasR : std::uint8_t { Exact, Double, Vendor, Lsb };
// m, the polygon's maximum depth slope: max(|dz/dx|, |dz/dy|) or sqrt(dz/dx^2 + dz/dy^2).
enum class DepthBiasSlope : std::uint8_t { Max, Sqrt };
// The front end's position arithmetic (vertex transform, clipping, perspective divide, viewport):
// FP32 as a shader core computes it, or FP64 for a precision study that separates the front
// end's rounding from the raster's quantization (docs/vertex-clip.md, "The FP64 front end").
enum class VertexArithmetic : std::uint8_t { FP32, FP64 };

const char* name(TieRule);
const char* name(CullMode);
const char* name(DepthFormat);
const char* name(DepthFunc);
const char* name(InterpMode);
const char* name(ViewportConvention);
const char* name(ClipDepth);
const char* name(DepthBiasR);
const char* name(DepthBiasSlope);
const char* name(VertexArithmetic);
bool parse(const std::string&, TieRule&);
bool parse(const std::string&, CullMode&);
bool parse(const std::string&, DepthFormat&);
bool parse(const std::string&, DepthFunc&);
bool parse(const std::string&, InterpMode&);
bool parse(const std::string&, ViewportConvention&);
bool parse(const std::string&, ClipDepth&);
bool parse(const std::string&, DepthBiasR&);
bool parse(const std::string&, DepthBiasSlope&);
bool parse(const std::string&, VertexArithmetic&);
// The names parse() accepts for an enum, joined with ", " (for error messages and --help).
template <class E>
std::string names_of();

// Tile sizes are distinct powers of two in [kMinTileSize, kMaxTileSize], each dividing the one
// before, so a walk has at most kMaxTileLevels levels (derive_budgets() checks the rule; the
// rasterizer and the timing model size their per-level arrays by it).
inline constexpr int kMinTileSize = 2, kMaxTileSize = 1024;
inline constexpr int kMaxTileLevels = 10;  // log2(kMaxTileSize / kMinTileSize) + 1
static_assert((kMaxTileSize >> (kMaxTileLevels - 1)) == kMinTileSize);

struct PrecisionConfig {
  // -- front end (vertex, clip, viewport) --
  VertexArithmetic vertex_arithmetic = VertexArithmetic::FP32;

  // -- setup / snapping --
  int subpixel_bits = 8;  // S, 0..16
  fxp::Quant snap_rounding = fxp::Quant::RndConv;
  TieRule tie_rule = TieRule::TopLeft;
  int guard_band_bits = 13;    // window x, y are clipped to [-2^g + 1, 2^g - 1] pixels
  int max_viewport_bits = 12;  // viewport extent and origin + extent at most 2^v pixels (v <= g)

  // -- rasterizer --
  std::vector<int> tile_levels{64, 16, 4};  // powers of two, decreasing, each dividing the one
                                            // before; the last >= 2; 2x2 quads inside the last

  // -- depth --
  DepthFormat depth_format = DepthFormat::D24;
  fxp::Quant depth_rounding = fxp::Quant::RndConv;  // UNORM conversion: rnd_conv or trn
  int depth_vertex_frac_bits = 32;  // ZF: FP32 window z is quantized to u0.ZF per vertex
  int depth_plane_guard_bits = 4;   // k: plane coefficients carry enough bits that the plane's
                                    // error at any sample is below 2^-k output LSB
  DepthBiasR depth_bias_r = DepthBiasR::Exact;            // depth bias: r convention
  DepthBiasSlope depth_bias_slope = DepthBiasSlope::Max;  // depth bias: m, max or sqrt form

  // -- interpolators --
  InterpMode interpolation = InterpMode::Perspective;
  int inv_w_bits = 30;         // QF: 1/w per vertex as a block-normalized u0.QF
  int bary_frac_bits = 16;     // BF: perspective barycentrics as u1.BF
  int attr_frac_bits = 16;     // AF: attributes as s15.AF
  int recip_input_bits = 24;   // M: reciprocal unit input mantissa fraction bits
  int recip_table_bits = 8;    // T: seed table index bits
  int recip_iterations = 1;    // Newton-Raphson steps after the seed
  int recip_output_bits = 24;  // R: reciprocal output fraction bits

  // -- texture unit (fxr/texture/texture.hpp, key precision.texture) --
  TexturePrecision texture;
};

// ---- the precision keys, declared once ----
//
// One key of the precision block (scene key precision.NAME, --set precision.NAME=VALUE): its
// name, unit and meaning, and for an integer key its range, which derive_budgets() checks. The
// loader (model/src/scene/load_precision.cpp), precision_to_json(), the range checks and
// `fxraster info --fields` all walk the same visit functions below, so a key added there is
// parsed, written, checked and listed.
struct PrecisionKey {
  const char* name;
  const char* unit;  // "bits", "steps", or "" for a named choice
  const char* desc;
  int lo = 0, hi = 0;  // integer keys: the range
};

// v(key, member) for each texture-unit key (precision.texture.NAME), in documentation order.
template <class T, class V>  // T = TexturePrecision or const TexturePrecision
void visit_texture_keys(T& t, V&& v) {
  v(PrecisionKey{"subtexel_bits", "bits",
                 "SB: bilinear weights as u0.SB (Vulkan subTexelPrecisionBits)", 0, 16},
    t.subtexel_bits);
  v(PrecisionKey{"lod_frac_bits", "bits",
                 "LF: fraction bits of lambda and of the trilinear weight (mipmapPrecisionBits)", 0,
                 16},
    t.lod_frac_bits);
  v(PrecisionKey{"coord_frac_bits", "bits", "CF: fraction bits of the incoming s, t", 4, 24},
    t.coord_frac_bits);
}

// v(key, member) for each key of the precision block, in documentation order. member is an int,
// one of the enums above, an fxp::Quant, the tile-level list (std::vector<int>) or, for
// "texture", the TexturePrecision group (whose keys visit_texture_keys() lists).
template <class P, class V>  // P = PrecisionConfig or const PrecisionConfig
void visit_precision_keys(P& p, V&& v) {
  v(PrecisionKey{"vertex_arithmetic", "",
                 "front end positions (transform, clip, divide, viewport): fp32 or fp64"},
    p.vertex_arithmetic);
  v(PrecisionKey{"subpixel_bits", "bits", "S: vertices snap to a 2^-S pixel grid", 0, 16},
    p.subpixel_bits);
  v(PrecisionKey{"snap_rounding", "", "rounding of the snap to the subpixel grid"},
    p.snap_rounding);
  v(PrecisionKey{"tie_rule", "", "which edges own the samples exactly on them"}, p.tie_rule);
  v(PrecisionKey{"guard_band_bits", "bits",
                 "g: window x, y are clipped to [-2^g + 1, 2^g - 1] pixels", 4, 20},
    p.guard_band_bits);
  v(PrecisionKey{"max_viewport_bits", "bits",
                 "v: the viewport lies inside [0, 2^v) pixels (v <= g)", 1, 16},
    p.max_viewport_bits);
  v(PrecisionKey{"tile_levels", "pixels",
                 "tile sizes of the walk: decreasing powers of two in [2, 1024], each dividing the "
                 "one before"},
    p.tile_levels);
  v(PrecisionKey{"depth_format", "", "stored depth: d16, d24 (UNORM) or d32f"}, p.depth_format);
  v(PrecisionKey{"depth_rounding", "", "UNORM depth conversion: rnd_conv or trn"},
    p.depth_rounding);
  v(PrecisionKey{"depth_vertex_frac_bits", "bits", "ZF: vertex depth quantized to u0.ZF", 8, 60},
    p.depth_vertex_frac_bits);
  v(PrecisionKey{"depth_plane_guard_bits", "bits",
                 "k: the plane's error at any sample is below 2^-k output LSB", 1, 16},
    p.depth_plane_guard_bits);
  v(PrecisionKey{"depth_bias_r", "", "depth bias: the r convention"}, p.depth_bias_r);
  v(PrecisionKey{"depth_bias_slope", "", "depth bias: m, the max or sqrt form"},
    p.depth_bias_slope);
  v(PrecisionKey{"interpolation", "", "perspective-correct or affine attributes"}, p.interpolation);
  v(PrecisionKey{"inv_w_bits", "bits", "QF: 1/w per vertex as a block-normalized u0.QF", 8, 40},
    p.inv_w_bits);
  v(PrecisionKey{"bary_frac_bits", "bits", "BF: perspective barycentrics as u1.BF", 4, 30},
    p.bary_frac_bits);
  v(PrecisionKey{"attr_frac_bits", "bits", "AF: attributes as s15.AF", 4, 16}, p.attr_frac_bits);
  v(PrecisionKey{"recip_input_bits", "bits", "M: reciprocal input mantissa fraction bits", 4, 40},
    p.recip_input_bits);
  v(PrecisionKey{"recip_table_bits", "bits",
                 "T: reciprocal seed table index bits (at most recip_input_bits)", 1, 16},
    p.recip_table_bits);
  v(PrecisionKey{"recip_iterations", "steps", "Newton-Raphson steps after the seed", 0, 4},
    p.recip_iterations);
  v(PrecisionKey{"recip_output_bits", "bits", "R: reciprocal output fraction bits", 4, 40},
    p.recip_output_bits);
  v(PrecisionKey{"texture", "", "the texture unit (precision.texture.*)"}, p.texture);
}

// Widths that a configuration needs, derived (and checked) by derive_budgets().
struct Budgets {
  int coord_bits = 0;        // signed width of internal vertex coordinates (units 2^-(S+1) px)
  int edge_coef_bits = 0;    // signed width of A and B
  int edge_value_bits = 0;   // signed width of E = A*x + B*y + C and of C
  int edge_accum_bits = 0;   // the walk's accumulator width: 64, the one datapath (<= 64 checked)
  int depth_out_bits = 0;    // n for UNORM, ZF for D32F (the plane's integer scale)
  int depth_plane_frac = 0;  // P: fraction bits of the depth plane below the output LSB
  int depth_coef_bits = 0;   // signed width of the depth plane coefficients dz/dx, dz/dy
  int depth_eval_bits = 0;   // widest partial sum of the plane evaluation (must be <= 127)
  int depth_num_bits = 0;    // widest intermediate of depth plane setup (must be <= 127)
  int persp_sum_bits = 0;    // width of sum(E_i * q_i)
  std::string str() const;   // one line per budget, for `fxraster info`
  bool operator==(const Budgets&) const = default;
};

// Checks ranges and budgets; throws ConfigError naming "precision.KEY" when the configuration
// is out of range or no supported width fits.
Budgets derive_budgets(const PrecisionConfig& cfg);

}  // namespace fxr
