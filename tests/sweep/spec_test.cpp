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
  EXPECT_EQ(back.spec_hash, r.spec_hash);
  EXPECT_EQ(back.point, 5);
  EXPECT_EQ(back.point_hash, r.point_hash);
  ASSERT_EQ(back.scenes.size(), 2u);
  EXPECT_EQ(back.scenes[1].cells, r.scenes[1].cells);
  EXPECT_EQ(back.scenes[0].host, r.scenes[0].host);
  for (const char* bad : {"[]", "{}", R"({"spec_hash": "12", "point": 1, "point_hash":
       "0000000000000000", "scenes": []})",
                          R"({"spec_hash": "0000000000000000", "point": 1, "point_hash":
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
