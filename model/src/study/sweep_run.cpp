// One sweep point on one scene, its record, and the CSVs assembled from the records
// (fxr/study/sweep.hpp, docs/sweep.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <limits>
#include <sstream>

#include "fxr/common/errors.hpp"
#include "fxr/common/input_file.hpp"
#include "fxr/depth/depth.hpp"
#include "fxr/io/triangles.hpp"
#include "fxr/pipeline/pipeline.hpp"
#include "fxr/pipeline/stats_json.hpp"
#include "fxr/reference/compare.hpp"
#include "fxr/reference/reference.hpp"
#include "fxr/scene/effects.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/shade/render.hpp"
#include "fxr/study/datapath_cost.hpp"
#include "fxr/study/sweep.hpp"
#include "fxr/study/zfight.hpp"
#include "fxr/timing/timing.hpp"

namespace fxr::study {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

// The metric columns after the point's identity and status, in sweep.csv's order.
std::vector<std::string> metric_columns(const SweepSpec& s) {
  std::vector<std::string> v = {"fragments", "pixels_written"};
  if (s.reference) {
    for (const char* c :
         {"coverage_mismatch", "fragment_count_mismatch", "depth_unit", "depth_p50", "depth_p99",
          "depth_max", "depth_mean", "eye_max", "eye_rel_max", "color_max", "color_mean", "psnr_db",
          "color_pixels_off", "shadow_px", "shadow_mismatch_px", "texture_px", "texture_color_mean",
          "texture_color_max"})
      v.push_back(c);
  }
  v.push_back("changed_color_px");
  v.push_back("changed_depth_px");
  if (s.has_zfight()) v.push_back("zfight_fraction");
  if (s.timing) {
    v.push_back("cycles");
    v.push_back("frame_time_us");
    v.push_back("bottleneck");
  }
  for (const char* c : {"edge_value_bits", "persp_sum_bits", "depth_eval_bits"})
    v.push_back(c);
  for (const auto& [name, value] : datapath_cost_columns(DatapathCost{}))
    v.push_back(name);
  return v;
}

// Doubles as the shortest text that reads back as the same double ("%.17g" is exact but long;
// the shortest round-trip form is the same bytes for the same value everywhere).
std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}
std::string num(std::uint64_t v) {
  return std::to_string(v);
}

std::string axis_cell(const std::optional<json>& v) {
  if (!v) return "";  // the baseline: the scene's own value
  return v->is_string() ? v->get<std::string>() : v->dump();
}

// RFC 4180: a cell with a comma, a quote or a line break is quoted, its quotes doubled.
std::string csv_cell(const std::string& c) {
  if (c.find_first_of(",\"\r\n") == std::string::npos) return c;
  std::string q = "\"";
  for (const char ch : c) {
    if (ch == '"') q += '"';
    q += ch;
  }
  return q + "\"";
}

std::string csv_line(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i)
    line.append(i ? "," : "").append(csv_cell(cells[i]));
  return line.append("\n");
}

// The process's CPU time in seconds. Host times are CPU time, not wall time: on a shared
// machine a run that waits for a core (another worker, someone's build) is not charged for the
// wait, which wall time doubles on two busy cores.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

std::vector<std::string> identity(const SweepSpec& spec, const SweepPoint& p, int scene) {
  std::vector<std::string> c = {std::to_string(p.index), hex64(p.hash),
                                spec.scenes[std::size_t(scene)]};
  for (const auto& v : p.values)
    c.push_back(axis_cell(v));
  return c;
}

}  // namespace

std::vector<std::string> sweep_columns(const SweepSpec& spec) {
  std::vector<std::string> v = {"point", "point_hash", "scene"};
  for (const SweepAxis& a : spec.axes)
    v.push_back(a.key);
  v.push_back("status");
  for (const std::string& m : metric_columns(spec))
    v.push_back(m);
  return v;
}

