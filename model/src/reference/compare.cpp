// Error of a model framebuffer against the float64 reference (fxr/reference/compare.hpp). The
// depth and colour encodings are converted here by their definitions (Vulkan `fundamentals`,
// "Fixed-Point Data Conversions": UNORM d = round(f * (2^n - 1))), not through the model's
// conversion code, so that the measurement does not share the model's arithmetic.
#include "fxr/reference/compare.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace fxr {
namespace {

int unorm_bits(DepthFormat f) {
  return f == DepthFormat::D16 ? 16 : 24;
}

double unorm_max(DepthFormat f) {
  return std::ldexp(1.0, unorm_bits(f)) - 1;
}

// The stored value of window depth d (clamped to [0, 1]): UNORM by the scene's rounding mode
// from d's exact binary value; D32F the binary32 nearest to d.
std::uint32_t stored_depth(DepthFormat f, fxp::Quant rounding, double d) {
  d = std::clamp(d, 0.0, 1.0);
  if (f == DepthFormat::D32F) return std::bit_cast<std::uint32_t>(static_cast<float>(d));
  const fxp::ExactDouble e = fxp::decompose(d);
  const fxp::i128 scaled = fxp::i128(e.mant) * ((fxp::i128(1) << unorm_bits(f)) - 1);
  if (e.exp >= 0) return static_cast<std::uint32_t>(scaled << e.exp);
  if (-e.exp > 126) return 0;
  return static_cast<std::uint32_t>(fxp::round_shift(scaled, -e.exp, rounding));
}

double window_depth(DepthFormat f, std::uint32_t stored) {
  if (f == DepthFormat::D32F) return std::bit_cast<float>(stored);
  return double(stored) / unorm_max(f);
}

// Unit in the last place of binary32 at |x| (the subnormal spacing below 2^-126).
double float_ulp(double x) {
  x = std::fabs(x);
  if (!(x >= 0x1p-126)) return 0x1p-149;
  return std::ldexp(1.0, std::ilogb(x) - 23);
}

std::uint8_t round8(double c) {  // round half to even of clamp(c, 0, 1) * 255
  const double v = std::clamp(c, 0.0, 1.0) * 255.0;
  return static_cast<std::uint8_t>(std::nearbyint(v));  // default mode: to nearest, ties even
}

// Per-pixel comparison state shared by compare() and the difference images.
class PixelCompare {
 public:
  PixelCompare(const Framebuffer& fb, const ReferenceImage& ref, const Scene& scene)
      : fb_(fb), ref_(ref), fmt_(fb.depth_format) {
    if (fb.width != ref.width || fb.height != ref.height)
      throw std::invalid_argument("compare: framebuffer is " + std::to_string(fb.width) + "x" +
                                  std::to_string(fb.height) + ", reference " +
                                  std::to_string(ref.width) + "x" + std::to_string(ref.height));
    const std::size_t n = std::size_t(fb.width) * fb.height;
    if (fb.color.size() != n || fb.coverage.size() != n || fb.depth.data().size() != n ||
        ref.rgba.size() != n || ref.depth.size() != n || ref.fragments.size() != n ||
        ref.written.size() != n || ref.eye_depth.size() != n)
      throw std::invalid_argument("compare: buffer sizes do not match width*height");
    for (int c = 0; c < 4; ++c)
      clear8_[c] = round8(scene.clear_color[c]);
    rounding_ = scene.precision.depth_rounding;
    clear_stored_ = stored_depth(fmt_, rounding_, scene.clear_depth);
  }

  bool model_written(std::size_t i) const {
    return fb_.coverage[i] > 0 && (fb_.color[i] != clear8_ || fb_.depth.data()[i] != clear_stored_);
  }
  // The reference's written state as the same buffers would show it.
  bool ref_written(std::size_t i) const {
    if (!ref_.written[i]) return false;
    std::array<std::uint8_t, 4> c{};
    for (int k = 0; k < 4; ++k)
      c[k] = round8(ref_.rgba[i][k]);
    return c != clear8_ || stored_depth(fmt_, rounding_, ref_.depth[i]) != clear_stored_;
  }
  double depth_error(std::size_t i) const {
    const std::uint32_t s = fb_.depth.data()[i];
    const double r = ref_.depth[i];
    if (fmt_ == DepthFormat::D32F) {
      return std::fabs(double(std::bit_cast<float>(s)) - r) / float_ulp(r);
    }
    return std::fabs(double(s) - r * unorm_max(fmt_));
  }
  double model_window_depth(std::size_t i) const { return window_depth(fmt_, fb_.depth.data()[i]); }

 private:
  const Framebuffer& fb_;
  const ReferenceImage& ref_;
  DepthFormat fmt_;
  fxp::Quant rounding_ = fxp::Quant::RndConv;
  std::array<std::uint8_t, 4> clear8_{};
  std::uint32_t clear_stored_ = 0;
};

}  // namespace

