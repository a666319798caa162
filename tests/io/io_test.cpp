// File output: atomic writes (no file and no temporary left when a writer fails midway), PNG
// round trips through OpenImageIO with the row flip (files row 0 = top, memory row 0 = bottom),
// the 16-bit depth visualisation and the float32 EXR, the raw dumps' byte layout, JSON key order,
// and byte-identical output for identical input.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <bit>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "fxr/io/atomic_file.hpp"
#include "fxr/io/image_io.hpp"
#include "fxr/io/json_io.hpp"
#include "fxr/io/outputs.hpp"
#include "fxr/io/raw_io.hpp"

namespace fxr {
namespace {

namespace fs = std::filesystem;

// A fresh, empty directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::string t = (fs::temp_directory_path() / "fxr-io-XXXXXX").string();
    if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
    path_ = t;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::vector<std::string> entries() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(path_))
      v.push_back(e.path().filename().string());
    std::sort(v.begin(), v.end());
    return v;
  }

 private:
  fs::path path_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(AtomicWrite, WriterThrowingMidwayLeavesNothing) {
  TempDir dir;
  const std::string path = dir.file("out.bin");
  EXPECT_THROW(write_file_atomic(path,
                                 [](std::ostream& os) {
                                   os << "half of the contents";
                                   throw std::logic_error("writer failed");
                                 }),
               std::logic_error);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(dir.entries().empty()) << "a temporary file was left behind";

  // A failing rewrite keeps the old, complete file.
  write_file_atomic(path, [](std::ostream& os) { os << "complete v1"; });
  EXPECT_THROW(write_file_atomic(path,
                                 [](std::ostream& os) {
                                   os << "v2 partial";
                                   throw std::runtime_error("boom");
                                 }),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "complete v1");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.bin"});

  // The by-name form likewise.
  EXPECT_THROW(write_file_atomic_by_name(dir.file("img.png"),
                                         [](const std::string& tmp) {
                                           std::ofstream(tmp) << "partial";
                                           throw std::runtime_error("encoder failed");
                                         }),
               std::runtime_error);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.bin"});
}

TEST(AtomicWrite, SuccessReplacesTheFileWithReadablePermissions) {
  TempDir dir;
  const std::string path = dir.file("a.txt");
  write_file_atomic(path, [](std::ostream& os) { os << "first"; });
  write_file_atomic(path, [](std::ostream& os) { os << "second"; });
  EXPECT_EQ(slurp(path), "second");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.txt"});
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST(AtomicWrite, UnwritableDirectoryNamesTheFile) {
  const std::string path = "/nonexistent-fxr-dir/sub/out.png";
  try {
    write_file_atomic(path, [](std::ostream& os) { os << "x"; });
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// A 3x2 image with distinct pixels; memory row 0 is the bottom row.
Image8 test_image() {
  Image8 img{3, 2, {}};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x)
      img.rgba.push_back({std::uint8_t(10 * x + 1), std::uint8_t(100 + y),
                          std::uint8_t(7 * x + 50 * y), std::uint8_t(255 - 20 * x - 60 * y)});
  return img;
}

TEST(Png, RoundTripFlipsRows) {
  TempDir dir;
  const std::string path = dir.file("c.png");
  const Image8 img = test_image();
  write_png(path, img);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"c.png"});
  // Read the file with OpenImageIO directly (asking for the stored, unassociated values): its
  // first scanline is the top row (memory row 1).
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  ASSERT_TRUE(in) << OIIO::geterror();
  EXPECT_EQ(in->format_name(), std::string("png"));
  const OIIO::ImageSpec spec = in->spec();
  ASSERT_EQ(spec.width, 3);
  ASSERT_EQ(spec.height, 2);
  ASSERT_EQ(spec.nchannels, 4);
  EXPECT_EQ(spec.format, OIIO::TypeDesc::UINT8);
  std::vector<std::uint8_t> px(3 * 2 * 4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, px.data()));
  for (int row = 0; row < 2; ++row) {
    for (int x = 0; x < 3; ++x) {
      const auto& want = img.rgba[std::size_t(1 - row) * 3 + x];
      for (int c = 0; c < 4; ++c)
        EXPECT_EQ(px[(row * 3 + x) * 4 + c], want[c]) << row << "," << x;
    }
  }
  // read_png flips back.
  const Image8 back = read_png(path);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.rgba, img.rgba);
}