std::vector<std::string> host_columns(const SweepSpec& spec) {
  std::vector<std::string> v = {"point", "point_hash", "scene"};
  for (const SweepAxis& a : spec.axes)
    v.push_back(a.key);
  v.push_back("status");
  for (const char* c : {"host_render_s", "host_back_end_s", "host_timing_s", "host_reference_s"})
    v.push_back(c);
  return v;
}

PrecisionConfig sweep_input_precision(const SweepSpec& spec, int scene,
                                      const std::vector<std::string>& scene_overrides) {
  const SweepInput& in = spec.inputs[std::size_t(scene)];
  const std::string& label = spec.scenes[std::size_t(scene)];
  PrecisionConfig p;
  int w = 0, h = 0;
  if (in.kind == SweepInputKind::Triangles) {
    // As `fxraster raster` (model/cli/cmd_raster.cpp): its options, and max_viewport_bits raised
    // until the framebuffer fits.
    p.subpixel_bits = in.subpixel_bits;
    p.depth_format = in.depth;
    p.tie_rule = in.tie_rule;
    w = in.width;
    h = in.height;
    while ((1 << p.max_viewport_bits) < std::max(w, h)) {
      if (++p.max_viewport_bits > p.guard_band_bits)
        throw ConfigError("", label + ": a " + std::to_string(w) + " x " + std::to_string(h) +
                                  " framebuffer exceeds the guard band (2^" +
                                  std::to_string(p.guard_band_bits) + " pixels)");
    }
  } else if (in.kind == SweepInputKind::Zfight) {
    const std::vector<DepthSetup> setups = zfight_config(false).setups;
    const auto it = std::find_if(setups.begin(), setups.end(),
                                 [&](const DepthSetup& d) { return d.name == in.setup; });
    if (it == setups.end()) throw InternalError("sweep: unknown z-fight set-up " + in.setup);
    p = pair_precision(*it);
    w = h = in.size;
  } else {
    throw InternalError("sweep: sweep_input_precision of a scene file");
  }
  for (const std::string& o : scene_overrides)
    if (o.rfind("precision.", 0) != 0)
      throw ConfigError(
          o.substr(0, o.find('=')),
          "has no meaning for " + label + " (" +
              (in.kind == SweepInputKind::Triangles ? "a triangle list" : "a z-fight pair") +
              " takes precision.* keys)");
  // The scene loader's own rules for the overrides (types, ranges, budgets, the framebuffer
  // against max_viewport_bits), on a scene of no objects holding the input's precision.
  const ordered_json text = {{"precision", precision_to_json(p)},
                             {"framebuffer", {{"width", w}, {"height", h}}},
                             {"objects", ordered_json::array()}};
  return parse_scene(text.dump(), label, scene_overrides).precision;
}

