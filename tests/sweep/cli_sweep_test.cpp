// `fxraster sweep` and `sweep-merge` as a user runs them (docs/sweep.md): the tables of a grid
// sweep, the same CSV bytes for --jobs 1 and 2, for shards merged and for a run killed halfway
// and resumed; the refusals (a changed spec, shards that overlap, miss points or come from
// another spec); a combination the model refuses as an invalid row; --dry-run writes nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/run_cli.hpp"
#include "common/tiny_scene.hpp"

namespace {

namespace fs = std::filesystem;
using fxr::test::file_bytes;
using fxr::test::run_command;
using fxr::test::run_fxraster;

// Two small scenes: the tiny flat quad (16 x 16, tests/common/tiny_scene.hpp) and a lit Gouraud
// sphere (48 x 48).
constexpr const char* kSphere = R"({
  "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]},
  "projection": {"type": "perspective", "fovy_deg": 45, "near": 0.5, "far": 10},
  "framebuffer": {"width": 48, "height": 48},
  "outputs": {"depth_png": false, "depth_exr": false},
  "lights": [{"type": "directional", "direction": [-0.3, 0.5, 1], "color": [1, 1, 1]}],
  "objects": [{"type": "sphere", "slices": 12, "stacks": 8, "color": [0.8, 0.5, 0.2],
               "shading": "gouraud"}]
}
)";

class CliSweep : public fxr::test::TempDirTest {
 protected:
  CliSweep() : TempDirTest("fxr_cli_sweep_") {}
  void SetUp() override {
    TempDirTest::SetUp();
    write("quad.json", fxr::test::tiny_scene("flat"));
    write("sphere.json", kSphere);
  }
  std::string spec(const std::string& name, const std::string& axes,
                   const std::string& extra = "") {
    return write(
        name, "{\"scenes\": [\"quad.json\", \"sphere.json\"],\n\"axes\": " + axes + extra + "}\n");
  }
  std::string sweep(const std::string& spec_path, const std::string& out,
                    const std::string& args = "") {
    const auto r = run_fxraster("sweep " + spec_path + " -o " + path(out) + " " + args);
    EXPECT_EQ(r.status, 0) << r.output;
    return r.output;
  }
  std::string csv(const std::string& out) const { return file_bytes(dir_ / out / "sweep.csv"); }
  static int lines(const std::string& text) {
    return int(std::count(text.begin(), text.end(), '\n'));
  }
};

constexpr const char* kGrid =
    R"({"precision.subpixel_bits": [2, 8], "precision.depth_format": ["d16", "d24"],
        "timing.interp.reciprocal_units": [1, 4]})";

