// The vector file format (vectors/README.md): packing by hand-derived examples, pack/unpack round
// trips over random layouts, the sidecar, and every malformed-input error with its file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "common/seed.hpp"
#include "fxr/vectors/units.hpp"

namespace fxr::vectors {
namespace {

using fxp::i128;
namespace fs = std::filesystem;

Layout small_layout() {
  return Layout("demo",
                {{"a", 4, false, Dir::In}, {"b", 4, true, Dir::In}, {"c", 1, false, Dir::Out}});
}

TEST(VectorFormat, PacksMsbFirstByHand) {
  const Layout l = small_layout();
  EXPECT_EQ(l.word_bits(), 9);
  EXPECT_EQ(l.hex_digits(), 3);
  EXPECT_EQ(l.padded_bits(), 12);
  EXPECT_EQ(l.lsb(0), 5);
  EXPECT_EQ(l.msb(0), 8);
  EXPECT_EQ(l.lsb(1), 1);
  EXPECT_EQ(l.lsb(2), 0);
  // a = 1010, b = -1 = 1111, c = 1: 1 0101 1111 -> 0x15f.
  EXPECT_EQ(pack(l, {0xA, -1, 1}), "15f");
  // a = 0001, b = -8 = 1000, c = 0: 0 0011 0000 -> 0x030.
  EXPECT_EQ(pack(l, {1, -8, 0}), "030");
  const Values v = unpack(l, "15F");
  EXPECT_EQ(v, (Values{0xA, -1, 1}));
  EXPECT_EQ(unpack(l, "030"), (Values{1, -8, 0}));
}

TEST(VectorFormat, RoundTripsRandomLayouts) {
  std::mt19937_64 rng(fxr::test::test_seed(20261213));
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Field> f;
    const int n = std::uniform_int_distribution<int>(1, 12)(rng);
    for (int i = 0; i < n; ++i) {
      const int w = std::uniform_int_distribution<int>(1, kMaxFieldBits)(rng);
      std::string name = "f";
      name += std::to_string(i);
      f.push_back({name, w, (rng() & 1) != 0, (rng() & 1) ? Dir::In : Dir::Out});
    }
    const Layout l("rand", f);
    Values v;
    for (const Field& fd : f) {
      const i128 lo = fxp::min_raw(fd.width, fd.is_signed),
                 hi = fxp::max_raw(fd.width, fd.is_signed);
      const int pick = int(rng() % 4);
      i128 x = pick == 0 ? lo : pick == 1 ? hi : 0;
      if (pick == 3) {  // random bits in the width
        const fxp::u128 bits = (fxp::u128(rng()) << 64 | rng()) &
                               ((fd.width >= 128 ? ~fxp::u128(0) : (fxp::u128(1) << fd.width) - 1));
        x = from_bits(fd, bits);
      }
      v.push_back(x);
    }
    const std::string line = pack(l, v);
    ASSERT_EQ(int(line.size()), l.hex_digits());
    ASSERT_EQ(unpack(l, line), v);
    // The top padding bits are zero: the first digit is below 2^(4 - pad).
    const int pad = l.padded_bits() - l.word_bits();
    const int first = std::stoi(line.substr(0, 1), nullptr, 16);
    EXPECT_LT(first, 1 << (4 - pad));
  }
}

TEST(VectorFormat, RefusesValuesThatDoNotFit) {
  const Layout l = small_layout();
  EXPECT_THROW(pack(l, {16, 0, 0}), std::invalid_argument);  // u4
  EXPECT_THROW(pack(l, {-1, 0, 0}), std::invalid_argument);  // unsigned
  EXPECT_THROW(pack(l, {0, 8, 0}), std::invalid_argument);   // s4 max is 7
  EXPECT_THROW(pack(l, {0, -9, 0}), std::invalid_argument);
  EXPECT_THROW(pack(l, {0, 0}), std::invalid_argument);  // count
  try {
    pack(l, {0, 8, 0});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'b'"), std::string::npos) << e.what();
  }
}

TEST(VectorFormat, RefusesMalformedLines) {
  const Layout l = small_layout();
  EXPECT_THROW(unpack(l, "15"), std::invalid_argument);     // too few digits
  EXPECT_THROW(unpack(l, "015f"), std::invalid_argument);   // too many
  EXPECT_THROW(unpack(l, "1g5"), std::invalid_argument);    // not hex
  EXPECT_THROW(unpack(l, "25f"), std::invalid_argument);    // padding bit 9 set
  EXPECT_THROW(unpack(l, "15f\r"), std::invalid_argument);  // CRLF
  EXPECT_THROW(Layout("x", {}), std::invalid_argument);
  EXPECT_THROW(Layout("x", {{"a", 0, false, Dir::In}}), std::invalid_argument);
  EXPECT_THROW(Layout("x", {{"a", 128, false, Dir::In}}), std::invalid_argument);
  EXPECT_THROW(Layout("x", {{"a", 1, false, Dir::In}, {"a", 2, false, Dir::In}}),
               std::invalid_argument);
}

class VectorFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(FXR_BINARY_DIR) / "tests" / "vectors_tmp" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  static void spit(const std::string& p, const std::string& s) {
    std::ofstream(p, std::ios::binary) << s;
  }
  // A reciprocal file of 20 vectors (smallest layout), written through the library.
  std::string write_recip(const std::string& name) {
    const auto u = make_unit("reciprocal", PrecisionConfig{});
    std::size_t nd = 0;
    const auto v = u->generate(7, 20, &nd);
    write_vector_file(path(name), u->layout(), u->sidecar(7, 20, nd), v);
    return path(name);
  }
  // Expect a VectorFileError whose message names `file` and, when line > 0, "line N".
  static void expect_error(const std::string& hex, const std::string& file, int line,
                           const std::string& needle) {
    try {
      load_vector_file(hex);
      ADD_FAILURE() << "no error for " << hex;
    } catch (const VectorFileError& e) {
      const std::string m = e.what();
      EXPECT_EQ(e.file(), file) << m;
      EXPECT_EQ(e.line(), line) << m;
      EXPECT_NE(m.find(file), std::string::npos) << m;
      if (line > 0) {
        EXPECT_NE(m.find("line " + std::to_string(line)), std::string::npos) << m;
      }
      EXPECT_NE(m.find(needle), std::string::npos) << m;
    }
  }
  fs::path dir_;
};

