// The vector-file side of the cosimulation (docs/rtl.md): the plain SystemVerilog testbench
// (fxr_tb, no C++ model) and fxraster-cosim on vector files — files this test writes from the C++
// blocks, and the golden files of vectors/ where they exist for a verilated configuration.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/run_cli.hpp"
#include "common/seed.hpp"
#include "file_units.hpp"
#include "units.hpp"

namespace fxr::rtl {
namespace {

namespace fs = std::filesystem;

using Proc = fxr::test::RunResult;
Proc run(const std::string& cmd) {
  return fxr::test::run_command(cmd);
}

const std::string kCosim = std::string(FXR_BINARY_DIR) + "/model/fxraster-cosim";
const std::string kTb = FXR_TB_BIN;

class VectorFiles : public ::testing::Test {
 public:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fxr_cosim_files_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

nlohmann::json extra(const PrecisionConfig& p, std::uint64_t seed) {
  // The sidecar members the cosim reads: the precision keys of the unit.
  nlohmann::json pr;
  pr["subpixel_bits"] = p.subpixel_bits;
  pr["max_viewport_bits"] = p.max_viewport_bits;
  pr["depth_format"] = name(p.depth_format);
  pr["depth_rounding"] = p.depth_rounding == fxp::Quant::Trn ? "trn" : "rnd_conv";
  pr["recip_input_bits"] = p.recip_input_bits;
  pr["recip_table_bits"] = p.recip_table_bits;
  pr["recip_iterations"] = p.recip_iterations;
  pr["recip_output_bits"] = p.recip_output_bits;
  return {{"precision", pr}, {"generator", {{"seed", seed}, {"by", "rtl_ref/tests"}}}};
}

// Files of the default precision written from the C++ blocks.
void write_default_files(const VectorFiles& t, std::uint64_t seed, int n,
                         const std::string& prefix) {
  std::mt19937_64 rng(seed);
  const PrecisionConfig p;
  {
    const auto in = random_coverage(rng, std::size_t(n), p);
    std::vector<CoverageOut> out;
    for (const auto& i : in)
      out.push_back(coverage_model(i, p.subpixel_bits));
    write_vectors(t.path(prefix + "coverage.hex"), "coverage", coverage_layout(p),
                  coverage_rows(in, out), extra(p, seed));
  }
  {
    const auto in = random_tile(rng, std::size_t(n), p);
    std::vector<TileOut> out;
    for (const auto& i : in)
      out.push_back(tile_model(i, p.subpixel_bits));
    write_vectors(t.path(prefix + "tile.hex"), "tile", tile_layout(p), tile_rows(in, out),
                  extra(p, seed));
  }
  {
    const auto in = random_depth(rng, std::size_t(n), p);
    std::vector<DepthOut> out;
    const DepthConfig dc = make_depth_config(p);
    for (const auto& i : in)
      out.push_back(depth_model(i, dc, 8));
    write_vectors(t.path(prefix + "depth.hex"), "depth", depth_layout(p), depth_rows(in, out),
                  extra(p, seed));
  }
  {
    const RecipConfig c{p.recip_input_bits, p.recip_table_bits, p.recip_iterations,
                        p.recip_output_bits};
    const Reciprocal block(c);
    const auto in = random_recip(rng, std::size_t(n), c);
    std::vector<RecipOut> out;
    for (const auto& i : in)
      out.push_back({block(i.m)});
    write_vectors(t.path(prefix + "reciprocal.hex"), "reciprocal", recip_layout(c),
                  recip_rows(in, out), extra(p, seed));
  }
}

TEST_F(VectorFiles, WrittenFilesReadBack) {
  write_default_files(*this, test::test_seed(11), 50, "");
  const Vectors v = read_vectors(path("depth.hex"));
  EXPECT_EQ(v.unit, "depth");
  EXPECT_EQ(v.word_bits, 460);  // the default depth word of vectors/README.md
  EXPECT_EQ(v.hex_digits, 115);
  EXPECT_EQ(v.rows.size(), 50u);
  EXPECT_EQ(read_vectors(path("coverage.hex")).word_bits, 325);
  EXPECT_EQ(read_vectors(path("tile.hex")).word_bits, 327);  // the default tile word
  EXPECT_EQ(read_vectors(path("reciprocal.hex")).word_bits, 50);
}

TEST_F(VectorFiles, SystemVerilogTestbenchPasses) {
  write_default_files(*this, test::test_seed(12), 3000, "");
  for (const char* unit : {"coverage", "tile", "depth", "reciprocal"}) {
    const Proc r =
        run(kTb + " +unit=" + unit + " +vectors=" + path(std::string(unit) + ".hex") + " +seed=7");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(std::string("PASS ") + unit + ": 3000 vectors"), std::string::npos)
        << r.output;
  }
}

// A wrong expected value in the file: the testbench must fail, naming the vector.
TEST_F(VectorFiles, SystemVerilogTestbenchCatchesAWrongVector) {
  write_default_files(*this, test::test_seed(13), 200, "");
  Vectors v = read_vectors(path("reciprocal.hex"));
  std::vector<RecipIn> in;
  std::vector<RecipOut> out;
  recip_from(v, in, out);
  out[117].r ^= 4;
  write_vectors(path("bad.hex"), "reciprocal", v.fields, recip_rows(in, out), v.sidecar);
  const Proc r = run(kTb + " +unit=reciprocal +vectors=" + path("bad.hex"));
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("reciprocal vector 117"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("FAIL"), std::string::npos) << r.output;
}

TEST_F(VectorFiles, CosimCommandPassesFailsAndRejects) {
  write_default_files(*this, test::test_seed(14), 1000, "");
  for (const char* unit : {"coverage", "tile", "depth", "reciprocal"}) {
    const Proc r = run(kCosim + " --unit " + unit + " " + path(std::string(unit) + ".hex"));
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("mismatches 0"), std::string::npos) << r.output;
  }
  // A wrong expected output: exit 1, the vector named.
  Vectors v = read_vectors(path("coverage.hex"));
  std::vector<CoverageIn> in;
  std::vector<CoverageOut> out;
  coverage_from(v, in, out);
  out[42].mask ^= 8;
  write_vectors(path("bad.hex"), "coverage", v.fields, coverage_rows(in, out), v.sidecar);
  Proc r = run(kCosim + " --unit coverage " + path("bad.hex"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("first mismatch at vector 42 (line 43)"), std::string::npos) << r.output;
  // A malformed line: exit 2, file and line named.
  {
    std::ifstream f(path("depth.hex"));
    std::stringstream s;
    s << f.rdbuf();
    std::string text = s.str();
    const std::size_t line3 = 2 * 116;  // 115 digits and a newline per line
    text[line3 + 5] = 'g';
    std::ofstream(path("depth.hex")) << text;
  }
  r = run(kCosim + " --unit depth " + path("depth.hex"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(path("depth.hex") + ":3: column 6"), std::string::npos) << r.output;
  // A unit that does not match the sidecar: exit 2.
  r = run(kCosim + " --unit depth " + path("reciprocal.hex"));
  EXPECT_EQ(r.status, 2) << r.output;
  // --trace writes a waveform.
  r = run(kCosim + " --unit reciprocal " + path("reciprocal.hex") + " --trace " + path("run.fst"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(path("run.fst")));
}

// The golden set of vectors/ (written by `fxraster vectors`): every file whose configuration has
// a verilated unit goes through fxraster-cosim and, for the default-precision files, fxr_tb.
TEST(GoldenVectors, AgreeWithTheRtl) {
  const fs::path root = fs::path(FXR_SOURCE_DIR) / "vectors";
  int checked = 0;
  for (const char* unit : {"coverage", "tile", "depth", "reciprocal"}) {
    if (!fs::exists(root / unit)) continue;
    for (const auto& e : fs::directory_iterator(root / unit)) {
      if (e.path().extension() != ".hex") continue;
      const std::string f = e.path().string();
      const Proc r = run(kCosim + " --unit " + unit + " " + f);
      if (r.status == 2 && r.output.find("has no verilated") != std::string::npos) {
        std::printf("[golden] %s: no verilated unit for its configuration, skipped\n", f.c_str());
        continue;
      }
      EXPECT_EQ(r.status, 0) << r.output;
      ++checked;
      const Vectors v = read_vectors(f);
      const bool tb_layout =
          (std::string(unit) == "coverage" && v.word_bits == 325) ||
          (std::string(unit) == "tile" && v.word_bits == 327) ||
          (std::string(unit) == "depth" && v.word_bits == 460 &&
           v.precision("depth_format") == "d24" && v.precision("depth_rounding") == "rnd_conv") ||
          (std::string(unit) == "reciprocal" && v.word_bits == 50 &&
           v.precision("recip_table_bits") == 8 && v.precision("recip_iterations") == 1);
      if (tb_layout && v.precision("subpixel_bits") == 8) {
        const Proc t = run(kTb + " +unit=" + unit + " +vectors=" + f);
        EXPECT_EQ(t.status, 0) << t.output;
        std::printf("[golden] %s", t.output.c_str());
      }
    }
  }
  std::printf("[golden] %d golden files checked against the RTL\n", checked);
  if (checked == 0) GTEST_SKIP() << "no golden vector files in vectors/ yet";
}

// The tile unit's golden file (written by `fxraster vectors --unit tile`, whose model classifies
// by the 128-bit per-sample test covers() at the four corners): the file, the C++ block
// (tile_class, the walk's int64 datapath) and the RTL agree on every vector, through
// fxraster-cosim and through fxr_tb.
TEST(GoldenVectors, TileDefault) {
  const std::string f = std::string(FXR_SOURCE_DIR) + "/vectors/tile/tile_default.hex";
  ASSERT_TRUE(fs::exists(f)) << f;
  const Vectors v = read_vectors(f);
  ASSERT_EQ(v.rows.size(), 600u);
  int count[3] = {0, 0, 0};
  for (const auto& row : v.rows)
    ++count[int(row[v.index("class")]) % 3];
  EXPECT_GT(count[0], 0);
  EXPECT_GT(count[1], 0);
  EXPECT_GT(count[2], 0);
  const Proc r = run(kCosim + " --unit tile " + f + " --seed 3");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("C++ block vs file: 0 of 600 vectors mismatch"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("sent 600, received 600, mismatches 0"), std::string::npos) << r.output;
  const Proc t = run(kTb + " +unit=tile +vectors=" + f + " +seed=3");
  EXPECT_EQ(t.status, 0) << t.output;
  EXPECT_NE(t.output.find("PASS tile: 600 vectors"), std::string::npos) << t.output;
}

}  // namespace
}  // namespace fxr::rtl
