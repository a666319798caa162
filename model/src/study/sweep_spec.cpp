// The sweep spec (fxr/study/sweep.hpp, docs/sweep.md): the strict reader of SPEC.json, its
// canonical form and hash, and the design's points.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <set>

#include "fxr/common/errors.hpp"
#include "fxr/common/input_file.hpp"
#include "fxr/common/limits.hpp"
#include "fxr/io/triangles.hpp"
#include "fxr/json/reader.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/study/sweep.hpp"
#include "fxr/study/zfight.hpp"
#include "fxr/timing/timing.hpp"

namespace fxr::study {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

inline constexpr InputKind kSweepSpecFile{"a sweep spec", 16 * kMiB};
inline constexpr int kMaxPoints = 1000000;  // grid size or samples, besides the baseline
inline constexpr int kMaxValues = 10000;    // values of one axis

// The metric columns an objective may name (sweep_columns() has them when the spec measures
// them: reference metrics need "reference", cycles need "timing").
const std::vector<std::string>& reference_metrics() {
  static const std::vector<std::string> v = {"coverage_mismatch",
                                             "fragment_count_mismatch",
                                             "depth_p50",
                                             "depth_p99",
                                             "depth_max",
                                             "depth_mean",
                                             "eye_max",
                                             "color_max",
                                             "color_mean",
                                             "color_pixels_off",
                                             "shadow_mismatch_px",
                                             "texture_color_mean",
                                             "texture_color_max"};
  return v;
}

// splitmix64: the designs' random numbers (a fixed, documented generator, so a seed gives the
// same points everywhere).
struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, n) by rejection (no modulo bias).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t(0) - (~std::uint64_t(0) % n);
    std::uint64_t v = next();
    while (v >= limit)
      v = next();
    return v % n;
  }
};

// A number's text for a label: an integer as one ("1000"), anything else as JSON writes it (the
// shortest text that reads back as the same double: "0.0001", "1e-07").
std::string short_num(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string((long long)v);
  return json(v).dump();
}

template <class E>
E enum_value(const jsonr::Ctx& c, const json& j, const std::string& path) {
  const std::string v = jsonr::string(c, j, path);
  E e{};
  if (!parse(v, e))
    c.fail(path, "unknown value '" + printable(v) + "' (expected one of " + names_of<E>() + ")");
  return e;
}