TEST_F(VectorFiles, WriteReadRoundTrip) {
  const std::string hex = write_recip("r.hex");
  const LoadedFile f = load_vector_file(hex);
  EXPECT_EQ(f.file.unit, "reciprocal");
  EXPECT_EQ(f.file.vectors.size(), 20u);
  EXPECT_EQ(f.file.seed, 7u);
  EXPECT_EQ(check_vectors(f), -1);
  EXPECT_EQ(f.file.sidecar["count"], 20);
  EXPECT_EQ(f.file.sidecar["fields"][0]["name"], "m");
  EXPECT_EQ(f.file.sidecar["fields"][0]["width"], 25);
  EXPECT_EQ(f.file.sidecar["generator"]["command"],
            "fxraster vectors --unit reciprocal --count 20 --seed 7");
  // 13 digits + newline per line.
  EXPECT_EQ(slurp(hex).size(), 20u * 14u);
  // No temporaries are left beside the files.
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_))
    ++n;
  EXPECT_EQ(n, 2);
}

TEST_F(VectorFiles, SameSeedSameBytes) {
  const std::string a = write_recip("a.hex"), b = write_recip("b.hex");
  EXPECT_EQ(slurp(a), slurp(b));
  EXPECT_EQ(slurp(a + ".json"), slurp(b + ".json"));
}

TEST_F(VectorFiles, MalformedLineNamesFileAndLine) {
  const std::string hex = write_recip("bad.hex");
  std::string s = slurp(hex);
  s[3 * 14 + 2] = 'x';  // line 4
  spit(hex, s);
  expect_error(hex, hex, 4, "not a hex digit");
}

TEST_F(VectorFiles, ShortLine) {
  const std::string hex = write_recip("short.hex");
  std::string s = slurp(hex);
  s.erase(14 * 9, 1);  // line 10 loses a digit
  spit(hex, s);
  expect_error(hex, hex, 10, "expected 13 hex digits");
}

TEST_F(VectorFiles, CountMismatch) {
  const std::string hex = write_recip("count.hex");
  std::string s = slurp(hex);
  spit(hex, s.substr(0, 14 * 19));
  expect_error(hex, hex, 19, "count is 20");
}