namespace {

// The texture error (docs/sweep.md, texture_px ...): the colour error of the pixels whose
// reference colour comes from a 2D colour texture (material.texture), found as the shadowed
// pixels are: the pixels the reference writes whose RGBA8 colour changes when every colour
// texture is replaced by a constant one. Over them, |model - ref * 255| per R, G, B channel (as
// color_mean and color_max are over every pixel, docs/reference.md).
struct TextureError {
  std::uint64_t pixels = 0;
  double mean = 0, max = 0;
};

bool scene_has_textures(const Scene& sc) {
  return std::any_of(sc.objects.begin(), sc.objects.end(),
                     [](const Object& o) { return o.material && o.material->texture; });
}

// The scene with every object's colour texture a 1 x 1 procedural texture of one colour (an
// unlikely one, so that a texel equal to it is rare), the sampler state kept.
Scene constant_textures(Scene sc) {
  for (Object& o : sc.objects)
    if (o.material && o.material->texture) {
      TextureDesc& t = *o.material->texture;
      t.source = TextureDesc::Source::Checker;
      t.file.clear();
      t.size = 1;
      t.cells = 1;
      t.color0 = t.color1 = {0.51, 0.27, 0.13, 1};
    }
  return sc;
}

TextureError texture_error(const Framebuffer& fb, const ReferenceImage& ref,
                           const ReferenceImage& flat) {
  TextureError t;
  double sum = 0;
  auto rgba8 = [](double v) { return std::nearbyint(std::clamp(v, 0.0, 1.0) * 255.0); };
  for (std::size_t i = 0; i < fb.color.size(); ++i) {
    if (!ref.written[i]) continue;
    bool textured = false;
    for (int c = 0; c < 4; ++c)
      textured =
          textured || rgba8(ref.rgba[i][std::size_t(c)]) != rgba8(flat.rgba[i][std::size_t(c)]);
    if (!textured) continue;
    ++t.pixels;
    for (int c = 0; c < 3; ++c) {
      const double e =
          std::fabs(double(fb.color[i][std::size_t(c)]) - ref.rgba[i][std::size_t(c)] * 255.0);
      t.max = std::max(t.max, e);
      sum += e;
    }
  }
  if (t.pixels) t.mean = sum / (3.0 * double(t.pixels));
  return t;
}

// What one render gives the measurements.
struct Rendered {
  const Framebuffer* fb = nullptr;
  const PipelineStats* stats = nullptr;
  Budgets budgets;
  PrecisionConfig precision;
  std::optional<timing::TimingReport> trep;
  std::optional<CompareReport> rep;
  std::optional<ShadowReport> shadows;  // scenes with a light casting shadows
  std::optional<TextureError> texture;  // scenes with a 2D colour texture
  std::optional<double> zfight;
  std::string render_s, back_end_s, timing_s, reference_s;  // host.csv's cells
};

}  // namespace

