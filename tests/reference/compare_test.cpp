// compare() on synthetic framebuffers and reference images with known differences: PSNR of a
// known error (values from the closed form 20 log10(255 / e), evaluated separately), depth errors
// in LSB and ulps, eye-space error through the hand formula d = 2fn / ((f+n) - z_n (f-n)),
// coverage and fragment-count mismatches, the JSON report and the difference images.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "fxr/reference/compare.hpp"

namespace fxr {
namespace {

constexpr int W = 4, H = 2;
constexpr std::array<std::uint8_t, 4> kClear8{0, 0, 0, 255};

Scene scene_for(DepthFormat fmt) {
  Scene s;
  s.width = W;
  s.height = H;
  s.viewport = {0, 0, W, H};
  s.clear_color = {0, 0, 0, 1};
  s.clear_depth = 1.0;
  s.precision.depth_format = fmt;
  return s;
}

std::uint32_t clear_stored(DepthFormat fmt) {
  return fmt == DepthFormat::D16   ? 0xffffu
         : fmt == DepthFormat::D24 ? 0xffffffu
                                   : std::bit_cast<std::uint32_t>(1.0f);
}

Framebuffer model_fb(DepthFormat fmt) {
  return Framebuffer(W, H, fmt, kClear8, clear_stored(fmt));
}

// A reference image where every pixel is written with colour `rgba` and depth `depth`.
ReferenceImage reference(std::array<double, 4> rgba, double depth) {
  ReferenceImage r;
  r.width = W;
  r.height = H;
  const std::size_t n = W * H;
  r.rgba.assign(n, rgba);
  r.depth.assign(n, depth);
  r.eye_depth.assign(n, 1.0);
  r.fragments.assign(n, 1);
  r.written.assign(n, 1);
  return r;
}

void fill_model(Framebuffer& fb, std::array<std::uint8_t, 4> c, std::uint32_t depth) {
  for (std::size_t i = 0; i < fb.color.size(); ++i) {
    fb.color[i] = c;
    fb.depth.at(int(i % W), int(i / W)) = depth;
    fb.coverage[i] = 1;
  }
}

TEST(Compare, PsnrOfAHalfLsbErrorEverywhere) {
  // Reference 0.5 -> 127.5 in 8-bit units; the model stores 128: |e| = 0.5 on every R, G, B, so
  // MSE = 0.25 and PSNR = 20 log10(255 / 0.5) = 54.15140352195873 dB.
  const Scene s = scene_for(DepthFormat::D24);
  Framebuffer fb = model_fb(DepthFormat::D24);
  fill_model(fb, {128, 128, 128, 255}, 8388608);
  const CompareReport r = compare(fb, reference({0.5, 0.5, 0.5, 1.0}, 0.5), s);
  EXPECT_DOUBLE_EQ(r.color_max, 0.5);
  EXPECT_DOUBLE_EQ(r.color_mean, 0.5);
  EXPECT_DOUBLE_EQ(r.color_mse, 0.25);
  ASSERT_TRUE(r.psnr_db.has_value());
  EXPECT_NEAR(*r.psnr_db, 54.15140352195873, 1e-9);
  EXPECT_EQ(r.alpha_max, 0);
  EXPECT_EQ(r.color_max_lsb, 0);  // 127.5 rounds half to even: 128
  EXPECT_EQ(r.color_pixels_off, 0u);
}

TEST(Compare, PsnrOfOneChannelOffByThree) {
  // Reference exactly 51/255 (0.2); one pixel's R is 54: squared error 9 over 8 pixels x 3
  // channels, MSE = 9/24, PSNR = 10 log10(255^2 / 0.375) = 52.390490931401914 dB.
  const Scene s = scene_for(DepthFormat::D24);
  Framebuffer fb = model_fb(DepthFormat::D24);
  fill_model(fb, {51, 51, 51, 255}, 0);
  fb.color[5][0] = 54;
  const CompareReport r = compare(fb, reference({0.2, 0.2, 0.2, 1.0}, 0.0), s);
  EXPECT_NEAR(r.color_max, 3.0, 1e-9);
  EXPECT_NEAR(r.color_mse, 9.0 / 24, 1e-9);
  ASSERT_TRUE(r.psnr_db.has_value());
  EXPECT_NEAR(*r.psnr_db, 52.390490931401914, 1e-9);
  EXPECT_EQ(r.color_max_lsb, 3);
  EXPECT_EQ(r.color_pixels_off, 1u);
  // Identical images have no PSNR (infinite): null in JSON.
  fb.color[5][0] = 51;
  const CompareReport same = compare(fb, reference({0.2, 0.2, 0.2, 1.0}, 0.0), s);
  EXPECT_FALSE(same.psnr_db.has_value());
  EXPECT_TRUE(same.to_json()["color"]["psnr_db"].is_null());
}

TEST(Compare, DepthErrorInUnormLsb) {
  for (DepthFormat fmt : {DepthFormat::D16, DepthFormat::D24}) {
    const double scale = fmt == DepthFormat::D16 ? 65535.0 : 16777215.0;
    const Scene s = scene_for(fmt);
    Framebuffer fb = model_fb(fmt);
    ReferenceImage ref = reference({0.5, 0.5, 0.5, 1}, 0.5);
    // Pixel errors by hand: 0.5 * scale = (scale - 1)/2 + 1/2, so the stored (scale+1)/2 is
    // 1/2 LSB off; at pixel 3 the reference is 0.25 -> 0.25 * scale, the model stores
    // floor(0.25 * scale) + 3 = 0.25 * scale + 2.25 (scale = 3 mod 4: the fraction is 3/4).
    fill_model(fb, {128, 128, 128, 255}, std::uint32_t((scale + 1) / 2));
    ref.depth[3] = 0.25;
    const std::uint32_t q = std::uint32_t(std::floor(0.25 * scale)) + 3;
    fb.depth.at(3, 0) = q;
    const CompareReport r = compare(fb, ref, s);
    EXPECT_EQ(r.depth_unit, "lsb");
    EXPECT_EQ(r.written_both, 8u);
    EXPECT_NEAR(r.depth_max, 2.25, 1e-6);
    EXPECT_NEAR(r.depth_mean, (7 * 0.5 + 2.25) / 8, 1e-6);
    EXPECT_EQ(r.depth_over_1, 1u);
    // Nearest rank of 8 errors {0.5 x7, 2.25}: p50 is the 4th smallest, p99 the 8th.
    EXPECT_NEAR(r.depth_p50, 0.5, 1e-6);
    EXPECT_NEAR(r.depth_p99, 2.25, 1e-6);
  }
}

TEST(Compare, DepthErrorInFloatUlps) {
  const Scene s = scene_for(DepthFormat::D32F);
  Framebuffer fb = model_fb(DepthFormat::D32F);
  ReferenceImage ref = reference({0, 0, 0, 1}, 0.5);
  fill_model(fb, {0, 0, 0, 255}, std::bit_cast<std::uint32_t>(0.5f));
  for (auto& c : fb.color)
    c = {1, 0, 0, 255};  // not the clear colour: every pixel is written
  for (auto& c : ref.rgba)
    c = {1.0 / 255, 0, 0, 1};
  fb.depth.at(1, 0) = std::bit_cast<std::uint32_t>(0.5f) + 2;  // 2 ulps of 2^-24 above 0.5
  ref.depth[2] = 0.75;
  fb.depth.at(2, 0) = std::bit_cast<std::uint32_t>(0.75f) - 1;  // 1 ulp below 0.75
  const CompareReport r = compare(fb, ref, s);
  EXPECT_EQ(r.depth_unit, "ulp");
  EXPECT_EQ(r.written_both, 8u);
  EXPECT_NEAR(r.depth_max, 2.0, 1e-9);
  // Pixel 2: the reference 0.75 is in [0.5, 1): ulp 2^-24, error 2^-24 -> 1.
  EXPECT_NEAR(r.depth_mean, 3.0 / 8, 1e-9);
  EXPECT_EQ(r.depth_over_1, 1u);
}

TEST(Compare, EyeSpaceErrorThroughNearFar) {
  // Perspective n = 1, f = 10 (GL): eye distance from window depth z_w is
  // d = 2fn / ((f+n) - (2 z_w - 1)(f-n)).
  const double n = 1, f = 10;
  auto eye = [&](double zw) { return 2 * f * n / ((f + n) - (2 * zw - 1) * (f - n)); };
  const Scene s = scene_for(DepthFormat::D24);
  Framebuffer fb = model_fb(DepthFormat::D24);
  ReferenceImage ref = reference({0.5, 0.5, 0.5, 1}, 0.9);
  ref.matrices.projection = glm::dmat4(0.0);
  ref.matrices.projection[0][0] = 1;
  ref.matrices.projection[1][1] = 1;
  ref.matrices.projection[2][2] = -(f + n) / (f - n);
  ref.matrices.projection[3][2] = -2 * f * n / (f - n);
  ref.matrices.projection[2][3] = -1;
  const std::uint32_t stored = 15099500;  // 0.9 * (2^24 - 1) = 15099493.5: 6.5 LSB off
  fill_model(fb, {128, 128, 128, 255}, stored);
  const CompareReport r = compare(fb, ref, s);
  ASSERT_TRUE(r.eye_available);
  const double expect = std::fabs(eye(stored / 16777215.0) - eye(0.9));
  EXPECT_NEAR(r.eye_max, expect, 1e-9 * expect);
  EXPECT_NEAR(r.eye_mean, expect, 1e-9 * expect);
  EXPECT_NEAR(r.eye_rel_max, expect / eye(0.9), 1e-9);
  EXPECT_NEAR(r.depth_max, 6.5, 1e-6);
  // The identity projection has a constant w row and a z row: still invertible (ortho-like).
  ReferenceImage ortho = ref;
  ortho.matrices.projection = glm::dmat4(1.0);
  EXPECT_TRUE(compare(fb, ortho, s).eye_available);
}

TEST(Compare, CoverageAndFragmentCountMismatches) {
  const Scene s = scene_for(DepthFormat::D24);
  Framebuffer fb = model_fb(DepthFormat::D24);
  ReferenceImage ref = reference({0.5, 0.5, 0.5, 1}, 0.5);
  fill_model(fb, {128, 128, 128, 255}, 8388608);
  // Pixel 0: written by the model only. Pixel 1: by the reference only. Pixel 2: the model
  // generated 2 fragments, the reference 1. Pixel 3: covered by the model but its fragment
  // failed the depth test (clear colour and depth remain): not written, as in the reference.
  ref.written[0] = 0;
  ref.fragments[0] = 0;
  ref.rgba[0] = {0, 0, 0, 1};
  ref.depth[0] = 1.0;
  fb.coverage[1] = 0;
  fb.color[1] = kClear8;
  fb.depth.at(1, 0) = 0xffffff;
  fb.coverage[2] = 2;
  ref.written[3] = 0;
  ref.rgba[3] = {0, 0, 0, 1};
  ref.depth[3] = 1.0;
  fb.color[3] = kClear8;
  fb.depth.at(3, 0) = 0xffffff;
  const CompareReport r = compare(fb, ref, s);
  EXPECT_EQ(r.pixels, 8u);
  EXPECT_EQ(r.written_model, 6u);
  EXPECT_EQ(r.written_reference, 6u);
  EXPECT_EQ(r.written_both, 5u);
  EXPECT_EQ(r.written_model_only, 1u);
  EXPECT_EQ(r.written_reference_only, 1u);
  EXPECT_EQ(r.coverage_mismatch, 2u);
  EXPECT_EQ(r.fragment_count_mismatch, 3u);  // pixels 0, 1, 2
  EXPECT_EQ(r.fragments_model, 8u);          // 1 + 0 + 2 + 1 + 4
  EXPECT_EQ(r.fragments_reference, 7u);      // 0 + 1 + 1 + 1 + 4

  const nlohmann::ordered_json j = r.to_json();
  EXPECT_EQ(j["coverage"]["mismatch"], 2);
  EXPECT_EQ(j["coverage"]["fragment_count_mismatch"], 3);
  EXPECT_EQ(j["depth"]["format"], "d24");
  EXPECT_EQ(j["depth"]["unit"], "lsb");
  // Sections in a fixed order.
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it)
    keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"width", "height", "coverage", "depth", "eye_depth",
                                            "color"}));

  // Depth heat map: model-only magenta, reference-only cyan, neither black, both on the ramp
  // (all errors 0.5 = the 99th percentile: red).
  const Image8 heat = depth_error_image(fb, ref, s);
  EXPECT_EQ(heat.rgba[0], (std::array<std::uint8_t, 4>{255, 0, 255, 255}));
  EXPECT_EQ(heat.rgba[1], (std::array<std::uint8_t, 4>{0, 255, 255, 255}));
  EXPECT_EQ(heat.rgba[3], (std::array<std::uint8_t, 4>{0, 0, 0, 255}));
  EXPECT_EQ(heat.rgba[2], (std::array<std::uint8_t, 4>{255, 0, 0, 255}));
  // With a full scale of 1.5 LSB an error of 0.5 is a third of the ramp: green.
  const Image8 heat2 = depth_error_image(fb, ref, s, 1.5);
  EXPECT_EQ(heat2.rgba[2], (std::array<std::uint8_t, 4>{0, 255, 0, 255}));
}

