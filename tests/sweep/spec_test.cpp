// The sweep's spec, designs, records and Pareto front (fxr/study/sweep.hpp, docs/sweep.md):
// spec errors naming the key path and line, the canonical hash, the grid's order, the random and
// Latin-hypercube designs, the record round trip, and the front against an independent
// two-objective sweep line and the definition of dominance.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/run_cli.hpp"
#include "fxr/common/errors.hpp"
#include "fxr/study/sweep.hpp"

namespace fxr::study {
namespace {

const std::string kScenes = R"("scenes": ["a.json"])";

SweepSpec parse(const std::string& body) {
  return parse_sweep_spec(body, "spec.json");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SweepSpec, ErrorsNameTheKeyPathAndLine) {
  struct Case {
    const char* text;
    const char* path;
    int line;
  } cases[] = {
      {"{\n\"axes\": {}\n}", "scenes", 1},
      {"{\n\"scenes\": [],\n\"axes\": {}}", "scenes", 2},
      {"{\"scenes\": [\"a.json\",\n \"a.json\"], \"axes\": {}}", "scenes[1]", 2},
      {"{\"scenes\": [\"a.json\"],\n\"axes\": []}", "axes", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {\n\"precision.subpixel_bits\": []}}",
       "axes.precision.subpixel_bits", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {\"precision.subpixel_bits\": [2,\n 2]}}",
       "axes.precision.subpixel_bits[1]", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {\"precision.subpixel_bits\": [\n null]}}",
       "axes.precision.subpixel_bits[0]", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {\n\"timing.\": [1]}}", "axes.timing.", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {},\n\"design\": \"lhs\"}", "design", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {},\n\"design\": {\"type\": \"sobol\"}}",
       "design.type", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {}, \"design\": {\"type\": \"lhs\",\n\"points\": 0}}",
       "design.points", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {}, \"design\": {\"type\": \"random\", \"points\": "
       "3,\n\"seed\": -1}}",
       "design.seed", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {},\n\"desing\": 1}", "desing", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {},\n\"objectives\": [\"psnr\"]}", "objectives[0]", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {}, \"timing\": false,\n\"objectives\": "
       "[\"cycles\"]}",
       "objectives[0]", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {}, \"reference\": false,\n\"objectives\": "
       "[\"color_mean\"]}",
       "objectives[0]", 2},
      {"{\"scenes\": [\"a.json\"], \"axes\": {},\n\"timing\": 1}", "timing", 2},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.text);
    EXPECT_EQ(e.rfind(std::string(c.path) + ": ", 0), 0u) << c.text << "\n -> " << e;
    EXPECT_NE(e.find("spec.json, line " + std::to_string(c.line)), std::string::npos)
        << c.text << "\n -> " << e;
  }
  // A grid beyond the limit of points: three axes of 101 values.
  std::string big = "{\"scenes\": [\"a.json\"], \"axes\": {";
  for (const char* k : {"x.a", "x.b", "x.c"}) {
    big += std::string(k == std::string("x.a") ? "" : ", ") + "\"" + k + "\": [";
    for (int i = 0; i <= 100; ++i)
      big.append(i ? "," : "").append(std::to_string(i));
    big += "]";
  }
  big += "}}";
  EXPECT_NE(error_of(big).find("1030301 points"), std::string::npos) << error_of(big);
  // Not JSON: the position of the syntax error.
  EXPECT_NE(error_of("{\"scenes\": [\"a.json\"],\n\"axes\": {").find("line 2"), std::string::npos);
}

// The object entries of "scenes": a triangle list and a z-fight pair (docs/sweep.md, "Inputs").
TEST(SweepSpec, InputEntryErrorsNameTheKeyPathAndLine) {
  const std::string t = R"("triangles": "t.txt", "size": [8, 8])";
  struct Case {
    std::string entry;
    const char* path;
    int line;
  } cases[] = {
      // An unknown key of either kind; neither or both kinds; a list of the same label twice.
      {"{" + t + ",\n\"windw\": true}", "scenes[1].windw", 3},
      {"{\"zfight\": {\"ratio\": 100, \"z\": 5, \"d_rel\": 0.1,\n\"colour\": 1}}",
       "scenes[1].zfight.colour", 3},
      {"{\"zfight\": {\"ratio\": 100, \"z\": 5, \"d_rel\": 0.1},\n\"size\": 3}", "scenes[1].size",
       3},
      {"{\"name\": \"x\"}", "scenes[1]", 2},
      {"{" + t + ", \"zfight\": {}}", "scenes[1]", 2},
      {"{\"triangles\": \"a.json\", \"size\": [8, 8]}", "scenes[1]", 2},
      // Bad values of a triangle list: raster's own ranges and names.
      {"{\"triangles\": \"t.txt\",\n\"size\": [8]}", "scenes[1].size", 3},
      {"{\"triangles\": \"t.txt\", \"size\": [8,\n 0]}", "scenes[1].size[1]", 3},
      {"{\"triangles\": \"t.txt\", \"size\": [8193, 8]}", "scenes[1].size[0]", 2},
      {"{\"triangles\": \"\", \"size\": [8, 8]}", "scenes[1].triangles", 2},
      {"{" + t + ",\n\"subpixel_bits\": 17}", "scenes[1].subpixel_bits", 3},
      {"{" + t + ",\n\"depth\": \"d8\"}", "scenes[1].depth", 3},
      {"{" + t + ",\n\"cull\": \"sideways\"}", "scenes[1].cull", 3},
      {"{" + t + ",\n\"window\": 1}", "scenes[1].window", 3},
      {"{\"triangles\": \"t.txt\"}", "scenes[1].size", 2},
      // Bad values of a z-fight pair: n = 1 < z, the far plane z (1 + d_rel) within f = ratio.
      {"{\"zfight\": {\"ratio\": 1,\n \"z\": 5, \"d_rel\": 0.1}}", "scenes[1].zfight.ratio", 2},
      {"{\"zfight\": {\"ratio\": 100,\n \"z\": 1, \"d_rel\": 0.1}}", "scenes[1].zfight.z", 3},
      {"{\"zfight\": {\"ratio\": 100,\n \"z\": 200, \"d_rel\": 0.1}}", "scenes[1].zfight.z", 3},
      {"{\"zfight\": {\"ratio\": 100, \"z\": 95,\n \"d_rel\": 0.1}}", "scenes[1].zfight.d_rel", 3},
      {"{\"zfight\": {\"ratio\": 100, \"z\": 5,\n \"d_rel\": -1}}", "scenes[1].zfight.d_rel", 3},
      {"{\"zfight\": {\"ratio\": 100, \"z\": 5, \"d_rel\": 0.1,\n\"pair\": \"side\"}}",
       "scenes[1].zfight.pair", 3},
      {"{\"zfight\": {\"ratio\": 100, \"z\": 5, \"d_rel\": 0.1,\n\"setup\": \"d8\"}}",
       "scenes[1].zfight.setup", 3},
      {"{\"zfight\": {\"ratio\": 100, \"z\": 5, \"d_rel\": 0.1,\n\"size\": 0}}",
       "scenes[1].zfight.size", 3},
      {"{\"zfight\": {\"z\": 5, \"d_rel\": 0.1}}", "scenes[1].zfight.ratio", 2},
  };
  for (const Case& c : cases) {
    const std::string text = "{\"scenes\": [\"a.json\",\n" + c.entry + "],\n\"axes\": {}}";
    const std::string e = error_of(text);
    EXPECT_EQ(e.rfind(std::string(c.path) + ": ", 0), 0u) << text << "\n -> " << e;
    EXPECT_NE(e.find("spec.json, line " + std::to_string(c.line)), std::string::npos)
        << text << "\n -> " << e;
  }
  // zfight_fraction is an objective only where some input is a pair.
  const std::string e =
      error_of("{\"scenes\": [\"a.json\"], \"axes\": {},\n\"objectives\": [\"zfight_fraction\"]}");
  EXPECT_EQ(e.rfind("objectives[0]: ", 0), 0u) << e;
  const SweepSpec ok = parse(R"({"scenes": [{"zfight": {"ratio": 10, "z": 2, "d_rel": 0.1}}],
      "objectives": ["zfight_fraction"]})");
  EXPECT_EQ(ok.objectives, std::vector<std::string>{"zfight_fraction"});
}

TEST(SweepSpec, InputEntriesTheirOptionsAndLabels) {
  const SweepSpec s = parse(R"({"scenes": ["a.json",
      {"triangles": "l/t.txt", "size": [40, 30], "window": true, "subpixel_bits": 4,
       "depth": "d16", "tie_rule": "all_inclusive", "depth_func": "lequal", "cull": "back"},
      {"name": "same list, 8 x 8", "triangles": "l/t.txt", "size": [8, 8]},
      {"zfight": {"ratio": 1000, "z": 50, "d_rel": 1e-4}},
      {"zfight": {"setup": "d32f_rev", "ratio": 1e5, "z": 316.5, "d_rel": 1e-7, "pair": "tilted",
                  "size": 32}}]})");
  ASSERT_EQ(s.inputs.size(), 5u);
  EXPECT_EQ(s.inputs[0].kind, SweepInputKind::Scene);
  const SweepInput& t = s.inputs[1];
  EXPECT_EQ(t.kind, SweepInputKind::Triangles);
  EXPECT_TRUE(t.window);
  EXPECT_EQ(t.width, 40);
  EXPECT_EQ(t.height, 30);
  EXPECT_EQ(t.subpixel_bits, 4);
  EXPECT_EQ(t.depth, DepthFormat::D16);
  EXPECT_EQ(t.tie_rule, TieRule::AllInclusive);
  EXPECT_EQ(t.depth_func, DepthFunc::LEqual);
  EXPECT_EQ(t.cull, CullMode::Back);
  // The raster command's defaults where the entry says nothing.
  const SweepInput& t2 = s.inputs[2];
  EXPECT_FALSE(t2.window);
  EXPECT_EQ(t2.subpixel_bits, 8);
  EXPECT_EQ(t2.depth, DepthFormat::D24);
  EXPECT_EQ(t2.tie_rule, TieRule::TopLeft);
  EXPECT_EQ(t2.depth_func, DepthFunc::Less);
  EXPECT_EQ(t2.cull, CullMode::None);
  const SweepInput& z = s.inputs[3];
  EXPECT_EQ(z.kind, SweepInputKind::Zfight);
  EXPECT_EQ(z.setup, "d24");
  EXPECT_FALSE(z.tilted);
  EXPECT_EQ(z.size, 64);
  EXPECT_EQ(z.ratio, 1000);
  EXPECT_EQ(s.inputs[4].setup, "d32f_rev");
  EXPECT_TRUE(s.inputs[4].tilted);
  // The scene column: the file as written, the name, or the pair's parameters.
  EXPECT_EQ(s.scenes[1], "l/t.txt");
  EXPECT_EQ(s.scenes[2], "same list, 8 x 8");
  EXPECT_EQ(s.scenes[3], "zfight facing d24 ratio=1000 z=50 d_rel=0.0001 size=64");
  EXPECT_EQ(s.scenes[4], "zfight tilted d32f_rev ratio=100000 z=316.5 d_rel=1e-07 size=32");
  EXPECT_EQ(s.scene_paths[1], "l/t.txt");  // relative to the spec's directory (here: none)
  EXPECT_EQ(s.scene_paths[3], "");
  EXPECT_TRUE(s.has_zfight());
  // The canonical form reads back to the same spec and the same inputs (sweep-merge).
  const SweepSpec back = sweep_spec_from_canonical(s.canonical, "sweep.json");
  EXPECT_EQ(back.hash, s.hash);
  EXPECT_EQ(back.scenes, s.scenes);
  // The column sits after changed_depth_px, before the timing columns.
  const std::vector<std::string> cols = sweep_columns(s);
  const auto at = std::find(cols.begin(), cols.end(), "zfight_fraction");
  ASSERT_NE(at, cols.end());
  EXPECT_EQ(*(at - 1), "changed_depth_px");
  EXPECT_EQ(*(at + 1), "cycles");
  EXPECT_FALSE(parse(R"({"scenes": ["a.json"]})").has_zfight());
}

// A spec of scene files alone is what it was before the new inputs: the hash and the columns of
// docs/sweeps/accuracy-vs-cost, written by the binary of the study (before this code existed).
TEST(SweepSpec, SceneFileSpecsKeepTheirHashAndColumns) {
  const std::string dir = std::string(FXR_SOURCE_DIR) + "/docs/sweeps/";
  const SweepSpec s = load_sweep_spec(dir + "accuracy-vs-cost.json");
  const nlohmann::json j =
      nlohmann::json::parse(fxr::test::file_bytes(dir + "accuracy-vs-cost/sweep.json"));
  EXPECT_EQ(hex64(s.hash), j["spec_hash"].get<std::string>());
  const std::string csv = fxr::test::file_bytes(dir + "accuracy-vs-cost/sweep.csv");
  std::string header;
  for (const std::string& c : sweep_columns(s))
    header += (header.empty() ? "" : ",") + c;
  EXPECT_EQ(csv.substr(0, csv.find('\n')), header);
}

TEST(SweepSpec, CanonicalHashFollowsTheContentNotTheLayout) {
  const SweepSpec a = parse(R"({"scenes": ["a.json"], "axes": {"p.x": [1, 2], "p.y": ["u"]}})");
  const SweepSpec b = parse(
      "{\n  \"axes\": {\"p.y\": [\"u\"],\n \"p.x\": [1,2]},\n  \"scenes\": [\"a.json\"],\n"
      "  \"design\": \"grid\", \"reference\": true, \"timing\": true}");
  const SweepSpec c = parse(R"({"scenes": ["a.json"], "axes": {"p.x": [1, 3], "p.y": ["u"]}})");
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_NE(a.hash, c.hash);
  EXPECT_EQ(a.objectives, (std::vector<std::string>{"color_mean", "cycles", "cost_total_fa"}));
  // The canonical form reads back to the same spec (sweep-merge relies on it).
  EXPECT_EQ(sweep_spec_from_canonical(a.canonical, "sweep.json").hash, a.hash);
}

TEST(SweepPoints, BaselineThenTheGridLastAxisFastest) {
  const SweepSpec s = parse(
      R"({"scenes": ["a.json"], "axes": {"timing.interp.reciprocal_units": [1, 4],
          "precision.depth_format": ["d16", "d24", "d32f"]}})");
  ASSERT_EQ(s.axes.size(), 2u);  // keys sorted: precision.* before timing.*
  EXPECT_EQ(s.axes[0].key, "precision.depth_format");
  EXPECT_TRUE(s.axes[1].timing);
  EXPECT_EQ(s.axes[1].target, "interp.reciprocal_units");
  const std::vector<SweepPoint> p = sweep_points(s);
  ASSERT_EQ(p.size(), 7u);
  EXPECT_EQ(p[0].label(), "baseline");
  EXPECT_TRUE(p[0].scene_overrides.empty() && p[0].timing_overrides.empty());
  const std::vector<std::string> want = {
      "precision.depth_format=\"d16\" timing.interp.reciprocal_units=1",
      "precision.depth_format=\"d16\" timing.interp.reciprocal_units=4",
      "precision.depth_format=\"d24\" timing.interp.reciprocal_units=1",
      "precision.depth_format=\"d24\" timing.interp.reciprocal_units=4",
      "precision.depth_format=\"d32f\" timing.interp.reciprocal_units=1",
      "precision.depth_format=\"d32f\" timing.interp.reciprocal_units=4"};
  std::vector<std::uint64_t> hashes = {p[0].hash};
  for (std::size_t i = 1; i < p.size(); ++i) {
    EXPECT_EQ(p[i].index, int(i));
    EXPECT_EQ(p[i].label(), want[i - 1]);
    hashes.push_back(p[i].hash);
  }
  std::sort(hashes.begin(), hashes.end());
  EXPECT_EQ(std::unique(hashes.begin(), hashes.end()), hashes.end());
  EXPECT_EQ(record_name(p[3]), "points/p000003-" + hex64(p[3].hash) + ".json");
}