SceneResult run_sweep_scene(const SweepSpec& spec, const SweepPoint& point, int scene,
                            const SweepBaseline* base, SweepBaseline* keep) {
  SceneResult out;
  out.cells = identity(spec, point, scene);
  out.host = out.cells;
  const std::size_t n_metrics = metric_columns(spec).size();
  auto invalid = [&](const ConfigError& e) {
    const std::string status = "invalid: " + printable(e.what(), 300);
    out.cells.push_back(status);
    out.cells.resize(out.cells.size() + n_metrics);
    out.host.push_back(status);
    out.host.resize(out.host.size() + 4);
    return out;
  };
  const SweepInput& in = spec.inputs[std::size_t(scene)];
  const std::string& path = spec.scene_paths[std::size_t(scene)];
  std::optional<Scene> sc;
  std::optional<PrecisionConfig> prec;
  std::optional<timing::TimingConfig> tcfg;
  try {
    if (in.kind == SweepInputKind::Scene) {
      sc = load_scene(path, point.scene_overrides);
      prec = sc->precision;
    } else {
      prec = sweep_input_precision(spec, scene, point.scene_overrides);
    }
    // A z-fight pair has no timing (render_pair records no work).
    if (spec.timing && in.kind != SweepInputKind::Zfight)
      tcfg = timing::timing_config_from_overrides(point.timing_overrides);
    (void)derive_budgets(*prec);
  } catch (const ConfigError& e) {
    // A combination the model refuses (each value alone was checked when the sweep started).
    return invalid(e);
  }

  timing::WorkRecorder recorder;
  std::optional<EffectsResult> er;
  std::optional<RenderResult> rr;
  std::optional<PairImage> pair;
  std::optional<Scene> list_settings;  // a triangle list's render, as its reference's settings
  Rendered m;
  m.precision = *prec;
  // Host times: the CPU time of the work, the minimum over host_repeats runs of it (the first
  // run's results are kept; the others are timed and dropped): a noisy machine slows runs, never
  // speeds them. host_back_end_s is the pipeline's own (wall-clock) setup + raster time, the
  // minimum over the same runs.
  const int reps = std::max(1, spec.host_repeats);
  auto fastest = [&](auto&& work) {
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < reps; ++r) {
      const double t = cpu_seconds();
      work(r);
      best = std::min(best, cpu_seconds() - t);
    }
    return best;
  };
  try {
    double back_end = std::numeric_limits<double>::infinity();
    if (in.kind == SweepInputKind::Scene) {
      m.render_s = num(fastest([&](int r) {
        if (r == 0) {
          er.emplace(render_effects(*sc, tcfg ? &recorder : nullptr));
          back_end = std::min(back_end, er->main.stats.host.setup + er->main.stats.host.raster);
          return;
        }
        timing::WorkRecorder again;
        const EffectsResult e = render_effects(*sc, tcfg ? &again : nullptr);
        back_end = std::min(back_end, e.main.stats.host.setup + e.main.stats.host.raster);
      }));
      m.fb = &er->main.fb;
      m.stats = &er->main.stats;
      m.budgets = er->main.budgets;
    } else if (in.kind == SweepInputKind::Triangles) {
      // As `fxraster raster` renders the list (model/cli/cmd_raster.cpp).
      RasterCoreConfig cfg;
      cfg.width = in.width;
      cfg.height = in.height;
      cfg.viewport = {0, 0, in.width, in.height};
      cfg.precision = *prec;
      cfg.depth_func = in.depth_func;
      cfg.cull = in.cull;
      m.render_s = num(fastest([&](int r) {
        if (r == 0) {
          rr.emplace(render_triangle_file(path, in.window, cfg, tcfg ? &recorder : nullptr));
          back_end = std::min(back_end, rr->stats.host.setup + rr->stats.host.raster);
          return;
        }
        timing::WorkRecorder again;
        const RenderResult e = render_triangle_file(path, in.window, cfg, tcfg ? &again : nullptr);
        back_end = std::min(back_end, e.stats.host.setup + e.stats.host.raster);
      }));
      m.fb = &rr->fb;
      m.stats = &rr->stats;
      m.budgets = rr->budgets;
      // What the list's render uses, for its float64 reference: the raster core's framebuffer,
      // viewport, clear values, depth test and cull, the clipper's conventions and depth range,
      // and the point's tie rule and depth format.
      const ClipConfig clip;
      Scene& ls = list_settings.emplace();
      ls.width = cfg.width;
      ls.height = cfg.height;
      ls.viewport = cfg.viewport;
      ls.scissor = cfg.scissor;
      for (int c = 0; c < 4; ++c)
        ls.clear_color[std::size_t(c)] = cfg.clear_rgba[std::size_t(c)] / 255.0;
      ls.clear_depth = cfg.clear_depth;
      ls.depth_near = clip.depth_near;
      ls.depth_far = clip.depth_far;
      ls.viewport_convention = clip.convention;
      ls.clip_depth = clip.clip_depth;
      ls.depth_func = cfg.depth_func;
      ls.depth_write = cfg.depth_write;
      ls.cull = cfg.cull;
      ls.front_ccw = cfg.front_ccw;
      ls.precision = cfg.precision;
    } else {
      const std::vector<DepthSetup> setups = zfight_config(false).setups;
      const auto it = std::find_if(setups.begin(), setups.end(),
                                   [&](const DepthSetup& d) { return d.name == in.setup; });
      pair.emplace();
      m.render_s = num(fastest([&](int r) {
        PairImage again;
        PairImage* img = r == 0 ? &*pair : &again;
        const PairRender pr = render_pair(*prec, it->reversed, in.size, 1.0, in.ratio, in.z,
                                          in.d_rel * in.z, in.tilted, img);
        if (r == 0) m.zfight = pr.fraction;
        back_end = std::min(back_end, img->stats.host.setup + img->stats.host.raster);
      }));
      m.fb = &pair->fb;
      m.stats = &pair->stats;
      m.budgets = derive_budgets(*prec);
    }
    m.back_end_s = num(back_end);
    if (tcfg) {
      m.timing_s = num(fastest([&](int r) {
        timing::TimingReport t = timing::run_timing(*tcfg, recorder.trace());
        if (r == 0) m.trep = std::move(t);
      }));
    } else if (in.kind == SweepInputKind::Scene) {
      m.timing_s = num(0.0);
    }
    if (spec.reference && in.kind == SweepInputKind::Triangles) {
      // The list's float64 reference (render_reference_triangles), rendered at every point: the
      // tie rule and the depth format it is compared in are the point's.
      m.reference_s = num(fastest([&](int r) {
        const ReferenceImage ref = render_reference_triangles(
            *list_settings, load_reference_triangles(path, in.window), in.window);
        CompareReport rep = compare(rr->fb, ref, *list_settings);
        if (r == 0) m.rep = std::move(rep);
      }));
    }
    if (spec.reference && in.kind == SweepInputKind::Scene) {
      // Scenes and triangle lists have a float64 reference (the z-fight study has none: its
      // accuracy columns are empty).
      m.reference_s = num(fastest([&](int r) {
        const ReferenceImage ref = render_reference(er->prepared);
        CompareReport rep = compare(er->main.fb, ref, er->prepared);
        std::optional<ShadowReport> shadows;
        if (scene_casts_shadows(*sc)) {
          // The shadow classification (compare_shadows): both renderers once more with no light
          // casting shadows (timed with the reference).
          Scene unshadowed = *sc;
          for (SceneLight& l : unshadowed.lights)
            l.casts_shadows = false;
          const EffectsResult eu = render_effects(unshadowed, nullptr);
          shadows = compare_shadows(er->main.fb, eu.main.fb, ref, render_reference(eu.prepared));
        }
        std::optional<TextureError> texture;
        if (scene_has_textures(er->prepared)) {
          // The textured pixels: the reference once more with every colour texture constant.
          const ReferenceImage flat = render_reference(constant_textures(er->prepared));
          texture = texture_error(er->main.fb, ref, flat);
        }
        if (r == 0) {
          m.rep = std::move(rep);
          m.shadows = std::move(shadows);
          m.texture = texture;
        }
      }));
    } else if (in.kind == SweepInputKind::Scene) {
      m.reference_s = num(0.0);
    }
  } catch (const ConfigError& e) {
    // Some refusals come only from the blocks a render builds (the interpolators' 128-bit
    // product, a shadow map's size against max_viewport_bits). The baseline rendered (it runs
    // first), so its scene, meshes and textures are fine: at any other point such an error is
    // the configuration's. At the baseline it is the scene's, and the sweep stops.
    if (point.index == 0) throw;
    return invalid(e);
  }
  const Framebuffer& fb = *m.fb;

  std::vector<std::string>& c = out.cells;
  c.push_back("ok");
  c.push_back(num(m.stats->raster.fragments));
  c.push_back(num(m.stats->rop.pixels_written));
  if (m.rep) {
    const CompareReport* rep = &*m.rep;
    c.push_back(num(rep->coverage_mismatch));
    c.push_back(num(rep->fragment_count_mismatch));
    c.push_back(rep->depth_unit);
    for (const double v : {rep->depth_p50, rep->depth_p99, rep->depth_max, rep->depth_mean})
      c.push_back(num(v));
    c.push_back(rep->eye_available ? num(rep->eye_max) : "");
    c.push_back(rep->eye_available ? num(rep->eye_rel_max) : "");
    c.push_back(num(rep->color_max));
    c.push_back(num(rep->color_mean));
    c.push_back(rep->psnr_db ? num(*rep->psnr_db) : "inf");
    c.push_back(num(rep->color_pixels_off));
    c.push_back(m.shadows ? num(m.shadows->reference_shadowed) : "");
    c.push_back(m.shadows ? num(m.shadows->mismatch) : "");
    c.push_back(m.texture ? num(m.texture->pixels) : "");
    c.push_back(m.texture && m.texture->pixels ? num(m.texture->mean) : "");
    c.push_back(m.texture && m.texture->pixels ? num(m.texture->max) : "");
  } else if (spec.reference) {
    c.resize(c.size() + 18);  // no reference for this input
  }
  // Pixels that differ from the baseline's render of the scene (0 for the baseline itself; every
  // pixel when the framebuffer size differs).
  std::uint64_t changed_color = 0, changed_depth = 0;
  const std::vector<std::uint32_t>& depth = fb.depth.data();
  if (base) {
    const std::size_t n = fb.color.size();
    if (base->width != fb.width || base->height != fb.height) {
      changed_color = changed_depth = n;
    } else {
      const bool same_format = base->depth_format == fb.depth_format;
      for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t rgba = 0;
        std::memcpy(&rgba, fb.color[i].data(), 4);
        changed_color += rgba != base->color[i];
        changed_depth += same_format ? depth[i] != base->depth[i]
                                     : depth_to_double(fb.depth_format, depth[i]) !=
                                           depth_to_double(base->depth_format, base->depth[i]);
      }
    }
  }
  c.push_back(num(changed_color));
  c.push_back(num(changed_depth));
  if (spec.has_zfight()) c.push_back(m.zfight ? num(*m.zfight) : "");
  if (m.trep) {
    c.push_back(num(m.trep->cycles));
    c.push_back(num(m.trep->frame_time_us()));
    c.push_back(timing::bottleneck_name(*m.trep));
  } else if (spec.timing) {
    c.resize(c.size() + 3);  // no timing for this input
  }
  c.push_back(std::to_string(m.budgets.edge_value_bits));
  c.push_back(std::to_string(m.budgets.persp_sum_bits));
  c.push_back(std::to_string(m.budgets.depth_eval_bits));
  for (const auto& [name, value] : datapath_cost_columns(datapath_cost(m.precision, m.budgets)))
    c.push_back(num(value));
  if (c.size() != out.host.size() + 1 + n_metrics)
    throw InternalError("sweep: a row's cells do not match its columns");

  out.host.push_back("ok");
  out.host.push_back(m.render_s);
  out.host.push_back(m.back_end_s);
  out.host.push_back(m.timing_s);
  out.host.push_back(m.reference_s);

  if (keep) {
    keep->width = fb.width;
    keep->height = fb.height;
    keep->depth_format = fb.depth_format;
    keep->color.resize(fb.color.size());
    for (std::size_t i = 0; i < fb.color.size(); ++i)
      std::memcpy(&keep->color[i], fb.color[i].data(), 4);
    keep->depth = depth;
  }
  return out;
}