TEST(Compare, HeatMapScaleIgnoresOutliers) {
  // 10x10 D24, reference depth 0.5 (8388607.5 in LSB): pixel k < 99 stores 8388608 + k (error
  // k + 0.5), pixel 99 is an outlier 100000 LSB off. Sorted errors: element floor(0.99 * 99) =
  // 98 is 98.5, the default full scale.
  Scene s = scene_for(DepthFormat::D24);
  s.width = s.height = 10;
  Framebuffer fb(10, 10, DepthFormat::D24, kClear8, 0xffffff);
  ReferenceImage ref;
  ref.width = ref.height = 10;
  ref.rgba.assign(100, {0.5, 0.5, 0.5, 1});
  ref.depth.assign(100, 0.5);
  ref.eye_depth.assign(100, 1);
  ref.fragments.assign(100, 1);
  ref.written.assign(100, 1);
  for (int k = 0; k < 100; ++k) {
    fb.color[k] = {128, 128, 128, 255};
    fb.coverage[k] = 1;
    fb.depth.at(k % 10, k / 10) = 8388608 + (k < 99 ? k : 100000);
  }
  const Image8 heat = depth_error_image(fb, ref, s);
  const std::array<std::uint8_t, 4> red{255, 0, 0, 255};
  EXPECT_EQ(heat.rgba[99], red);    // saturated
  EXPECT_EQ(heat.rgba[98], red);    // the full scale itself
  EXPECT_GT(heat.rgba[0][2], 240);  // 0.5 / 98.5 of the ramp: still blue
  EXPECT_LT(heat.rgba[0][1], 10);
}