TEST(SweepPoints, OneAtATime) {
  const SweepSpec s = parse(R"({"scenes": ["a.json"], "axes": {"p.a": [1, 2, 3], "p.b": ["x", "y"]},
      "design": "one-at-a-time"})");
  const std::vector<SweepPoint> p = sweep_points(s);
  ASSERT_EQ(p.size(), 1u + 3u + 2u);
  const std::vector<std::string> want = {"baseline", "p.a=1",     "p.a=2",
                                         "p.a=3",    "p.b=\"x\"", "p.b=\"y\""};
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p[i].label(), want[i]);
    EXPECT_EQ(int(p[i].values[0].has_value()) + int(p[i].values[1].has_value()), i ? 1 : 0);
  }
  // The string and the object form are the same design.
  EXPECT_EQ(
      parse(R"({"scenes": ["a.json"], "axes": {"p.a": [1]},
      "design": {"type": "one-at-a-time"}})")
          .hash,
      parse(R"({"scenes": ["a.json"], "axes": {"p.a": [1]}, "design": "one-at-a-time"})").hash);
}

TEST(SweepPoints, ListedConfigurations) {
  const SweepSpec s = parse(R"({"scenes": ["a.json"], "design": {"type": "list", "points": [
      {"precision.subpixel_bits": 4, "precision.recip_output_bits": 16},
      {"precision.subpixel_bits": 12},
      {"timing.interp.reciprocal_units": 2, "precision.subpixel_bits": 4}]}})");
  ASSERT_EQ(s.axes.size(), 3u);  // the keys the points name, sorted, with the values they use
  EXPECT_EQ(s.axes[0].key, "precision.recip_output_bits");
  EXPECT_EQ(s.axes[1].key, "precision.subpixel_bits");
  EXPECT_EQ(s.axes[1].values.size(), 2u);
  const std::vector<SweepPoint> p = sweep_points(s);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[1].label(), "precision.recip_output_bits=16 precision.subpixel_bits=4");
  EXPECT_EQ(p[2].label(), "precision.subpixel_bits=12");
  EXPECT_EQ(p[3].label(), "precision.subpixel_bits=4 timing.interp.reciprocal_units=2");
  for (
      const char* bad :
      {R"({"scenes": ["a.json"], "axes": {"p.a": [1]}, "design": {"type": "list", "points": [{"p.b": 1}]}})",
       R"({"scenes": ["a.json"], "design": {"type": "list", "points": []}})",
       R"({"scenes": ["a.json"], "design": {"type": "list", "points": [{}]}})",
       R"({"scenes": ["a.json"], "design": {"type": "list", "points": [{"p.a": 1}, {"p.a": 1}]}})",
       R"({"scenes": ["a.json"], "design": {"type": "list", "points": [{"p.a": null}]}})"}) {
    EXPECT_NE(error_of(bad).find("spec.json"), std::string::npos) << bad << " -> " << error_of(bad);
  }
  // No axis at all: the baseline alone.
  EXPECT_EQ(sweep_points(parse(R"({"scenes": ["a.json"]})")).size(), 1u);
}