ordered_json record_to_json(const PointRecord& r) {
  ordered_json scenes = ordered_json::array();
  for (const SceneResult& s : r.scenes)
    scenes.push_back({{"cells", s.cells}, {"host", s.host}});
  return {{"run_key", hex64(r.key)},
          {"point", r.point},
          {"point_hash", hex64(r.point_hash)},
          {"scenes", scenes}};
}

PointRecord record_from_json(const json& j, const std::string& source) {
  auto bad = [&](const std::string& why) -> PointRecord {
    throw ConfigError("", source + ": not a sweep point record (" + why + ")");
  };
  if (!j.is_object()) return bad("not an object");
  PointRecord r;
  auto hex = [&](const char* key, std::uint64_t& out) {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_string() || it->get<std::string>().size() != 16) {
      bad(std::string("no ") + key);
      return;
    }
    out = std::stoull(it->get<std::string>(), nullptr, 16);
  };
  hex("run_key", r.key);
  hex("point_hash", r.point_hash);
  const auto p = j.find("point");
  if (p == j.end() || !p->is_number_integer()) return bad("no point");
  r.point = p->get<int>();
  const auto sc = j.find("scenes");
  if (sc == j.end() || !sc->is_array()) return bad("no scenes");
  for (const json& s : *sc) {
    SceneResult res;
    if (!s.is_object() || !s.contains("cells") || !s.contains("host")) return bad("a scene entry");
    for (const char* key : {"cells", "host"}) {
      const json& a = s[key];
      if (!a.is_array()) return bad(std::string("a scene's ") + key);
      for (const json& v : a) {
        if (!v.is_string()) return bad(std::string("a scene's ") + key);
        (std::strcmp(key, "cells") == 0 ? res.cells : res.host).push_back(v.get<std::string>());
      }
    }
    r.scenes.push_back(std::move(res));
  }
  return r;
}