CompareReport compare(const Framebuffer& fb, const ReferenceImage& ref, const Scene& scene) {
  const PixelCompare pc(fb, ref, scene);
  CompareReport r;
  r.width = fb.width;
  r.height = fb.height;
  r.depth_format = fb.depth_format;
  r.depth_unit = fb.depth_format == DepthFormat::D32F ? "ulp" : "lsb";
  const std::optional<EyeDepthMap> eye = EyeDepthMap::make(
      ref.matrices.projection, scene.depth_near, scene.depth_far, scene.clip_depth);
  r.eye_available = eye.has_value();
  const std::size_t n = std::size_t(fb.width) * fb.height;
  r.pixels = n;
  double depth_sum = 0, eye_sum = 0, err_sum = 0, sq_sum = 0;
  std::uint64_t eye_count = 0;
  std::vector<double> depth_errors;  // for the percentiles
  for (std::size_t i = 0; i < n; ++i) {
    const bool m = pc.model_written(i), w = pc.ref_written(i);
    r.written_model += m;
    r.written_reference += w;
    r.written_model_only += m && !w;
    r.written_reference_only += w && !m;
    r.fragments_model += fb.coverage[i];
    r.fragments_reference += ref.fragments[i];
    r.fragment_count_mismatch += fb.coverage[i] != ref.fragments[i];
    if (m && w) {
      ++r.written_both;
      const double e = pc.depth_error(i);
      r.depth_max = std::max(r.depth_max, e);
      depth_sum += e;
      r.depth_over_1 += e > 1;
      depth_errors.push_back(e);
      if (eye) {
        const double em = (*eye)(pc.model_window_depth(i)), er = (*eye)(ref.depth[i]);
        if (std::isfinite(em) && std::isfinite(er)) {
          const double d = std::fabs(em - er);
          r.eye_max = std::max(r.eye_max, d);
          if (er != 0) r.eye_rel_max = std::max(r.eye_rel_max, d / std::fabs(er));
          eye_sum += d;
          ++eye_count;
        }
      }
    }
    for (int c = 0; c < 4; ++c) {
      const double e = std::fabs(double(fb.color[i][c]) - ref.rgba[i][c] * 255.0);
      const int lsb = std::abs(int(fb.color[i][c]) - int(round8(ref.rgba[i][c])));
      r.color_max_lsb = std::max(r.color_max_lsb, lsb);
      if (c == 3) {
        r.alpha_max = std::max(r.alpha_max, e);
        continue;
      }
      r.color_max = std::max(r.color_max, e);
      err_sum += e;
      sq_sum += e * e;
    }
    bool off = false;
    for (int c = 0; c < 4; ++c)
      off = off || fb.color[i][c] != round8(ref.rgba[i][c]);
    r.color_pixels_off += off;
  }
  r.coverage_mismatch = r.written_model_only + r.written_reference_only;
  if (r.written_both) r.depth_mean = depth_sum / double(r.written_both);
  // Percentiles by rank (nearest-rank method): a few pixels where model and reference keep
  // different surfaces dominate the maximum; the median and p99 describe the rest.
  auto percentile = [&](double q) {
    if (depth_errors.empty()) return 0.0;
    const std::size_t k = std::min(depth_errors.size() - 1,
                                   std::size_t(std::ceil(q * double(depth_errors.size()))) - 1);
    std::nth_element(depth_errors.begin(), depth_errors.begin() + std::ptrdiff_t(k),
                     depth_errors.end());
    return depth_errors[k];
  };
  r.depth_p50 = percentile(0.50);
  r.depth_p99 = percentile(0.99);
  if (eye_count) r.eye_mean = eye_sum / double(eye_count);
  if (n) {
    r.color_mean = err_sum / (3.0 * double(n));
    r.color_mse = sq_sum / (3.0 * double(n));
    if (r.color_mse > 0) r.psnr_db = 10.0 * std::log10(255.0 * 255.0 / r.color_mse);
  }
  return r;
}

nlohmann::ordered_json CompareReport::to_json() const {
  nlohmann::ordered_json j;
  j["width"] = width;
  j["height"] = height;
  j["coverage"] = {{"pixels", pixels},
                   {"written_model", written_model},
                   {"written_reference", written_reference},
                   {"written_both", written_both},
                   {"written_model_only", written_model_only},
                   {"written_reference_only", written_reference_only},
                   {"mismatch", coverage_mismatch},
                   {"fragments_model", fragments_model},
                   {"fragments_reference", fragments_reference},
                   {"fragment_count_mismatch", fragment_count_mismatch}};
  j["depth"] = {{"format", name(depth_format)},
                {"unit", depth_unit},
                {"pixels", written_both},
                {"max", depth_max},
                {"mean", depth_mean},
                {"p50", depth_p50},
                {"p99", depth_p99},
                {"over_1", depth_over_1}};
  if (eye_available) {
    j["eye_depth"] = {{"max", eye_max}, {"mean", eye_mean}, {"rel_max", eye_rel_max}};
  } else {
    j["eye_depth"] = nullptr;
  }
  j["color"] = {{"max", color_max},
                {"mean", color_mean},
                {"mse", color_mse},
                {"psnr_db", psnr_db ? nlohmann::ordered_json(*psnr_db) : nullptr},
                {"alpha_max", alpha_max},
                {"max_lsb_vs_rounded", color_max_lsb},
                {"pixels_off", color_pixels_off}};
  return j;
}

