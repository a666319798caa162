// The timing configuration from JSON, strictly (fxr/timing/timing.hpp; the keys and defaults are
// in docs/timing.md "Configuration"). Errors name the key path and the file and line of the key,
// or the --timing-set override the value came from, with the strict reader the scene loader uses
// too (fxr/json/reader.hpp, library fxr_json).
#include <algorithm>
#include <cctype>
#include <cmath>

#include "fxr/common/input_file.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/json/reader.hpp"
#include "fxr/timing/timing.hpp"

namespace fxr::timing {
namespace {

using jsonr::Ctx;
using jsonr::integer;
using jsonr::KeyLines;
using jsonr::Obj;
using jsonr::Override;
using jsonr::show;
using nlohmann::json;
using nlohmann::ordered_json;

void read_int(Obj& o, const std::string& key, int& out, int lo, int hi) {
  if (const json* v = o.opt(key)) out = integer(o.ctx(), *v, o.at(key), lo, hi);
}

constexpr int kMaxRate = 1 << 16;  // items per cycle / cycles per item
constexpr int kMaxLatency = 1 << 16;
constexpr int kMaxFifo = 1 << 20;

void read_latency_fifo(Obj& o, int& latency, int* fifo) {
  read_int(o, "latency", latency, 1, kMaxLatency);
  if (fifo) read_int(o, "fifo", *fifo, 1, kMaxFifo);
}

void read_bool(Obj& o, const std::string& key, bool& out) {
  if (const json* v = o.opt(key)) {
    if (!v->is_boolean()) o.ctx().fail(o.at(key), "expected true or false, got " + show(*v));
    out = v->get<bool>();
  }
}

// A stage whose latency the logic-depth model derives from the precision's widths: a latency
// given here is the stage's at every precision, unless latency_from_widths: true makes it the
// calibration point at the default widths (the form timing_config_to_json writes).
void read_derived_latency(Obj& o, int& latency, bool& from_widths, int* fifo) {
  if (o.opt("latency")) from_widths = false;
  read_bool(o, "latency_from_widths", from_widths);
  read_latency_fifo(o, latency, fifo);
}

void read_layout(Obj& o, const std::string& key, Layout& out) {
  if (const json* v = o.opt(key)) {
    const std::string name = jsonr::string(o.ctx(), *v, o.at(key));
    if (!parse(name, out))
      o.ctx().fail(o.at(key), "expected \"linear\" or \"tiled\", got " + show(*v));
  }
}

constexpr int kMaxCacheBytes = 1 << 30;

void read_cache(Obj& m, const std::string& name, CacheConfig& cache) {
  const json* v = m.opt(name);
  if (!v) return;
  Obj o(m.ctx(), *v, m.at(name));
  read_int(o, "size_bytes", cache.size_bytes, 1, kMaxCacheBytes);
  read_int(o, "line_bytes", cache.line_bytes, 1, 1 << 16);
  read_int(o, "ways", cache.ways, 1, 1 << 16);
  read_int(o, "mshrs", cache.mshrs, 1, kMaxFifo);
  read_int(o, "queue", cache.queue, 0, kMaxFifo);
  if (const json* r = o.opt("replacement")) {
    const std::string policy = jsonr::string(o.ctx(), *r, o.at("replacement"));
    if (policy != "lru")
      o.ctx().fail(o.at("replacement"), "expected \"lru\" (the only policy), got " + show(*r));
  }
  o.finish("a cache");
  const long long way_bytes = (long long)cache.line_bytes * cache.ways;
  if (cache.size_bytes % way_bytes != 0)
    m.ctx().fail(o.at("size_bytes"),
                 std::to_string(cache.size_bytes) +
                     " is not a multiple of line_bytes * ways = " + std::to_string(way_bytes));
}

void read_memory(Obj& o, MemoryConfig& m) {
  read_bool(o, "enabled", m.enabled);
  read_int(o, "bytes_per_cycle", m.bytes_per_cycle, 1, kMaxRate);
  read_int(o, "latency", m.latency, 0, kMaxLatency);
  read_layout(o, "framebuffer_layout", m.framebuffer_layout);
  read_int(o, "framebuffer_tile", m.framebuffer_tile, 1, 1 << 12);
  read_layout(o, "texture_layout", m.texture_layout);
  read_cache(o, "depth_cache", m.depth_cache);
  read_cache(o, "color_cache", m.color_cache);
  read_cache(o, "texture_cache", m.texture_cache);
}

TimingConfig build(const json& root, const Ctx& c) {
  TimingConfig t;
  Obj top(c, root, "");
  if (const json* v = top.opt("clock_mhz")) {
    if (!v->is_number() || !std::isfinite(v->get<double>()) || !(v->get<double>() > 0))
      c.fail("clock_mhz", "expected a positive number, got " + show(*v));
    t.clock_mhz = v->get<double>();
  }
  auto section = [&](const std::string& name, auto&& read) {
    if (const json* v = top.opt(name)) {
      Obj o(c, *v, name);
      read(o);
      o.finish(name);
    }
  };
  section("vertex", [&](Obj& o) {
    read_int(o, "cycles_per_vertex", t.vertex.cycles_per_vertex, 0, kMaxRate);
    read_int(o, "cycles_per_lighting", t.vertex.cycles_per_lighting, 0, kMaxRate);
    read_latency_fifo(o, t.vertex.latency, nullptr);
  });
  section("clip", [&](Obj& o) {
    read_int(o, "cycles_per_triangle", t.clip.cycles_per_triangle, 1, kMaxRate);
    read_int(o, "cycles_per_clipped", t.clip.cycles_per_clipped, 0, kMaxRate);
    read_latency_fifo(o, t.clip.latency, &t.clip.fifo);
  });
  section("setup", [&](Obj& o) {
    read_int(o, "cycles_per_triangle", t.setup.cycles_per_triangle, 1, kMaxRate);
    read_int(o, "cycles_per_dropped", t.setup.cycles_per_dropped, 1, kMaxRate);
    read_int(o, "attributes_per_cycle", t.setup.attributes_per_cycle, 1, kMaxRate);
    read_latency_fifo(o, t.setup.latency, &t.setup.fifo);
  });
  section("tile_walk", [&](Obj& o) {
    if (const json* v = o.opt("tiles_per_cycle")) {
      const std::string p = o.at("tiles_per_cycle");
      if (v->is_number()) {
        t.tile_walk.tiles_per_cycle = {integer(c, *v, p, 1, kMaxRate)};
      } else {
        if (!v->is_array() || v->empty() || v->size() > std::size_t(kMaxTileLevels))
          c.fail(p,
                 "expected a number or an array of 1 to 10 numbers (tiles per cycle per "
                 "level), got " +
                     show(*v));
        t.tile_walk.tiles_per_cycle.clear();
        for (std::size_t i = 0; i < v->size(); ++i)
          t.tile_walk.tiles_per_cycle.push_back(
              integer(c, (*v)[i], jsonr::index_path(p, i), 1, kMaxRate));
      }
    }
    read_int(o, "descend_latency", t.tile_walk.descend_latency, 0, kMaxLatency);
    read_bool(o, "tile_jobs", t.tile_walk.tile_jobs);
    read_derived_latency(o, t.tile_walk.latency, t.tile_walk.latency_from_widths,
                         &t.tile_walk.fifo);
  });
  section("coverage", [&](Obj& o) {
    read_int(o, "initiation_interval", t.coverage.initiation_interval, 1, kMaxRate);
    read_int(o, "units", t.coverage.units, 1, kMaxRate);
    read_derived_latency(o, t.coverage.latency, t.coverage.latency_from_widths, &t.coverage.fifo);
  });
  section("depth", [&](Obj& o) {
    read_int(o, "units", t.depth.units, 1, kMaxRate);
    read_int(o, "initiation_interval", t.depth.initiation_interval, 1, kMaxRate);
    read_derived_latency(o, t.depth.latency, t.depth.latency_from_widths, &t.depth.fifo);
  });
  section("interp", [&](Obj& o) {
    read_int(o, "pixels_per_cycle", t.interp.pixels_per_cycle, 1, kMaxRate);
    read_int(o, "channels_per_cycle", t.interp.channels_per_cycle, 1, kMaxRate);
    read_int(o, "reciprocal_units", t.interp.reciprocal_units, 1, kMaxRate);
    if (const json* v = o.opt("reciprocal_latency"); v && !v->is_null())
      t.interp.reciprocal_latency = integer(c, *v, o.at("reciprocal_latency"), 1, kMaxLatency);
    if (const json* v = o.opt("reciprocal_ii"); v && !v->is_null())
      t.interp.reciprocal_ii = integer(c, *v, o.at("reciprocal_ii"), 1, kMaxRate);
    if (const json* v = o.opt("reciprocal_pipelined")) {
      if (!v->is_boolean())
        c.fail(o.at("reciprocal_pipelined"), "expected true or false, got " + show(*v));
      t.interp.reciprocal_pipelined = v->get<bool>();
      if (!t.interp.reciprocal_pipelined && t.interp.reciprocal_ii)
        c.fail(o.at("reciprocal_pipelined"),
               "false sets the reciprocal's II to its latency; give reciprocal_ii or this, not "
               "both");
    }
    read_derived_latency(o, t.interp.latency, t.interp.latency_from_widths, &t.interp.fifo);
  });
  section("texture", [&](Obj& o) {
    read_int(o, "taps_per_cycle", t.texture.taps_per_cycle, 1, kMaxRate);
    read_derived_latency(o, t.texture.latency, t.texture.latency_from_widths, &t.texture.fifo);
  });
  section("shade", [&](Obj& o) {
    read_int(o, "lanes", t.shade.lanes, 1, kMaxRate);
    read_int(o, "cycles_per_light", t.shade.cycles_per_light, 0, kMaxRate);
    read_int(o, "cycles_per_perturbation", t.shade.cycles_per_perturbation, 0, kMaxRate);
    read_int(o, "cycles_per_reflection", t.shade.cycles_per_reflection, 0, kMaxRate);
    read_latency_fifo(o, t.shade.latency, &t.shade.fifo);
  });
  section("rop", [&](Obj& o) {
    read_int(o, "pixels_per_cycle", t.rop.pixels_per_cycle, 1, kMaxRate);
    read_latency_fifo(o, t.rop.latency, &t.rop.fifo);
  });
  section("logic", [&](Obj& o) {
    read_int(o, "levels_per_cycle", t.logic.levels_per_cycle, 1, kMaxLatency);
  });
  section("memory", [&](Obj& o) { read_memory(o, t.memory); });
  top.finish("the timing configuration");
  return t;
}

TimingConfig load_text(const std::string& text, const std::string& source,
                       const std::vector<std::string>& overrides) {
  if (const std::size_t line = nul_line(text))
    throw ConfigError("", source + ", line " + std::to_string(line) +
                              ": a NUL byte; a timing configuration is JSON text");
  json root = jsonr::parse_json(text, source);
  KeyLines lines = KeyLines::scan(text, source);
  std::vector<Override> applied;
  for (const std::string& o : overrides)
    jsonr::apply_override(root, o, "--timing-set", "interp.reciprocal_units=4", applied);
  const Ctx ctx(source, std::move(lines), std::move(applied), "--timing-set");
  return build(root, ctx);
}

}  // namespace

TimingConfig parse_timing_config(const std::string& json_text, const std::string& source,
                                 const std::vector<std::string>& overrides) {
  return jsonr::guard_json_input(source, [&] { return load_text(json_text, source, overrides); });
}

TimingConfig load_timing_config(const std::string& path,
                                const std::vector<std::string>& overrides) {
  return jsonr::guard_json_input(
      path, [&] { return load_text(read_input_file(path, kTimingFile), path, overrides); });
}

TimingConfig timing_config_from_overrides(const std::vector<std::string>& overrides) {
  const std::string source = "the default timing configuration";
  return jsonr::guard_json_input(source, [&] { return load_text("{}", source, overrides); });
}

ordered_json timing_config_to_json(const TimingConfig& c) {
  auto opt = [](const std::optional<int>& v) { return v ? ordered_json(*v) : ordered_json(); };
  auto cache = [](const CacheConfig& k) {
    return ordered_json{
        {"size_bytes", k.size_bytes}, {"line_bytes", k.line_bytes}, {"ways", k.ways},
        {"mshrs", k.mshrs},           {"queue", k.queue},           {"replacement", "lru"}};
  };
  return {
      {"clock_mhz", c.clock_mhz},
      {"vertex",
       {{"cycles_per_vertex", c.vertex.cycles_per_vertex},
        {"cycles_per_lighting", c.vertex.cycles_per_lighting},
        {"latency", c.vertex.latency}}},
      {"clip",
       {{"cycles_per_triangle", c.clip.cycles_per_triangle},
        {"cycles_per_clipped", c.clip.cycles_per_clipped},
        {"latency", c.clip.latency},
        {"fifo", c.clip.fifo}}},
      {"setup",
       {{"cycles_per_triangle", c.setup.cycles_per_triangle},
        {"cycles_per_dropped", c.setup.cycles_per_dropped},
        {"attributes_per_cycle", c.setup.attributes_per_cycle},
        {"latency", c.setup.latency},
        {"fifo", c.setup.fifo}}},
      {"tile_walk",
       {{"tiles_per_cycle", c.tile_walk.tiles_per_cycle},
        {"latency", c.tile_walk.latency},
        {"latency_from_widths", c.tile_walk.latency_from_widths},
        {"fifo", c.tile_walk.fifo},
        {"descend_latency", c.tile_walk.descend_latency},
        {"tile_jobs", c.tile_walk.tile_jobs}}},
      {"coverage",
       {{"initiation_interval", c.coverage.initiation_interval},
        {"units", c.coverage.units},
        {"latency", c.coverage.latency},
        {"latency_from_widths", c.coverage.latency_from_widths},
        {"fifo", c.coverage.fifo}}},
      {"depth",
       {{"units", c.depth.units},
        {"initiation_interval", c.depth.initiation_interval},
        {"latency", c.depth.latency},
        {"latency_from_widths", c.depth.latency_from_widths},
        {"fifo", c.depth.fifo}}},
      {"interp",
       {{"pixels_per_cycle", c.interp.pixels_per_cycle},
        {"channels_per_cycle", c.interp.channels_per_cycle},
        {"reciprocal_units", c.interp.reciprocal_units},
        {"reciprocal_latency", opt(c.interp.reciprocal_latency)},
        {"reciprocal_ii", opt(c.interp.reciprocal_ii)},
        {"reciprocal_pipelined", c.interp.reciprocal_pipelined},
        {"latency", c.interp.latency},
        {"latency_from_widths", c.interp.latency_from_widths},
        {"fifo", c.interp.fifo}}},
      {"texture",
       {{"taps_per_cycle", c.texture.taps_per_cycle},
        {"latency", c.texture.latency},
        {"latency_from_widths", c.texture.latency_from_widths},
        {"fifo", c.texture.fifo}}},
      {"shade",
       {{"lanes", c.shade.lanes},
        {"cycles_per_light", c.shade.cycles_per_light},
        {"cycles_per_perturbation", c.shade.cycles_per_perturbation},
        {"cycles_per_reflection", c.shade.cycles_per_reflection},
        {"latency", c.shade.latency},
        {"fifo", c.shade.fifo}}},
      {"rop",
       {{"pixels_per_cycle", c.rop.pixels_per_cycle},
        {"latency", c.rop.latency},
        {"fifo", c.rop.fifo}}},
      {"logic", {{"levels_per_cycle", c.logic.levels_per_cycle}}},
      {"memory",
       {{"enabled", c.memory.enabled},
        {"bytes_per_cycle", c.memory.bytes_per_cycle},
        {"latency", c.memory.latency},
        {"framebuffer_layout", name(c.memory.framebuffer_layout)},
        {"framebuffer_tile", c.memory.framebuffer_tile},
        {"texture_layout", name(c.memory.texture_layout)},
        {"depth_cache", cache(c.memory.depth_cache)},
        {"color_cache", cache(c.memory.color_cache)},
        {"texture_cache", cache(c.memory.texture_cache)}}},
  };
}

}  // namespace fxr::timing
