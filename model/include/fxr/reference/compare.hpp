// fxr/reference/compare.hpp — the error of a model framebuffer against the float64 reference:
// coverage and fragment-count mismatches, depth error in LSB (UNORM) or ulps (D32F) and in
// eye-space units, colour error in 8-bit units with PSNR, and difference images for the writers.
// Every metric is defined in docs/reference.md ("Error metrics").
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fxr/pipeline/framebuffer.hpp"
#include "fxr/reference/reference.hpp"
#include "fxr/scene/scene.hpp"

namespace fxr {

// An RGBA8 image for the writers; row-major, row 0 = the bottom row (as the framebuffer).
struct Image8 {
  int width = 0, height = 0;
  std::vector<std::array<std::uint8_t, 4>> rgba;
};

struct CompareReport {
  int width = 0, height = 0;
  DepthFormat depth_format = DepthFormat::D24;

  // Coverage. "Written" is the final state a pixel shows: some fragment passed the depth test
  // and left a colour or depth different from the clear values (docs/reference.md).
  std::uint64_t pixels = 0;
  std::uint64_t written_model = 0, written_reference = 0, written_both = 0;
  std::uint64_t written_model_only = 0, written_reference_only = 0;
  std::uint64_t coverage_mismatch = 0;  // written_model_only + written_reference_only
  std::uint64_t fragments_model = 0, fragments_reference = 0;
  std::uint64_t fragment_count_mismatch = 0;  // pixels whose fragment counts differ

  // Depth over the pixels written in both: UNORM |stored - ref * (2^n - 1)| in LSB; D32F
  // |stored - ref| in ulps of binary32 at ref.
  std::string depth_unit = "lsb";
  double depth_max = 0, depth_mean = 0;
  double depth_p50 = 0, depth_p99 = 0;  // nearest-rank percentiles of the same errors
  std::uint64_t depth_over_1 = 0;       // pixels with an error above 1 LSB (ulp)
  // Eye-space depth (-z_eye, scene units) of both values through the projection's near/far;
  // absent when the projection or depth range cannot be inverted (EyeDepthMap).
  bool eye_available = false;
  double eye_max = 0, eye_mean = 0;
  double eye_rel_max = 0;  // max |eye_model - eye_ref| / eye_ref

  // Colour in 8-bit units over all pixels, R, G and B: |model - ref * 255|.
  double color_max = 0, color_mean = 0, color_mse = 0;
  std::optional<double> psnr_db;  // 10 log10(255^2 / mse); absent when mse = 0
  double alpha_max = 0;
  int color_max_lsb = 0;               // max |model - round_half_even(ref * 255)|, RGBA
  std::uint64_t color_pixels_off = 0;  // pixels with some channel != the rounded reference

  // Sections coverage, depth, eye_depth, color, in this order (stable for stats.json).
  nlohmann::ordered_json to_json() const;
};

// Throws std::invalid_argument when the sizes differ.
CompareReport compare(const Framebuffer& fb, const ReferenceImage& ref, const Scene& scene);

// Shadow classification against the reference's exact geometric shadows. A pixel is shadowed
// in a renderer where its RGBA8 colour (the reference's rounded half to even, as compare()
// rounds it) differs between the scene and the same scene with no light casting shadows. Over
// the pixels written in both shadowed renders (model coverage > 0, reference written):
struct ShadowReport {
  std::uint64_t compared = 0;            // pixels written in both renders
  std::uint64_t reference_shadowed = 0;  // of those, shadowed in the reference
  std::uint64_t model_shadowed = 0;      // shadowed in the model
  std::uint64_t mismatch = 0;            // shadowed in one and not the other (acne, peter-panning,
                                         // the map's resolution at the edges)
};
// Throws std::invalid_argument when the sizes differ.
ShadowReport compare_shadows(const Framebuffer& model, const Framebuffer& model_unshadowed,
                             const ReferenceImage& ref, const ReferenceImage& ref_unshadowed);

// |model - ref * 255| * scale per RGB channel, rounded and clamped to 255; alpha 255.
Image8 color_diff_image(const Framebuffer& fb, const ReferenceImage& ref, double scale = 16);

// Depth error heat map: pixels written in both get a ramp blue (0) - green - yellow - red
// (full_scale and above) of the depth error in LSB/ulps; written by the model only: magenta;
// by the reference only: cyan; by neither: black. full_scale <= 0: the 99th percentile of the
// errors (element floor(0.99 (m - 1)) of the m sorted errors; 1 if that is 0).
Image8 depth_error_image(const Framebuffer& fb, const ReferenceImage& ref, const Scene& scene,
                         double full_scale = 0);

}  // namespace fxr
