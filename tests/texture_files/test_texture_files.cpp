// Textures from image files through OpenImageIO (a test program of its own, test_texture_files, so
// that only it pays for loading OpenImageIO; tests/texture links without it): channel expansion,
// row order, 16-bit and float conversion, cube maps from files, and the errors (missing file,
// not an image, channel count, size) naming the file.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "fxr/texture/texture.hpp"

namespace fxr {
namespace {

namespace fs = std::filesystem;

class TextureFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fxr_texture_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }

  // Writes w x h pixels (file order: top row first) with nc channels of `type`.
  template <class T>
  void write(const std::string& file, int w, int h, int nc, const std::vector<T>& px,
             OIIO::TypeDesc type) {
    auto out = OIIO::ImageOutput::create(file);
    ASSERT_TRUE(out) << OIIO::geterror();
    OIIO::ImageSpec spec(w, h, nc, type);
    if (nc == 2 || nc == 4) spec.attribute("oiio:UnassociatedAlpha", 1);
    ASSERT_TRUE(out->open(file, spec)) << out->geterror();
    ASSERT_TRUE(out->write_image(type, px.data())) << out->geterror();
    ASSERT_TRUE(out->close());
  }

  static std::string error_of(const std::string& p, bool mips = false) {
    try {
      Texture::from_file(p, mips);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

TEST_F(TextureFiles, PngChannelsExpandAndRowsFlip) {
  // 2x2 image, file rows top first: top row (10, 20), bottom row (30, 40) in channel 0.
  for (int nc = 1; nc <= 4; ++nc) {
    std::vector<std::uint8_t> px;
    for (int p = 0; p < 4; ++p)
      for (int c = 0; c < nc; ++c)
        px.push_back(std::uint8_t(10 * (p + 1) + c));
    std::string fname = std::to_string(nc);  // (not "c" + ...: GCC 12 -Wrestrict false positive)
    fname += "ch.png";
    const std::string f = path(fname);
    write(f, 2, 2, nc, px, OIIO::TypeDesc::UINT8);
    const Texture tex = Texture::from_file(f, true);
    ASSERT_EQ(tex.width(), 2);
    ASSERT_EQ(tex.num_levels(), 2);
    // Texel row 0 is the file's bottom row: file pixel index 2 (value 30 + c) at (0, 0).
    const Texel t00 = tex.texel(0, 0, 0), t01 = tex.texel(0, 0, 1);
    Texel want00{}, want01{};
    auto expand = [nc](int base) -> Texel {
      auto v = [&](int c) { return std::uint8_t(base + c); };
      if (nc == 1) return {v(0), v(0), v(0), 255};
      if (nc == 2) return {v(0), v(0), v(0), v(1)};
      if (nc == 3) return {v(0), v(1), v(2), 255};
      return {v(0), v(1), v(2), v(3)};
    };
    want00 = expand(30);
    want01 = expand(10);
    EXPECT_EQ(t00, want00) << nc;
    EXPECT_EQ(t01, want01) << nc;
  }
}

TEST_F(TextureFiles, SixteenBitAndFloatConversion) {
  // 16-bit PNG: v -> round(v / 257) (= RNE of v/65535·255; no ties exist).
  const std::vector<std::uint16_t> v16{0, 128, 129, 385, 386, 65535, 32896, 32767};
  write(path("w.png"), 8, 1, 1, v16, OIIO::TypeDesc::UINT16);
  const Texture t16 = Texture::from_file(path("w.png"), false);
  for (int x = 0; x < 8; ++x) {
    const int want = int(std::lround(double(v16[std::size_t(x)]) / 257.0));
    EXPECT_EQ(t16.texel(0, x, 0)[0], want) << v16[std::size_t(x)];
  }
  // Float EXR: clamp to [0, 1], ·255, round half to even; NaN -> 0.
  // 0.5 -> 127.5 -> 128 (the only exact tie a binary float can give), 0.25 -> 63.75 -> 64,
  // 0.1f (0.10000000149) -> 25.50000038 -> 26.
  const std::vector<float> vf{0.5f, 0.25f, -1.0f, 2.0f, NAN, 0.1f, 0.0f, 1.0f};
  const std::array<int, 8> want{128, 64, 0, 255, 0, 26, 0, 255};
  write(path("f.exr"), 8, 1, 1, vf, OIIO::TypeDesc::FLOAT);
  const Texture tf = Texture::from_file(path("f.exr"), false);
  for (int x = 0; x < 8; ++x)
    EXPECT_EQ(tf.texel(0, x, 0)[0], want[std::size_t(x)]) << x;
}

TEST_F(TextureFiles, JpegLoads) {
  std::vector<std::uint8_t> px(16 * 16 * 3, 128);
  write(path("g.jpg"), 16, 16, 3, px, OIIO::TypeDesc::UINT8);
  const Texture tex = Texture::from_file(path("g.jpg"), true);
  EXPECT_EQ(tex.num_levels(), 5);
  EXPECT_NEAR(tex.texel(0, 3, 3)[1], 128, 2);  // lossy
  EXPECT_EQ(tex.texel(0, 3, 3)[3], 255);
}

// Six face files and a cross file: each face's centre direction reads that face's colour.
TEST_F(TextureFiles, CubeMapFromSixFilesAndFromACross) {
  std::array<std::string, 6> paths;
  for (int f = 0; f < 6; ++f) {
    std::string n = std::to_string(f);
    n += "face.png";
    paths[std::size_t(f)] = path(n);
    write(paths[std::size_t(f)], 4, 4, 3, std::vector<std::uint8_t>(48, std::uint8_t(40 * f + 1)),
          OIIO::TypeDesc::UINT8);
  }
  const CubeMap six = CubeMap::from_files(paths, true);
  // Cross 16x12: the file's top band holds +Y in column 1; middle −X +Z +X −Z; bottom −Y.
  std::vector<std::uint8_t> cross(16 * 12 * 3, 0);
  const std::array<std::array<int, 2>, 6> cell{{{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}}};
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x)
        for (int c = 0; c < 3; ++c)
          cross[(std::size_t(cell[std::size_t(f)][1] * 4 + y) * 16 +
                 std::size_t(cell[std::size_t(f)][0] * 4 + x)) *
                    3 +
                std::size_t(c)] = std::uint8_t(40 * f + 1);
  write(path("cross.png"), 16, 12, 3, cross, OIIO::TypeDesc::UINT8);
  const CubeMap cr = CubeMap::from_cross_file(path("cross.png"), true);
  const std::array<std::array<float, 3>, 6> centre{
      {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
  SamplerConfig cfg;
  for (int f = 0; f < 6; ++f) {
    const auto& d = centre[std::size_t(f)];
    const CubeCoord c = cube_face_coords(d[0], d[1], d[2], cfg.precision);
    ASSERT_EQ(int(c.face), f);
    TextureStats st;
    EXPECT_EQ(sample_lod(six.faces[std::size_t(f)], cfg, c.s, c.t, 0, st)[0], 40 * f + 1);
    EXPECT_EQ(sample_lod(cr.faces[std::size_t(f)], cfg, c.s, c.t, 0, st)[0], 40 * f + 1);
  }
  // A cross of the wrong shape names the file.
  write(path("bad_cross.png"), 16, 16, 3, std::vector<std::uint8_t>(16 * 16 * 3),
        OIIO::TypeDesc::UINT8);
  try {
    CubeMap::from_cross_file(path("bad_cross.png"), false);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_cross.png"), std::string::npos) << e.what();
  }
}

TEST_F(TextureFiles, ErrorsNameTheFile) {
  const std::string missing = path("nope.png");
  std::string m = error_of(missing);
  EXPECT_NE(m.find("texture '" + missing + "'"), std::string::npos) << m;
  EXPECT_NE(m.find("no such file"), std::string::npos) << m;

  const std::string junk = path("junk.png");
  std::ofstream(junk) << "not an image";
  m = error_of(junk);
  EXPECT_NE(m.find(junk), std::string::npos) << m;
  EXPECT_NE(m.find("cannot read"), std::string::npos) << m;

  const std::string five = path("five.exr");
  write(five, 2, 2, 5, std::vector<float>(20, 0.5f), OIIO::TypeDesc::FLOAT);
  m = error_of(five);
  EXPECT_NE(m.find(five), std::string::npos) << m;
  EXPECT_NE(m.find("has 5 channels"), std::string::npos) << m;

  const std::string npot = path("npot.png");
  write(npot, 3, 2, 3, std::vector<std::uint8_t>(18, 7), OIIO::TypeDesc::UINT8);
  m = error_of(npot, true);
  EXPECT_NE(m.find(npot), std::string::npos) << m;
  EXPECT_NE(m.find("power-of-two"), std::string::npos) << m;
  EXPECT_EQ(error_of(npot, false), "");  // without mipmaps any size is fine

  m = error_of(dir_.string());
  EXPECT_NE(m.find("is a directory"), std::string::npos) << m;
}

}  // namespace
}  // namespace fxr