// One object entry of "scenes": a triangle list or a z-fight pair. Returns its label (the scene
// column: "name", else the list's file as written, else the pair's parameters); `file` the list.
std::string parse_input(const jsonr::Ctx& c, const json& j, const std::string& p, SweepInput& in,
                        std::string& file) {
  jsonr::Obj o(c, j, p);
  std::string label;
  if (const json* n = o.opt("name")) {
    label = jsonr::string(c, *n, o.at("name"));
    if (label.empty()) c.fail(o.at("name"), "an empty name");
  }
  const bool has_tri = j.contains("triangles"), has_zf = j.contains("zfight");
  const json* tri = has_tri ? o.opt("triangles") : nullptr;
  const json* zf = has_zf ? o.opt("zfight") : nullptr;
  if (has_tri == has_zf)
    c.fail(p,
           "an object entry of scenes is a triangle list {\"triangles\": FILE, \"size\": [W, "
           "H], ...} or a z-fight pair {\"zfight\": {...}}: name one of the two");
  if (tri) {
    // `fxraster raster FILE --size WxH [--window] [--subpixel-bits S] [--depth F] [--tie-rule R]
    // [--depth-func F] [--cull C]`, each option by its name.
    in.kind = SweepInputKind::Triangles;
    file = jsonr::string(c, *tri, o.at("triangles"));
    if (file.empty()) c.fail(o.at("triangles"), "an empty file name");
    const json& size = o.req("size");
    const std::string sp = o.at("size");
    if (!size.is_array() || size.size() != 2)
      c.fail(sp, "expected [W, H], the framebuffer size, got " + jsonr::show(size));
    const PrecisionConfig defaults;
    const long long side_max = 1LL << defaults.guard_band_bits;  // as raster --size
    in.width = jsonr::integer(c, size[0], jsonr::index_path(sp, 0), 1, side_max);
    in.height = jsonr::integer(c, size[1], jsonr::index_path(sp, 1), 1, side_max);
    if (const std::string ex = buffer_excess(std::uint64_t(in.width) * std::uint64_t(in.height) *
                                             kFramebufferBytesPerPixel);
        !ex.empty())
      c.fail(sp, "a " + std::to_string(in.width) + " x " + std::to_string(in.height) +
                     " framebuffer " + ex);
    if (const json* v = o.opt("window")) in.window = jsonr::boolean(c, *v, o.at("window"));
    if (const json* v = o.opt("subpixel_bits"))
      in.subpixel_bits = jsonr::integer(c, *v, o.at("subpixel_bits"), 0, 16);
    if (const json* v = o.opt("depth")) in.depth = enum_value<DepthFormat>(c, *v, o.at("depth"));
    if (const json* v = o.opt("tie_rule"))
      in.tie_rule = enum_value<TieRule>(c, *v, o.at("tie_rule"));
    if (const json* v = o.opt("depth_func"))
      in.depth_func = enum_value<DepthFunc>(c, *v, o.at("depth_func"));
    if (const json* v = o.opt("cull")) in.cull = enum_value<CullMode>(c, *v, o.at("cull"));
    o.finish("a triangle list entry");
    return label.empty() ? file : label;
  }
  in.kind = SweepInputKind::Zfight;
  const std::string zp = o.at("zfight");
  jsonr::Obj z(c, *zf, zp);
  if (const json* v = z.opt("setup")) {
    in.setup = jsonr::string(c, *v, z.at("setup"));
    std::string names;
    bool found = false;
    for (const DepthSetup& d : zfight_config(false).setups) {
      names += (names.empty() ? "" : ", ") + d.name;
      found = found || d.name == in.setup;
    }
    if (!found)
      c.fail(z.at("setup"),
             "unknown set-up '" + printable(in.setup) + "' (expected one of " + names + ")");
  }
  // n = 1; f = ratio; the pair at eye distance z, the far plane at z + d_rel z; the study's own
  // limits: both planes within [n, f] (the tilted pair spans +-6 % of z).
  in.ratio = jsonr::number_in(c, z.req("ratio"), z.at("ratio"), 1, 1e9, true);
  if (const json* v = z.opt("pair")) {
    const std::string pr = jsonr::string(c, *v, z.at("pair"));
    if (pr != "facing" && pr != "tilted")
      c.fail(z.at("pair"), "unknown pair '" + printable(pr) + "' (facing, tilted)");
    in.tilted = pr == "tilted";
  }
  const double reach = in.tilted ? 1.06 : 1.0;
  in.z = jsonr::number_in(c, z.req("z"), z.at("z"), in.tilted ? 1 / 0.94 : 1.0, in.ratio / reach,
                          !in.tilted, false);
  in.d_rel = jsonr::number_in(c, z.req("d_rel"), z.at("d_rel"), 0, 1);
  if ((in.z + in.d_rel * in.z) * reach > in.ratio)
    c.fail(z.at("d_rel"), "the far plane (z + d_rel z = " + short_num(in.z + in.d_rel * in.z) +
                              (in.tilted ? ", +6 % tilted" : "") +
                              ") lies beyond f = ratio = " + short_num(in.ratio));
  if (const json* v = z.opt("size")) in.size = jsonr::integer(c, *v, z.at("size"), 1, 4096);
  z.finish("a z-fight pair");
  o.finish("a z-fight entry");
  if (!label.empty()) return label;
  return "zfight " + std::string(in.tilted ? "tilted" : "facing") + " " + in.setup +
         " ratio=" + short_num(in.ratio) + " z=" + short_num(in.z) +
         " d_rel=" + short_num(in.d_rel) + " size=" + std::to_string(in.size);
}