TEST(SweepPoints, RandomAndLatinHypercubeDesigns) {
  auto design = [](const char* type, int n, int seed) {
    return parse(std::string(R"({"scenes": ["a.json"], "axes": {"p.a": [0, 1, 2],
        "p.b": [0, 1, 2, 3, 4, 5, 6]}, "design": {"type": ")") +
                 type + "\", \"points\": " + std::to_string(n) +
                 ", \"seed\": " + std::to_string(seed) + "}}");
  };
  auto picks = [](const SweepSpec& s) {
    std::vector<std::vector<int>> v;
    for (const SweepPoint& p : sweep_points(s)) {
      if (p.index == 0) continue;
      std::vector<int> row;
      for (const auto& x : p.values)
        row.push_back(x->get<int>());
      v.push_back(row);
    }
    return v;
  };
  for (const char* type : {"random", "lhs"}) {
    SCOPED_TRACE(type);
    const auto a = picks(design(type, 20, 7)), b = picks(design(type, 20, 7)),
               c = picks(design(type, 20, 8));
    EXPECT_EQ(a.size(), 20u);
    EXPECT_EQ(a, b);  // the seed decides
    EXPECT_NE(a, c);
    for (const auto& row : a) {
      EXPECT_TRUE(row[0] >= 0 && row[0] < 3);
      EXPECT_TRUE(row[1] >= 0 && row[1] < 7);
    }
  }
  // Latin hypercube: over n points each of an axis's m values is used floor(n/m) or ceil(n/m)
  // times (stratum j of n takes value floor(j m / n)).
  for (const int n : {3, 7, 10, 21, 50}) {
    const auto a = picks(design("lhs", n, 3));
    for (int axis = 0; axis < 2; ++axis) {
      const int m = axis == 0 ? 3 : 7;
      std::map<int, int> count;
      for (const auto& row : a)
        ++count[row[std::size_t(axis)]];
      for (int v = 0; v < m; ++v) {
        EXPECT_GE(count[v], n / m) << "n " << n << " axis " << axis << " value " << v;
        EXPECT_LE(count[v], (n + m - 1) / m) << "n " << n << " axis " << axis << " value " << v;
      }
    }
  }
  // Random: 700 points use every value of both axes.
  const auto r = picks(design("random", 700, 11));
  for (int axis = 0; axis < 2; ++axis) {
    std::map<int, int> count;
    for (const auto& row : r)
      ++count[row[std::size_t(axis)]];
    EXPECT_EQ(int(count.size()), axis == 0 ? 3 : 7);
  }
}

