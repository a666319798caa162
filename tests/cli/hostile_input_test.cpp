// Hostile input, as a user gives it to the fxraster command: every malformed input ends with exit
// status 2 and one line on stderr (nothing on stdout) that names the file, key path, option or
// line, quickly and in bounded memory. One table per class of the findings:
//
//   1. a library's exception (std::stoul, nlohmann, std::bad_alloc) leaked out with exit 1;
//   2. an unbounded read or loop (/dev/zero, /dev/urandom, --count -1);
//   3. bad input accepted (a wrapped --size, text after a NUL, an OBJ index that wraps, nan);
//   4. a message of several lines, or pointing at the wrong place.
//
// A row: the files to write into the test's directory, the arguments (through the shell; {D} is
// the directory, {S} the source tree's scenes/), the exit status and a substring the one line
// must contain. Each row is a test of its own (ctest runs them in parallel).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "common/run_cli.hpp"

namespace fs = std::filesystem;

namespace {

struct File {
  File(std::string n, std::string t, std::uintmax_t sparse = 0, std::string link = {})
      : name(std::move(n)), text(std::move(t)), sparse_size(sparse), link_to(std::move(link)) {}
  std::string name;
  std::string text;
  std::uintmax_t sparse_size;  // > 0: a sparse file of this size instead (no bytes written)
  std::string link_to;         // not empty: a symbolic link to this path instead
};

// A string literal with the NUL bytes in it.
#define BYTES(s) std::string(s, sizeof(s) - 1)

struct Row {
  std::string name;  // the test's name
  std::vector<File> files;
  std::string args;
  int status = 2;
  std::string expect;  // the one line contains it
};

// The row's name where gtest prints a parameter (ctest's test names carry it).
void PrintTo(const Row& row, std::ostream* os) {
  *os << row.name;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// A small scene: the base of the rows that only need some scene to override.
const char* const kScene = R"({"framebuffer": {"width": 16, "height": 16},
  "objects": [{"type": "cube"}]}
)";

std::string obj_scene(const std::string& file) {
  return R"({"framebuffer": {"width": 16, "height": 16}, "objects": [{"type": "obj", "file": ")" +
         file + "\"}]}\n";
}

// A 16x16 RGB PNG cut after 60 bytes: the signature, IHDR and part of IDAT.
const std::string kTruncatedPng(
    "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x10\x00\x00"
    "\x00\x10\x08\x02\x00\x00\x00\x90\x91\x68\x36\x00\x00\x00\x14\x49\x44\x41\x54\x78\x9c\x63"
    "\x68\x20\x11\x30\x8c\x6a\x18\xd5\x30\x7c\x35\x00\x00\x25\x84\x80",
    60);

std::string texture_scene(const std::string& file) {
  return R"({"framebuffer": {"width": 16, "height": 16},
  "materials": {"m": {"texture": {"file": ")" +
         file + R"("}}},
  "objects": [{"type": "quad", "material": "m"}]}
)";
}

// `n` spot lights with 4096 x 4096 shadow maps (201 MB of buffers each).
std::string shadow_scene(int n) {
  std::string lights;
  for (int i = 0; i < n; ++i) {
    lights += std::string(i ? ",\n" : "") +
              R"(  {"type": "spot", "position": [0, 4, 4], "direction": [0, -1, -1],
   "casts_shadows": true, "shadow": {"size": 4096}})";
  }
  return R"({"framebuffer": {"width": 16, "height": 16}, "lights": [
)" + lights +
         R"(],
  "objects": [{"type": "cube", "shading": "phong"}]}
)";
}

const std::string kWideFb =
    " --set precision.max_viewport_bits=16 --set precision.guard_band_bits=17";