namespace {

template <class Cells>
std::string assemble(const std::vector<std::string>& header, const std::vector<PointRecord>& recs,
                     Cells cells) {
  std::string text = csv_line(header);
  for (const PointRecord& r : recs)
    for (const SceneResult& s : r.scenes) {
      const std::vector<std::string>& c = cells(s);
      if (c.size() != header.size())
        throw InternalError("sweep: a record's row does not match the columns");
      text += csv_line(c);
    }
  return text;
}

}  // namespace

std::string sweep_csv(const SweepSpec& spec, const std::vector<PointRecord>& records) {
  return assemble(sweep_columns(spec), records,
                  [](const SceneResult& s) -> const std::vector<std::string>& { return s.cells; });
}

std::string host_csv(const SweepSpec& spec, const std::vector<PointRecord>& records) {
  return assemble(host_columns(spec), records,
                  [](const SceneResult& s) -> const std::vector<std::string>& { return s.host; });
}

std::vector<std::size_t> pareto_front(const std::vector<std::vector<double>>& objectives) {
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < objectives.size(); ++i) {
    bool dominated = false;
    for (std::size_t j = 0; j < objectives.size() && !dominated; ++j) {
      if (i == j) continue;
      bool le = true, lt = false;
      for (std::size_t k = 0; k < objectives[i].size(); ++k) {
        le = le && objectives[j][k] <= objectives[i][k];
        lt = lt || objectives[j][k] < objectives[i][k];
      }
      dominated = le && lt;
    }
    if (!dominated) front.push_back(i);
  }
  return front;
}