TEST(Png, FramebufferColourAndDeterminism) {
  TempDir dir;
  Framebuffer fb(3, 2, DepthFormat::D24, {1, 2, 3, 4}, 0xffffff);
  fb.color = test_image().rgba;
  write_color_png(dir.file("a.png"), fb);
  write_color_png(dir.file("b.png"), fb);
  EXPECT_EQ(read_png(dir.file("a.png")).rgba, fb.color);
  EXPECT_EQ(slurp(dir.file("a.png")), slurp(dir.file("b.png")));
}

TEST(Png, WriterFailuresNameTheFileAndLeaveNothing) {
  TempDir dir;
  const std::string bad_ext = dir.file("x.notanimageformat");
  try {
    write_png(bad_ext, test_image());
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad_ext), std::string::npos) << e.what();
  }
  EXPECT_TRUE(dir.entries().empty());
  EXPECT_THROW(write_png("/nonexistent-fxr-dir/c.png", test_image()), std::runtime_error);
  EXPECT_THROW(write_png(dir.file("empty.png"), Image8{}), std::runtime_error);
  EXPECT_THROW(read_png(dir.file("missing.png")), std::runtime_error);
}

TEST(DepthImages, SixteenBitVisualisationMapping) {
  // 4x1 D16 (65535 = 3 * 21845, so thirds are exact): depths 1/3, 2/3, 1 covered, one pixel
  // uncovered. dmin = 1/3 maps to 65535, dmax = 1 to 1, 2/3 to 1 + 65534/2 = 32768, the
  // uncovered pixel to 0.
  TempDir dir;
  Framebuffer fb16(4, 1, DepthFormat::D16, {0, 0, 0, 255}, 0xffff);
  fb16.depth.at(0, 0) = 21845;
  fb16.depth.at(1, 0) = 43690;
  fb16.depth.at(2, 0) = 65535;
  fb16.coverage = {1, 1, 1, 0};
  const std::string path = dir.file("d.depth.png");
  write_depth_png(path, fb16);
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  ASSERT_EQ(in->spec().nchannels, 1);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::UINT16);
  std::vector<std::uint16_t> px(4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT16, px.data()));
  EXPECT_EQ(px, (std::vector<std::uint16_t>{65535, 32768, 1, 0}));
  // One covered depth only: it is drawn at full brightness.
  fb16.coverage = {0, 1, 0, 0};
  write_depth_png(path, fb16);
  auto in2 = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in2);
  ASSERT_TRUE(in2->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT16, px.data()));
  EXPECT_EQ(px, (std::vector<std::uint16_t>{0, 65535, 0, 0}));
}

TEST(DepthImages, ExrHoldsWindowDepthTopRowFirst) {
  TempDir dir;
  Framebuffer fb(2, 2, DepthFormat::D24, {0, 0, 0, 255}, 0xffffff);
  fb.depth.at(0, 0) = 0;
  fb.depth.at(1, 0) = 8388608;
  fb.depth.at(0, 1) = 1234567;  // top row
  const std::string path = dir.file("d.depth.exr");
  write_depth_exr(path, fb);
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in) << OIIO::geterror();
  EXPECT_EQ(in->format_name(), std::string("openexr"));
  ASSERT_EQ(in->spec().nchannels, 1);
  EXPECT_EQ(in->spec().channelnames[0], "Z");
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::FLOAT);
  std::vector<float> px(4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, px.data()));
  const double q = 16777215.0;
  EXPECT_EQ(px[0], float(1234567 / q));  // file row 0 = top = memory row 1
  EXPECT_EQ(px[1], 1.0f);
  EXPECT_EQ(px[2], 0.0f);
  EXPECT_EQ(px[3], float(8388608 / q));
  // D32F stores the float itself.
  Framebuffer ff(1, 1, DepthFormat::D32F, {0, 0, 0, 255}, std::bit_cast<std::uint32_t>(0.1f));
  write_depth_exr(dir.file("f.exr"), ff);
  auto in2 = OIIO::ImageInput::open(dir.file("f.exr"));
  ASSERT_TRUE(in2);
  float v = 0;
  ASSERT_TRUE(in2->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, &v));
  EXPECT_EQ(v, 0.1f);
  // Identical input, identical bytes.
  write_depth_exr(dir.file("again.exr"), fb);
  EXPECT_EQ(slurp(path), slurp(dir.file("again.exr")));
}