SweepSpec build(const json& root, const jsonr::Ctx& c, const std::string& source,
                const fs::path& base) {
  SweepSpec s;
  s.source = source;
  jsonr::Obj top(c, root, "");
  ordered_json canon;

  const json& scenes = top.req("scenes");
  if (!scenes.is_array() || scenes.empty())
    c.fail("scenes",
           "expected a non-empty array of scene file names, triangle lists "
           "{\"triangles\": FILE, ...} or z-fight pairs {\"zfight\": {...}}, got " +
               jsonr::show(scenes));
  ordered_json canon_scenes = ordered_json::array();
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const std::string p = jsonr::index_path("scenes", i);
    std::string name, file;
    SweepInput in;
    if (scenes[i].is_object()) {
      name = parse_input(c, scenes[i], p, in, file);
      canon_scenes.push_back(ordered_json::parse(scenes[i].dump()));
    } else {
      name = jsonr::string(c, scenes[i], p);
      if (name.empty()) c.fail(p, "an empty file name");
      file = name;
      canon_scenes.push_back(name);
    }
    if (std::find(s.scenes.begin(), s.scenes.end(), name) != s.scenes.end())
      c.fail(p, "scene '" + printable(name) + "' is listed twice" +
                    (scenes[i].is_object() ? " (give one of them a \"name\")" : ""));
    s.scenes.push_back(name);
    s.scene_paths.push_back(
        file.empty() || base.empty() ? file : (base / file).lexically_normal().string());
    s.scene_where.push_back(c.where(p));
    s.inputs.push_back(in);
  }
  canon["scenes"] = canon_scenes;

  static const json kNoAxes = json::object();
  const json* axes_p = top.opt("axes");
  const json& axes = axes_p ? *axes_p : kNoAxes;
  if (!axes.is_object())
    c.fail("axes", "expected an object KEY: [VALUES], got " + jsonr::show(axes));
  ordered_json canon_axes = ordered_json::object();
  auto axis_named = [&](const std::string& key, const std::string& p) {
    SweepAxis a;
    a.key = key;
    a.timing = key.rfind("timing.", 0) == 0;
    a.target = a.timing ? key.substr(7) : key;
    if (a.target.empty() || key.find('=') != std::string::npos)
      c.fail(p, "not a key path (precision.subpixel_bits, timing.interp.reciprocal_units, ...)");
    return a;
  };
  auto check_value = [&](const json& v, const std::string& p) {
    if (v.is_null() || v.is_object())
      c.fail(p, "a value must be a number, a string, a boolean or an array, got " + jsonr::show(v));
  };
  for (const auto& [key, values] : axes.items()) {  // nlohmann's order: the keys sorted
    const std::string p = jsonr::child_path("axes", key);
    SweepAxis a = axis_named(key, p);
    if (!values.is_array() || values.empty() || values.size() > std::size_t(kMaxValues))
      c.fail(p, "expected an array of 1 to " + std::to_string(kMaxValues) + " values, got " +
                    jsonr::show(values));
    std::set<std::string> seen;
    for (std::size_t i = 0; i < values.size(); ++i) {
      const json& v = values[i];
      check_value(v, jsonr::index_path(p, i));
      if (!seen.insert(v.dump()).second)
        c.fail(jsonr::index_path(p, i), "the value " + jsonr::show(v) + " is listed twice");
      a.values.push_back(v);
      a.where.push_back(c.where(jsonr::index_path(p, i)));
    }
    canon_axes[key] = ordered_json::parse(values.dump());
    s.axes.push_back(std::move(a));
  }
  ordered_json canon_design = {{"type", "grid"}};
  if (const json* d = top.opt("design")) {
    if (d->is_string()) {
      const std::string t = d->get<std::string>();
      if (t == "one-at-a-time") {
        s.design = SweepDesign::OneAtATime;
        canon_design = {{"type", t}};
      } else if (t != "grid") {
        c.fail("design", "\"" + printable(t) +
                             "\": a string design is \"grid\" or \"one-at-a-time\"; random and "
                             "Latin-hypercube designs are objects {\"type\": \"random\" | \"lhs\", "
                             "\"points\": N, \"seed\": S}");
      }
    } else {
      jsonr::Obj o(c, *d, "design");
      const std::string type = jsonr::string(c, o.req("type"), o.at("type"));
      if (type == "grid") {
        s.design = SweepDesign::Grid;
      } else if (type == "list") {
        // Named configurations: each point an object KEY: VALUE (the other keys at the
        // baseline); the axes are the keys the points name, each with the values they use.
        s.design = SweepDesign::List;
        if (!s.axes.empty())
          c.fail("axes", "a list design names its keys in its points; leave \"axes\" out");
        const json& pts = o.req("points");
        const std::string pp = o.at("points");
        if (!pts.is_array() || pts.empty() || pts.size() > std::size_t(kMaxPoints))
          c.fail(pp, "expected an array of 1 to " + std::to_string(kMaxPoints) +
                         " objects KEY: VALUE, got " + jsonr::show(pts));
        std::map<std::string, SweepAxis> by_key;
        std::vector<std::map<std::string, std::size_t>> chosen;
        std::set<std::string> seen_points;
        for (std::size_t i = 0; i < pts.size(); ++i) {
          const std::string pi = jsonr::index_path(pp, i);
          if (!pts[i].is_object() || pts[i].empty())
            c.fail(pi, "expected a non-empty object KEY: VALUE, got " + jsonr::show(pts[i]));
          if (!seen_points.insert(pts[i].dump()).second)
            c.fail(pi, "the same point is listed twice");
          std::map<std::string, std::size_t> pick;
          for (const auto& [key, v] : pts[i].items()) {
            const std::string pk = jsonr::child_path(pi, key);
            auto it = by_key.find(key);
            if (it == by_key.end()) it = by_key.emplace(key, axis_named(key, pk)).first;
            check_value(v, pk);
            SweepAxis& a = it->second;
            std::size_t idx = 0;
            while (idx < a.values.size() && a.values[idx] != v)
              ++idx;
            if (idx == a.values.size()) {
              a.values.push_back(v);
              a.where.push_back(c.where(pk));
            }
            pick[key] = idx;
          }
          chosen.push_back(std::move(pick));
        }
        for (auto& [key, a] : by_key) {  // sorted, as axes are
          canon_axes[key] = ordered_json::parse(json(a.values).dump());
          s.axes.push_back(std::move(a));
        }
        for (const auto& pick : chosen) {
          std::vector<std::size_t> row;
          for (const SweepAxis& a : s.axes) {
            const auto it = pick.find(a.key);
            row.push_back(it == pick.end() ? kNotSet : it->second);
          }
          s.listed.push_back(std::move(row));
        }
        canon_design = {{"type", type}, {"points", ordered_json::parse(pts.dump())}};
      } else if (type == "one-at-a-time") {
        s.design = SweepDesign::OneAtATime;
        canon_design = {{"type", type}};
      } else if (type == "random" || type == "lhs") {
        s.design = type == "random" ? SweepDesign::Random : SweepDesign::Lhs;
        s.samples = jsonr::integer(c, o.req("points"), o.at("points"), 1, kMaxPoints);
        if (const json* seed = o.opt("seed")) {
          if (!seed->is_number_unsigned())
            c.fail(o.at("seed"), "expected a non-negative integer, got " + jsonr::show(*seed));
          s.seed = seed->get<std::uint64_t>();
        }
        canon_design = {{"type", type}, {"points", s.samples}, {"seed", s.seed}};
      } else {
        c.fail(o.at("type"),
               "unknown design '" + printable(type) + "' (grid, one-at-a-time, list, random, lhs)");
      }
      o.finish("the design");
    }
  }
  if (s.design == SweepDesign::Grid) {
    double n = 1;
    for (const SweepAxis& a : s.axes)
      n *= double(a.values.size());
    if (n > kMaxPoints)
      c.fail("axes", "the full grid has " + jsonr::fmt_num(n) + " points, more than " +
                         std::to_string(kMaxPoints) +
                         "; use a random or lhs design (\"design\": {\"type\": \"lhs\", "
                         "\"points\": N})");
  }
  canon["axes"] = canon_axes;
  canon["design"] = canon_design;

  if (const json* r = top.opt("reference")) s.reference = jsonr::boolean(c, *r, "reference");
  if (const json* t = top.opt("timing")) s.timing = jsonr::boolean(c, *t, "timing");
  canon["reference"] = s.reference;
  canon["timing"] = s.timing;
  // Host time only: not in the canonical spec (sweep.csv does not depend on it), in the run key.
  if (const json* h = top.opt("host_repeats"))
    s.host_repeats = int(jsonr::integer(c, *h, "host_repeats", 1, kMaxHostRepeats));

  // Objectives: numeric columns of sweep.csv, each minimized.
  std::vector<std::string> allowed = {"cost_total_fa", "changed_color_px", "changed_depth_px"};
  if (s.reference)
    allowed.insert(allowed.end(), reference_metrics().begin(), reference_metrics().end());
  if (s.timing) allowed.push_back("cycles");
  if (s.has_zfight()) allowed.push_back("zfight_fraction");
  if (const json* ob = top.opt("objectives")) {
    if (!ob->is_array() || ob->empty())
      c.fail("objectives", "expected a non-empty array of column names, got " + jsonr::show(*ob));
    for (std::size_t i = 0; i < ob->size(); ++i) {
      const std::string p = jsonr::index_path("objectives", i);
      const std::string name = jsonr::string(c, (*ob)[i], p);
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        std::string list;
        for (const std::string& a : allowed)
          list += (list.empty() ? "" : ", ") + a;
        c.fail(p, "'" + printable(name) + "' is not a metric this sweep measures (" + list + ")");
      }
      if (std::find(s.objectives.begin(), s.objectives.end(), name) != s.objectives.end())
        c.fail(p, "'" + name + "' is listed twice");
      s.objectives.push_back(name);
    }
  } else {
    if (s.reference) s.objectives.push_back("color_mean");
    if (s.timing) s.objectives.push_back("cycles");
    s.objectives.push_back("cost_total_fa");
  }
  canon["objectives"] = s.objectives;
  top.finish("a sweep spec");

  s.canonical = canon;
  s.hash = fnv1a64(canon.dump());
  return s;
}