TEST(SweepRecord, RoundTripAndRefusals) {
  PointRecord r{0x0123456789abcdefull, 5, 0xfedcba9876543210ull, {}};
  r.scenes.push_back({{"5", "x", "a.json", "ok", "1.5"}, {"5", "x", "a.json", "ok", "0.1"}});
  r.scenes.push_back({{"5", "x", "b.json", "invalid: w, \"q\"", ""}, {"5", "x", "b.json", "", ""}});
  const nlohmann::json j = nlohmann::json::parse(record_to_json(r).dump());
  const PointRecord back = record_from_json(j, "r.json");
  EXPECT_EQ(back.key, r.key);
  EXPECT_EQ(back.point, 5);
  EXPECT_EQ(back.point_hash, r.point_hash);
  ASSERT_EQ(back.scenes.size(), 2u);
  EXPECT_EQ(back.scenes[1].cells, r.scenes[1].cells);
  EXPECT_EQ(back.scenes[0].host, r.scenes[0].host);
  for (const char* bad : {"[]", "{}", R"({"run_key": "12", "point": 1, "point_hash":
       "0000000000000000", "scenes": []})",
                          R"({"run_key": "0000000000000000", "point": 1, "point_hash":
       "0000000000000000", "scenes": [{"cells": [1], "host": []}]})"}) {
    EXPECT_THROW(record_from_json(nlohmann::json::parse(bad), "r.json"), ConfigError) << bad;
  }
}

