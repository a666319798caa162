// Every counter of every statistics struct reaches stats.json: each table (fxr/common/fields.hpp)
// is filled with distinct values through its own member pointers, the JSON is written, and each
// field must be found under its section by its name with its value. A counter added to a struct
// without a table entry fails to compile (the table's static_assert); one whose table entry the
// JSON writer drops fails here.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fxr/pipeline/stats_json.hpp"
#include "fxr/reference/reference.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/shade/render.hpp"

namespace fxr {
namespace {

using nlohmann::ordered_json;

// Sets every counter of s to base, base + 1, ... in table order; returns the next value.
template <class S>
std::uint64_t fill(S& s, std::uint64_t base) {
  for (const CounterField<S>& f : fields_of<S>())
    s.*f.member = base++;
  return base;
}

template <class S>
void expect_section(const ordered_json& j, const std::string& section, const S& s) {
  ASSERT_TRUE(j.contains(section)) << "no section '" << section << "' in " << j.dump();
  for (const CounterField<S>& f : fields_of<S>()) {
    ASSERT_TRUE(j[section].contains(f.name)) << section << "." << f.name << " is not written";
    const std::uint64_t got = j[section][f.name];
    EXPECT_EQ(got, s.*f.member) << section << "." << f.name;
    EXPECT_NE(std::string(f.unit), "") << f.name;
    EXPECT_NE(std::string(f.desc), "") << f.name;
  }
}

TEST(StatsFields, EveryPipelineCounterIsInStatsJson) {
  PipelineStats s;
  std::uint64_t v = 1;
  v = fill(s.vertex, v);
  v = fill(s.vertex.lighting, v);
  v = fill(s.clip, v);
  v = fill(s.setup, v);
  v = fill(s.raster, v);
  s.raster.levels.resize(2);
  v = fill(s.raster.levels[0], v);
  v = fill(s.raster.levels[1], v);
  v = fill(s.interp, v);
  v = fill(s.depth, v);
  v = fill(s.rop, v);
  const ordered_json j = stats_to_json(s);
  expect_section(j, "vertex", s.vertex);
  expect_section(j, "vertex_lighting", s.vertex.lighting);
  expect_section(j, "clip", s.clip);
  expect_section(j, "setup", s.setup);
  expect_section(j, "raster", s.raster);
  for (int l = 0; l < 2; ++l) {
    ordered_json level;
    level["level"] = j["raster"]["levels"][std::size_t(l)];
    expect_section(level, "level", s.raster.levels[std::size_t(l)]);
  }
  expect_section(j, "interp", s.interp);  // clamped_outside included
  expect_section(j, "depth", s.depth);
  expect_section(j, "rop", s.rop);
}

TEST(StatsFields, EveryEffectCounterIsInStatsJson) {
  Composition c;
  c.texture = c.bump = c.normal_map = c.environment = c.skybox = true;
  c.fragment_lighting = c.shadow_lookup = c.displacement = true;
  EffectStats s;
  std::uint64_t v = 1;
  for (TextureStats* t : {&s.texture, &s.bump, &s.normal_map, &s.environment, &s.skybox})
    v = fill(*t, v);
  v = fill(s.fragment_lighting, v);
  v = fill(s.shadow, v);
  v = fill(s.displacement, v);
  const ordered_json j = effects_stats_to_json(c, s);
  expect_section(j, "texture", s.texture);
  expect_section(j, "bump", s.bump);
  expect_section(j, "normal_map", s.normal_map);
  expect_section(j, "environment", s.environment);
  expect_section(j, "skybox", s.skybox);
  expect_section(j, "fragment_lighting", s.fragment_lighting);
  expect_section(j, "shadow_lookup", s.shadow);
  expect_section(j, "displacement", s.displacement);
}

TEST(StatsFields, AdditionIsCounterByCounter) {
  SetupStats a, b;
  fill(a, 10);
  fill(b, 100);
  a += b;
  std::uint64_t want = 110;
  for (const CounterField<SetupStats>& f : fields_of<SetupStats>()) {
    EXPECT_EQ(a.*f.member, want) << f.name;
    want += 2;
  }
  ReferenceStats r;
  fill(r, 7);
  const ordered_json rj = counters_to_json(r);
  EXPECT_EQ(rj.size(), fields_of<ReferenceStats>().size());
}

// ---- the precision keys ----

// Every key of the table, as (JSON path under "precision", range or 0, 0).
struct KeyList {
  std::string prefix;
  std::vector<std::pair<std::string, PrecisionKey>>& out;
  void operator()(const PrecisionKey& k, const TexturePrecision& t) const {
    visit_texture_keys(t, KeyList{prefix + k.name + ".", out});
  }
  template <class T>
  void operator()(const PrecisionKey& k, const T&) const {
    out.push_back({prefix + k.name, k});
  }
};

std::vector<std::pair<std::string, PrecisionKey>> all_keys() {
  std::vector<std::pair<std::string, PrecisionKey>> keys;
  const PrecisionConfig p;
  visit_precision_keys(p, KeyList{"", keys});
  return keys;
}

// Moves every key off its default to another legal value.
struct Changer {
  void operator()(const PrecisionKey& k, int& v) const { v = v == k.lo ? k.lo + 1 : k.lo; }
  void operator()(const PrecisionKey&, fxp::Quant& q) const {
    q = q == fxp::Quant::Trn ? fxp::Quant::RndConv : fxp::Quant::Trn;
  }
  void operator()(const PrecisionKey&, std::vector<int>& t) const { t = {32, 8}; }
  void operator()(const PrecisionKey&, TexturePrecision& t) const {
    visit_texture_keys(t, Changer{});
  }
  template <class E>
  void operator()(const PrecisionKey&, E& e) const {
    e = E(int(e) == 0 ? 1 : 0);
  }
};

// precision_to_json writes every key, and the loader reads every key back: a configuration with
// every key changed survives the round trip through a scene's text.
TEST(PrecisionKeys, EveryKeyIsWrittenAndReadBack) {
  PrecisionConfig p;
  visit_precision_keys(p, Changer{});
  p.subpixel_bits = 4;  // the ranges' low ends do not all fit one budget
  p.guard_band_bits = 13;
  p.max_viewport_bits = 12;
  p.depth_vertex_frac_bits = 24;
  p.inv_w_bits = 24;
  p.recip_input_bits = 20;
  p.recip_output_bits = 20;
  p.depth_rounding = fxp::Quant::Trn;
  const nlohmann::ordered_json j = precision_to_json(p);
  std::size_t written = 0;
  for (const auto& [path, key] : all_keys()) {
    const auto dot = path.find('.');
    const bool nested = dot != std::string::npos;
    const nlohmann::ordered_json& parent = nested ? j[path.substr(0, dot)] : j;
    EXPECT_TRUE(parent.contains(nested ? path.substr(dot + 1) : path)) << path;
    ++written;
  }
  EXPECT_EQ(written, j.size() - 1 + j["texture"].size());  // no member beyond the table
  const Scene s = parse_scene(
      "{\"objects\": [{\"type\": \"cube\"}], \"precision\": " + j.dump() + "}", "roundtrip.json");
  EXPECT_EQ(precision_to_json(s.precision), j);
}

// docs/scene-format.md lists every key with its range: a key added to the table without its
// documentation, or a range changed in one place only, fails here.
TEST(PrecisionKeys, SceneFormatDocumentsEveryKeyAndRange) {
  std::ifstream in(std::string(FXR_SOURCE_DIR) + "/docs/scene-format.md");
  ASSERT_TRUE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const auto& [path, key] : all_keys()) {
    const std::string cell = "| `" + path + "` |";
    const auto at = doc.find(cell);
    ASSERT_NE(at, std::string::npos) << "docs/scene-format.md has no row for precision." << path;
    const std::string line = doc.substr(at, doc.find('\n', at) - at);
    if (key.lo != 0 || key.hi != 0) {
      std::ostringstream lo, hi;
      lo << "[" << key.lo << ", ";
      hi << ", " << key.hi << "]";
      EXPECT_NE(line.find(lo.str()), std::string::npos) << line << " (table: " << key.lo << ")";
      if (path != "recip_table_bits") {  // its upper bound is min(16, recip_input_bits)
        EXPECT_NE(line.find(hi.str()), std::string::npos) << line << " (table: " << key.hi << ")";
      }
    }
  }
}

}  // namespace
}  // namespace fxr