SweepSpec parse_text(const std::string& text, const std::string& source, const fs::path& base) {
  if (const std::size_t line = nul_line(text))
    throw ConfigError(
        "", source + ", line " + std::to_string(line) + ": a NUL byte; a sweep spec is JSON text");
  const json root = jsonr::parse_json(text, source);
  const jsonr::Ctx ctx(source, jsonr::KeyLines::scan(text, source), {}, "", base);
  return build(root, ctx, source, base);
}

}  // namespace

const char* name(SweepDesign d) {
  switch (d) {
    case SweepDesign::Grid:
      return "grid";
    case SweepDesign::Random:
      return "random";
    case SweepDesign::Lhs:
      return "lhs";
    case SweepDesign::OneAtATime:
      return "one-at-a-time";
    case SweepDesign::List:
      return "list";
  }
  return "?";
}

bool SweepSpec::has_zfight() const {
  return std::any_of(inputs.begin(), inputs.end(),
                     [](const SweepInput& in) { return in.kind == SweepInputKind::Zfight; });
}

std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char ch : text) {
    h ^= std::uint8_t(ch);
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

SweepSpec load_sweep_spec(const std::string& path) {
  return jsonr::guard_json_input(path, [&] {
    return parse_text(read_input_file(path, kSweepSpecFile), path, fs::path(path).parent_path());
  });
}

SweepSpec parse_sweep_spec(const std::string& text, const std::string& source) {
  return jsonr::guard_json_input(
      source, [&] { return parse_text(text, source, fs::path(source).parent_path()); });
}

SweepSpec sweep_spec_from_canonical(const ordered_json& canonical, const std::string& source) {
  const std::string text = canonical.dump(2);
  return jsonr::guard_json_input(source, [&] { return parse_text(text, source, fs::path()); });
}

void check_sweep_values(const SweepSpec& spec) {
  // The scenes as written first: an unreadable or invalid scene is not a value's fault.
  for (std::size_t s = 0; s < spec.scene_paths.size(); ++s) {
    const SweepInput& in = spec.inputs[s];
    const std::string p = jsonr::index_path("scenes", s);
    const std::string where = " (" + spec.scene_where[s] + ")";
    try {
      switch (in.kind) {
        case SweepInputKind::Scene:
          (void)load_scene(spec.scene_paths[s]);
          break;
        case SweepInputKind::Triangles:
          try {
            if (in.window) {
              (void)load_window_triangles(spec.scene_paths[s]);
            } else {
              (void)load_clip_triangles(spec.scene_paths[s]);
            }
          } catch (const ConfigError& e) {
            throw ConfigError(p + ".triangles", printable(std::string(e.what()) + where, 4096));
          }
          (void)derive_budgets(sweep_input_precision(spec, int(s), {}));
          break;
        case SweepInputKind::Zfight:
          (void)derive_budgets(sweep_input_precision(spec, int(s), {}));
          break;
      }
    } catch (const ConfigError& e) {
      if (e.path() == p + ".triangles") throw;
      throw ConfigError(p, printable(std::string(e.what()) + where, 4096));
    }
  }
  for (const SweepAxis& a : spec.axes) {
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      const std::vector<std::string> kv = {a.target + "=" + a.values[i].dump()};
      const std::string path = jsonr::index_path(jsonr::child_path("axes", a.key), i);
      auto fail = [&](const std::string& what, const std::string& e) {
        throw ConfigError(printable(path, 512),
                          printable("the value " + jsonr::show(a.values[i]) + " " + what + ": " +
                                        e + " (" + a.where[i] + ")",
                                    4096));
      };
      if (a.timing) {
        try {
          (void)timing::timing_config_from_overrides(kv);
        } catch (const ConfigError& e) {
          fail("is refused by the timing model", e.what());
        }
        continue;
      }
      for (std::size_t s = 0; s < spec.scene_paths.size(); ++s) {
        const SweepInput& in = spec.inputs[s];
        if (in.kind != SweepInputKind::Scene && a.target.rfind("precision.", 0) != 0)
          fail("has no meaning for " + printable(spec.scenes[s]),
               std::string(in.kind == SweepInputKind::Triangles ? "a triangle list"
                                                                : "a z-fight pair") +
                   " takes precision.* and timing.* keys only (" + jsonr::index_path("scenes", s) +
                   ", " + spec.scene_where[s] + ")");
        try {
          if (in.kind == SweepInputKind::Scene) {
            const Scene sc = load_scene(spec.scene_paths[s], kv);
            (void)derive_budgets(sc.precision);
          } else {
            (void)derive_budgets(sweep_input_precision(spec, int(s), kv));
          }
        } catch (const ConfigError& e) {
          fail("is refused on scene " + printable(spec.scenes[s]), e.what());
        }
      }
    }
  }
}