TEST_F(CliSweep, GridSweepWritesItsTables) {
  const std::string s = spec("grid.json", kGrid);
  const std::string out = sweep(s, "out");
  EXPECT_NE(out.find("9 points x 2 scenes (0 rows invalid)"), std::string::npos) << out;
  const std::string c = csv("out");
  EXPECT_EQ(lines(c), 1 + 9 * 2);
  EXPECT_EQ(c.rfind("point,point_hash,scene,precision.depth_format,precision.subpixel_bits,"
                    "timing.interp.reciprocal_units,status,fragments,pixels_written,"
                    "coverage_mismatch,",
                    0),
            0u);
  // The baseline (point 0, no override) changes no pixel of itself.
  EXPECT_NE(c.find("\n0,cbf29ce484222325,quad.json,,,,ok,"), std::string::npos) << c;
  const nlohmann::json j = nlohmann::json::parse(file_bytes(dir_ / "out" / "sweep.json"));
  EXPECT_EQ(j["points"], 9);
  EXPECT_EQ(j["spec_hash"].get<std::string>().size(), 16u);
  EXPECT_EQ(fxr::test::dir_entries(dir_ / "out" / "points").size(), 9u);
  EXPECT_GE(lines(file_bytes(dir_ / "out" / "pareto.csv")), 3);  // a header, a row per scene
  EXPECT_EQ(lines(file_bytes(dir_ / "out" / "host.csv")), 1 + 9 * 2);
  // Columns by name: changed_depth_px of the d16 points of the quad is its covered area.
  std::istringstream in(c);
  std::string header, row;
  std::getline(in, header);
  std::vector<std::string> names;
  for (std::stringstream h(header); std::getline(h, row, ',');)
    names.push_back(row);
  const auto col = [&](const std::string& n) {
    return std::size_t(std::find(names.begin(), names.end(), n) - names.begin());
  };
  int d16_rows = 0;
  while (std::getline(in, row)) {
    std::vector<std::string> cells;
    for (std::stringstream r(row); std::getline(r, header, ',');)
      cells.push_back(header);
    if (cells[col("point")] == "0") {
      EXPECT_EQ(cells[col("changed_color_px")], "0");
      EXPECT_EQ(cells[col("changed_depth_px")], "0");
    }
    if (cells[col("precision.depth_format")] == "d16") {
      // The quad lies at depth 1/3 (ortho, z = 0 between near 0.5 and far 2), which D16 and D24
      // both store exactly (21845 / 65535, 5592405 / 16777215): no change. The sphere's depths
      // are re-quantized: some change, only covered pixels can.
      const long changed = std::stol(cells[col("changed_depth_px")]);
      if (cells[col("scene")] == "quad.json") {
        EXPECT_EQ(changed, 0) << row;
      } else {
        EXPECT_GT(changed, 0) << row;
        EXPECT_LE(changed, std::stol(cells[col("pixels_written")])) << row;
      }
      ++d16_rows;
    }
    EXPECT_EQ(cells[col("status")], "ok");
  }
  EXPECT_EQ(d16_rows, 8);
}

TEST_F(CliSweep, JobsShardsAndResumeGiveTheSameBytes) {
  const std::string s = spec("grid.json", kGrid);
  sweep(s, "one");
  sweep(s, "two", "--jobs 2");
  EXPECT_EQ(csv("two"), csv("one"));
  EXPECT_EQ(file_bytes(dir_ / "two" / "pareto.csv"), file_bytes(dir_ / "one" / "pareto.csv"));
  for (int k = 0; k < 3; ++k) {
    const std::string o =
        sweep(s, "shard" + std::to_string(k), "--shard " + std::to_string(k) + "/3");
    EXPECT_NE(o.find("shard " + std::to_string(k) + "/3"), std::string::npos) << o;
    EXPECT_FALSE(fs::exists(dir_ / ("shard" + std::to_string(k)) / "sweep.csv"));
  }
  auto merge = [&](const std::string& dirs) {
    std::string cmd = "sweep-merge -o " + path("merged"), d;
    for (std::stringstream ss(dirs); ss >> d;)
      cmd.append(" ").append(path(d));
    return run_fxraster(cmd);
  };
  const auto m = merge("shard0 shard1 shard2");
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_EQ(csv("merged"), csv("one"));
  EXPECT_EQ(file_bytes(dir_ / "merged" / "pareto.csv"), file_bytes(dir_ / "one" / "pareto.csv"));
  EXPECT_EQ(file_bytes(dir_ / "merged" / "host.csv").size() > 0, true);
  fs::remove_all(dir_ / "merged");
  // Refusals: a missing shard, an overlap, another spec.
  const auto missing = merge("shard0 shard2");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("points have no record"), std::string::npos) << missing.output;
  const auto overlap = merge("shard0 shard1 shard2 one");
  EXPECT_EQ(overlap.status, 2);
  EXPECT_NE(overlap.output.find("is in both"), std::string::npos) << overlap.output;
  sweep(spec("other.json", R"({"precision.subpixel_bits": [2, 4]})"), "other");
  const auto foreign = merge("shard0 other");
  EXPECT_EQ(foreign.status, 2);
  EXPECT_NE(foreign.output.find("another spec"), std::string::npos) << foreign.output;
  EXPECT_FALSE(fs::exists(dir_ / "merged"));

  // Resume: a rerun into a finished directory renders nothing and rewrites the same bytes.
  const std::string again = sweep(s, "one");
  EXPECT_NE(again.find("9 resumed"), std::string::npos) << again;
  EXPECT_EQ(csv("one"), csv("two"));
  // A changed spec is refused, naming the directory.
  const auto changed =
      run_fxraster("sweep " + spec("grid2.json", R"({"precision.subpixel_bits": [2, 8]})") +
                   " -o " + path("one"));
  EXPECT_EQ(changed.status, 2);
  EXPECT_NE(changed.output.find("holds the sweep of another spec"), std::string::npos)
      << changed.output;
}