// -- 1. A library's exception leaked out (exit 1, "error: stoul") --
const std::vector<Row> kLibraryExceptions = {
    {"SetIndexBeyondSizeT",
     {{"s.json", kScene}},
     "render {S}/default.json -o {D}/out --set 'objects[99999999999999999999].type=cube'",
     2,
     "--set objects[99999999999999999999].type=cube: index 99999999999999999999 is out of range"},
    {"SetNumberOverflow",
     {{"s.json", kScene}},
     "render {D}/s.json -o {D}/out --set clear.depth=1e999",
     2,
     "clear.depth: --set clear.depth=1e999: number overflow"},
    {"SetNumberOverflowInInfo",
     {{"s.json", kScene}},
     "info {D}/s.json --set camera.eye=[0,0,-1e400]",
     2,
     "--set camera.eye=[0,0,-1e400]"},
    {"TimingSetNumberOverflow",
     {},
     "info --timing-set clock_mhz=1e999",
     2,
     "--timing-set clock_mhz=1e999"},
    {"VectorsSetIndexBeyondSizeT",
     {},
     "vectors --unit depth --count 4 -o {D}/v.hex"
     " --set 'precision.tile_levels[99999999999999999999]=8'",
     2,
     "index out of range"},
    {"VectorsSetNumberOverflow",
     {},
     "vectors --unit depth --count 4 -o {D}/v.hex --set precision.subpixel_bits=1e999",
     2,
     "--set precision.subpixel_bits=1e999"},
    {"FramebufferTooLargeToAllocate",
     {{"s.json", kScene}},
     "render {D}/s.json -o {D}/out --set framebuffer.width=65536 --set framebuffer.height=65536" +
         kWideFb,
     2,
     "framebuffer: a 65536 x 65536 framebuffer (12 bytes a pixel) needs 51539607552 bytes"},
    {"FramebufferTooLargeInInfo",
     {{"s.json", kScene}},
     "info {D}/s.json --set framebuffer.width=65536 --set framebuffer.height=65536" + kWideFb,
     2,
     "more than the limit of 8589934592 bytes (8 GiB); reduce framebuffer.width"},
    {"ReferenceImageTooLarge",
     {{"s.json", kScene}},
     "render {D}/s.json -o {D}/out --compare-reference --set framebuffer.width=16384"
     " --set framebuffer.height=16384" +
         kWideFb,
     2,
     "--compare-reference: the render of"},
    {"ShadowMapsTooLarge",
     {{"s.json", shadow_scene(48)}},
     "info {D}/s.json",
     2,
     "lights[0].shadow.size: a 16 x 16 framebuffer (12 bytes a pixel) with 48 shadow maps needs"},
    {"SetValueNestedTooDeep",
     {{"s.json", kScene}},
     "info {D}/s.json --set 'camera=" + std::string(300, '[') + std::string(300, ']') + "'",
     2,
     "the value nests deeper than 256 levels"},
};

// -- 2. Unbounded reads and loops --
const std::vector<Row> kUnbounded = {
    {"RenderDevUrandom",
     {},
     "render /dev/urandom -o {D}/out",
     2,
     "/dev/urandom: is a character device, not a regular file; a scene file is read"},
    {"RenderDevZero", {}, "render /dev/zero -o {D}/out", 2, "/dev/zero: is a character device"},
    {"InfoDevZero", {}, "info /dev/zero", 2, "/dev/zero: is a character device"},
    {"SceneDirectory", {}, "info {D}", 2, "is a directory, not a regular file"},
    {"TimingConfigDevZero",
     {},
     "info --timing-config /dev/zero",
     2,
     "/dev/zero: is a character device, not a regular file; a timing configuration"},
    {"RasterDevZero",
     {},
     "raster /dev/zero --size 8x8 -o {D}/t",
     2,
     "/dev/zero: is a character device, not a regular file; a triangle list"},
    {"ObjDevZero",
     {{"s.json", obj_scene("/dev/zero")}},
     "info {D}/s.json",
     2,
     "OBJ file '/dev/zero' does not exist or is not a regular file"},
    {"TextureDevZero",
     {{"s.json", texture_scene("/dev/zero")}},
     "info {D}/s.json",
     2,
     "materials.m.texture.file: file '/dev/zero' does not exist or is not a regular file"},
    {"SceneOverTheSizeLimit",
     {{"big.json", "", (std::uintmax_t(64) << 20) + 1}},
     "info {D}/big.json",
     2,
     "big.json: 67108865 bytes (64 MiB), more than the limit for a scene file, 67108864 bytes"},
    {"ObjOverTheSizeLimit",
     {{"big.obj", "", (std::uintmax_t(512) << 20) + 1}, {"s.json", obj_scene("big.obj")}},
     "info {D}/s.json",
     2,
     "more than the limit for an OBJ file, 536870912 bytes (512 MiB)"},
    {"TrianglesOverTheSizeLimit",
     {{"big.txt", "", (std::uintmax_t(256) << 20) + 1}},
     "raster {D}/big.txt --size 8x8 -o {D}/t",
     2,
     "more than the limit for a triangle list"},
    {"VectorsCountMinusOne",
     {},
     "vectors --unit depth --count -1 --seed 1 -o {D}/v.hex",
     2,
     "--count: expected an integer in [1, 10000000], got '-1' (negative values are refused)"},
    {"VectorsCountTwoToThe64",
     {},
     "vectors --unit depth --count 18446744073709551616 --seed 1 -o {D}/v.hex",
     2,
     "--count: expected an integer in [1, 10000000], got '18446744073709551616' (out of range)"},
    {"VectorsCountTenToThe9",
     {},
     "vectors --unit depth --count 1000000000 --seed 1 -o {D}/v.hex",
     2,
     "--count: expected an integer in [1, 10000000], got '1000000000' (out of range)"},
    {"VectorsCountZero",
     {},
     "vectors --unit depth --count 0 -o {D}/v.hex",
     2,
     "--count: expected an integer in [1, 10000000], got '0'"},
    {"VectorsCheckSidecarDevZero",
     {{"v.hex", "0\n"}, {"v.hex.json", "", 0, "/dev/zero"}},
     "vectors --check {D}/v.hex",
     2,
     "v.hex.json: is a character device"},
};

