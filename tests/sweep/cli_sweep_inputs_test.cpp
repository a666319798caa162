// `fxraster sweep` over the inputs beside scene files (docs/sweep.md, "Inputs"): raw triangle
// lists, whose rows are what `fxraster raster` gives on the same list, and the depth-fighting
// study's plane pairs, whose zfight_fraction follows the analytic resolution
// (fxr/study/zfight.hpp); the spec errors the new entries bring (an unreadable list, a scene key
// a list has no use for); --jobs 2 and shards merged still the same bytes; and the quick study
// of CI (docs/sweeps/quick.json).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/run_cli.hpp"
#include "common/tiny_scene.hpp"
#include "fxr/study/zfight.hpp"

namespace {

namespace fs = std::filesystem;
using fxr::test::file_bytes;
using fxr::test::run_fxraster;

// Clip space (w = 1): two triangles that intersect in depth, a sliver; window space: two
// triangles with per-vertex colours (16 x 16).
constexpr const char* kClipList =
    "-0.9 -0.8 0.6 1  0.7 -0.7 -0.4 1  -0.1 0.85 0.1 1  0.9 0.2 0.1\n"
    "-0.7 0.7 -0.3 1  0.85 0.2 0.5 1  -0.4 -0.9 0.2 1  0.1 0.3 0.9\n"
    "-0.95 0.93 0 1  0.95 0.9 0 1  0.95 0.915 0 1  1 1 0.2\n";
constexpr const char* kWindowList =
    "1.3 1.7 0.25 1 0 0  14.6 2.2 0.75 0 1 0  7.1 13.9 0.5 0 0 1\n"
    "0.5 15.5 0.9 1 1 1  15.5 15.5 0.1 1 1 1  8 0.5 0.5 1 1 1\n";

// A CSV without quoted commas (the tests' labels have none): rows of cells by column name.
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& n) const {
    const auto it = std::find(names.begin(), names.end(), n);
    EXPECT_NE(it, names.end()) << n;
    return std::size_t(it - names.begin());
  }
  const std::string& at(std::size_t row, const std::string& n) const { return rows[row][col(n)]; }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::stringstream ss(line); std::getline(ss, cell, ',');)
    cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

Table read_table(const std::string& text) {
  Table t;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  t.names = split(line);
  while (std::getline(in, line)) {
    t.rows.push_back(split(line));
    EXPECT_EQ(t.rows.back().size(), t.names.size()) << line;
  }
  return t;
}

class CliSweepInputs : public fxr::test::TempDirTest {
 protected:
  CliSweepInputs() : TempDirTest("fxr_cli_sweep_inputs_") {}
  void SetUp() override {
    TempDirTest::SetUp();
    write("quad.json", fxr::test::tiny_scene("flat"));
    write("clip.txt", kClipList);
    write("win.txt", kWindowList);
  }
  fxr::test::RunResult sweep(const std::string& spec_path, const std::string& out,
                             const std::string& args = "") {
    return run_fxraster("sweep " + spec_path + " -o " + path(out) + " " + args);
  }
  Table table(const std::string& out) const {
    return read_table(file_bytes(dir_ / out / "sweep.csv"));
  }
};