// The front of two objectives by an independent method: sorted by the first objective (then the
// second), a vector is on the front iff its second objective is below every earlier one's, or it
// equals the last front vector exactly.
std::vector<std::size_t> sweep_line_front(const std::vector<std::vector<double>>& v) {
  std::vector<std::size_t> order(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<std::size_t> front;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> last;
  for (const std::size_t i : order) {
    if (v[i][1] < best || v[i] == last) {
      front.push_back(i);
      if (v[i][1] < best) best = v[i][1];
      last = v[i];
    }
  }
  std::sort(front.begin(), front.end());
  return front;
}

TEST(SweepPareto, MatchesTheSweepLineAndTheDefinition) {
  std::mt19937_64 rng(2026);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + rng() % 60;
    std::vector<std::vector<double>> two, three;
    for (std::size_t i = 0; i < n; ++i) {  // small integers: many ties
      two.push_back({double(rng() % 8), double(rng() % 8)});
      three.push_back({double(rng() % 6), double(rng() % 6), double(rng() % 6)});
    }
    EXPECT_EQ(pareto_front(two), sweep_line_front(two)) << "trial " << trial;
    // Three objectives: no front vector is dominated by any vector, every other vector is
    // dominated by some front vector (dominance is transitive and the set finite).
    const std::vector<std::size_t> f = pareto_front(three);
    auto dominates = [&](std::size_t a, std::size_t b) {
      bool le = true, lt = false;
      for (int k = 0; k < 3; ++k) {
        le = le && three[a][std::size_t(k)] <= three[b][std::size_t(k)];
        lt = lt || three[a][std::size_t(k)] < three[b][std::size_t(k)];
      }
      return le && lt;
    };
    for (std::size_t i = 0; i < n; ++i) {
      const bool on = std::find(f.begin(), f.end(), i) != f.end();
      bool dominated = false, by_front = false;
      for (std::size_t j = 0; j < n; ++j) {
        dominated = dominated || dominates(j, i);
        by_front = by_front || (dominates(j, i) && std::find(f.begin(), f.end(), j) != f.end());
      }
      EXPECT_EQ(on, !dominated) << "trial " << trial << " vector " << i;
      if (!on) {
        EXPECT_TRUE(by_front) << "trial " << trial << " vector " << i;
      }
    }
  }
}

}  // namespace
}  // namespace fxr::study