std::string pareto_csv(const SweepSpec& spec, const std::vector<PointRecord>& records) {
  const std::vector<std::string> cols = sweep_columns(spec);
  std::vector<std::size_t> obj_col;
  for (const std::string& o : spec.objectives)
    obj_col.push_back(std::size_t(std::find(cols.begin(), cols.end(), o) - cols.begin()));
  const std::size_t status_col = 3 + spec.axes.size();
  std::vector<std::string> header = {"scene", "point", "point_hash"};
  for (const SweepAxis& a : spec.axes)
    header.push_back(a.key);
  for (const std::string& o : spec.objectives)
    header.push_back(o);
  std::string text = csv_line(header);
  for (std::size_t sc = 0; sc < spec.scenes.size(); ++sc) {
    std::vector<const SceneResult*> rows;
    std::vector<std::vector<double>> obj;
    for (const PointRecord& r : records) {
      if (sc >= r.scenes.size()) continue;
      const SceneResult& s = r.scenes[sc];
      if (s.cells[status_col] != "ok") continue;
      std::vector<double> v;
      for (const std::size_t c : obj_col)  // an empty cell (no eye depth): not comparable, +inf
        v.push_back(s.cells[c].empty() ? std::numeric_limits<double>::infinity()
                                       : std::strtod(s.cells[c].c_str(), nullptr));
      rows.push_back(&s);
      obj.push_back(std::move(v));
    }
    for (const std::size_t i : pareto_front(obj)) {
      const std::vector<std::string>& c = rows[i]->cells;
      std::vector<std::string> line = {c[2], c[0], c[1]};
      for (std::size_t k = 0; k < spec.axes.size(); ++k)
        line.push_back(c[3 + k]);
      for (const std::size_t oc : obj_col)
        line.push_back(c[oc]);
      text += csv_line(line);
    }
  }
  return text;
}

}  // namespace fxr::study