TEST_F(CliSweepInputs, TriangleListRowsAreWhatRasterGives) {
  const std::string s = write("t.json", R"({"scenes": [
      {"triangles": "clip.txt", "size": [40, 30]},
      {"triangles": "win.txt", "window": true, "size": [16, 16], "cull": "back"}],
    "axes": {"precision.subpixel_bits": [2, 8], "precision.depth_format": ["d16", "d24"]}})");
  const auto r = sweep(s, "out");
  ASSERT_EQ(r.status, 0) << r.output;
  const Table t = table("out");
  ASSERT_EQ(t.rows.size(), 5u * 2u);
  // The same list through `fxraster raster` with the point's options: its stats.json counters.
  struct Raster {
    std::string fragments, written;
    std::string depth;  // PREFIX.depth.raw
  };
  auto raster = [&](const std::string& list, const std::string& opts, const std::string& name) {
    const auto rr = run_fxraster("raster " + path(list) + " " + opts + " -o " + path(name));
    EXPECT_EQ(rr.status, 0) << rr.output;
    const nlohmann::json j = nlohmann::json::parse(file_bytes(path(name + ".stats.json")));
    return Raster{std::to_string(j["stats"]["raster"]["fragments"].get<std::uint64_t>()),
                  std::to_string(j["stats"]["rop"]["pixels_written"].get<std::uint64_t>()),
                  file_bytes(path(name + ".depth.raw"))};
  };
  std::map<std::string, Raster> base;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const bool win = t.at(i, "scene") == "win.txt";
    const std::string fmt = t.at(i, "precision.depth_format");
    const std::string sub = t.at(i, "precision.subpixel_bits");
    std::string opts = win ? "--window --size 16x16 --cull back" : "--size 40x30";
    if (!fmt.empty()) opts += " --depth " + fmt;
    if (!sub.empty()) opts += " --subpixel-bits " + sub;
    const Raster want =
        raster(win ? "win.txt" : "clip.txt", opts, std::string("r").append(std::to_string(i)));
    EXPECT_EQ(t.at(i, "status"), "ok");
    EXPECT_EQ(t.at(i, "fragments"), want.fragments) << opts;
    EXPECT_EQ(t.at(i, "pixels_written"), want.written) << opts;
    // The list's float64 reference (render_reference_triangles) fills the accuracy columns but
    // the eye-space ones (no projection); the timing model runs on the list's work.
    EXPECT_NE(t.at(i, "color_mean"), "");
    EXPECT_NE(t.at(i, "depth_max"), "");
    EXPECT_NE(t.at(i, "coverage_mismatch"), "");
    EXPECT_EQ(t.at(i, "eye_max"), "");
    EXPECT_NE(t.at(i, "cycles"), "");
    // changed_depth_px against the baseline's depth.raw, where the format is the baseline's
    // (stored values compared): counted here from raster's dumps.
    if (t.at(i, "point") == "0") base[t.at(i, "scene")] = want;
    if (fmt == "d24" || fmt.empty()) {
      const std::string& a = base[t.at(i, "scene")].depth;
      ASSERT_EQ(a.size(), want.depth.size());
      long changed = 0;
      for (std::size_t k = 0; k + 4 <= a.size(); k += 4)
        changed += a.compare(k, 4, want.depth, k, 4) != 0;
      EXPECT_EQ(std::to_string(changed), t.at(i, "changed_depth_px")) << opts;
    }
  }
  EXPECT_EQ(t.names.end(), std::find(t.names.begin(), t.names.end(), "zfight_fraction"));
}

// A triangle list's accuracy against its float64 reference: with 16 subpixel bits the model's
// coverage is the reference's and its depth within about an LSB (D24) or two ulps (D32F at 12
// bits: 16 needs a depth plane wider than 127 bits); with fewer bits the snapped vertices move
// coverage, more the fewer bits (subpixel bits 0 the most).
TEST_F(CliSweepInputs, TriangleListAccuracyAgainstTheReference) {
  const std::string list = std::string(FXR_SOURCE_DIR) + "/docs/sweeps/quick-triangles.txt";
  write("q.txt", file_bytes(list));
  const std::string s = write("t.json", R"({"scenes": [
      {"triangles": "q.txt", "size": [96, 72]},
      {"triangles": "win.txt", "window": true, "size": [16, 16], "cull": "back"}],
    "design": {"type": "list", "points": [
      {"precision.subpixel_bits": 16}, {"precision.subpixel_bits": 8},
      {"precision.subpixel_bits": 4}, {"precision.subpixel_bits": 2},
      {"precision.subpixel_bits": 0},
      {"precision.subpixel_bits": 12, "precision.depth_format": "d32f"}]}})");
  const auto r = sweep(s, "out");
  ASSERT_EQ(r.status, 0) << r.output;
  const Table t = table("out");
  ASSERT_EQ(t.rows.size(), 7u * 2u);  // the baseline, then the six configurations
  std::map<std::string, long> previous;
  for (std::size_t i = 2; i < t.rows.size(); ++i) {
    ASSERT_EQ(t.at(i, "status"), "ok") << i;
    const std::string& scene = t.at(i, "scene");
    const long cov = std::stol(t.at(i, "coverage_mismatch"));
    const long frag = std::stol(t.at(i, "fragment_count_mismatch"));
    const std::string sub = t.at(i, "precision.subpixel_bits");
    EXPECT_NE(t.at(i, "psnr_db"), "");
    if (sub == "16" || sub == "12") {
      EXPECT_EQ(cov, 0) << scene << " S=" << sub;
      EXPECT_EQ(frag, 0) << scene << " S=" << sub;
      EXPECT_LE(std::stod(t.at(i, "color_max")), 0.51) << scene;  // 8-bit rounding alone
      if (sub == "16") {
        EXPECT_EQ(t.at(i, "depth_unit"), "lsb");
        EXPECT_LE(std::stod(t.at(i, "depth_max")), 4.0) << scene;
        if (scene == "q.txt") {
          EXPECT_LE(std::stod(t.at(i, "depth_p99")), 1.5);
        }
      } else {
        EXPECT_EQ(t.at(i, "depth_unit"), "ulp");
      }
    }
    if (sub != "12") {
      // Coverage mismatches never fall as the subpixel bits fall (16, 8, 4, 2, 0 in order).
      if (previous.count(scene)) {
        EXPECT_GE(cov, previous[scene]) << scene << " S=" << sub;
      }
      previous[scene] = cov;
    }
    if (sub == "0") {
      EXPECT_GT(cov, 0) << scene;
    }
  }
}