// Host time is the minimum of host_repeats runs, in host.csv only: sweep.csv is the same bytes
// for any host_repeats; a rerun with another host_repeats is refused (it is in the run key).
TEST_F(CliSweep, HostRepeatsChangeHostCsvOnly) {
  const std::string s = spec("grid.json", kGrid);
  sweep(s, "r1", "--host-repeats 1");
  sweep(s, "r3", "--host-repeats 3 --jobs 2");
  EXPECT_EQ(csv("r3"), csv("r1"));
  const std::string host = file_bytes(dir_ / "r3" / "host.csv");
  EXPECT_EQ(host.substr(0, host.find('\n')),
            "point,point_hash,scene,precision.depth_format,precision.subpixel_bits,"
            "timing.interp.reciprocal_units,status,host_render_s,host_back_end_s,host_timing_s,"
            "host_reference_s");
  EXPECT_EQ(lines(host), 1 + 9 * 2);
  const nlohmann::json j1 = nlohmann::json::parse(file_bytes(dir_ / "r1" / "sweep.json"));
  const nlohmann::json j3 = nlohmann::json::parse(file_bytes(dir_ / "r3" / "sweep.json"));
  EXPECT_EQ(j1["host_repeats"], 1);
  EXPECT_EQ(j3["host_repeats"], 3);
  EXPECT_EQ(j1["spec_hash"], j3["spec_hash"]);  // the spec is the same,
  EXPECT_NE(j1["run_key"], j3["run_key"]);      // the run is not
  // The default, then the spec's key.
  sweep(s, "rd");
  EXPECT_EQ(nlohmann::json::parse(file_bytes(dir_ / "rd" / "sweep.json"))["host_repeats"], 3);
  const std::string s2 = spec("grid2.json", kGrid, R"(, "host_repeats": 2)");
  sweep(s2, "r2");
  EXPECT_EQ(nlohmann::json::parse(file_bytes(dir_ / "r2" / "sweep.json"))["host_repeats"], 2);
  EXPECT_EQ(csv("r2"), csv("r1"));
  const auto other = run_fxraster("sweep " + s + " -o " + path("r1") + " --host-repeats 2");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.output.find("another host_repeats (1, this run 2)"), std::string::npos)
      << other.output;
  for (const char* bad : {"--host-repeats 0", "--host-repeats x", "--host-repeats 1001"}) {
    const auto e = run_fxraster("sweep " + s + " -o " + path("bad") + " " + bad);
    EXPECT_EQ(e.status, 2) << bad << ": " << e.output;
  }
  const auto e = run_fxraster("sweep " + spec("bad.json", kGrid, R"(, "host_repeats": 0)") +
                              " -o " + path("bad"));
  EXPECT_EQ(e.status, 2) << e.output;
  EXPECT_NE(e.output.find("host_repeats"), std::string::npos) << e.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

