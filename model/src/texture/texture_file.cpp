// Texture and cube-map images from files through OpenImageIO (fxr/texture/texture.hpp). The
// only floating point here is the conversion of non-8-bit files to RGBA8 at load time.
#include <OpenImageIO/imageio.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "fxr/common/input_file.hpp"
#include "fxr/texture/texture.hpp"

namespace fxr {
namespace {

std::runtime_error file_error(const std::string& path, const std::string& why) {
  return std::runtime_error("texture '" + path + "': " + why);
}

// The first line of an OpenImageIO error (it stacks the reasons of the layers, one a line).
std::string first_line(const std::string& e) {
  const std::string line = e.substr(0, e.find('\n'));
  return line.empty() ? "unknown error" : printable(line, 200);
}

// The process's stderr (fd 2) sent to /dev/null while OpenImageIO reads a file: libpng, under
// OIIO's PNG reader, prints its own "libpng error: ..." and "libpng warning: ..." lines there
// before OIIO returns the same reason as its error, and no OIIO attribute silences it. What is
// reported is OIIO's error, as one line. Restored when the scope ends, also by an exception.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) quiet_ = ::dup2(null, 2) >= 0;
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ < 0) return;
    if (quiet_) ::dup2(saved_, 2);
    ::close(saved_);
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
  bool quiet_ = false;
};

// An image file's pixels as RGBA8, row 0 = the file's bottom row.
struct Rgba8Image {
  int width = 0, height = 0;
  std::vector<Texel> px;
};

Rgba8Image read_rgba8(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw file_error(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw file_error(path, "is a directory");
  try {
    check_input_file(path, kTextureFile);  // a regular file, at most the limit long
  } catch (const ConfigError& e) {
    throw file_error(path, std::string(e.what()).substr(path.size() + 2));
  }
  const QuietStderr quiet;
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // the file's values, not premultiplied
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw file_error(path, "cannot read it as an image: " + first_line(OIIO::geterror()));
  const OIIO::ImageSpec spec = in->spec();
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  if (nc < 1 || nc > 4)
    throw file_error(path, "has " + std::to_string(nc) +
                               " channels; a texture takes 1 to 4 (gray, gray + alpha, RGB, RGBA)");
  const int max_size = 1 << kMaxTextureSizeLog2;
  if (w < 1 || h < 1 || w > max_size || h > max_size || spec.depth > 1)
    throw file_error(path, "size " + std::to_string(w) + "x" + std::to_string(h) +
                               " is outside 1..32768 (or is a volume)");
  if (std::uint64_t(w) * std::uint64_t(h) > kMaxTextureTexels)
    throw file_error(path, "size " + std::to_string(w) + "x" + std::to_string(h) +
                               " is more than " + std::to_string(kMaxTextureTexels) +
                               " texels (the limit of a texture image, e.g. 8192x8192)");
  const std::size_t n = std::size_t(w) * std::size_t(h);
  std::vector<std::uint8_t> px8(n * std::size_t(nc));
  if (spec.format == OIIO::TypeDesc::UINT8) {
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, px8.data()))
      throw file_error(path, "cannot read its pixels: " + first_line(in->geterror()));
  } else {
    // 16-bit, half, float: clamp(v, 0, 1) * 255 rounded half to even; NaN -> 0.
    std::vector<float> pxf(n * std::size_t(nc));
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, pxf.data()))
      throw file_error(path, "cannot read its pixels: " + first_line(in->geterror()));
    for (std::size_t i = 0; i < pxf.size(); ++i) {
      const double v = std::isnan(pxf[i]) ? 0.0 : std::clamp(double(pxf[i]), 0.0, 1.0);
      px8[i] = std::uint8_t(std::nearbyint(v * 255.0));
    }
  }
  in->close();
  Rgba8Image img{w, h, std::vector<Texel>(n)};
  for (int row = 0; row < h; ++row) {
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* s =
          &px8[(std::size_t(row) * std::size_t(w) + std::size_t(x)) * std::size_t(nc)];
      Texel c{};
      if (nc <= 2)
        c = {s[0], s[0], s[0], nc == 2 ? s[1] : std::uint8_t(255)};
      else
        c = {s[0], s[1], s[2], nc == 4 ? s[3] : std::uint8_t(255)};
      img.px[std::size_t(h - 1 - row) * std::size_t(w) + std::size_t(x)] = c;  // flip
    }
  }
  return img;
}

}  // namespace

Texture Texture::from_file(const std::string& path, bool mipmaps) {
  Rgba8Image img = read_rgba8(path);
  return from_rgba8(img.width, img.height, std::move(img.px), mipmaps, path);
}

CubeMap CubeMap::from_files(const std::array<std::string, 6>& paths, bool mipmaps) {
  std::array<Texture, 6> faces;
  for (std::size_t i = 0; i < 6; ++i)
    faces[i] = Texture::from_file(paths[i], mipmaps);
  return from_faces(std::move(faces), paths[0]);
}

CubeMap CubeMap::from_cross_file(const std::string& path, bool mipmaps) {
  Rgba8Image img = read_rgba8(path);
  return from_cross_rgba8(img.width, img.height, img.px, mipmaps, path);
}

}  // namespace fxr