TEST_F(CliSweepInputs, ZfightFractionFollowsTheAnalyticResolution) {
  // n = 1, f = 1000, z = 500. The analytic resolution (an independent formula: the eye distance
  // of one stored depth step, floored at the vertex depth's 2^-ZF) of the set-up each row
  // renders with: far above it (8x) no pixel fights, far below it (1/256) nearly all do (> 0.9),
  // below it (1/16) many do (> 0.3: the two planes' depths round apart at some pixels, the bound
  // of tests/zfight FightingBelowAndNoneAboveTheResolution).
  using fxr::study::analytic_resolution;
  using fxr::study::DepthSetup;
  const double n = 1, f = 1000, z = 500;
  const DepthSetup d24{"d24", fxr::DepthFormat::D24, false, 32, 13};
  const DepthSetup rev{"d32f_rev", fxr::DepthFormat::D32F, true, 32, 13};
  const double r24 = analytic_resolution(d24, n, f, z), rrev = analytic_resolution(rev, n, f, z);
  auto entry = [&](const std::string& setup, const std::string& pair, double d) {
    std::ostringstream e;
    e.precision(17);
    e << R"({"zfight": {"setup": ")" << setup << R"(", "ratio": 1000, "z": 500, "d_rel": )" << d / z
      << R"(, "pair": ")" << pair << R"(", "size": 32}})";
    return e.str();
  };
  // d24 pairs at 8x and 1/256 of its resolution; reversed D32F at 8x its own (far finer)
  // resolution, which D24 cannot resolve.
  const std::string s = write(
      "z.json",
      "{\"scenes\": [" + entry("d24", "facing", 8 * r24) + ", " + entry("d24", "tilted", 8 * r24) +
          ", " + entry("d24", "facing", r24 / 256) + ", " + entry("d24", "tilted", r24 / 256) +
          ", " + entry("d32f_rev", "facing", 8 * rrev) + ", " + entry("d24", "facing", 8 * rrev) +
          R"(], "axes": {"precision.depth_format": ["d16"],
                        "precision.depth_vertex_frac_bits": [16]}, "design": "one-at-a-time"})");
  const auto r = sweep(s, "out");
  ASSERT_EQ(r.status, 0) << r.output;
  const Table t = table("out");
  ASSERT_EQ(t.rows.size(), 3u * 6u);
  ASSERT_GT(rrev * 8, 0);
  ASSERT_LT(rrev * 8 * 16, r24);  // the d24 pair at 8 rrev is far below d24's resolution
  int clean = 0, fighting = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::size_t sc = i % 6;
    const bool reversed = sc == 4;
    const double d =
        sc == 4 || sc == 5 ? 8 * rrev : (sc < 2 ? 8 * r24 : r24 / 256);  // as written above
    // The set-up of the row: the entry's, with the point's depth format or vertex depth bits.
    DepthSetup row = reversed ? rev : d24;
    if (t.at(i, "precision.depth_format") == "d16") row.format = fxr::DepthFormat::D16;
    if (t.at(i, "precision.depth_vertex_frac_bits") == "16") row.vertex_frac_bits = 16;
    const double res = analytic_resolution(row, n, f, z);
    const double frac = std::stod(t.at(i, "zfight_fraction"));
    EXPECT_EQ(t.at(i, "status"), "ok");
    if (d >= 8 * res) {
      EXPECT_EQ(frac, 0.0) << t.at(i, "scene") << " point " << t.at(i, "point");
      ++clean;
    } else if (d <= res / 256) {
      EXPECT_GT(frac, 0.9) << t.at(i, "scene") << " point " << t.at(i, "point");
      ++fighting;
    } else if (d <= res / 16) {
      EXPECT_GT(frac, 0.3) << t.at(i, "scene") << " point " << t.at(i, "point");
      ++fighting;
    } else {
      ADD_FAILURE() << "row " << i << ": d / res = " << d / res << " is in neither band";
    }
    EXPECT_EQ(t.at(i, "color_mean"), "");  // no reference, no timing for a pair
    EXPECT_EQ(t.at(i, "cycles"), "");
    EXPECT_EQ(t.at(i, "fragments"), "2048");  // 32 x 32, two planes covering the screen
  }
  // The baseline: 3 clean (8x) and 3 fighting rows; d16 and ZF 16 (steps 256x coarser) make
  // every row fight.
  EXPECT_EQ(clean, 3);
  EXPECT_EQ(fighting, 15);
}