std::string SweepPoint::label() const {
  std::string s;
  auto add = [&](const char* prefix, const std::string& o) {
    if (!s.empty()) s.append(" ");
    s.append(prefix).append(o);
  };
  for (const std::string& o : scene_overrides)
    add("", o);
  for (const std::string& o : timing_overrides)
    add("timing.", o);
  return s.empty() ? "baseline" : s;
}

std::vector<SweepPoint> sweep_points(const SweepSpec& spec) {
  const std::size_t n_axes = spec.axes.size();
  // Per point, per axis: the value index (kNotSet: the axis is not overridden).
  std::vector<std::vector<std::size_t>> picks;
  if (spec.design == SweepDesign::List) {
    picks = spec.listed;
  } else if (spec.design == SweepDesign::OneAtATime) {
    for (std::size_t k = 0; k < n_axes; ++k)
      for (std::size_t v = 0; v < spec.axes[k].values.size(); ++v) {
        std::vector<std::size_t> pick(n_axes, kNotSet);
        pick[k] = v;
        picks.push_back(pick);
      }
  } else if (spec.design == SweepDesign::Grid) {
    std::size_t total = n_axes ? 1 : 0;  // no axis: the baseline alone
    for (const SweepAxis& a : spec.axes)
      total *= a.values.size();
    for (std::size_t i = 0; i < total; ++i) {
      std::vector<std::size_t> pick(n_axes);
      std::size_t rest = i;
      for (std::size_t k = n_axes; k-- > 0;) {  // the last axis varies fastest
        pick[k] = rest % spec.axes[k].values.size();
        rest /= spec.axes[k].values.size();
      }
      picks.push_back(pick);
    }
  } else {
    SplitMix rng{spec.seed};
    const std::size_t n = std::size_t(spec.samples);
    picks.assign(n, std::vector<std::size_t>(n_axes));
    for (std::size_t k = 0; k < n_axes; ++k) {
      const std::size_t m = spec.axes[k].values.size();
      if (spec.design == SweepDesign::Random) {
        for (std::size_t i = 0; i < n; ++i)
          picks[i][k] = std::size_t(rng.below(m));
      } else {
        // Latin hypercube over the value indices: point i falls in stratum perm[i] of n equal
        // strata of [0, m), and takes the value whose index is that stratum's start, floor(j m / n)
        // (each value is used n/m times, give or take one, when n >= m).
        std::vector<std::size_t> perm(n);
        std::iota(perm.begin(), perm.end(), std::size_t(0));
        for (std::size_t i = n; i > 1; --i)  // Fisher-Yates
          std::swap(perm[i - 1], perm[std::size_t(rng.below(i))]);
        for (std::size_t i = 0; i < n; ++i)
          picks[i][k] = perm[i] * m / n;
      }
    }
  }
  std::vector<SweepPoint> pts;
  pts.reserve(picks.size() + 1);
  SweepPoint base;
  base.index = 0;
  base.values.assign(n_axes, std::nullopt);
  base.hash = fnv1a64("");
  pts.push_back(base);
  for (std::size_t i = 0; i < picks.size(); ++i) {
    SweepPoint p;
    p.index = int(i + 1);
    std::string text;
    for (std::size_t k = 0; k < n_axes; ++k) {
      const SweepAxis& a = spec.axes[k];
      if (picks[i][k] == kNotSet) {
        p.values.emplace_back(std::nullopt);
        continue;
      }
      const json& v = a.values[picks[i][k]];
      p.values.emplace_back(v);
      const std::string kv = a.target + "=" + v.dump();
      (a.timing ? p.timing_overrides : p.scene_overrides).push_back(kv);
      text += a.key + "=" + v.dump() + "\n";
    }
    p.hash = fnv1a64(text);
    pts.push_back(std::move(p));
  }
  return pts;
}