TEST_F(VectorFiles, MissingFinalNewline) {
  const std::string hex = write_recip("nl.hex");
  std::string s = slurp(hex);
  s.pop_back();
  spit(hex, s);
  expect_error(hex, hex, 20, "no newline");
}

TEST_F(VectorFiles, OutOfDomainValueIsReportedByLine) {
  const std::string hex = write_recip("dom.hex");
  std::string s = slurp(hex);
  s.replace(14 * 5, 13, "0000000000001");  // m = 1 < 2^M on line 6
  spit(hex, s);
  const LoadedFile f = load_vector_file(hex);
  try {
    check_vectors(f);
    ADD_FAILURE() << "no error";
  } catch (const VectorFileError& e) {
    EXPECT_EQ(e.line(), 6) << e.what();
  }
}

TEST_F(VectorFiles, WrongExpectedOutputIsFound) {
  const std::string hex = write_recip("wrong.hex");
  std::string s = slurp(hex);
  char& d = s[14 * 7 + 12];  // last digit of line 8: the low bits of r
  d = d == '0' ? '1' : '0';
  spit(hex, s);
  Values expect;
  EXPECT_EQ(check_vectors(load_vector_file(hex), &expect), 7);
  EXPECT_EQ(expect.size(), 2u);
}

TEST_F(VectorFiles, SidecarErrors) {
  const std::string hex = write_recip("side.hex");
  const std::string side = hex + ".json";
  const std::string good = slurp(side);
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
    spit(side, s);
  };
  with("\"width\": 25", "\"width\": 24");
  expect_error(hex, side, 0, "fields[0].msb");
  with("\"unit\": \"reciprocal\"", "\"unit\": \"nosuch\"");
  expect_error(hex, side, 0, "unknown unit");
  with("\"recip_input_bits\": 24", "\"recip_input_bits\": 99");
  expect_error(hex, side, 0, "recip_input_bits");
  with("\"format_version\": 1", "\"format_version\": 2");
  expect_error(hex, side, 0, "format_version");
  with("\"dir\": \"in\"", "\"dir\": \"sideways\"");
  expect_error(hex, side, 0, "dir");
  spit(side, "{ not json");
  expect_error(hex, side, 0, "not valid JSON");
  fs::remove(side);
  expect_error(hex, side, 0, "cannot read the sidecar");
}

TEST_F(VectorFiles, LayoutMismatchAgainstTheUnit) {
  // A file whose fields are self-consistent but do not match the unit for its precision.
  const Layout l("reciprocal", {{"m", 25, false, Dir::In}, {"r", 24, false, Dir::Out}});
  const auto u = make_unit("reciprocal", PrecisionConfig{});
  write_vector_file(path("mm.hex"), l, u->sidecar(1, 1, 0), {{Value(1) << 24, 0}});
  expect_error(path("mm.hex"), path("mm.hex") + ".json", 0, "fields[1]");
}

TEST(VectorPrecision, SetsUseTheSceneKeys) {
  const PrecisionConfig p = precision_from_sets(
      {"precision.subpixel_bits=4", "precision.depth_format=d16", "precision.tile_levels[1]=8"});
  EXPECT_EQ(p.subpixel_bits, 4);
  EXPECT_EQ(p.depth_format, DepthFormat::D16);
  EXPECT_EQ(p.tile_levels, (std::vector<int>{64, 8, 4}));
  EXPECT_THROW(precision_from_sets({"precision.nosuch=1"}), ConfigError);
  EXPECT_THROW(precision_from_sets({"subpixel_bits=4"}), ConfigError);
  EXPECT_THROW(precision_from_sets({"precision.subpixel_bits=99"}), ConfigError);
  EXPECT_THROW(precision_from_sets({"precision.depth_format=d12"}), ConfigError);
  EXPECT_THROW(precision_from_sets({"precision.tile_levels[9]=8"}), ConfigError);
  try {
    precision_from_sets({"precision.subpixel_bits=99"});
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("precision.subpixel_bits"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_unit("nosuch", PrecisionConfig{}), ConfigError);
}

}  // namespace
}  // namespace fxr::vectors