// -- 3. Bad input accepted --
const std::vector<Row> kAccepted = {
    {"RasterSizeWraps",
     {{"t.txt", "\n"}},
     "raster {D}/t.txt --size 4294967297x1 -o {D}/t",
     2,
     "--size (width): expected an integer in [1, 8192], got '4294967297'"},
    {"RasterSizeThreeNumbers",
     {{"t.txt", "\n"}},
     "raster {D}/t.txt --size 10x10x10 -o {D}/t",
     2,
     "--size: expected WxH, e.g. 640x480, got '10x10x10'"},
    {"RasterSizeMissingHeight",
     {{"t.txt", "\n"}},
     "raster {D}/t.txt --size 8x -o {D}/t",
     2,
     "--size (height): expected an integer in [1, 8192], got ''"},
    {"RasterSizeNegative",
     {{"t.txt", "\n"}},
     "raster {D}/t.txt --size 8x-8 -o {D}/t",
     2,
     "--size (height): expected an integer in [1, 8192], got '-8' (negative values"},
    {"RasterSizeHex",
     {{"t.txt", "\n"}},
     "raster {D}/t.txt --size 0x10x8 -o {D}/t",
     2,
     "--size: expected WxH"},
    {"RasterSubpixelBitsNegative",
     {{"t.txt", "\n"}},
     "raster {D}/t.txt --size 8x8 --subpixel-bits -1 -o {D}/t",
     2,
     "--subpixel-bits: expected an integer in [0, 16], got '-1'"},
    {"RasterSubpixelBitsFraction",
     {{"t.txt", "\n"}},
     "raster {D}/t.txt --size 8x8 --subpixel-bits 4.5 -o {D}/t",
     2,
     "--subpixel-bits: expected an integer in [0, 16], got '4.5'"},
    {"RasterRepeatZero",
     {{"t.txt", "\n"}},
     "raster {D}/t.txt --size 8x8 --repeat 0 -o {D}/t",
     2,
     "--repeat: expected an integer in [1, 10000], got '0' (out of range)"},
    {"RasterRepeatNegative",
     {{"t.txt", "\n"}},
     "raster {D}/t.txt --size 8x8 --repeat -3 -o {D}/t",
     2,
     "--repeat: expected an integer in [1, 10000], got '-3' (negative values are refused)"},
    {"RenderRepeatTooLarge",
     {{"s.json", "{\"objects\": []}"}},
     "render {D}/s.json --repeat 10001 -o {D}/out",
     2,
     "--repeat: expected an integer in [1, 10000], got '10001' (out of range)"},
    {"SceneTextAfterNul",
     {{"s.json", BYTES("{\"objects\": []}\0{\"garbage\": 1}")}},
     "info {D}/s.json",
     2,
     "s.json, line 1: a NUL byte; a scene file is JSON text"},
    {"SceneNulOnLineThree",
     {{"s.json", BYTES("{\n\"objects\":\n []\0 }\n")}},
     "info {D}/s.json",
     2,
     "s.json, line 3: a NUL byte"},
    {"TimingConfigNul",
     {{"t.json", BYTES("{}\0")}},
     "info --timing-config {D}/t.json",
     2,
     "t.json, line 1: a NUL byte; a timing configuration is JSON text"},
    {"ObjIndexWrapsAroundInt",
     {{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967299\n"}, {"s.json", obj_scene("m.obj")}},
     "info {D}/s.json",
     2,
     "m.obj', line 4: f: vertex index 4294967299 is out of range (3 vertices)"},
    {"ObjPositionNan",
     {{"m.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}, {"s.json", obj_scene("m.obj")}},
     "render {D}/s.json -o {D}/out",
     2,
     "m.obj', line 1: v: 'nan' is not a decimal number"},
    {"ObjPositionBeyondFloat",
     {{"m.obj", "v 1e39 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}, {"s.json", obj_scene("m.obj")}},
     "info {D}/s.json",
     2,
     "m.obj', line 1: v: '1e39' is outside the float range"},
    {"ObjPositionTrailingJunk",
     {{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0x\nf 1 2 3\n"}, {"s.json", obj_scene("m.obj")}},
     "info {D}/s.json",
     2,
     "m.obj', line 3: v: '0x' is not a decimal number"},
    {"ObjTooFewNumbers",
     {{"m.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}, {"s.json", obj_scene("m.obj")}},
     "info {D}/s.json",
     2,
     "m.obj', line 1: v takes 3 to 7 numbers, found 2"},
    {"ObjIndexZero",
     {{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"}, {"s.json", obj_scene("m.obj")}},
     "info {D}/s.json",
     2,
     "line 4: f: vertex index 0: OBJ indices start at 1"},
    {"ObjRelativeIndexBeforeTheStart",
     {{"m.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n"}, {"s.json", obj_scene("m.obj")}},
     "info {D}/s.json",
     2,
     "line 3: f: vertex index -3 is out of range (2 vertices before this line)"},
    {"ObjTexcoordIndexOutOfRange",
     {{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/5\n"},
      {"s.json", obj_scene("m.obj")}},
     "info {D}/s.json",
     2,
     "line 5: f: texture coordinate index 5 is out of range (1 texture coordinates)"},
    {"ObjFaceOfTwo",
     {{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\nf 1 2 3\n"}, {"s.json", obj_scene("m.obj")}},
     "info {D}/s.json",
     2,
     "line 4: a face needs at least 3 vertices, found 2"},
    {"ObjNul",
     {{"m.obj", BYTES("v 0 0 0\nv 1 0 0\0\nv 0 1 0\nf 1 2 3\n")}, {"s.json", obj_scene("m.obj")}},
     "info {D}/s.json",
     2,
     "m.obj', line 2: a NUL byte; an OBJ file is text"},
    {"VectorsSeedNegative",
     {},
     "vectors --unit depth --count 4 --seed -5 -o {D}/v.hex",
     2,
     "--seed: expected an integer in [0, 18446744073709551615], got '-5' (negative values"},
    {"VectorsSeedTwoToThe64",
     {},
     "vectors --unit depth --count 4 --seed 18446744073709551616 -o {D}/v.hex",
     2,
     "--seed: expected an integer in [0, 18446744073709551615], got '18446744073709551616'"},
    {"VectorsCountHex",
     {},
     "vectors --unit depth --count 0x10 -o {D}/v.hex",
     2,
     "--count: expected an integer in [1, 10000000], got '0x10'"},
};

// -- 4. Messages of several lines, or pointing at the wrong place --
const std::vector<Row> kMessages = {
    {"TruncatedPngTexture",
     {{"t.png", kTruncatedPng}, {"s.json", texture_scene("t.png")}},
     "render {D}/s.json -o {D}/out",
     2,
     "materials.m.texture: texture '{D}/t.png': cannot read its pixels: "},
    {"JunkPngTexture",
     {{"t.png", "not an image\n"}, {"s.json", texture_scene("t.png")}},
     "render {D}/s.json -o {D}/out",
     2,
     "t.png': cannot read it as an image: "},
    {"UnknownKeyFromSet",
     {{"s.json", kScene}},
     "render {D}/s.json -o {D}/out --set nosuch.key=1",
     2,
     "nosuch: unknown key 'nosuch'; the keys of a scene are: "},
    {"UnknownKeyFromSetNamesTheSet",
     {{"s.json", kScene}},
     "info {D}/s.json --set camera.nosuch=1",
     2,
     "camera.nosuch: unknown key 'nosuch'; the keys of the camera are: eye, target, up "
     "({D}/s.json, "
     "--set camera.nosuch=1)"},
    {"CameraFarButDifferent",
     {{"s.json", R"({"camera": {"eye": [1e300, 0, 0], "target": [-1e300, 0, 0]}, "objects": []})"}},
     "info {D}/s.json",
     2,
     "camera.target: is too far from camera.eye: the length 2e+300 overflows a double when "
     "squared"},
    {"CameraCloseButDifferent",
     {{"s.json", R"({"camera": {"eye": [0, 0, 1e-200], "target": [0, 0, 0]}, "objects": []})"}},
     "info {D}/s.json",
     2,
     "camera.target: is too close to camera.eye: the length 1e-200 underflows"},
    {"TriangleListNul",
     {{"t.txt", BYTES("0 0 0.5  8 0 0.5  8 8 0.\0 5  1 0 0\n")}},
     "raster {D}/t.txt --window --size 8x8 -o {D}/t",
     2,
     "t.txt:1: a NUL byte at column 25; a triangle list is text"},
    {"TriangleListControlCharacter",
     {{"t.txt", "0 0 0.5  8 0 0.5  8 8 \x01  1 0 0\n"}},
     "raster {D}/t.txt --window --size 8x8 -o {D}/t",
     2,
     "t.txt:1: field z2: '\\x01' is not a number"},
    {"KeyWithNewline",
     {{"s.json", R"({"objects": [], "obj\nects": 1})"}},
     "info {D}/s.json",
     2,
     "unknown key 'obj\\nects'"},
    {"ValueWithNul",
     {{"s.json", R"({"objects": [{"type": "cu\u0000be"}]})"}},
     "info {D}/s.json",
     2,
     "objects[0].type: unknown value 'cu\\0be'"},
    {"UnknownOptionIsOneLine",
     {},
     "zfight --bogus",
     2,
     "The following argument was not expected: --bogus (--help lists the options)"},
    {"MissingArgumentIsOneLine",
     {},
     "raster --size 8x8 -o {D}/t",
     2,
     "triangles is required (--help lists the options)"},
    {"ObjBadReferenceIsOneLine",
     {{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/2/3/4 2 3\n"}, {"s.json", obj_scene("m.obj")}},
     "info {D}/s.json",
     2,
     "line 4: f: '1/2/3/4' is not a vertex reference"},
};

class CliHostileInput : public fxr::test::TempDirTest, public ::testing::WithParamInterface<Row> {
 protected:
  CliHostileInput() : TempDirTest("hostile_in_") {}
  // The test's own directory, named after the row (a parameterized test's name has a '/').
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fxr_hostile_in_" + GetParam().name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
};

TEST_P(CliHostileInput, EndsWithStatusAndOneLine) {
  const Row& row = GetParam();
  for (const File& f : row.files) {
    if (!f.link_to.empty()) {
      fs::create_symlink(f.link_to, dir_ / f.name);
    } else if (f.sparse_size) {
      std::ofstream(dir_ / f.name).put(' ');
      fs::resize_file(dir_ / f.name, f.sparse_size);
    } else {
      std::ofstream(dir_ / f.name, std::ios::binary) << f.text;
    }
  }
  auto expand = [&](std::string s) {
    s = replace_all(s, "{D}", dir_.string());
    return replace_all(s, "{S}", FXR_SOURCE_DIR "/scenes");
  };
  const auto t0 = std::chrono::steady_clock::now();
  const fxr::test::RunResult r = fxr::test::run_fxraster(expand(row.args));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, row.status) << r.output;
  // Exactly one line (stdout and stderr together: nothing is printed before the error).
  ASSERT_FALSE(r.output.empty());
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << r.output;
  EXPECT_EQ(r.output.rfind("fxraster: error: ", 0), 0u) << r.output;
  EXPECT_NE(r.output.find(expand(row.expect)), std::string::npos)
      << "expected: " << expand(row.expect) << "\n got: " << r.output;
  EXPECT_LT(s, 20.0) << "a refusal must be quick";
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "a refused input writes nothing";
}

std::string row_name(const ::testing::TestParamInfo<Row>& info) {
  return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(LibraryExceptions, CliHostileInput,
                         ::testing::ValuesIn(kLibraryExceptions), row_name);
INSTANTIATE_TEST_SUITE_P(UnboundedReads, CliHostileInput, ::testing::ValuesIn(kUnbounded),
                         row_name);
INSTANTIATE_TEST_SUITE_P(BadInputAccepted, CliHostileInput, ::testing::ValuesIn(kAccepted),
                         row_name);
INSTANTIATE_TEST_SUITE_P(Messages, CliHostileInput, ::testing::ValuesIn(kMessages), row_name);

}  // namespace