TEST(Compare, ColourDifferenceImage) {
  const Scene s = scene_for(DepthFormat::D24);
  Framebuffer fb = model_fb(DepthFormat::D24);
  fill_model(fb, {128, 128, 128, 255}, 8388608);
  fb.color[6] = {140, 120, 128, 255};
  const ReferenceImage ref = reference({0.5, 0.5, 0.5, 1}, 0.5);
  const Image8 d = color_diff_image(fb, ref, 16);
  // |128 - 127.5| * 16 = 8; |140 - 127.5| * 16 = 200; |120 - 127.5| * 16 = 120.
  EXPECT_EQ(d.rgba[0], (std::array<std::uint8_t, 4>{8, 8, 8, 255}));
  EXPECT_EQ(d.rgba[6], (std::array<std::uint8_t, 4>{200, 120, 8, 255}));
  const Image8 d2 = color_diff_image(fb, ref, 64);  // 12.5 * 64 = 800: clamped
  EXPECT_EQ(d2.rgba[6][0], 255);
}

TEST(Compare, SizeMismatchIsRefused) {
  const Scene s = scene_for(DepthFormat::D24);
  const Framebuffer fb(3, 2, DepthFormat::D24, kClear8, 0xffffff);
  EXPECT_THROW(compare(fb, reference({0, 0, 0, 1}, 1), s), std::invalid_argument);
}

}  // namespace
}  // namespace fxr

