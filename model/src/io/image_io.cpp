// Image files through OpenImageIO (fxr/io/image_io.hpp): PNG RGBA8 and 16-bit depth
// visualisation, float32 OpenEXR depth. Memory order is row 0 = bottom; files have row 0 = top.
#include "fxr/io/image_io.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace fxr {
namespace {

OutputError image_error(const std::string& path, const std::string& why) {
  return OutputError(path, why);
}

// Stages `pixels` (top row first, interleaved channels of type T) for `path` in `out`.
template <class T>
void write_image(OutputSet& out_set, const std::string& path, OIIO::ImageSpec spec,
                 const std::vector<T>& pixels, OIIO::TypeDesc type) {
  out_set.stage_by_name(path, [&](const std::string& tmp) {
    auto out = OIIO::ImageOutput::create(tmp);
    if (!out) throw image_error(path, "no image writer: " + OIIO::geterror());
    if (!out->open(tmp, spec)) throw image_error(path, out->geterror());
    if (!out->write_image(type, pixels.data())) {
      const std::string why = out->geterror();
      out->close();
      throw image_error(path, why);
    }
    if (!out->close()) throw image_error(path, out->geterror());
  });
}

// Row-major index of the file's pixel (x, row) for memory row 0 = bottom.
std::size_t flipped(int w, int h, int x, int row) {
  return std::size_t(h - 1 - row) * w + x;
}

// One file as a transaction of its own.
template <class F>
void write_alone(const std::string& path, const F& stage) {
  OutputSet out;
  stage(out, path);
  out.commit();
}

}  // namespace

double stored_depth_to_window(DepthFormat format, std::uint32_t stored) {
  if (format == DepthFormat::D32F) return std::bit_cast<float>(stored);
  const int n = format == DepthFormat::D16 ? 16 : 24;
  return double(stored) / (std::ldexp(1.0, n) - 1);
}

void write_png(OutputSet& out, const std::string& path, const Image8& img) {
  if (img.width < 1 || img.height < 1 || img.rgba.size() != std::size_t(img.width) * img.height)
    throw image_error(path, "image is " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + " with " +
                                std::to_string(img.rgba.size()) + " pixels");
  std::vector<std::uint8_t> px(img.rgba.size() * 4);
  for (int row = 0; row < img.height; ++row) {
    for (int x = 0; x < img.width; ++x) {
      const auto& c = img.rgba[flipped(img.width, img.height, x, row)];
      std::copy(c.begin(), c.end(), px.begin() + (std::size_t(row) * img.width + x) * 4);
    }
  }
  OIIO::ImageSpec spec(img.width, img.height, 4, OIIO::TypeDesc::UINT8);
  // The RGBA values are straight (unassociated) colour, as PNG stores it: without this hint
  // OpenImageIO would treat them as premultiplied and divide by alpha on writing.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  write_image(out, path, spec, px, OIIO::TypeDesc::UINT8);
}

void write_png(const std::string& path, const Image8& img) {
  write_alone(path, [&](OutputSet& out, const std::string& p) { write_png(out, p, img); });
}

void write_color_png(OutputSet& out, const std::string& path, const Framebuffer& fb) {
  write_png(out, path, Image8{fb.width, fb.height, fb.color});
}

void write_color_png(const std::string& path, const Framebuffer& fb) {
  write_alone(path, [&](OutputSet& out, const std::string& p) { write_color_png(out, p, fb); });
}

void write_depth_png(OutputSet& out, const std::string& path, const Framebuffer& fb) {
  const std::size_t n = std::size_t(fb.width) * fb.height;
  if (fb.width < 1 || fb.height < 1 || fb.depth.data().size() != n || fb.coverage.size() != n)
    throw image_error(path, "framebuffer buffers do not match its size");
  std::vector<double> d(n);
  double dmin = INFINITY, dmax = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    d[i] = stored_depth_to_window(fb.depth_format, fb.depth.data()[i]);
    if (fb.coverage[i] > 0) {
      dmin = std::min(dmin, d[i]);
      dmax = std::max(dmax, d[i]);
    }
  }
  std::vector<std::uint16_t> px(n);
  for (int row = 0; row < fb.height; ++row) {
    for (int x = 0; x < fb.width; ++x) {
      const std::size_t i = flipped(fb.width, fb.height, x, row);
      std::uint16_t v = 0;
      if (fb.coverage[i] > 0) {
        v = dmax > dmin ? std::uint16_t(1 + std::nearbyint(65534.0 * (dmax - d[i]) / (dmax - dmin)))
                        : 65535;
      }
      px[std::size_t(row) * fb.width + x] = v;
    }
  }
  OIIO::ImageSpec spec(fb.width, fb.height, 1, OIIO::TypeDesc::UINT16);
  write_image(out, path, spec, px, OIIO::TypeDesc::UINT16);
}

void write_depth_png(const std::string& path, const Framebuffer& fb) {
  write_alone(path, [&](OutputSet& out, const std::string& p) { write_depth_png(out, p, fb); });
}

void write_depth_exr(OutputSet& out, const std::string& path, const Framebuffer& fb) {
  const std::size_t n = std::size_t(fb.width) * fb.height;
  if (fb.width < 1 || fb.height < 1 || fb.depth.data().size() != n)
    throw image_error(path, "framebuffer buffers do not match its size");
  std::vector<float> px(n);
  for (int row = 0; row < fb.height; ++row) {
    for (int x = 0; x < fb.width; ++x) {
      const std::uint32_t s = fb.depth.data()[flipped(fb.width, fb.height, x, row)];
      px[std::size_t(row) * fb.width + x] =
          static_cast<float>(stored_depth_to_window(fb.depth_format, s));
    }
  }
  OIIO::ImageSpec spec(fb.width, fb.height, 1, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"Z"};
  spec.attribute("compression", "zip");
  // OpenImageIO stamps EXR files with the current time (capDate) unless DateTime is given; an
  // empty one keeps identical input giving identical bytes.
  spec.attribute("DateTime", "");
  write_image(out, path, spec, px, OIIO::TypeDesc::FLOAT);
}

void write_depth_exr(const std::string& path, const Framebuffer& fb) {
  write_alone(path, [&](OutputSet& out, const std::string& p) { write_depth_exr(out, p, fb); });
}

Image8 read_png(const std::string& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // the file's values, not premultiplied
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw std::runtime_error("cannot read '" + path + "': " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  if (w < 1 || h < 1 || nc < 1 || nc > 4)
    throw std::runtime_error("cannot read '" + path + "': unsupported layout");
  std::vector<std::uint8_t> px(std::size_t(w) * h * nc);
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, px.data()))
    throw std::runtime_error("cannot read '" + path + "': " + in->geterror());
  in->close();
  Image8 img{w, h, std::vector<std::array<std::uint8_t, 4>>(std::size_t(w) * h)};
  for (int row = 0; row < h; ++row) {
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* s = &px[(std::size_t(row) * w + x) * nc];
      std::array<std::uint8_t, 4> c{};
      if (nc <= 2) {
        c = {s[0], s[0], s[0], nc == 2 ? s[1] : std::uint8_t(255)};
      } else {
        c = {s[0], s[1], s[2], nc == 4 ? s[3] : std::uint8_t(255)};
      }
      img.rgba[flipped(w, h, x, row)] = c;
    }
  }
  return img;
}

}  // namespace fxr