TEST(RawDumps, LittleEndianRowMajorBottomRowFirst) {
  TempDir dir;
  Framebuffer fb(3, 2, DepthFormat::D32F, {0, 0, 0, 255}, std::bit_cast<std::uint32_t>(1.0f));
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x)
      fb.coverage[fb.index(x, y)] = 0x01020304u * std::uint32_t(1 + x) + 16 * y;
  fb.depth.at(2, 1) = std::bit_cast<std::uint32_t>(0.375f);
  const std::string prefix = dir.file("run");
  write_raw_dumps(prefix, fb);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"run.cov.raw", "run.depth.raw"}));
  const std::string cov = slurp(prefix + ".cov.raw");
  ASSERT_EQ(cov.size(), 3u * 2 * 4);
  // Byte k*4 + b is byte b (least significant first) of pixel k = y*3 + x.
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 3; ++x) {
      const std::uint32_t v = 0x01020304u * std::uint32_t(1 + x) + 16 * y;
      for (int b = 0; b < 4; ++b)
        EXPECT_EQ(std::uint8_t(cov[(y * 3 + x) * 4 + b]), (v >> (8 * b)) & 0xff) << x << "," << y;
    }
  }
  const std::string dep = slurp(prefix + ".depth.raw");
  ASSERT_EQ(dep.size(), 24u);
  // 1.0f = 0x3f800000 little-endian: 00 00 80 3f; 0.375f = 0x3ec00000 at pixel (2, 1) = 5.
  EXPECT_EQ(dep.substr(0, 4), std::string("\x00\x00\x80\x3f", 4));
  EXPECT_EQ(dep.substr(20, 4), std::string("\x00\x00\xc0\x3e", 4));
  EXPECT_EQ(read_raw_u32(prefix + ".cov.raw"), fb.coverage);
  EXPECT_EQ(read_raw_u32(prefix + ".depth.raw"), fb.depth.data());
}

TEST(Json, KeyOrderIsStableAndFilesEndWithANewline) {
  TempDir dir;
  nlohmann::ordered_json o;
  o["zeta"] = 1;
  o["alpha"] = {{"y", 2}, {"x", std::nan("")}};
  write_json(dir.file("o.json"), o);
  EXPECT_EQ(slurp(dir.file("o.json")),
            "{\n  \"zeta\": 1,\n  \"alpha\": {\n    \"y\": 2,\n    \"x\": null\n  }\n}\n");
  nlohmann::json sorted;
  sorted["zeta"] = 1;
  sorted["alpha"] = 2;
  write_json(dir.file("s.json"), sorted);
  EXPECT_EQ(slurp(dir.file("s.json")), "{\n  \"alpha\": 2,\n  \"zeta\": 1\n}\n");
  const nlohmann::ordered_json back = read_json(dir.file("o.json"));
  EXPECT_EQ(back.begin().key(), "zeta");
  EXPECT_THROW(read_json(dir.file("missing.json")), std::runtime_error);
  EXPECT_THROW(write_json("/nonexistent-fxr-dir/x.json", o), std::runtime_error);
}

TEST(Outputs, FileNamesOfAPrefix) {
  const OutputPaths p = output_paths("out/default");
  EXPECT_EQ(p.color_png, "out/default.png");
  EXPECT_EQ(p.depth_png, "out/default.depth.png");
  EXPECT_EQ(p.depth_exr, "out/default.depth.exr");
  EXPECT_EQ(p.stats_json, "out/default.stats.json");
  EXPECT_EQ(p.coverage_raw, "out/default.cov.raw");
  EXPECT_EQ(p.depth_raw, "out/default.depth.raw");
  EXPECT_EQ(p.color_diff_png, "out/default.diff.png");
  EXPECT_EQ(p.depth_error_png, "out/default.depth_err.png");
}

}  // namespace
}  // namespace fxr