namespace {

// FNV-1a 64 of a file's bytes (any size: read in blocks).
std::string file_digest(const std::string& path, const std::string& what) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ConfigError("", what + ": cannot read " + printable(path) + " (for the run key)");
  std::uint64_t h = 0xcbf29ce484222325ull;
  std::vector<char> buf(1 << 16);
  while (f) {
    f.read(buf.data(), std::streamsize(buf.size()));
    for (std::streamsize i = 0; i < f.gcount(); ++i) {
      h ^= std::uint8_t(buf[std::size_t(i)]);
      h *= 0x100000001b3ull;
    }
  }
  if (f.bad()) throw ConfigError("", what + ": error reading " + printable(path));
  return hex64(h);
}

// The files a scene names: OBJ meshes, image textures, cube-map faces and crosses (resolved
// paths, in the scene's order, without repeats).
std::vector<std::string> scene_files(const Scene& sc) {
  std::vector<std::string> v;
  auto add = [&](const std::string& f) {
    if (!f.empty() && std::find(v.begin(), v.end(), f) == v.end()) v.push_back(f);
  };
  auto tex = [&](const std::optional<TextureDesc>& t) {
    if (t && t->source == TextureDesc::Source::File) add(t->file);
  };
  auto material = [&](const Material& m) {
    tex(m.texture);
    tex(m.bump_map);
    tex(m.normal_map);
    tex(m.displacement_map);
    if (const auto& e = m.environment_map) {
      if (e->source == CubeDesc::Source::Faces)
        for (const std::string& f : e->faces)
          add(f);
      if (e->source == CubeDesc::Source::Cross) add(e->cross);
    }
  };
  for (const Object& o : sc.objects) {
    add(o.file);
    if (o.material) material(*o.material);
  }
  for (const Material& m : sc.materials)
    material(m);
  return v;
}

}  // namespace