namespace fxr {
namespace {

// compare_shadows on four 4x1 images written by hand: pixel 0 shadowed in both, 1 in the
// reference only (acne would be the other way), 2 in the model only, 3 in neither; a fifth
// column is unwritten in the model and must not count. The reference's colours differ by less
// than half an 8-bit step at pixel 3 (not shadowed at RGBA8).
TEST(CompareShadows, ClassifiesByTheColourChangeAtRgba8) {
  const int w = 5;
  Framebuffer m(w, 1, DepthFormat::D24, {0, 0, 0, 255}, 0), mu = m;
  ReferenceImage r, ru;
  r.width = ru.width = w;
  r.height = ru.height = 1;
  r.rgba.assign(w, {0.5, 0.5, 0.5, 1});
  ru.rgba = r.rgba;
  r.written.assign(w, 1);
  for (int i = 0; i < w; ++i) {
    m.coverage[std::size_t(i)] = i < 4 ? 1 : 0;
    m.color[std::size_t(i)] = mu.color[std::size_t(i)] = {128, 128, 128, 255};
  }
  m.color[0] = {64, 64, 64, 255};  // model: pixel 0 and 2 darker with shadows
  m.color[2] = {127, 128, 128, 255};
  m.color[4] = {1, 1, 1, 255};        // unwritten in the model (coverage 0)
  r.rgba[0] = {0.25, 0.25, 0.25, 1};  // reference: pixels 0 and 1 darker
  r.rgba[1] = {0.3, 0.5, 0.5, 1};
  r.rgba[3] = {0.5 + 0.4 / 255, 0.5, 0.5, 1};  // rounds to the same 8-bit value
  r.rgba[4] = {0, 0, 0, 1};
  const ShadowReport s = compare_shadows(m, mu, r, ru);
  EXPECT_EQ(s.compared, 4u);
  EXPECT_EQ(s.reference_shadowed, 2u);
  EXPECT_EQ(s.model_shadowed, 2u);
  EXPECT_EQ(s.mismatch, 2u);
  Framebuffer small(4, 1, DepthFormat::D24, {0, 0, 0, 255}, 0);
  EXPECT_THROW(compare_shadows(small, mu, r, ru), std::invalid_argument);
}

}  // namespace
}  // namespace fxr