TEST_F(CliSweepInputs, SpecErrorsOfTheNewEntries) {
  auto error = [&](const std::string& name, const std::string& text) {
    const auto r = sweep(write(name, text), "out_" + name);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / ("out_" + name)));
    return r.output;
  };
  // A list that cannot be read: the entry's key path and line.
  std::string e = error("missing.json", R"({"scenes": ["quad.json",
      {"triangles": "nope.txt", "size": [8, 8]}]})");
  EXPECT_NE(e.find("error: scenes[1].triangles: "), std::string::npos) << e;
  EXPECT_NE(e.find("nope.txt"), std::string::npos) << e;
  EXPECT_NE(e.find("missing.json, line 2)"), std::string::npos) << e;
  // A list that does not parse: the list's line too.
  write("bad.txt", "0 0 0 1  1 0 0 1  0 1 0 1  1 0\n");
  e = error("badlist.json", R"({"scenes": [{"triangles": "bad.txt", "size": [8, 8]}]})");
  EXPECT_NE(e.find("error: scenes[0].triangles: "), std::string::npos) << e;
  EXPECT_NE(e.find("bad.txt:1"), std::string::npos) << e;
  // A scene key a list or a pair has no use for: the axis value's key path and line.
  e = error("shading.json", R"({"scenes": ["quad.json", {"triangles": "clip.txt", "size": [8, 8]}],
      "axes": {"precision.subpixel_bits": [4],
               "objects[0].shading": ["gouraud"]}})");
  EXPECT_NE(e.find("error: axes.objects[0].shading[0]: "), std::string::npos) << e;
  EXPECT_NE(e.find("no meaning for clip.txt"), std::string::npos) << e;
  EXPECT_NE(e.find("shading.json, line 3)"), std::string::npos) << e;
  e = error("zshading.json", R"({"scenes": [{"zfight": {"ratio": 10, "z": 2, "d_rel": 0.1}}],
      "axes": {"framebuffer.width": [8]}})");
  EXPECT_NE(e.find("error: axes.framebuffer.width[0]: "), std::string::npos) << e;
  EXPECT_NE(e.find("z-fight pair"), std::string::npos) << e;
  // A precision value the model refuses on the list, as on a scene.
  e = error("sub.json", R"({"scenes": [{"triangles": "clip.txt", "size": [8, 8]}],
      "axes": {"precision.subpixel_bits": [4,
                                           17]}})");
  EXPECT_NE(e.find("error: axes.precision.subpixel_bits[1]: "), std::string::npos) << e;
  EXPECT_NE(e.find("sub.json, line 3)"), std::string::npos) << e;
  // A framebuffer beyond max_viewport_bits set by the point: refused by the value alone.
  e = error("mvb.json", R"({"scenes": [{"triangles": "clip.txt", "size": [300, 8]}],
      "axes": {"precision.max_viewport_bits": [8]}})");
  EXPECT_NE(e.find("error: axes.precision.max_viewport_bits[0]: "), std::string::npos) << e;
}