ordered_json sweep_input_files(const SweepSpec& spec) {
  const fs::path base = fs::path(spec.source).parent_path().lexically_normal();
  auto shown = [&](const std::string& p) {
    const fs::path rel = fs::path(p).lexically_normal().lexically_relative(base);
    return rel.empty() ? p : rel.generic_string();
  };
  ordered_json out = ordered_json::array();
  for (std::size_t s = 0; s < spec.scenes.size(); ++s) {
    const std::string what = jsonr::index_path("scenes", s);
    std::vector<std::string> files;
    if (spec.inputs[s].kind == SweepInputKind::Scene) {
      files.push_back(spec.scene_paths[s]);
      for (const std::string& f : scene_files(load_scene(spec.scene_paths[s])))
        files.push_back(f);
    } else if (spec.inputs[s].kind == SweepInputKind::Triangles) {
      files.push_back(spec.scene_paths[s]);
    }
    ordered_json list = ordered_json::array();
    for (const std::string& f : files)
      list.push_back({{"file", shown(f)}, {"fnv1a64", file_digest(f, what)}});
    out.push_back({{"scene", spec.scenes[s]}, {"files", list}});
  }
  return out;
}

std::uint64_t sweep_run_key(const SweepSpec& spec, const ordered_json& inputs,
                            const std::string& revision, const std::string& model_version) {
  // The contents only (a file's digest, not its path: the same inputs under another working
  // directory give the same key).
  std::string text = spec.canonical.dump() + "\ninputs:";
  for (const auto& in : inputs) {
    text += "\n";
    for (const auto& f : in.at("files"))
      text += f.at("fnv1a64").get<std::string>() + " ";
  }
  text += "\nrevision:" + revision + "\nmodel_version:" + model_version +
          "\nhost_repeats:" + std::to_string(spec.host_repeats);
  return fnv1a64(text);
}

std::string record_name(const SweepPoint& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "points/p%06d-%s.json", p.index, hex64(p.hash).c_str());
  return buf;
}

}  // namespace fxr::study