Image8 color_diff_image(const Framebuffer& fb, const ReferenceImage& ref, double scale) {
  if (fb.width != ref.width || fb.height != ref.height || ref.rgba.size() != fb.color.size())
    throw std::invalid_argument("color_diff_image: framebuffer and reference sizes differ");
  Image8 img{fb.width, fb.height, std::vector<std::array<std::uint8_t, 4>>(fb.color.size())};
  for (std::size_t i = 0; i < fb.color.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const double e = std::fabs(double(fb.color[i][c]) - ref.rgba[i][c] * 255.0) * scale;
      img.rgba[i][c] = static_cast<std::uint8_t>(std::nearbyint(std::clamp(e, 0.0, 255.0)));
    }
    img.rgba[i][3] = 255;
  }
  return img;
}

Image8 depth_error_image(const Framebuffer& fb, const ReferenceImage& ref, const Scene& scene,
                         double full_scale) {
  const PixelCompare pc(fb, ref, scene);
  const std::size_t n = fb.color.size();
  std::vector<double> err(n, -1);  // -1: not written in both
  std::vector<double> both;
  for (std::size_t i = 0; i < n; ++i) {
    if (pc.model_written(i) && pc.ref_written(i)) {
      err[i] = pc.depth_error(i);
      both.push_back(err[i]);
    }
  }
  // Default full scale: the 99th percentile, so that a few outliers (pixels where model and
  // reference kept different surfaces) do not flatten the map.
  double p99 = 0;
  if (!both.empty()) {
    const auto k = both.begin() + std::ptrdiff_t(0.99 * double(both.size() - 1));
    std::nth_element(both.begin(), k, both.end());
    p99 = *k;
  }
  const double scale = full_scale > 0 ? full_scale : (p99 > 0 ? p99 : 1.0);
  // Ramp stops at t = 0, 1/3, 2/3, 1: blue, green, yellow, red.
  static constexpr std::array<std::array<double, 3>, 4> kStops{
      {{0, 0, 255}, {0, 255, 0}, {255, 255, 0}, {255, 0, 0}}};
  Image8 img{fb.width, fb.height, std::vector<std::array<std::uint8_t, 4>>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    std::array<std::uint8_t, 4>& p = img.rgba[i];
    p[3] = 255;
    if (err[i] < 0) {
      const bool m = pc.model_written(i), w = pc.ref_written(i);
      if (m)
        p = {255, 0, 255, 255};
      else if (w)
        p = {0, 255, 255, 255};
      else
        p = {0, 0, 0, 255};
      continue;
    }
    const double t = std::clamp(err[i] / scale, 0.0, 1.0) * 3.0;
    const int k = std::min(int(t), 2);
    const double u = t - k;
    for (int c = 0; c < 3; ++c) {
      const double v = kStops[k][c] + u * (kStops[k + 1][c] - kStops[k][c]);
      p[c] = static_cast<std::uint8_t>(std::nearbyint(v));
    }
  }
  return img;
}

ShadowReport compare_shadows(const Framebuffer& model, const Framebuffer& model_unshadowed,
                             const ReferenceImage& ref, const ReferenceImage& ref_unshadowed) {
  const std::size_t n = std::size_t(model.width) * std::size_t(model.height);
  if (model_unshadowed.width != model.width || model_unshadowed.height != model.height ||
      ref.width != model.width || ref.height != model.height ||
      ref_unshadowed.width != model.width || ref_unshadowed.height != model.height ||
      model.color.size() != n || model.coverage.size() != n || model_unshadowed.color.size() != n ||
      ref.rgba.size() != n || ref.written.size() != n || ref_unshadowed.rgba.size() != n)
    throw std::invalid_argument("compare_shadows: the four images' sizes differ");
  ShadowReport r;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(model.coverage[i] > 0 && ref.written[i])) continue;
    ++r.compared;
    bool ref_shadow = false;
    for (int k = 0; k < 4; ++k)
      ref_shadow = ref_shadow || round8(ref.rgba[i][k]) != round8(ref_unshadowed.rgba[i][k]);
    const bool model_shadow = model.color[i] != model_unshadowed.color[i];
    r.reference_shadowed += ref_shadow;
    r.model_shadowed += model_shadow;
    r.mismatch += ref_shadow != model_shadow;
  }
  return r;
}

}  // namespace fxr