TEST_F(CliSweepInputs, JobsAndShardsGiveTheSameBytes) {
  const std::string s = write("m.json", R"({"scenes": ["quad.json",
      {"triangles": "clip.txt", "size": [40, 30]},
      {"zfight": {"ratio": 1000, "z": 30, "d_rel": 1e-4, "pair": "tilted", "size": 32}}],
    "axes": {"precision.subpixel_bits": [2, 8], "precision.depth_format": ["d16", "d24"],
             "timing.interp.reciprocal_units": [1, 4]},
    "objectives": ["cycles", "zfight_fraction", "cost_total_fa"]})");
  ASSERT_EQ(sweep(s, "one").status, 0);
  ASSERT_EQ(sweep(s, "two", "--jobs 2").status, 0);
  const std::string one = file_bytes(dir_ / "one" / "sweep.csv");
  EXPECT_EQ(file_bytes(dir_ / "two" / "sweep.csv"), one);
  EXPECT_EQ(file_bytes(dir_ / "two" / "pareto.csv"), file_bytes(dir_ / "one" / "pareto.csv"));
  std::string dirs;
  for (const char* k : {"0", "1", "2"}) {
    const std::string name = std::string("s").append(k);
    ASSERT_EQ(sweep(s, name, std::string("--shard ").append(k).append("/3")).status, 0);
    dirs.append(" ").append(path(name));
  }
  const auto m = run_fxraster("sweep-merge -o " + path("merged") + dirs);
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_EQ(file_bytes(dir_ / "merged" / "sweep.csv"), one);
  EXPECT_EQ(file_bytes(dir_ / "merged" / "pareto.csv"), file_bytes(dir_ / "one" / "pareto.csv"));
  const Table t = table("one");
  ASSERT_EQ(t.rows.size(), 9u * 3u);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_EQ(t.at(i, "status"), "ok");
    // The fraction is a pair's alone.
    EXPECT_EQ(t.at(i, "zfight_fraction").empty(), i % 3 != 2) << i;
  }
  // --dry-run lists the points and times the baseline on every input.
  const auto d = sweep(s, "dry", "--dry-run");
  EXPECT_EQ(d.status, 0) << d.output;
  EXPECT_NE(d.output.find("9 points (grid design) x 3 scenes"), std::string::npos) << d.output;
}

// The quick variant of the accuracy-vs-cost study that CI runs (docs/sweeps/quick.json,
// docs/accuracy-vs-cost.md): default.json, one triangle list and one z-fight pair.
TEST_F(CliSweepInputs, QuickStudy) {
  const std::string spec = std::string(FXR_SOURCE_DIR) + "/docs/sweeps/quick.json";
  const auto r = sweep(spec, "quick", "--jobs 2");
  ASSERT_EQ(r.status, 0) << r.output;
  // One-at-a-time over 2 + 2 + 1 values: the baseline and 5 points, on 3 inputs.
  EXPECT_NE(r.output.find("6 points x 3 scenes (0 rows invalid)"), std::string::npos) << r.output;
  const Table t = table("quick");
  ASSERT_EQ(t.rows.size(), 18u);
  const std::vector<std::string> identity = {"point",
                                             "point_hash",
                                             "scene",
                                             "precision.depth_format",
                                             "precision.recip_iterations",
                                             "precision.subpixel_bits",
                                             "status",
                                             "fragments",
                                             "pixels_written"};
  EXPECT_TRUE(std::equal(identity.begin(), identity.end(), t.names.begin()));
  EXPECT_EQ(t.names.back(), "bytes_color");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_EQ(t.at(i, "status"), "ok");
    EXPECT_EQ(t.at(i, "point"), std::to_string(i / 3));
    const std::string& scene = t.at(i, "scene");
    const int kind = int(i % 3);  // the spec's order: the scene, the list, the pair
    EXPECT_EQ(scene.find(kind == 0   ? "default.json"
                         : kind == 1 ? "quick-triangles.txt"
                                     : "zfight tilted d24"),
              kind == 0 ? scene.size() - 12 : 0)
        << scene;
    EXPECT_EQ(t.at(i, "color_mean").empty(), kind == 2);
    EXPECT_EQ(t.at(i, "cycles").empty(), kind == 2);
    EXPECT_EQ(t.at(i, "zfight_fraction").empty(), kind != 2);
  }
  EXPECT_TRUE(fs::exists(dir_ / "quick" / "pareto.csv"));
}

}  // namespace