// The run key covers the input files' contents and the binary's version: after a scene file
// changes, a rerun into the same directory is refused (naming the file), not resumed with stale
// points; a merge refuses shards of another fxraster version or other input files.
TEST_F(CliSweep, ChangedInputFileOrVersionIsRefused) {
  const std::string s = spec("grid.json", kGrid);
  sweep(s, "one", "--host-repeats 1");
  const nlohmann::json j = nlohmann::json::parse(file_bytes(dir_ / "one" / "sweep.json"));
  ASSERT_EQ(j["inputs"].size(), 2u);
  EXPECT_EQ(j["inputs"][0]["files"][0]["file"], "quad.json");
  EXPECT_EQ(j["model_version"].get<std::string>().empty(), false);
  const std::string again = sweep(s, "one", "--host-repeats 1");
  EXPECT_NE(again.find("9 resumed"), std::string::npos) << again;
  // The same spec and scenes, the sphere's colour changed.
  std::string sphere = file_bytes(dir_ / "sphere.json");
  sphere.replace(sphere.find("0.8, 0.5, 0.2"), 13, "0.2, 0.5, 0.8");
  write("sphere.json", sphere);
  const auto r = run_fxraster("sweep " + s + " -o " + path("one") + " --host-repeats 1");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("other input files (sphere.json changed since it was made)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(fxr::test::lines_naming(r.output, "fxraster: error"), 1) << r.output;
  // Into a new directory the changed scene gives other rows.
  sweep(s, "new", "--host-repeats 1");
  EXPECT_NE(csv("new"), csv("one"));

  // Merge: two shards of the same run merge; a shard stamped by another revision, or made from
  // other input files, is refused.
  sweep(s, "s0", "--host-repeats 1 --shard 0/2");
  sweep(s, "s1", "--host-repeats 1 --shard 1/2");
  const auto ok = run_fxraster("sweep-merge -o " + path("m") + " " + path("s0") + " " + path("s1"));
  ASSERT_EQ(ok.status, 0) << ok.output;
  EXPECT_EQ(csv("m"), csv("new"));
  auto tamper = [&](const std::string& key, const nlohmann::json& value) {
    fs::remove_all(dir_ / "t1");
    fs::copy(dir_ / "s1", dir_ / "t1", fs::copy_options::recursive);
    nlohmann::ordered_json t =
        nlohmann::ordered_json::parse(file_bytes(dir_ / "t1" / "sweep.json"));
    t[key] = value;
    write("t1/sweep.json", t.dump(2));
    return run_fxraster("sweep-merge -o " + path("m2") + " " + path("s0") + " " + path("t1"));
  };
  const auto rev = tamper("fxraster", "0123456789ab");
  EXPECT_EQ(rev.status, 2);
  EXPECT_NE(rev.output.find("a shard made by another fxraster"), std::string::npos) << rev.output;
  const auto ver = tamper("model_version", "99.0.0");
  EXPECT_EQ(ver.status, 2);
  EXPECT_NE(ver.output.find("a shard made by another fxraster"), std::string::npos) << ver.output;
  nlohmann::json inputs = j["inputs"];
  const auto inp = tamper("inputs", inputs);  // the shard of the first sphere.json
  EXPECT_EQ(inp.status, 2);
  EXPECT_NE(inp.output.find("a shard of other input files"), std::string::npos) << inp.output;
  EXPECT_FALSE(fs::exists(dir_ / "m2"));
}

TEST_F(CliSweep, KilledHalfwayAndResumed) {
  // 1 + 48 points: long enough to be killed while it runs.
  std::string bits = "[";
  for (int b = 0; b <= 15; ++b)
    bits += (b ? ", " : "") + std::to_string(b);
  bits += "]";
  const std::string s =
      spec("long.json", "{\"precision.subpixel_bits\": " + bits +
                            ", \"precision.depth_format\": [\"d16\", \"d24\", \"d32f\"]}");
  sweep(s, "whole");
  const std::string cmd = std::string(FXR_BINARY_DIR) + "/model/fxraster sweep " + s + " -o " +
                          path("killed") + " >/dev/null 2>&1 & echo $!";
  const auto started = run_command(cmd);
  const int pid = std::stoi(started.output);
  const fs::path points = dir_ / "killed" / "points";
  std::size_t done = 0;
  for (int i = 0; i < 6000 && done < 4; ++i) {  // up to 60 s
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::error_code ec;
    done = 0;
    if (fs::exists(points, ec))
      for (const auto& e : fs::directory_iterator(points, ec))
        done += e.path().filename().string()[0] == 'p';
  }
  run_command("kill -9 " + std::to_string(pid));
  run_command("while kill -0 " + std::to_string(pid) + " 2>/dev/null; do sleep 0.01; done");
  EXPECT_GE(done, 4u);
  EXPECT_FALSE(fs::exists(dir_ / "killed" / "sweep.csv")) << "the run ended before the kill";
  const std::string resumed = sweep(s, "killed");
  EXPECT_EQ(resumed.find(" 0 resumed"), std::string::npos) << resumed;
  EXPECT_EQ(csv("killed"), csv("whole"));
}

TEST_F(CliSweep, RefusedCombinationIsAnInvalidRow) {
  // Each value alone is valid (v <= g holds with the other at its default); g = 12 with v = 13
  // is not.
  const std::string s =
      spec("combo.json",
           R"({"precision.guard_band_bits": [12, 13], "precision.max_viewport_bits": [12, 13]})");
  const std::string out = sweep(s, "out");
  EXPECT_NE(out.find("(2 rows invalid)"), std::string::npos) << out;
  const std::string c = csv("out");
  EXPECT_NE(c.find(",12,13,\"invalid: precision.max_viewport_bits"), std::string::npos) << c;
  // A refusal that comes only from a block the render builds (the interpolators' 128-bit product:
  // guard band 16 makes the edge values 51 bits, and 51 + QF 40 + R 40 > 128) is a row as well.
  const std::string w = spec("wide.json", R"({"precision.recip_output_bits": [24, 40],
      "precision.inv_w_bits": [30, 40], "precision.guard_band_bits": [13, 16]})");
  const std::string wout = sweep(w, "wide");
  EXPECT_NE(wout.find("9 points x 2 scenes (2 rows invalid)"), std::string::npos) << wout;
  EXPECT_EQ(fxr::test::lines_naming(csv("wide"), "the barycentric product E*q*r needs"), 2);
  // A value the model refuses alone is an error of the spec: its key path and line.
  const auto bad =
      run_fxraster("sweep " + spec("bad.json", "{\"precision.subpixel_bits\": [2,\n 17]}") +
                   " -o " + path("bad"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("axes.precision.subpixel_bits[1]"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("bad.json, line 3"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

// The shadow columns (compare_shadows): on fx-shadow the reference's shadowed pixels are the same
// at every point (the model's settings do not touch the reference), and a map without bias
// (shadow acne over the lit floor) disagrees with the exact shadows on far more pixels than the
// scene's own bias; a scene without shadow-casting lights leaves both cells empty.
TEST_F(CliSweep, ShadowColumnsSeeAcne) {
  const std::string s = write("shadow.json", std::string("{\"scenes\": [\"") + FXR_SOURCE_DIR +
                                                 "/scenes/fx-shadow.json\"], \"timing\": false,\n"
                                                 "\"design\": {\"type\": \"list\", \"points\": ["
                                                 "{\"lights[0].shadow.bias_constant\": 0, "
                                                 "\"lights[0].shadow.bias_slope\": 0}]}}\n");
  sweep(s, "out");
  sweep(write("quad-only.json", "{\"scenes\": [\"quad.json\"], \"timing\": false}\n"), "quad");
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    for (std::string x; std::getline(ss, x, ',');)
      f.push_back(x);
    if (!l.empty() && l.back() == ',') f.push_back("");
    return f;
  };
  // The rows of a sweep.csv, each as column name -> cell.
  auto rows = [&](const std::string& text) {
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> head = split(line);
    std::vector<std::map<std::string, std::string>> out;
    while (std::getline(in, line)) {
      const auto f = split(line);
      EXPECT_EQ(f.size(), head.size()) << line;
      std::map<std::string, std::string> r;
      for (std::size_t k = 0; k < head.size() && k < f.size(); ++k)
        r[head[k]] = f[k];
      out.push_back(r);
    }
    return out;
  };
  const auto shadow = rows(csv("out")), quad = rows(csv("quad"));
  ASSERT_EQ(shadow.size(), 2u);
  ASSERT_EQ(quad.size(), 1u);
  ASSERT_EQ(quad[0].count("shadow_px"), 1u);
  EXPECT_EQ(quad[0].at("shadow_px"), "");
  EXPECT_EQ(quad[0].at("shadow_mismatch_px"), "");
  EXPECT_EQ(shadow[0].at("shadow_px"), shadow[1].at("shadow_px"));
  EXPECT_GT(std::stoll(shadow[0].at("shadow_px")), 1000);
  const long long base = std::stoll(shadow[0].at("shadow_mismatch_px"));
  const long long acne = std::stoll(shadow[1].at("shadow_mismatch_px"));
  EXPECT_GT(acne, 10 * base + 1000) << "baseline " << base << ", no bias " << acne;
}

// The texture columns: the tiny quad (64 pixels, tests/common/tiny_scene.hpp) with a black and
// white checker texture has all its 64 pixels textured (each changes colour when the texture is
// made constant); the untextured quad has empty texture cells.
TEST_F(CliSweep, TextureColumnsCoverTheTexturedPixels) {
  write("tex.json", fxr::test::tiny_scene("gouraud", R"({"texture": {"pattern": "checker",
      "size": 8, "cells": 2, "color0": [1, 1, 1], "color1": [0, 0, 0], "mip": "none"}})"));
  const std::string s = write(
      "tex_spec.json",
      R"({"scenes": ["tex.json", "quad.json"], "axes": {"precision.texture.subtexel_bits": [2]}})");
  sweep(s, "out", "--host-repeats 1");
  std::istringstream in(csv("out"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  for (std::stringstream h(line); std::getline(h, line, ',');)
    head.push_back(line);
  const auto col = [&](const std::string& n) {
    return std::size_t(std::find(head.begin(), head.end(), n) - head.begin());
  };
  ASSERT_LT(col("texture_color_max"), head.size());
  EXPECT_EQ(col("texture_px"), col("shadow_mismatch_px") + 1);
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    for (std::stringstream r(line); std::getline(r, line, ',');)
      c.push_back(line);
    c.resize(head.size());
    if (c[col("scene")] == "tex.json") {
      EXPECT_EQ(c[col("texture_px")], "64");
      const double mean = std::stod(c[col("texture_color_mean")]);
      const double max = std::stod(c[col("texture_color_max")]);
      EXPECT_GE(mean, 0);
      EXPECT_GE(max, mean);
      EXPECT_LE(max, 255);
    } else {
      EXPECT_EQ(c[col("texture_px")], "");
      EXPECT_EQ(c[col("texture_color_mean")], "");
    }
    ++rows;
  }
  EXPECT_EQ(rows, 4);
}

TEST_F(CliSweep, DryRunPrintsThePointsAndWritesNothing) {
  const std::string s =
      spec("grid.json", kGrid, R"(, "design": {"type": "lhs", "points": 5, "seed": 3})");
  const auto r = run_fxraster("sweep " + s + " -o " + path("out") + " --dry-run --jobs 2");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("6 points (lhs design, seed 3) x 2 scenes, 3 axes"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("baseline"), std::string::npos);
  EXPECT_NE(r.output.find("estimate: 6 of 6 points to run"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  for (const char* bad : {"--jobs 0", "--jobs x", "--shard 3/3", "--shard 1", "--shard 0/0"}) {
    const auto e = run_fxraster("sweep " + s + " -o " + path("out") + " " + bad);
    EXPECT_EQ(e.status, 2) << bad << ": " << e.output;
    EXPECT_EQ(fxr::test::lines_naming(e.output, "fxraster: error"), 1) << e.output;
  }
}

// The shard scripts (scripts/sweep-parallel.sh, scripts/sweep-slurm.sh) against the unsharded run.
class CliSweepScripts : public CliSweep {
 protected:
  std::string script(const std::string& name) const {
    return std::string(FXR_SOURCE_DIR) + "/scripts/" + name;
  }
  std::string env() const { return "FXRASTER=" + std::string(FXR_BINARY_DIR) + "/model/fxraster "; }
  // An environment variable set to 1: the tool is required, its absence a failure, not a skip.
  static bool required(const char* var) {
    const char* v = std::getenv(var);
    return v != nullptr && std::string(v) == "1";
  }
};

TEST_F(CliSweepScripts, GnuParallelShardsMergeToTheSameBytes) {
  if (run_command("command -v parallel").status != 0) {
    // FXR_REQUIRE_PARALLEL=1 (CI's host steps, .ci/run): a missing GNU parallel fails.
    if (required("FXR_REQUIRE_PARALLEL"))
      FAIL() << "GNU parallel is not installed and FXR_REQUIRE_PARALLEL=1";
    GTEST_SKIP() << "GNU parallel is not installed (scripts/install-deps.sh installs it)";
  }
  const std::string s = spec("grid.json", kGrid);
  sweep(s, "one");
  const auto r = run_command(env() + script("sweep-parallel.sh") + " " + s + " 2 " + path("par"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(csv("par"), csv("one"));
  EXPECT_EQ(file_bytes(dir_ / "par" / "pareto.csv"), file_bytes(dir_ / "one" / "pareto.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "par.shards" / "0" / "sweep.json"));
  EXPECT_TRUE(fs::exists(dir_ / "par.shards" / "1" / "sweep.json"));
}

// A real one-node Slurm cluster (scripts/slurm-single-node.sh), started and stopped here: the
// sweep as a job array of two shards and a dependent merge job.
TEST_F(CliSweepScripts, SlurmJobArrayMergesToTheSameBytes) {
  const std::string cluster = path("cluster");
  const auto up = run_command(script("slurm-single-node.sh") + " start " + cluster);
  if (up.status != 0) {
    run_command(script("slurm-single-node.sh") + " stop " + cluster);
    const std::string why =
        "no single-node Slurm cluster on this machine (status " + std::to_string(up.status) +
        "): " + up.output +
        fxr::test::file_bytes(fs::path(cluster) / "log" / "slurmd.log").substr(0, 2000);
    // Only status 3 is "this machine cannot run one" (not root, slurm-wlm or munge missing:
    // scripts/slurm-single-node.sh), a skip — unless FXR_REQUIRE_SLURM=1 (CI's host steps,
    // .ci/run, which install them). Anything else (the daemons did not come up, the node never
    // went idle) is a failure.
    if (up.status == 3 && !required("FXR_REQUIRE_SLURM")) GTEST_SKIP() << why;
    FAIL() << why << (up.status == 3 ? " (FXR_REQUIRE_SLURM=1: the cluster is required here)" : "");
  }
  struct Stop {
    std::string cmd;
    ~Stop() { run_command(cmd); }
  } stop{script("slurm-single-node.sh") + " stop " + cluster};
  const std::string s = spec("grid.json", kGrid);
  sweep(s, "one");
  const auto r = run_command("SLURM_CONF=" + cluster + "/slurm.conf " + env() + "timeout 300 " +
                             script("sweep-slurm.sh") + " " + s + " 2 " + path("sl") + " --wait");
  ASSERT_EQ(r.status, 0) << r.output << file_bytes(dir_ / "sl.shards" / "slurm-merge.out")
                         << file_bytes(dir_ / "sl.shards" / "slurm-0.out");
  EXPECT_NE(r.output.find("array job"), std::string::npos) << r.output;
  EXPECT_EQ(csv("sl"), csv("one"));
  EXPECT_EQ(file_bytes(dir_ / "sl" / "pareto.csv"), file_bytes(dir_ / "one" / "pareto.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "sl.shards" / "slurm-1.out"));
}

}  // namespace
